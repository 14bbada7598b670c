#pragma once
// `uwme-sim run`: camera → accelerator view → host → next reference, frame by frame,
// with the outputs of docs/outputs.md.
#include <atomic>
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

#include <functional>

#include <nlohmann/json.hpp>

#include "app/config.h"

namespace uwme::app {

struct RunOptions {
  std::filesystem::path input;
  std::filesystem::path out;
  std::optional<std::string> vcd;
  bool quiet = false;
  bool verbose = false;  // one line per frame on stderr
  bool viz = false;      // per-frame pictures in OUT/viz
  std::string config_file;       // --config, for report.json's "inputs" ("" for the defaults)
  long long frames_to_run = -1;  // set by run_command: the frames the run will do (-1: not known)
};

// Set by SIGINT/SIGTERM: the run finishes the current frame, writes its outputs with
// "interrupted": true and returns 128 + signal.
extern std::atomic<int> g_stop_signal;
void install_stop_handlers();

class FrameSource;
class RunSession;

// A progress line on stderr for a person watching (a terminal), quiet otherwise.
class ProgressLine {
 public:
  // total: the frames the run will do (-1: not known).
  ProgressLine(bool quiet, long long total);
  ~ProgressLine();
  // After frame `frame` (frames.csv's number), `done` frames in all.
  void update(int frame, int done) const;

 private:
  bool enabled_;
  long long total_;
  std::chrono::steady_clock::time_point start_;
  mutable bool shown_ = false;
};

// A model of the accelerator other than the built-in reference model (the SystemC
// views live in their own library, registered by the program that links them).
// check: config errors (ConfigError) before any output is written; run: the frames,
// through session.record_frame; returns the exit status like run_command, fills
// `error`, report.json's "stages" and any extra report blocks.
struct ModelRunner {
  std::function<void(const Config&, const RunOptions&)> check;
  std::function<int(const Config&, const RunOptions&, FrameSource&, RunSession&, std::string& error,
                    nlohmann::json& stages, nlohmann::json& extra)>
      run;
};
void register_model(const std::string& name, ModelRunner runner);

// Runs the configured model. Returns the exit status: 0, 2 (bad input met during the
// run: the outputs of the frames before it are complete) or 128 + signal. Throws
// ConfigError / InputError for problems found before the first frame.
int run_command(const Config& cfg, const RunOptions& options);

}  // namespace uwme::app
