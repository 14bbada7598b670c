#include "testbench/chip_testbench_lt.h"

namespace uwme::tb {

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
      video("video", chip_video_params(config)),
      accelerator("accelerator", accelerator_lt_config(config, quantum)),
      host("host", accelerator.pci.host(), chip_host_params(config, accelerator, video.timing().samples_per_line),
           std::move(frame_done), [this](int k) { return accelerator.monitors().at(k); }),
      next_frame_(std::move(next_frame)) {
  video.socket.bind(accelerator.video);
  video.set_frame_callback([this](cv::Mat& frame) { return take_frame(end_requested_, host, next_frame_, frame); });
  host_signals_.connect(accelerator, host);
  host.set_stuck_probe([this](int k) {
    const tlmv::AcceleratorLt& a = accelerator;
    return where_is_frame({&a.monitors(), video.frames_sent(), a.points_started(), video.name(),
                           a.corner_detector.name(), a.board.name(), a.address_generator.name(), a.matcher.name(),
                           a.pci.name()},
                          k);
  });
}

}  // namespace uwme::tb
