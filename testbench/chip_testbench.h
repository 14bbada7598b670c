// Whole-chip testbench: PAL camera -> accelerator board -> PCI -> host, in one
// simulation (thesis fig. 6.1 and 6.15). The host side is the HostDriver module
// (host_driver.h), which talks to the board only through its PCI registers and the
// host RAM the board's DMA uses, and runs the host software through a callback (the
// same code the reference model's run uses).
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
};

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

  sc_core::sc_signal<std::uint8_t> pixel{"pixel"};
  sc_core::sc_signal<bool> hsync{"hsync"}, vsync{"vsync"}, field{"field"}, active{"active"};
  sc_core::sc_signal<bool> cmd_toggle{"cmd_toggle"}, cmd_has_ref{"cmd_has_ref"};
  sc_core::sc_signal<std::uint32_t> done_frames{"done_frames"}, done_pairs{"done_pairs"};
  sc_core::sc_signal<bool> done_dropped{"done_dropped"};
};

}  // namespace uwme::tb
