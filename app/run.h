#pragma once
// `uwme-sim run`: camera → accelerator view → host → next reference, frame by frame,
// with the outputs of SPEC §9.
#include <atomic>
#include <filesystem>
#include <optional>
#include <string>

#include "app/config.h"

namespace uwme::app {

struct RunOptions {
  std::filesystem::path input;
  std::filesystem::path out;
  std::optional<std::string> vcd;
  bool quiet = false;
};

// Set by SIGINT/SIGTERM: the run finishes the current frame, writes its outputs with
// "interrupted": true and returns 128 + signal.
extern std::atomic<int> g_stop_signal;
void install_stop_handlers();

// Runs the configured model. Returns the exit status: 0, 2 (bad input met during the
// run: the outputs of the frames before it are complete) or 128 + signal. Throws
// ConfigError / InputError for problems found before the first frame.
int run_command(const Config& cfg, const RunOptions& options);

}  // namespace uwme::app
