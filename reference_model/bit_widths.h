#pragma once
// Bit widths of the accelerator's datapath, as functions of the pixel width and the
// correlation window (thesis tables 6.1, 6.5, 6.6; eq. 6.9 and 6.10). The reference
// model asserts its intermediate values against these, so a change of window or pixel
// width that would overflow the hardware is caught here first.
#include <cstdint>

namespace uwme::widths {

constexpr int kPixelBits = 8;

// Bits needed for an unsigned value v (at least 1).
constexpr int bits_for(std::uint64_t v) {
  int b = 1;
  while (b < 64 && (v >> b) != 0) ++b;
  return b;
}
// ceil(log2(v)) for v >= 1, the rounding the thesis uses in eq. 6.9/6.10.
constexpr int ceil_log2(std::uint64_t v) {
  int b = 0;
  while (b < 64 && (std::uint64_t{1} << b) < v) ++b;
  return b;
}

// Table 6.1: corner detector, per step.
constexpr int prewitt_product_bits(int signal = kPixelBits) { return 2 * signal + 4; }  // Ix², Ix·Iy, Iy²
constexpr int window_sum_bits(int signal = kPixelBits) { return prewitt_product_bits(signal) + 4; }  // a, b, c
constexpr int cornerness_full_bits(int signal = kPixelBits) { return 2 * window_sum_bits(signal); }  // P
// Table 6.2 / 6.12: the synthesised design keeps P in 34 bits.
constexpr int kCornernessBits = 34;

// Table 6.5 (eq. 6.9): PE accumulators for an n×n correlation window.
constexpr int acc_bits(int n) { return ceil_log2(255ull * n * n); }          // sum1, sum5
constexpr int macc_bits(int n) { return ceil_log2(255ull * 255ull * n * n); }  // sum2, sum3, sum4

// Table 6.6 (eq. 6.10): PPE operators.
constexpr int m1_bits(int n) { return ceil_log2((255ull * n * n) * (255ull * n * n)); }
constexpr int m2_bits(int n) { return ceil_log2((255ull * 255ull * n * n) * (1ull * n * n)); }
constexpr int m3_bits(int n) { return m1_bits(n) + m2_bits(n); }
// Eq. 6.10 prints b_SQRT = b_M1/2, but table 6.6 lists b_SQRT = b_M1 (32 bits for
// 15x15): the root of the b_M3-bit radicand. The table is what was built.
constexpr int sqrt_bits(int n) { return m3_bits(n) / 2; }
constexpr int div_bits(int n) { return sqrt_bits(n) + 20; }

// The PPE's score is an integer in [-2^20, 2^20] (numerator shifted left 20 bits).
constexpr int kScoreFractionBits = 20;
constexpr std::int64_t kScoreOne = std::int64_t{1} << kScoreFractionBits;

// Correlation windows. The hardware (RTL and TLM views) has the thesis' 64-bit PPE:
// b_M3 = 64 at 15×15 (table 6.6) and 66 at 17×17, so 15 is its largest window. The
// software model (reference model's matching, `uwme-sim eval`) also takes chapter 4's
// 25×25 (thesis 4.4.2: 25×25 in a 61×61 search window). Eq. 6.9/6.10 at n = 17…25:
//
//   n    b_acc  b_macc  b_M1 = b_M2  b_M3  b_SQRT  b_DIV
//   17   17     25      33           66    33      53
//   19   17     25      33           66    33      53
//   21   17     25      34           68    34      54
//   23   18     26      35           70    35      55
//   25   18     26      35           70    35      55
//
// so the software PPE holds D in 128 bits (unsigned __int128) and takes its root with
// the generalised Li root / isqrt_floor_wide; everything else still fits 64 bits. (These
// are eq. 6.10's bounds, which the widths follow as the hardware's do; the largest D two
// 8-bit windows can give, (⌊n²/2⌋·⌈n²/2⌉·255²)², has 64 bits at n = 21 and 66 at 25.)
constexpr int kMaxHardwareCorrWindow = 15;
constexpr int kMaxSoftwareCorrWindow = 25;
// The thesis' chapter-4 search window (4.4.2), inside match.search_window's range.
constexpr int kThesisChapter4SearchWindow = 61;

static_assert(m3_bits(kMaxHardwareCorrWindow) == 64, "table 6.6: the 64-bit radicand of 15x15");
static_assert(m3_bits(kMaxHardwareCorrWindow + 2) > 64, "15 is the largest window of a 64-bit PPE");
// The software PPE at its largest window (mncc.cpp relies on each of these):
static_assert(m3_bits(kMaxSoftwareCorrWindow) <= 128, "D = var_c * var_r fits unsigned __int128");
static_assert(m1_bits(kMaxSoftwareCorrWindow) <= 63 && m2_bits(kMaxSoftwareCorrWindow) <= 63,
              "var_c, var_r and the numerator (b_M1/b_M2 bits) fit int64");
static_assert(sqrt_bits(kMaxSoftwareCorrWindow) <= 63, "the root Q fits int64");
static_assert(div_bits(kMaxSoftwareCorrWindow) + 1 <= 63,
              "the signed dividend num << 20 (b_DIV + sign bits) fits int64: the division stays 64-bit, exact");
static_assert(macc_bits(kMaxSoftwareCorrWindow) <= 31, "sum2..sum4 fit the 32-bit lanes of the SIMD PE sums");

}  // namespace uwme::widths
