// The host PC's side of the accelerator board (thesis 4.2.2 and fig. 6.15), as a SystemC
// module that sees the board only as a PCI device: its status registers and interrupt
// (done_frames_i counts finished frames; done_dropped_i, done_pairs_i describe the last
// one), its command register (cmd_toggle_o, cmd_has_ref_o, cmd_keep_ref_o) and the host RAM the board's
// bus-master DMA reads and writes (the PciDma's host buffer, laid out as
// board::HostMemoryMap, board_protocol.h).
// Per finished frame it reads the pairs and the current image from RAM, hands them to
// the host software (a callback: the code every model's run shares), lets the host's
// modelled CPU time pass (HostReply::host_time), writes the next reference image and
// prediction into RAM and toggles the command register (with HostReply::command_first
// the command goes before the host's time). It ends the simulation when the
// video stream has ended and every frame that entered the board has come back; a
// watchdog turns a board that stops finishing frames into an error.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <systemc>

#include "reference_model/prediction.h"
#include "systemc_modules/board_controller/board_controller.h"
#include "systemc_modules/board_protocol/board_protocol.h"
#include "systemc_modules/common/sc_compat.h"

namespace uwme::tb {

struct ReceivedPair {
  int point = 0;
  int cx = 0, cy = 0, rx = 0, ry = 0;
  std::int32_t score = 0;
  // The board's texture decision (its record's fourth word), with the unit on the board.
  std::optional<rtl::PairTextureWord> texture;
};

struct ChipFrame {
  int frame = 0;
  bool dropped = false;
  cv::Mat image;                   // the current image as received over PCI
  std::vector<ReceivedPair> pairs; // kept pairs, in point order
  rtl::FrameMonitor monitor;       // the board's timing of the frame (measurement, not PCI)
};

// What the host decides after a frame: the reference for the next frame.
struct HostReply {
  bool has_reference = false;
  cv::Mat reference;               // CV_8UC1, width x height
  // The board keeps the reference it has (the same image as the last command's): only
  // the prediction goes down (thesis 4.2.2: I_r(k+1) = I_r(k) while the overlap lasts).
  bool keep_reference = false;
  FixedHomography prediction = FixedHomography::identity();
  // The host CPU's (modelled) time for this frame: the command goes down this much after
  // the frame's results were read,
  sc_core::sc_time host_time = sc_core::SC_ZERO_TIME;
  // or at once, before the host's work on the frame (a decision that lags a frame: the
  // command was decided from the frame before, host.decision_lag).
  bool command_first = false;
};

// When the host worked on a frame (simulated time, µs).
struct HostInterval {
  int frame = -1;
  double start_us = 0, end_us = 0;
};

struct HostDriverParams {
  board::HostMemoryMap map;     // where the board's DMA puts and takes things in host RAM
  int width = 0, height = 0;    // the images'
  sc_core::sc_time watchdog;    // no frame finishing for this long = a hang
  bool stop_when_done = true;   // sc_stop() at the end
};

class HostDriver : public sc_core::sc_module {
 public:
  using FrameDone = std::function<HostReply(const ChipFrame& frame)>;
  using MonitorProbe = std::function<rtl::FrameMonitor(int frame)>;

  sc_core::sc_in<std::uint32_t> done_frames_i{"done_frames_i"}, done_pairs_i{"done_pairs_i"};
  sc_core::sc_in<bool> done_dropped_i{"done_dropped_i"};
  sc_core::sc_out<bool> cmd_toggle_o{"cmd_toggle_o"}, cmd_has_ref_o{"cmd_has_ref_o"}, cmd_keep_ref_o{"cmd_keep_ref_o"};

  UWME_SC_HAS_PROCESS(HostDriver);
  HostDriver(const sc_core::sc_module_name& name, std::vector<std::uint8_t>& ram, const HostDriverParams& params,
             FrameDone frame_done, MonitorProbe monitor);

  // From the testbench's video source: a frame entered the board / the stream ended.
  void frame_entered() { ++frames_in_; }
  void stream_ended();
  bool stream_has_ended() const { return stream_ended_; }

  int frames_in() const { return frames_in_; }
  int frames_out() const { return frames_out_; }
  const std::vector<HostInterval>& intervals() const { return intervals_; }
  const std::string& error() const { return error_; }  // watchdog / protocol error, empty if none
  // Names the block that holds frame k (the watchdog's message), e.g.
  // "tb.accelerator.matcher (points started, no last result)".
  void set_stuck_probe(std::function<std::string(int frame)> probe) { stuck_probe_ = std::move(probe); }
  bool done() const { return done_; }
  const sc_core::sc_event& done_event() const { return done_event_; }

 private:
  void run();
  ChipFrame read_frame(int k);
  void send_command(const HostReply& reply);

  std::vector<std::uint8_t>& ram_;
  HostDriverParams params_;
  FrameDone frame_done_;
  MonitorProbe monitor_;
  std::function<std::string(int)> stuck_probe_;
  int frames_in_ = 0, frames_out_ = 0;
  bool stream_ended_ = false, done_ = false;
  std::string error_;
  std::vector<HostInterval> intervals_;
  sc_core::sc_event done_event_, stream_end_event_;
};

}  // namespace uwme::tb
