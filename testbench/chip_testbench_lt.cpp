#include "testbench/chip_testbench_lt.h"

namespace uwme::tb {

namespace {

PalSourceParams video_params(const ChipTestbenchConfig& c) {
  PalSourceParams p = c.video;
  p.width = c.accelerator.width;
  p.height = c.accelerator.height;
  p.clock_hz = c.clocks.pixel_hz;
  p.fields_per_image = 2;  // one field per PAL frame is processed (25 images/s)
  return p;
}

HostDriverParams host_params(const ChipTestbenchConfig& c, const tlmv::AcceleratorLt& board,
                             int samples_per_line) {
  HostDriverParams p;
  p.map.prediction = board.prediction_addr();
  p.map.reference = board.reference_addr();
  p.map.pairs = board.pairs_addr();
  p.map.image = board.image_addr();
  p.map.width = c.accelerator.width;
  p.map.height = c.accelerator.height;
  const sc_core::sc_time frame_period =
      sc_core::sc_time(1.0 / c.clocks.pixel_hz, sc_core::SC_SEC) * (2.0 * samples_per_line * 312.5);
  p.watchdog = frame_period * c.watchdog_frames;
  p.stop_when_done = c.stop_when_done;
  return p;
}

}  // namespace

tlmv::AcceleratorLtConfig accelerator_lt_config(const ChipTestbenchConfig& c, sc_core::sc_time quantum) {
  tlmv::AcceleratorLtConfig a;
  a.board = c.accelerator;
  a.board.pci.clock_hz = c.clocks.pci_hz;
  a.board.sdram.clock_hz = c.clocks.memory_hz;
  a.pixel_hz = c.clocks.pixel_hz;
  a.compute_hz = c.clocks.compute_hz;
  a.quantum = quantum;
  return a;
}

ChipTestbenchLt::ChipTestbenchLt(const sc_core::sc_module_name& name, const ChipTestbenchConfig& config,
                                 sc_core::sc_time quantum, NextFrame next_frame, FrameDone frame_done)
    : sc_core::sc_module(name),
      video("video", video_params(config)),
      accelerator("accelerator", accelerator_lt_config(config, quantum)),
      host("host", accelerator.pci.host(), host_params(config, accelerator, video.timing().samples_per_line),
           std::move(frame_done), [this](int k) { return accelerator.monitors().at(k); }),
      next_frame_(std::move(next_frame)) {
  video.socket.bind(accelerator.video);
  video.set_frame_callback([this](cv::Mat& frame) {
    if (end_requested_ || host.stream_has_ended() || !next_frame_(frame)) {
      host.stream_ended();
      return false;
    }
    host.frame_entered();
    return true;
  });
  accelerator.cmd_toggle_i(cmd_toggle);
  accelerator.cmd_has_ref_i(cmd_has_ref);
  accelerator.done_frames_o(done_frames);
  accelerator.done_dropped_o(done_dropped);
  accelerator.done_pairs_o(done_pairs);
  host.cmd_toggle_o(cmd_toggle);
  host.cmd_has_ref_o(cmd_has_ref);
  host.done_frames_i(done_frames);
  host.done_dropped_i(done_dropped);
  host.done_pairs_i(done_pairs);
}

}  // namespace uwme::tb
