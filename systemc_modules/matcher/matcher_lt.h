#pragma once
// Loosely-timed view of the address generator + matcher (thesis 6.2.2–6.2.5; RTL views
// address_generator.h, matcher.h): untimed computation on the reference model's kernel
// (match_point with the predicted, clamped search centre of eq. 4.3), with the RTL's
// cycle behaviour annotated in fc clocks:
//   fetch  before the first point: the address generator loads the first point's
//          correlation window (current image) and search window (reference) through the
//          4-byte window-buffer port, ⌈(x mod 4 + w) / 4⌉ words per row of width w
//          starting at column x, one word per fc clock, plus kFetchOverheadCycles
//          (request, SDRAM latency and the dual-clock FIFO; measured on the RTL);
//   match  points · T_PE (the array's schedule: eq. 6.14 for Yang, table 5.2 for AB1 /
//          AS1) + T_PPE + 2 (timing.h): later windows load while the PE array works on
//          the previous point, so the array never waits; with K lanes the starts follow
//          timing::lane_schedule (the one write port loads the lanes in turn).
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "reference_model/accelerator.h"
#include "reference_model/timing.h"

namespace uwme::tlmv {

struct MatchFrameLt {
  std::vector<MatchResult> results;  // one per corner, in corner order
  std::uint64_t fetch_cycles = 0;    // fc clocks, list release -> first point started
  std::uint64_t match_cycles = 0;    // fc clocks, first point started -> last result
  std::uint64_t array_cycles = 0;    // fc clocks between the first and the last start
  std::uint64_t cycles_per_point = 0;  // T_PE of one array (with one lane the spacing of the starts)
};

class MatcherLt {
 public:
  // Request to the frame buffers, SDRAM row opening and CAS latency, and the crossing
  // into the fc domain, in fc clocks (the RTL's first fetch minus its window words).
  static constexpr std::uint64_t kFetchOverheadCycles = 8;

  explicit MatcherLt(const AcceleratorParams& params) : params_(params) {}
  MatchFrameLt match(const cv::Mat& current, const cv::Mat& reference, const std::vector<Corner>& corners,
                     const FixedHomography& prediction) const;
  // Words the window-buffer port moves for a w × w window whose top-left column is x.
  static std::uint64_t window_words(int x, int w) { return static_cast<std::uint64_t>(timing::window_words(x, w)); }

 private:
  AcceleratorParams params_;
};

}  // namespace uwme::tlmv
