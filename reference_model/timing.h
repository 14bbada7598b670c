#pragma once
// The thesis' timing equations, and the closed forms of the accelerator as built (the RTL
// of systemc_modules/, docs/timing.md) that the reference model reports in frames.csv.
// The RTL measures its cycles in simulation; tests compare the two (tests/app/
// test_cli_rtl.cpp) and the RTL's anchors against the thesis' equations.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "reference_model/array_kind.h"

namespace uwme::timing {

// Eq. 6.13: pixel clocks from a pixel's arrival to its non-max-suppressed P,
// 3·(2W + 3) + 5 (three 3×3 window generators of two lines and three pixels each, and
// five pipeline registers).
constexpr std::int64_t corner_latency_cycles(int width) { return 3 * (2 * std::int64_t{width} + 3) + 5; }

// Eq. 6.14: array cycles per point of the Yang linear array, (2α+1)(p+1)(2p+1−2α) + 2α.
constexpr std::int64_t pe_cycles_per_point(int corr_window, int search_window) {
  const std::int64_t a = (corr_window - 1) / 2, p = (search_window - 1) / 2;
  return (2 * a + 1) * (p + 1) * (2 * p + 1 - 2 * a) + 2 * a;
}

// Eq. 6.8: the operations per second the matching needs in software terms,
//   Op = [(3·2 + 2)·(2α+1)² + 12] · [(2p+1) − 2α]² · Np · fr
// per candidate window, three multiply-accumulates (2 operations each) and two
// accumulations per pixel of the (2α+1)² correlation window (eq. 6.6) and twelve steps
// of eq. 6.7; [(2p+1) − 2α]² candidates per point, Np points, fr images per second.
struct MatchingOps {
  std::int64_t per_candidate = 0;   // (3·2 + 2)·(2α+1)² + 12
  std::int64_t candidates = 0;      // [(2p+1) − 2α]²
  std::int64_t points = 0;          // Np
  double frame_rate = 0;            // fr, images per second
  double per_second() const { return static_cast<double>(per_candidate * candidates * points) * frame_rate; }
};
constexpr MatchingOps matching_ops(int corr_window, int search_window, int points, double frame_rate) {
  const std::int64_t n = corr_window, k = search_window - (corr_window - 1);
  return {(3 * 2 + 2) * n * n + 12, k * k, points, frame_rate};
}

// The PE arrays as built (systemc_modules/matcher/*_array.h): cycles per point with points
// back to back, and PEs. K = (2p+1) − 2α candidates per line; table 5.2 with the FSBMA
// displacement p' = p − α (so 2p'+1 = K and 2p'+n = 2p+1):
//   Yang: K·n·L − (L − n) + (K − 1) with r-rows of L = max(p+1, n) slots, which is
//         eq. 6.14 (table 5.2's n·(2p'+1)² + 2α) when p = 2α;
//   AB1, AS1: n·(2p'+1)·(2p'+n) = n·K·(2p+1) (eq. 5.4, 5.6).
constexpr std::int64_t array_cycles_per_point(ArrayKind array, int corr_window, int search_window) {
  const std::int64_t n = corr_window, side = search_window, k = side - (n - 1);
  if (array != ArrayKind::Yang) return n * k * side;
  const std::int64_t l = std::max<std::int64_t>((side - 1) / 2 + 1, n);
  return k * n * l - (l - n) + (k - 1);
}
// PEs: n for AB1, K for AS1 and Yang (table 5.2).
constexpr int array_pes(ArrayKind array, int corr_window, int search_window) {
  return array == ArrayKind::AB1 ? corr_window : search_window - (corr_window - 1);
}

// Words the matcher's 4-byte window-buffer port moves for a w × w window whose top-left
// column is x ≥ 0: ⌈(x mod 4 + w) / 4⌉ SDRAM words per row, one fc clock each
// (systemc_modules/address_generator/address_generator.h).
constexpr std::int64_t window_words(int x, int w) { return std::int64_t{w} * ((x % 4 + w + 3) / 4); }
// A point's two windows: the correlation window at cx and the search window at sx.
constexpr std::int64_t point_load_words(int cx, int sx, int corr_window, int search_window) {
  return window_words(cx - (corr_window - 1) / 2, corr_window) + window_words(sx - (search_window - 1) / 2, search_window);
}

// Lanes (match.arrays = K): point i goes to lane i mod K. The address generator loads
// point i's windows (its window words, one per fc clock) after point i−1 started, then
// starts it after kStartCommandCycles more, but not before its lane can take it: in the
// clock of the last step of the point the lane ran before (i − K), as with one array.
//   s_i = max(s_{i−1} + words_i + kStartCommandCycles, s_{i−K} + T)
// so with one lane s_i = s_{i−1} + T (windows load while the array works), and with
// many lanes the one write port (and SDRAM port) bounds the rate. Measured on the RTL:
// the start command takes one clock after the last word.
constexpr std::int64_t kStartCommandCycles = 1;
// Before the first point of a frame: the request to the frame buffers, the SDRAM row
// opening and CAS latency, and the crossing into the fc domain, in fc clocks on top of
// the first point's window words (the RTL's first fetch, measured: 299–315 clocks of
// which 292–307 are words).
constexpr std::int64_t kFirstFetchOverheadCycles = 8;
constexpr std::int64_t first_fetch_cycles(std::int64_t first_point_words) {
  return first_point_words + kFirstFetchOverheadCycles;
}
struct LaneSchedule {
  std::int64_t array_cycles = 0;  // first start -> last start
  std::int64_t match_cycles = 0;  // first start -> last result (+ T_PPE + hand-over)
};
// load_words: per point, in order (the first point's are loaded before s_0, not counted).
LaneSchedule lane_schedule(const std::vector<std::int64_t>& load_words, std::int64_t cycles_per_point, int lanes,
                           int corr_window);

// Table 6.13: T_PPE ≈ the square root's bits plus the multiplier, divider and max stages.
constexpr int kPpeExtraStages = 3;
std::int64_t ppe_latency_cycles(int corr_window);

// The design's end of a field (docs/timing.md, "array of SPE"): after the field's last
// pixel the pipeline drains for 8 clocks until COMPARE has evaluated the last NMS centre
// (W−4, H−4) — its 7×7 support ends at the last pixel, eight registers behind IN — then
// the SPE array is read out best first, one corner per clock (N clocks, as table 6.10's
// 12.5 µs), and settles / hands over in 2 more.
constexpr std::int64_t kCornerDrainCycles = 8, kSpeHandOverCycles = 2;
constexpr std::int64_t corner_end_of_field_cycles(int n_points) {
  return kCornerDrainCycles + n_points + kSpeHandOverCycles;
}

// The PPE's result goes through a FIFO into the pair RAM: 2 fc clocks that table 6.13's
// T_PPE does not count (docs/timing.md, "PPE").
constexpr std::int64_t kPairHandOverCycles = 2;

// The camera's line in pixel-clock samples (the testbench's PAL source,
// testbench/pal_source.h): N = round(line · f) samples, a front porch of
// F = round(1.65 µs · f) after the active line, the W active samples before it, and what
// is left, N − W − F, for the sync, which needs at least 2 samples. The reference model
// applies the same rule to video.pixel_clock_mhz as the SystemC views' camera.
constexpr double kFrontPorchUs = 1.65;
// The field line (0: the vsync line) on which the active window starts.
constexpr int kFirstActiveLine = 23;
constexpr int kMinSyncSamples = 2;
struct CameraLine {
  int samples_per_line = 0;  // N
  int front_porch = 0;       // F
  int active_start = 0;      // N − W − F: the first active sample of a line
  bool fits() const { return active_start >= kMinSyncSamples; }
};
// Samples in x µs at f: rounded to the nearest, halves up, robust to binary fractions
// such as 1.65 µs · 10 MHz = 16.499999… (→ 17).
int samples_at(double us, double clock_hz);
CameraLine camera_line(double clock_hz, double line_us, double front_porch_us, int width);

// One PCI DMA block (systemc_modules/pci/pci_dma.h): bursts of at most 256 bytes, each
// with 2 clocks of arbitration, 1 of address and 1 of turnaround around its data phases.
// The board controller writes a block's start at a PCI edge and the DMA samples it at
// the next: one clock per block before its first burst.
constexpr std::int64_t kPciBurstBytes = 256, kPciBurstOverheadClocks = 4, kPciStartClocks = 1;
double pci_block_clocks(std::int64_t bytes, double bytes_per_clock, std::int64_t burst_bytes = kPciBurstBytes);

// Uploading the current image, the board's uploader delivers the first word to the DMA's
// FIFO in PCI clock 6 of the job (the job's start crossing into the memory domain, the
// SDRAM read, the FIFO's crossing back; measured on the RTL): a first data phase that
// would complete earlier (4 bytes per clock: in clock 1 + 2 + 1 + 1 = 5) waits for it.
constexpr std::int64_t kUploadFirstWordClock = 6;
std::int64_t image_up_wait_clocks(double bytes_per_clock);

struct FrameTimingInputs {
  int width = 420, height = 288;
  double pixel_clock_mhz = 8.0;
  int corr_window = 15, search_window = 29;
  double match_clock_mhz = 15.0;
  double pci_clock_mhz = 33.0;
  double pci_bytes_per_clock = 1.0;  // the thesis' 3.66 ms per image: one byte per PCI clock
  int pci_burst_bytes = static_cast<int>(kPciBurstBytes);
  ArrayKind array = ArrayKind::Yang;
  int arrays = 1;                    // lanes
  int n_points = 100;                // SPE array size (drain cycles)
  int matched_points = 0;            // points actually searched this frame
  std::vector<std::int64_t> load_words;  // with arrays > 1: window words of each searched point
  bool has_reference = true;
  int pairs_sent = 0;
  bool texture_on_board = false;     // partition.texture = board: 16-byte pair records
};

struct FrameTiming {
  std::int64_t corner_cycles = 0;  // pixel clocks after the field's last pixel (drain + read-out)
  std::int64_t match_cycles = 0;   // fc cycles: points · T_PE + T_PPE + hand-over (the PPE is pipelined)
  double corner_us = 0, match_us = 0, pci_us = 0, frame_us = 0;
};

// Bytes on PCI per frame: the reference image and the prediction (9 words) down, the
// pairs (4 × 16-bit coordinates + 32-bit score) and the current image up.
std::int64_t pci_bytes(const FrameTimingInputs& in);
// The frame's PCI time is that of its blocks (pci_block_clocks): pairs and current image
// up, and with a reference the prediction and the reference image down.
FrameTiming frame_timing(const FrameTimingInputs& in);

constexpr double kFramePeriodUs = 40000.0;  // 25 frames/s

}  // namespace uwme::timing
