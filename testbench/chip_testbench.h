// Whole-chip testbench: PAL camera -> accelerator board -> PCI -> host, in one
// simulation (thesis fig. 6.1 and 6.15). The host side is the HostDriver module
// (host_driver.h), which talks to the board only through its PCI registers and the
// host RAM the board's DMA uses, and runs the host software through a callback (the
// same code the reference model's run uses).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <systemc>

#include "reference_model/prediction.h"
#include "systemc_modules/accelerator/accelerator.h"
#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/common/video_sample_signal.h"
#include "testbench/host_driver.h"
#include "testbench/pal_source.h"

namespace uwme::tb {

struct ChipClocks {
  double pixel_hz = 8.0e6;
  double memory_hz = 400.0e6 / 3.0;  // PC133 SDRAM
  double compute_hz = 15.0e6;        // fc
  double pci_hz = 33.0e6;
};

struct ChipTestbenchConfig {
  rtl::AcceleratorConfig accelerator;
  ChipClocks clocks;
  PalSourceParams video;           // width/height/clock are set from accelerator/clocks
  bool gated_clocks = true;        // GatedClock domains (docs/clocks.md); false: free-running sc_clocks
  double watchdog_frames = 8.0;    // frame periods without any frame finishing = a hang
  bool stop_when_done = true;      // sc_stop() at the end (false: several benches in one simulation)
  // The pixel line takes the PAL source's posted rows (video_sample_signal.h) unless
  // something traces it; false: one write per pixel always (the twin tests' reference).
  bool posted_video_rows = true;
};

// The board's PCI registers and interrupt as the host sees them, for either view of the
// board (both have the same cmd_* inputs and done_* outputs).
struct HostSignals {
  sc_core::sc_signal<bool> cmd_toggle{"cmd_toggle"}, cmd_has_ref{"cmd_has_ref"}, cmd_keep_ref{"cmd_keep_ref"};
  sc_core::sc_signal<std::uint32_t> done_frames{"done_frames"}, done_pairs{"done_pairs"};
  sc_core::sc_signal<bool> done_dropped{"done_dropped"};

  template <class Board>
  void connect(Board& board, HostDriver& host) {
    board.cmd_toggle_i(cmd_toggle);
    board.cmd_has_ref_i(cmd_has_ref);
    board.cmd_keep_ref_i(cmd_keep_ref);
    board.done_frames_o(done_frames);
    board.done_dropped_o(done_dropped);
    board.done_pairs_o(done_pairs);
    host.cmd_toggle_o(cmd_toggle);
    host.cmd_has_ref_o(cmd_has_ref);
    host.cmd_keep_ref_o(cmd_keep_ref);
    host.done_frames_i(done_frames);
    host.done_dropped_i(done_dropped);
    host.done_pairs_i(done_pairs);
  }
};

// The PAL source's parameters in the chip testbench (either view of the camera):
// one image field per PAL frame (or every field: video.fields = 2), the board's size and
// pixel clock.
PalSourceParams chip_video_params(const ChipTestbenchConfig& c);

// The host driver's parameters: the board's host-RAM layout (either view's host_map(),
// board_protocol.h), the watchdog in frame periods.
template <class Board>
HostDriverParams chip_host_params(const ChipTestbenchConfig& c, const Board& board, int samples_per_line) {
  HostDriverParams p;
  p.map = board.host_map();
  p.width = c.accelerator.width;
  p.height = c.accelerator.height;
  const sc_core::sc_time frame_period =
      sc_core::sc_time(1.0 / c.clocks.pixel_hz, sc_core::SC_SEC) *
      (static_cast<double>(samples_per_line) * c.video.lines_per_frame);
  p.watchdog = frame_period * c.watchdog_frames;
  p.stop_when_done = c.stop_when_done;
  return p;
}

// The camera's next frame for either view: from `next` unless the stream was ended (then
// the host is told so).
bool take_frame(bool end_requested, HostDriver& host, const std::function<bool(cv::Mat&)>& next, cv::Mat& frame);

// What the watchdog's message needs of either view's board: its per-frame monitors
// (board_controller.h), the camera's progress, the matcher's points started in all, and
// the hierarchical names of the blocks a frame passes through.
struct BoardProbe {
  const std::map<int, rtl::FrameMonitor>* monitors = nullptr;
  int frames_sent = 0;
  std::uint64_t points_started = 0;
  std::string video, corner_detector, board, address_generator, matcher, pci;
};
// The block that holds frame k (the watchdog's message), e.g.
// "tb.accelerator.matcher (21 of 100 points started, no last result)".
std::string where_is_frame(const BoardProbe& probe, int k);

class ChipTestbench : public sc_core::sc_module {
 public:
  using NextFrame = std::function<bool(cv::Mat& frame)>;          // false: end of the stream
  using FrameDone = HostDriver::FrameDone;

  ChipTestbench(const sc_core::sc_module_name& name, const ChipTestbenchConfig& config, NextFrame next_frame,
                FrameDone frame_done);

  // The four clock domains: GatedClock or sc_clock (both are sc_signal<bool> channels).
  std::unique_ptr<sc_core::sc_signal<bool>> pixel_clock, memory_clock, compute_clock, pci_clock;
  PalSource video;
  rtl::Accelerator accelerator;
  HostDriver host;

  int frames_in() const { return host.frames_in(); }
  int frames_out() const { return host.frames_out(); }
  const std::vector<HostInterval>& host_intervals() const { return host.intervals(); }
  const std::string& error() const { return host.error(); }  // watchdog / protocol error, empty if none
  bool done() const { return host.done(); }
  const sc_core::sc_event& done_event() const { return host.done_event(); }
  // Stop accepting frames (e.g. on SIGINT): the stream ends after the current one.
  void request_end() { end_requested_ = true; }

 private:

  ChipTestbenchConfig config_;
  NextFrame next_frame_;
  bool end_requested_ = false;

  rtl::VideoSampleSignal pixel{"pixel"};
  sc_core::sc_signal<bool> hsync{"hsync"}, vsync{"vsync"}, field{"field"}, active{"active"};
  HostSignals host_signals_;
};

}  // namespace uwme::tb
