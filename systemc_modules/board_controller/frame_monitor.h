#pragma once
// Per-frame performance monitors of the board (simulation instrumentation, not
// hardware): what each view of the board controller measured of one frame, in the
// units frames.csv, schedule.csv and report.json give them (docs/outputs.md).
#include <cstdint>
#include <functional>
#include <map>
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
  // The texture unit (partition.texture = board): its compute clocks (texture_frame_cycles),
  // the memory clocks it waited for its patches, and its stage (start -1: none).
  std::uint64_t texture_cycles = 0, texture_fetch_cycles = 0;
  double texture_start_us = -1, texture_end_us = -1;
  double pairs_up_start_us = 0, pairs_up_end_us = 0, image_up_start_us = 0, image_up_end_us = 0;
  double pci_us = 0;                 // the same, as simulated time (in the time resolution's grid)
  std::uint64_t pci_clocks = 0;      // PCI clocks of the frame's DMA jobs, each from its start edge to done
  std::uint64_t pci_bytes_down = 0, pci_bytes_up = 0;  // the lengths of the frame's DMA jobs
};

// What the RTL board controller's four clock-domain modules measure, in one place: each
// writes the fields of the frames it handles (a frame's monitor is complete once the
// host has its interrupt). Instrumentation only: no module decides anything from it.
struct FrameMonitorLog {
  std::map<int, FrameMonitor> frames;
  std::uint64_t corner_latency = 0;                 // eq. 6.13, the last non-zero probe
  std::function<std::uint64_t()> latency_probe;     // the corner detector's measurement
  // The matcher side's times of the frame being matched; the memory side copies them into
  // that frame's monitor when its match toggle arrives.
  double first_start_us = 0, last_start_us = 0, last_result_us = 0;
  double fclk_period_us = 0;  // the matcher clock's (its cycle counts), from the matcher side
  // The texture unit's cumulative counters (its compute_cycles() and fetch_cycles()), with
  // the unit on the board; the memory side takes each frame's share.
  std::function<std::uint64_t()> texture_compute_probe, texture_fetch_probe;
};

}  // namespace uwme::rtl
