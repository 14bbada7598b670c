// Whole-chip testbench: PAL camera -> accelerator board -> PCI -> host, in one
// simulation (thesis fig. 6.1 and 6.15). The host side is a thread that plays the
// host PC's driver: it waits for the board's interrupt (done_frames_o), reads the pairs
// and the current image from host memory (where the board's DMA put them), hands them
// to the host software (a callback: the same code the reference model's run uses) and
// writes the next reference image and prediction into host memory, then the command
// register. It ends the simulation when the video stream has ended and every frame
// that entered the board has come back.
#pragma once

#include <functional>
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
};

struct ReceivedPair {
  int point = 0;
  int cx = 0, cy = 0, rx = 0, ry = 0;
  std::int32_t score = 0;
};

struct ChipFrame {
  int frame = 0;
  bool dropped = false;
  cv::Mat image;                   // the current image as received over PCI
  std::vector<ReceivedPair> pairs; // kept pairs, in point order
  rtl::FrameMonitor monitor;
};

// What the host decides after a frame: the reference for the next frame.
struct HostReply {
  bool has_reference = false;
  cv::Mat reference;               // CV_8UC1, width x height
  FixedHomography prediction = FixedHomography::identity();
  // The host CPU's (modelled) time for this frame: the command goes down this much after
  // the frame's results were read.
  sc_core::sc_time host_time = sc_core::SC_ZERO_TIME;
};

// When the host worked on a frame (simulated time, µs).
struct HostInterval {
  int frame = -1;
  double start_us = 0, end_us = 0;
};

class ChipTestbench : public sc_core::sc_module {
 public:
  using NextFrame = std::function<bool(cv::Mat& frame)>;          // false: end of the stream
  using FrameDone = std::function<HostReply(const ChipFrame& frame)>;

  UWME_SC_HAS_PROCESS(ChipTestbench);
  ChipTestbench(const sc_core::sc_module_name& name, const ChipTestbenchConfig& config, NextFrame next_frame,
                FrameDone frame_done);

  // The four clock domains: GatedClock or sc_clock (both are sc_signal<bool> channels).
  std::unique_ptr<sc_core::sc_signal<bool>> pixel_clock, memory_clock, compute_clock, pci_clock;
  PalSource video;
  rtl::Accelerator accelerator;

  int frames_in() const { return frames_in_; }
  int frames_out() const { return frames_out_; }
  const std::vector<HostInterval>& host_intervals() const { return host_intervals_; }
  const std::string& error() const { return error_; }  // watchdog / protocol error, empty if none
  bool done() const { return done_; }
  const sc_core::sc_event& done_event() const { return done_event_; }
  // Stop accepting frames (e.g. on SIGINT): the stream ends after the current one.
  void request_end() { end_requested_ = true; }

 private:
  void host_thread();
  ChipFrame read_frame(int k);
  void send_command(const HostReply& reply);
  std::vector<HostInterval> host_intervals_;

  ChipTestbenchConfig config_;
  NextFrame next_frame_;
  FrameDone frame_done_;
  int frames_in_ = 0, frames_out_ = 0;
  bool stream_ended_ = false, end_requested_ = false;
  std::string error_;
  bool done_ = false;
  sc_core::sc_event done_event_, stream_end_event_;

  sc_core::sc_signal<std::uint8_t> pixel{"pixel"};
  sc_core::sc_signal<bool> hsync{"hsync"}, vsync{"vsync"}, field{"field"}, active{"active"};
  sc_core::sc_signal<bool> cmd_toggle{"cmd_toggle"}, cmd_has_ref{"cmd_has_ref"};
  sc_core::sc_signal<std::uint32_t> done_frames{"done_frames"}, done_pairs{"done_pairs"};
  sc_core::sc_signal<bool> done_dropped{"done_dropped"};
};

}  // namespace uwme::tb
