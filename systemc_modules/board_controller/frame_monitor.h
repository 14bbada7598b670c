#pragma once
// Per-frame performance monitors of the board (simulation instrumentation, not
// hardware): what each view of the board controller measured of one frame, in the
// units frames.csv, schedule.csv and report.json give them (docs/outputs.md).
#include <cstdint>
#include <string>

namespace uwme::rtl {

// Performance monitors of one frame (simulation instrumentation, not hardware).
struct FrameMonitor {
  int frame = -1;
  bool dropped = false;
  std::string drop_reason;          // board::drop_reason_text (frames.csv, report.json)
  bool has_reference = false;
  std::uint32_t corners = 0, pairs = 0;
  std::uint64_t corner_cycles = 0;   // pixel clocks, last pixel -> list read out
  std::uint64_t corner_latency = 0;  // pixel clocks, eq. 6.13 as the detector measured it
  std::uint64_t fetch_cycles = 0;    // fc clocks, list release -> first point started
  std::uint64_t match_cycles = 0;    // fc clocks, first point started -> last result
  std::uint64_t array_cycles = 0;    // fc clocks between the first and the last start (T_PE each with one lane)
  double array_schedule_cycles = 0;  // one PE array's cycles per point (the matcher's count: eq. 6.14, table 5.2)
  std::uint64_t stall_cycles = 0;    // fc clocks the matcher waited for a window (from the AG)
  double capture_start_us = 0, capture_end_us = 0, corner_end_us = 0;
  double release_us = 0, first_start_us = 0, last_result_us = 0;
  double ref_down_start_us = -1, ref_down_end_us = -1;
  double pairs_up_start_us = 0, pairs_up_end_us = 0, image_up_start_us = 0, image_up_end_us = 0;
  double pci_us = 0;                 // the same, as simulated time (in the time resolution's grid)
  std::uint64_t pci_clocks = 0;      // PCI clocks of the frame's DMA jobs, each from its start edge to done
};

}  // namespace uwme::rtl
