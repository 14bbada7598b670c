#include "reference_model/timing_closure.h"

#include <algorithm>
#include <cstdint>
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

// Texture unit: its single-cycle operators (docs/resources.md "Texture unit (on the
// board)"), the longest one and its name.
struct Path {
  int cells;
  const char* what;
};
Path texture_path(const TextureUnitGeometry& g, const TextureUnitParams& params) {
  const TextureStatistic statistic = params.statistic;
  const int b = g.root_bits;
  const Path paths[] = {
      {2 * b + 1, "texture divider, one quotient bit per clock: (2 root_bits + 1)-bit subtracter and remainder select"},
      {g.variance_bits + 1, "texture similarity: num = n Sab - Sa Sb, (variance_bits + 1)-bit subtracter"},
      {2 * g.sum_bits, "texture (Sa)^2 / (Sb)^2 / Sa Sb accumulators, 2 sum_bits"},
      {2 * b, "texture divisor sqrt(Da) sqrt(Db), 2 root_bits shift-and-add"},
      {g.square_sum_bits, "texture Sa^2 / Sb^2 / Sab accumulators, square_sum_bits"},
      {b + 2, "texture square root, one stage per clock: root_bits + 2"},
      {g.energy_bits + (statistic == TextureStatistic::StdDev ? 1 : 0), "texture window sum, energy_bits"},
      {g.f_bits, "texture F adder, f_bits"},
  };
  Path longest = paths[0];
  for (const Path& p : paths)
    if (p.cells > longest.cells) longest = p;
  if (statistic == TextureStatistic::StdDev) {
    // w²·ΣF² − (ΣF)²: the radicand's subtracter, bits of w⁴·|F|max² (resources.cpp).
    const auto w = static_cast<std::uint64_t>(params.energy_window);
    const int radicand = widths::bits_for(w * w * w * w * g.f_max * g.f_max);
    if (radicand > longest.cells) longest = {radicand, "texture std_dev radicand w^2 SF^2 - (SF)^2"};
  }
  return longest;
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
  if (in.texture_on_board) {
    const TextureUnitGeometry g = texture_unit_geometry(in.texture);  // throws on what it refuses
    if (!g.fits_64_bits)
      throw std::invalid_argument("clock_limits: the texture unit's variance of " + std::to_string(g.variance_bits) +
                                  " bits exceeds its 64-bit datapath");
    const Path p = texture_path(g, in.texture);
    l.texture_on_board = true;
    l.texture_unit.path_cells = p.cells;
    // A divider row like the PPE's: the matcher's constant (0.074 ns per cell).
    l.texture_unit.max_mhz =
        kThesisMatcherMaxMhz * (static_cast<double>(matcher_path_cells(kThesisCorrWindow)) / p.cells);
    l.texture_unit.critical_path = p.what;
  }
  return l;
}

TimingClosure check_timing_closure(const ClockLimits& limits, const ConfiguredClocks& clocks) {
  TimingClosure t;
  t.corner_detector = closure(clocks.pixel_clock_mhz, limits.corner_detector.max_mhz);
  t.matcher = closure(clocks.match_clock_mhz, limits.matcher.max_mhz);
  t.met = t.corner_detector.met && t.matcher.met;
  if (limits.texture_on_board) {
    t.texture_checked = true;
    t.texture_unit = closure(clocks.memory_clock_mhz, limits.texture_unit.max_mhz);
    t.met = t.met && t.texture_unit.met;
  }
  return t;
}

}  // namespace uwme
