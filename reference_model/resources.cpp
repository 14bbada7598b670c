#include "reference_model/resources.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "reference_model/bit_widths.h"

namespace uwme {
namespace {

using widths::acc_bits;
using widths::bits_for;
using widths::ceil_log2;
using widths::kPixelBits;
using widths::macc_bits;

// ---- Unit costs (Stratix LE: one 4-input LUT + one flip-flop, carry chain) ----------
// An adder, subtracter or comparator bit with its output register is one LE; a
// register with a 2:1 input multiplexer is one LE. Everything below counts such bits
// ("structural bits") from the widths; the per-block coefficients turn them into LEs.

// Calibrated coefficients (least squares on the thesis rows, docs/resources.md):
constexpr double kPeArrayControlLe = 230.0;   // per array: s1/s2 address generator, counters (table 6.14)
constexpr double kLePerMultiplierBit = 2.2;   // a×b multiplier in LEs: 2.2·a·b (table 6.14/6.15, 15×15 row)
constexpr double kPpeLePerBit = 0.655;        // PPE: LEs per structural bit (table 6.14)
constexpr double kPpeFixedLe = 265.0;         // PPE: max block, control (table 6.14)
// Table 6.11 (one row: one coefficient each): 1658 LEs and 9352 bits at W = 420, P = 34.
constexpr double kCornerTableLe = 1658.0;
constexpr double kCornerTableMemoryBits = 9352.0;
constexpr int kCornerTableWidth = 420, kCornerTableHeight = 288, kCornerTablePBits = 34;

// One multiplier the fitter maps onto DSP elements if it can.
struct Multiplier {
  int a_bits, b_bits;  // operand widths (signed widths where the operand is signed)
};

int dsp_elements(const Multiplier& m) { return dsp_elements_for_multiplier(std::max(m.a_bits, m.b_bits)); }
double le_if_in_logic(const Multiplier& m) { return kLePerMultiplierBit * m.a_bits * m.b_bits; }

// ---- Corner detector (fig. 6.2–6.5, table 6.1) --------------------------------------
constexpr int kGradientBits = kPixelBits + 3;  // Ix, Iy: 3-pixel sums (10 bits) differenced, signed
// Products Ix², Ix·Iy (signed, one bit more), Iy² (table 6.1: 20 bits).
constexpr int kProductsBits = 2 * widths::prewitt_product_bits() + widths::prewitt_product_bits() + 1;

double corner_structural_bits(int width, int height, int p_bits, PFormat format) {
  const int sum = widths::window_sum_bits();        // a, b, c: 24 bits (table 6.1)
  const int full = widths::cornerness_full_bits();  // P before saturation: 48 bits
  double bits = 0;
  bits += 9.0 * kPixelBits;                                         // window registers over the pixels (fig. 6.3)
  // Prewitt (eq. 6.1): per gradient two 3-pixel sums (a 9- and a 10-bit adder each) and
  // an 11-bit difference.
  bits += 2.0 * (2 * ((kPixelBits + 1) + (kPixelBits + 2)) + kGradientBits);
  bits += 9.0 * kProductsBits;                                      // window registers over the products
  bits += 3.0 * 8 * sum;                                            // a, b, c: 8 adders each (eq. 6.2)
  bits += 2.0 * (sum + 1) + (full + 1) + sum;                       // a−λ, c−λ, the final difference, a > λ (eq. 6.3/6.4)
  bits += p_format_logic(p_bits, format).total();                   // 48 → P bits (table 6.2): saturation or float
  bits += 9.0 * p_bits + 8.0 * p_bits;                              // window over P, 8 comparators (NMS)
  bits += 2.0 * (bits_for(static_cast<std::uint64_t>(width)) + bits_for(static_cast<std::uint64_t>(height)));  // x, y, margins
  return bits;
}

}  // namespace

PFormatLogic p_format_logic(int p_bits, PFormat format) {
  const int full = widths::cornerness_full_bits();
  PFormatLogic l;
  if (format == PFormat::Saturate) {
    l.saturation_bits = p_bits + (full - p_bits);  // P all-ones multiplexers + the upper bits' OR
    return l;
  }
  const PFloatFields f = p_float_fields(p_bits);
  l.encoder_bits = full;  // OR scan over the full width
  for (int j = 0; j < f.exponent_bits; ++j) {
    int lines = 0;  // shifts 1..max_shift with bit j set
    for (int e = 1; e <= f.max_shift; ++e) lines += (e >> j) & 1;
    l.encoder_bits += lines > 1 ? (lines - 1 + 2) / 3 : 0;
  }
  for (int k = 0; k < f.exponent_bits; ++k)
    l.shifter_bits += std::min(full, f.mantissa_bits + (1 << k) - 1);
  return l;
}

namespace {

std::vector<Multiplier> corner_multipliers() {
  const int sum = widths::window_sum_bits();
  return {{kGradientBits, kGradientBits},
          {kGradientBits, kGradientBits},
          {kGradientBits, kGradientBits},   // Ix², Ix·Iy, Iy²
          {sum + 1, sum + 1},               // (a−λ)(c−λ)
          {sum + 1, sum + 1}};              // b² (signed)
}

// Thesis: only the pixels go through line FIFOs in RAM (fig. 6.3, "every incoming pixel
// is stored in a FIFO structure which is implemented using internal memory"): 2·W·8
// bits, scaled to table 6.11.
double corner_memory_bits(int width) {
  return 2.0 * width * kPixelBits * kCornerTableMemoryBits / (2.0 * kCornerTableWidth * kPixelBits);
}

// ---- SPE array (fig. 6.4, table 6.12) -----------------------------------------------
// Full: one P-bit comparator and one P-bit register per SPE plus one control LE:
// N·(2P+1), which is table 6.12 exactly. Time-shared (two compares per pixel clock):
// (N+1)/2 elements of two P-bit registers, two comparators, a P-bit hi/lo multiplexer
// and two control LEs (derived from the same unit costs; no thesis row).
std::int64_t spe_le(int n_points, int p_bits, SpeMode mode) {
  if (mode == SpeMode::Full) return static_cast<std::int64_t>(n_points) * (2 * p_bits + 1);
  return static_cast<std::int64_t>((n_points + 1) / 2) * (5 * p_bits + 2);
}

// ---- PE array (fig. 6.6–6.8, table 6.5) ---------------------------------------------
// AS1-type PE (Yang and AS1, fig. 6.8 b): three multipliers, three multiply-accumulators
// of b_macc bits and two accumulators of b_acc bits (eq. 6.9), the r register (8 bits)
// and, in Yang's array, the s1/s2 multiplexer (8 bits).
// AB1-type PE (fig. 6.8 a): three multipliers and five adders whose widths grow along the
// array (PE j adds the j-th pixel of a column: ceil(log2(255·j)), ceil(log2(255²·j))),
// two 8-bit data registers; the (2p+1)−2α candidates are accumulated after the array in
// the Acc block, five full-width accumulators per candidate.
double pe_array_structural_bits(ArrayKind kind, int n, int candidates) {
  const int five = 2 * acc_bits(n) + 3 * macc_bits(n);
  switch (kind) {
    case ArrayKind::Yang: return static_cast<double>(candidates) * (five + 2 * kPixelBits);
    case ArrayKind::AS1: return static_cast<double>(candidates) * (five + kPixelBits);
    case ArrayKind::AB1: {
      double bits = 0;
      for (int j = 1; j <= n; ++j)
        bits += 2 * ceil_log2(255ull * j) + 3 * ceil_log2(255ull * 255ull * j) + 2 * kPixelBits;
      return bits + static_cast<double>(candidates) * five;  // + the Acc block
    }
  }
  return 0;
}

// ---- PPE (fig. 6.9, table 6.6) ------------------------------------------------------
// Three subtracters (b_M1+1, b_M1+1, b_M2+1 bits), Li's root in B = b_SQRT pipelined
// stages (stage j: a (j+2)-bit adder/subtracter, j−1 root bits and 2(B−j) radicand bits
// carried on), the divider of the 21-bit quotient (one (B+1)-bit subtracter per bit).
double ppe_structural_bits(int n) {
  const int b = widths::sqrt_bits(n);
  double bits = 2.0 * (widths::m1_bits(n) + 1) + (widths::m2_bits(n) + 1);
  for (int j = 1; j <= b; ++j) bits += (j + 2) + (b - j) + 2 * (j - 1);
  bits += (widths::kScoreFractionBits + 1.0) * (b + 1);
  return bits;
}

// M1: sum1², sum5²; M2: sum1·sum5; M3: var_c·var_r. The three n²·sum products are by a
// constant (shifts and adds, in the structural bits' scale).
std::vector<Multiplier> ppe_multipliers(int n) {
  const int a = acc_bits(n), m1 = widths::m1_bits(n);
  return {{a, a}, {a, a}, {a, a}, {m1, m1}};
}

std::int64_t round_le(double v) { return static_cast<std::int64_t>(std::llround(v)); }

// ---- Texture unit (on the board; reference_model/texture_unit.h) --------------------
// docs/resources.md "Texture unit (on the board)": every term and its factor. The unit
// streams one F position per memory clock over the (2G+1)² grid of a patch (the
// closed-form clocks of texture_unit.h), so its datapath is one of each operator.
constexpr int kTextureSimilarityBits = kTextureSimilarityFractionBits + 2;  // C ∈ [−2^16, 2^16]: 18 bits
constexpr int kTextureResultFlags = 3;        // outside, zero_variance, kept
constexpr int kTextureEpsilonBits = kTextureEpsilonFractionBits + 1;  // ε_q ∈ [0, 2^16]
// Li's root, pipelined (the PPE's, fig. 6.9): B stages, stage j a (j+2)-bit
// adder/subtracter, j−1 root bits and 2(B−j) radicand bits carried on.
double pipelined_root_bits(int b) {
  double bits = 0;
  for (int j = 1; j <= b; ++j) bits += (j + 2) + (b - j) + 2 * (j - 1);
  return bits;
}
// Li's root iterated, one root bit per clock (texture_unit.h: both roots in root_bits
// clocks): one (B+2)-bit adder/subtracter, the (B+2)-bit remainder, the B-bit root, the
// 2B-bit radicand shifted two bits per clock, the iteration counter.
double iterative_root_bits(int b) { return (b + 2) + (b + 2) + b + 2 * b + bits_for(static_cast<std::uint64_t>(b)); }
// A constant multiplier by c in shift-and-add: popcount(c) − 1 adders of `bits`.
double constant_multiplier_bits(std::uint64_t c, int bits) {
  return static_cast<double>(std::max(0, __builtin_popcountll(c) - 1)) * bits;
}
// One separable w×w running sum over the (2G+1)-wide F grid: each column's sum updated
// by the new term and the one w rows back (an adder and a subtracter of column_bits),
// the window sum by the new column sum and the one w columns back (an adder and a
// subtracter of window_bits), the last w column sums in registers, the window sum's
// register. Memory: the terms of the last w rows and the line of column sums.
struct RunningSum {
  int term_bits, column_bits, window_bits;
};
double running_sum_bits(const RunningSum& r, int w) {
  return 2.0 * r.column_bits + static_cast<double>(w) * r.column_bits + 3.0 * r.window_bits;
}
std::int64_t running_sum_memory(const RunningSum& r, int w, int side) {
  return static_cast<std::int64_t>(w) * side * r.term_bits + static_cast<std::int64_t>(side) * r.column_bits;
}

TextureUnitGeometry texture_geometry_on_board(const TextureUnitParams& p) {
  const TextureUnitGeometry g = texture_unit_geometry(p);  // throws on parameters it refuses
  if (!g.fits_64_bits)
    throw std::invalid_argument("texture unit: variance of " + std::to_string(g.variance_bits) +
                                " bits exceeds the 64-bit datapath (cannot go on the board)");
  return g;
}

// The terms before the LE factors, and the multipliers.
TextureUnitTerms texture_terms(const ResourceInputs& in, const TextureUnitGeometry& g,
                               std::vector<Multiplier>& multipliers) {
  const TextureUnitParams& p = in.texture;
  const int w = p.energy_window;
  const int side = 2 * g.f_half + 1;  // the F grid, 2G+1
  const int patch_side = 2 * g.patch_half + 1;
  const int per_axis = static_cast<int>(g.offsets.size());
  const int b_n = bits_for(static_cast<std::uint64_t>(in.n_points));
  const int b_w = bits_for(static_cast<std::uint64_t>(in.width)), b_h = bits_for(static_cast<std::uint64_t>(in.height));
  const std::uint64_t f_max = g.f_max, w_u = static_cast<std::uint64_t>(w);
  TextureUnitTerms t;

  // F (eq. 4.24 by correlation): the pixel window of the mask's non-zero rows (5 pixels
  // each), and the shift-and-add tree: one term per set bit of every |coefficient|,
  // T − 1 adders of f_bits.
  int rows = 0, terms = 0;
  for (const auto& row : texture_kernel(p.mask)) {
    bool used = false;
    for (const int c : row) {
      terms += __builtin_popcount(static_cast<unsigned>(std::abs(c)));
      used = used || c != 0;
    }
    rows += used ? 1 : 0;
  }
  t.window_filter_bits += 5.0 * rows * kPixelBits + static_cast<double>(std::max(0, terms - 1)) * g.f_bits;

  std::vector<RunningSum> sums;
  if (p.statistic == TextureStatistic::StdDev) {
    // ΣF (signed) and ΣF² over the window, then w²·ΣF² − (ΣF)² and its root (pipelined:
    // an energy every s clocks); F² and (ΣF)² on multipliers of their own.
    sums.push_back({g.f_bits, bits_for(w_u * f_max) + 1, g.energy_bits + 1});
    sums.push_back({bits_for(f_max * f_max), bits_for(w_u * f_max * f_max), bits_for(w_u * w_u * f_max * f_max)});
    const int radicand = bits_for(w_u * w_u * w_u * w_u * f_max * f_max);
    t.arithmetic_bits += constant_multiplier_bits(w_u * w_u, radicand) + radicand + pipelined_root_bits((radicand + 1) / 2);
    multipliers.push_back({g.f_bits, g.f_bits});
    multipliers.push_back({g.energy_bits + 1, g.energy_bits + 1});
  } else {
    // |F|, max(F, 0) or max(−F, 0): a conditional negation or a clear, f_bits.
    t.window_filter_bits += g.f_bits;
    sums.push_back({g.f_bits - 1, bits_for(w_u * f_max), g.energy_bits});
  }
  for (const RunningSum& r : sums) {
    t.window_filter_bits += running_sum_bits(r, w);
    t.line_storage += running_sum_memory(r, w, side);
  }

  // Correlation (eq. 4.23 in the PPE's form), with the closed-form clocks of
  // texture_unit.h (nothing between the reference patch's last sample and the roots):
  // a's register, the five accumulators Σa, Σb, Σa², Σb², Σab, and the products of sums
  // accumulated sample by sample — (Σa)² and (Σb)² as (Σ + x)² = Σ² + 2xΣ + x² (a 2Σ-bit
  // pre-adder and accumulator each), Σa·Σb as Σ_i Σa·b_i (Σa is complete before the
  // reference patch): 2Σ bits each.
  const int sum = g.sum_bits;
  t.accumulator_bits = g.energy_bits + 2.0 * sum + 3.0 * g.square_sum_bits + 2.0 * (2.0 * 2 * sum) + 2.0 * sum;
  // Four multipliers, one product per clock each: x² (a² in the current patch, b² in the
  // reference one), a·b, x·Σx (a·Σa, b·Σb: the squares' 2xΣ), Σa·b.
  t.multiplier_bits = std::max(g.energy_bits, sum);
  multipliers.insert(multipliers.begin(), {{g.energy_bits, g.energy_bits},
                                           {g.energy_bits, g.energy_bits},
                                           {sum, g.energy_bits},
                                           {sum, g.energy_bits}});
  t.multipliers = static_cast<int>(multipliers.size());

  // Similarity: n·Σab, n·Σa², n·Σb² by the constant n; num, Da, Db; two roots, one bit
  // per clock in parallel; the divisor √Da·√Db accumulated as √Db's bits appear (a 2B-bit
  // adder and register: no multiplier); the divider (|num|, a (2B+1)-bit subtracter and
  // remainder, quotient and saturation of kTextureDivideCycles bits, its counter).
  const int v = g.variance_bits, b = g.root_bits;
  t.arithmetic_bits += 3.0 * constant_multiplier_bits(static_cast<std::uint64_t>(g.samples), v);
  t.arithmetic_bits += 3.0 * v + 1;
  t.arithmetic_bits += 2.0 * iterative_root_bits(b);
  t.arithmetic_bits += 2.0 * (2 * b);
  t.arithmetic_bits += v + 2.0 * (2 * b + 1) + 2.0 * kTextureDivideCycles + bits_for(kTextureDivideCycles);
  // Threshold (fig. 4.10): the rank pass (C_i's register, one comparator, i/j/rank
  // counters), the two rank-equality comparators and s(lo), s(hi); ΣC and the mean's
  // divider (subtracter and remainder of b_N + 1, the shifted sum/quotient, its counter);
  // s(hi) − s(lo), q, mean + q; the threshold, the decision comparator, ε_q; the two
  // products ε_q·(n−1) and frac·(s(hi) − s(lo)) by shift-and-add (an adder and a register
  // each, one counter), within the rank pass and the mean's 32 clocks.
  const int c = kTextureSimilarityBits;
  t.arithmetic_bits += 2.0 * c + 5.0 * b_n + 2.0 * c + (c + b_n) + 2.0 * (b_n + 1) + (c + b_n) +
                       bits_for(kTextureMeanCycles) + 3.0 * (c + 1) + 2.0 * c + kTextureEpsilonBits +
                       2.0 * (kTextureEpsilonBits + b_n) + 2.0 * (kTextureEpsilonFractionBits + c + 1) +
                       bits_for(kTextureEpsilonBits);

  // Control: patch counters, the pixel's image coordinates and their reflection, the
  // frame memory's word address; the F raster, the sample grid (step s, or h in the
  // nine-points mode), the pair counter and the pair list's address, the vector's
  // address; the window check (the predicted position, two comparators per axis).
  const int step = p.subsample > 0 ? p.subsample : std::max(1, g.h);
  const std::uint64_t frame_words = static_cast<std::uint64_t>((in.width + 3) / 4) * static_cast<std::uint64_t>(in.height);
  t.control_bits = 2.0 * bits_for(static_cast<std::uint64_t>(patch_side)) + 2.0 * (b_w + 1) + 2.0 * (b_h + 1) +
                   bits_for(frame_words) + 2.0 * bits_for(static_cast<std::uint64_t>(side)) +
                   2.0 * bits_for(static_cast<std::uint64_t>(per_axis)) + bits_for(static_cast<std::uint64_t>(step)) +
                   2.0 * b_n + bits_for(static_cast<std::uint64_t>(g.samples)) + 3.0 * (b_w + 1) + 3.0 * (b_h + 1);

  // Memory: the two patches, the current vector, a similarity and the flags per pair.
  t.patch_buffers = 2ll * patch_side * patch_side * kPixelBits;
  t.energy_vector = static_cast<std::int64_t>(g.samples) * g.energy_bits;
  t.similarities = static_cast<std::int64_t>(in.n_points) * kTextureSimilarityBits;
  t.result_flags = static_cast<std::int64_t>(in.n_points) * kTextureResultFlags;
  t.predicted_centres = static_cast<std::int64_t>(in.n_points) * ((b_w + 1) + (b_h + 1));
  t.decision_words = static_cast<std::int64_t>(in.n_points) * (kTextureSimilarityBits + kTextureResultFlags);
  return t;
}


void add(BlockResources& to, const BlockResources& b) {
  to.le += b.le;
  to.dsp += b.dsp;
  to.memory_bits += b.memory_bits;
}

}  // namespace

int dsp_elements_for_multiplier(int bits) {
  if (bits <= 9) return 1;
  if (bits <= 18) return 2;
  if (bits <= 36) return 8;
  const int tiles = (bits + 35) / 36;
  return 8 * tiles * tiles;
}

ResourceEstimate estimate_resources(const ResourceInputs& in) {
  const int n = in.corr_window;
  const int alpha = (n - 1) / 2;
  const int candidates = in.search_window - 2 * alpha;  // (2p+1) − 2α per line
  if (n < 3 || n % 2 == 0 || n > 15 || in.search_window % 2 == 0 || candidates < 1 || in.arrays < 1 ||
      in.n_points < 1 || in.p_bits < 1 || in.p_bits > widths::cornerness_full_bits() || in.width < 8 || in.height < 8)
    throw std::invalid_argument("estimate_resources: inputs outside the modelled design (n " + std::to_string(n) +
                                ", search " + std::to_string(in.search_window) + ")");
  if (in.p_format == PFormat::Float && p_float_fields(in.p_bits).mantissa_bits < 1)
    throw std::invalid_argument("estimate_resources: p_bits " + std::to_string(in.p_bits) +
                                " too small for the float P format");
  ResourceEstimate r;
  TextureUnitGeometry texture_geometry;
  std::vector<Multiplier> texture_multipliers;
  if (in.texture_on_board) {
    texture_geometry = texture_geometry_on_board(in.texture);
    r.texture_terms = texture_terms(in, texture_geometry, texture_multipliers);
  }
  r.pes_per_array = in.array == ArrayKind::AB1 ? n : candidates;

  // LEs before the DSP budget.
  // Calibrated on table 6.11's saturating 34-bit P.
  const double corner_scale = kCornerTableLe / corner_structural_bits(kCornerTableWidth, kCornerTableHeight,
                                                                      kCornerTablePBits, PFormat::Saturate);
  double corner_le = corner_scale * corner_structural_bits(in.width, in.height, in.p_bits, in.p_format);
  double pe_le = in.arrays * (kPeArrayControlLe + pe_array_structural_bits(in.array, n, candidates));
  double ppe_le = in.arrays * (kPpeFixedLe + kPpeLePerBit * ppe_structural_bits(n));

  // The fitter's DSP budget: corner detector, then the PPEs, then the PEs one by one
  // (a PE's three products stay together); what does not fit goes into LEs.
  int left = in.dsp_elements_available > 0 ? in.dsp_elements_available : 1 << 30;
  auto place = [&](const std::vector<Multiplier>& ms, std::int64_t& dsp, double& le) {
    int need = 0;
    for (const Multiplier& m : ms) need += dsp_elements(m);
    if (need <= left) {
      left -= need;
      dsp += need;
      return;
    }
    for (const Multiplier& m : ms) le += le_if_in_logic(m);
    r.multipliers_in_le += static_cast<int>(ms.size());
  };
  for (const Multiplier& m : corner_multipliers()) place({m}, r.corner_detector.dsp, corner_le);
  for (int k = 0; k < in.arrays; ++k)
    for (const Multiplier& m : ppe_multipliers(n)) place({m}, r.ppe.dsp, ppe_le);
  const Multiplier pixel_product{kPixelBits, kPixelBits};  // Ic², Ic·Ir, Ir² (8×8 unsigned)
  for (int k = 0; k < in.arrays; ++k)
    for (int j = 0; j < r.pes_per_array; ++j) place({pixel_product, pixel_product, pixel_product}, r.pe_array.dsp, pe_le);
  // The texture unit last (added to the thesis' fit), one multiplier at a time.
  if (in.texture_on_board) {
    const TextureUnitTerms& t = r.texture_terms;
    double texture_le = corner_scale * t.window_filter_bits + t.accumulator_bits + kPpeLePerBit * t.arithmetic_bits +
                        t.control_bits;
    const int before = r.multipliers_in_le;
    for (const Multiplier& m : texture_multipliers) place({m}, r.texture_unit.dsp, texture_le);
    r.texture_multipliers_in_le = r.multipliers_in_le - before;
    r.texture_unit.le = round_le(texture_le);
    r.texture_unit.memory_bits =
        t.patch_buffers + t.line_storage + t.energy_vector + t.similarities + t.result_flags + t.predicted_centres +
        t.decision_words;
  }

  r.corner_detector.le = round_le(corner_le);
  r.corner_detector.memory_bits = round_le(corner_memory_bits(in.width));
  r.spe_array.le = spe_le(in.n_points, in.p_bits, in.spe_mode);
  r.pe_array.le = round_le(pe_le);
  r.ppe.le = round_le(ppe_le);
  for (const BlockResources* b : {&r.corner_detector, &r.spe_array, &r.pe_array, &r.ppe, &r.buffers, &r.texture_unit})
    add(r.total, *b);

  // Our RTL's stores: WG1/WG2/WG3 (docs/rtl_corner_detector.md) and the matcher's two
  // banks of correlation + search window per array (matcher.h).
  r.rtl_memory_bits.corner_line_fifos =
      2ll * in.width * (kPixelBits + kProductsBits + in.p_bits);
  r.rtl_memory_bits.window_buffers =
      2ll * in.arrays * (static_cast<std::int64_t>(n) * n + static_cast<std::int64_t>(in.search_window) * in.search_window) *
      kPixelBits;
  r.rtl_memory_bits.total = r.rtl_memory_bits.corner_line_fifos + r.rtl_memory_bits.window_buffers;
  return r;
}

}  // namespace uwme
