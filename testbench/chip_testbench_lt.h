// Whole-chip testbench of the loosely-timed view: the same pieces as chip_testbench.h —
// the camera (its TLM view, pal_source_lt.h), the board (accelerator_lt.h) and the
// same HostDriver module, which sees the board only through its PCI registers, the
// interrupt and host RAM — so that both views run the host software through the same
// callback and are compared frame by frame.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <systemc>

#include "systemc_modules/accelerator/accelerator_lt.h"
#include "testbench/chip_testbench.h"
#include "testbench/host_driver.h"
#include "testbench/pal_source_lt.h"

namespace uwme::tb {

// The TLM board's configuration from the chip testbench's (clocks, board, quantum).
tlmv::AcceleratorLtConfig accelerator_lt_config(const ChipTestbenchConfig& c, sc_core::sc_time quantum);

class ChipTestbenchLt : public sc_core::sc_module {
 public:
  using NextFrame = ChipTestbench::NextFrame;
  using FrameDone = HostDriver::FrameDone;

  ChipTestbenchLt(const sc_core::sc_module_name& name, const ChipTestbenchConfig& config, sc_core::sc_time quantum,
                  NextFrame next_frame, FrameDone frame_done);

  PalSourceLt video;
  tlmv::AcceleratorLt accelerator;
  HostDriver host;

  int frames_in() const { return host.frames_in(); }
  int frames_out() const { return host.frames_out(); }
  const std::vector<HostInterval>& host_intervals() const { return host.intervals(); }
  const std::string& error() const { return host.error(); }
  bool done() const { return host.done(); }
  void request_end() { end_requested_ = true; }

 private:
  NextFrame next_frame_;
  bool end_requested_ = false;
  HostSignals host_signals_;
};

}  // namespace uwme::tb
