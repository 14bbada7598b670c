#pragma once
// What the two SystemC views of the board (--model rtl, --model tlm) share in a run:
// the testbench's callbacks (the next frame from the input; on each finished frame the
// session's host software and its reply), the kernel's report handling around
// sc_start(), the stages measured from the board's per-frame monitors, and the frame
// schedule (schedule.csv / schedule.png). run_rtl.cpp and run_tlm.cpp add what only
// their view has.
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "app/config.h"
#include "app/run.h"
#include "app/session.h"
#include "testbench/chip_testbench.h"

namespace uwme::app {

// The chip testbench's configuration from the run's config (both views).
tb::ChipTestbenchConfig chip_config(const Config& cfg);

// What both SystemC views need of the config (a PCI of 1, 2 or 4 bytes per clock, the
// PAL camera's 25 frames/s) and the board's own limits: `check_board` throws
// std::invalid_argument with a message that starts with the key ("match.prefilter: ...").
// Throws ConfigError naming the key.
void check_chip_config(const Config& cfg, const std::function<void(const tb::ChipTestbenchConfig&)>& check_board);

class ChipRun {
 public:
  ChipRun(const Config& cfg, const RunOptions& options, FrameSource& source, RunSession& session,
          std::string& error);

  // The testbench's callbacks; they refer to this object.
  tb::ChipTestbench::NextFrame next_frame();
  tb::HostDriver::FrameDone frame_done();

  // sc_start() with the kernel's errors turned into this run's error (exit status 2);
  // `view` names the model in the message ("RTL", "TLM").
  void simulate(const char* view, const std::string& bench_error);

  // report.json "stages" from the board's monitors.
  nlohmann::json stages(const std::map<int, rtl::FrameMonitor>& monitors, std::uint64_t corner_latency_cycles,
                        const char* timing_source) const;
  // schedule.csv and schedule.png (thesis fig. 6.15) as the simulation ran the frames.
  void write_schedule(const std::map<int, rtl::FrameMonitor>& monitors,
                      const std::vector<tb::HostInterval>& host) const;

  const tb::ChipTestbenchConfig& chip() const { return chip_; }
  int status() const { return status_; }

 private:
  const RunOptions& options_;
  FrameSource& source_;
  RunSession& session_;
  std::string& error_;
  tb::ChipTestbenchConfig chip_;
  ProgressLine progress_;
  std::deque<FrameNotes> pending_notes_;  // per frame that entered the board, oldest first
  long long max_frames_ = 0;
  int status_ = 0;
  int entered_ = 0;
};

}  // namespace uwme::app
