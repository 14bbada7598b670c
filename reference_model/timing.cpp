#include "reference_model/timing.h"

#include "reference_model/bit_widths.h"
#include "reference_model/pair_list.h"   // the pair list's sizes
#include "reference_model/prediction.h"  // kPredictionBytes, nine Q39.24 words

#include <algorithm>
#include <cmath>

namespace uwme::timing {

std::int64_t ppe_latency_cycles(int corr_window) { return widths::sqrt_bits(corr_window) + kPpeExtraStages; }

namespace {
constexpr std::int64_t kHeaderBytes = kPairCountBytes;  // the pair count
}  // namespace

int samples_at(double us, double clock_hz) { return static_cast<int>(std::floor(us * (clock_hz * 1e-6) + 0.5 + 1e-9)); }

CameraLine camera_line(double clock_hz, double line_us, double front_porch_us, int width) {
  CameraLine line;
  line.samples_per_line = samples_at(line_us, clock_hz);
  line.front_porch = samples_at(front_porch_us, clock_hz);
  line.active_start = line.samples_per_line - width - line.front_porch;
  return line;
}

LaneSchedule lane_schedule(const std::vector<std::int64_t>& load_words, std::int64_t cycles_per_point, int lanes,
                           int corr_window) {
  LaneSchedule out;
  if (load_words.empty()) return out;
  const std::size_t k = static_cast<std::size_t>(std::max(lanes, 1));
  std::vector<std::int64_t> start(load_words.size(), 0);
  for (std::size_t i = 1; i < start.size(); ++i) {
    start[i] = start[i - 1] + load_words[i] + kStartCommandCycles;
    if (i >= k) start[i] = std::max(start[i], start[i - k] + cycles_per_point);
  }
  out.array_cycles = start.back();
  // Lanes finish in start order: the last point's result is the last.
  out.match_cycles = start.back() + cycles_per_point + ppe_latency_cycles(corr_window) + kPairHandOverCycles;
  return out;
}

double pci_block_clocks(std::int64_t bytes, double bytes_per_clock, std::int64_t burst_bytes) {
  double clocks = static_cast<double>(kPciStartClocks);
  for (std::int64_t left = bytes; left > 0; left -= burst_bytes)
    clocks += std::ceil(static_cast<double>(std::min(left, burst_bytes)) / bytes_per_clock) +
              static_cast<double>(kPciBurstOverheadClocks);
  return clocks;
}

std::int64_t image_up_wait_clocks(double bytes_per_clock) {
  // Start, arbitration (2) and address (1), then the first data phase of 4 bytes.
  const double first_phase_done = static_cast<double>(kPciStartClocks) + 3.0 + std::ceil(4.0 / bytes_per_clock);
  return std::max<std::int64_t>(0, kUploadFirstWordClock - static_cast<std::int64_t>(first_phase_done));
}

std::int64_t pci_bytes(const FrameTimingInputs& in) {
  const std::int64_t image = std::int64_t{in.width} * in.height;
  const std::int64_t down = in.has_reference ? image + kPredictionBytes : 0;
  const std::int64_t up = image + kHeaderBytes + std::int64_t{pair_record_bytes(in.texture_on_board)} * in.pairs_sent;
  return down + up;
}

FrameTiming frame_timing(const FrameTimingInputs& in) {
  FrameTiming t;
  t.corner_cycles = corner_end_of_field_cycles(in.n_points);
  t.corner_us = static_cast<double>(t.corner_cycles) / in.pixel_clock_mhz;
  if (in.has_reference && in.matched_points > 0) {
    const std::int64_t per_point = array_cycles_per_point(in.array, in.corr_window, in.search_window);
    if (in.arrays > 1)
      t.match_cycles = lane_schedule(in.load_words, per_point, in.arrays, in.corr_window).match_cycles;
    else
      t.match_cycles = in.matched_points * per_point + ppe_latency_cycles(in.corr_window) + kPairHandOverCycles;
  }
  t.match_us = static_cast<double>(t.match_cycles) / in.match_clock_mhz;
  const std::int64_t image = std::int64_t{in.width} * in.height;
  double clocks = pci_block_clocks(kHeaderBytes + std::int64_t{pair_record_bytes(in.texture_on_board)} * in.pairs_sent, in.pci_bytes_per_clock, in.pci_burst_bytes) +
                  pci_block_clocks(image, in.pci_bytes_per_clock, in.pci_burst_bytes) +
                  static_cast<double>(image_up_wait_clocks(in.pci_bytes_per_clock));
  if (in.has_reference)
    clocks += pci_block_clocks(kPredictionBytes, in.pci_bytes_per_clock, in.pci_burst_bytes) + pci_block_clocks(image, in.pci_bytes_per_clock, in.pci_burst_bytes);
  t.pci_us = clocks / in.pci_clock_mhz;
  t.frame_us = t.corner_us + t.match_us + t.pci_us;
  return t;
}

}  // namespace uwme::timing
