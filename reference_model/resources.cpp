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

double corner_structural_bits(int width, int height, int p_bits) {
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
  bits += p_bits + (full - p_bits);                                 // saturation 48 → P bits (table 6.2)
  bits += 9.0 * p_bits + 8.0 * p_bits;                              // window over P, 8 comparators (NMS)
  bits += 2.0 * (bits_for(static_cast<std::uint64_t>(width)) + bits_for(static_cast<std::uint64_t>(height)));  // x, y, margins
  return bits;
}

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
  ResourceEstimate r;
  r.pes_per_array = in.array == ArrayKind::AB1 ? n : candidates;

  // LEs before the DSP budget.
  const double corner_scale =
      kCornerTableLe / corner_structural_bits(kCornerTableWidth, kCornerTableHeight, kCornerTablePBits);
  double corner_le = corner_scale * corner_structural_bits(in.width, in.height, in.p_bits);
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

  r.corner_detector.le = round_le(corner_le);
  r.corner_detector.memory_bits = round_le(corner_memory_bits(in.width));
  r.spe_array.le = spe_le(in.n_points, in.p_bits, in.spe_mode);
  r.pe_array.le = round_le(pe_le);
  r.ppe.le = round_le(ppe_le);
  for (const BlockResources* b : {&r.corner_detector, &r.spe_array, &r.pe_array, &r.ppe, &r.buffers}) add(r.total, *b);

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
