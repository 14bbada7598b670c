#include "reference_model/timing_closure.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "reference_model/bit_widths.h"

namespace uwme {
namespace {

// The thesis' design point, where its two figures were synthesised (table 6.15).
constexpr int kThesisCorrWindow = 15;
constexpr int kThesisPBits = widths::kCornernessBits;  // 34 (table 6.12)

// Corner detector: the Compute-P stage's (a−λ)(c−λ) − b² difference, 2·b_sum + 1 bits,
// or a P-bit operator after it if P were ever wider (it cannot be: P ≤ 48).
int corner_path_cells(int p_bits) { return std::max(2 * widths::window_sum_bits() + 1, p_bits); }

// Matcher: the single-cycle operators of a PE and of the PPE, the longest one.
int matcher_path_cells(int n) {
  const int b = widths::sqrt_bits(n);
  const int divider = (widths::kScoreFractionBits + 1) * (b + 1);  // 21 rows of (B+1) bits
  const int macc = widths::macc_bits(n);                           // PE multiply-accumulate
  const int subtracter = std::max(widths::m1_bits(n), widths::m2_bits(n)) + 1;  // PPE variances
  const int root_stage = b + 2;                                    // one stage of Li's root
  return std::max({divider, macc, subtracter, root_stage});
}

void check_inputs(const ResourceInputs& in) {
  const int n = in.corr_window;
  if (n < 3 || n % 2 == 0 || n > 15 || in.arrays < 1 || in.p_bits < 1 || in.p_bits > widths::cornerness_full_bits())
    throw std::invalid_argument("clock_limits: inputs outside the modelled design (n " + std::to_string(n) + ", P " +
                                std::to_string(in.p_bits) + ", arrays " + std::to_string(in.arrays) + ")");
}

BlockClosure closure(double clock_mhz, double max_mhz) { return {clock_mhz, max_mhz, clock_mhz <= max_mhz}; }

}  // namespace

ClockLimits clock_limits(const ResourceInputs& in) {
  check_inputs(in);
  ClockLimits l;
  // Delay ∝ path length, one constant per block: f_max = f_thesis · L_thesis / L.
  l.corner_detector.path_cells = corner_path_cells(in.p_bits);
  l.corner_detector.max_mhz =
      kThesisCornerDetectorMaxMhz * (static_cast<double>(corner_path_cells(kThesisPBits)) / l.corner_detector.path_cells);
  l.corner_detector.critical_path = "Compute P: (a-lambda)(c-lambda) - b^2, 49-bit difference (eq. 6.4, table 6.1)";
  // Each of the K arrays has its own PPE: the same path for any K (no fan-out derating).
  l.matcher.path_cells = matcher_path_cells(in.corr_window);
  l.matcher.max_mhz =
      kThesisMatcherMaxMhz * (static_cast<double>(matcher_path_cells(kThesisCorrWindow)) / l.matcher.path_cells);
  l.matcher.critical_path = "PPE divider in one cycle: 21 rows of (b_SQRT+1)-bit subtracters (eq. 6.10, table 6.6)";
  return l;
}

TimingClosure check_timing_closure(const ClockLimits& limits, const ConfiguredClocks& clocks) {
  TimingClosure t;
  t.corner_detector = closure(clocks.pixel_clock_mhz, limits.corner_detector.max_mhz);
  t.matcher = closure(clocks.match_clock_mhz, limits.matcher.max_mhz);
  t.met = t.corner_detector.met && t.matcher.met;
  return t;
}

}  // namespace uwme
