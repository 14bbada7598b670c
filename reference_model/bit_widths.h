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

}  // namespace uwme::widths
