// uwme::widths against the thesis' tables 6.1, 6.5 and 6.6.
#include "reference_model/bit_widths.h"

#include <gtest/gtest.h>

namespace {

using namespace uwme::widths;

TEST(BitWidths, Table61CornerDetector) {
  EXPECT_EQ(prewitt_product_bits(), 20);
  EXPECT_EQ(window_sum_bits(), 24);
  EXPECT_EQ(cornerness_full_bits(), 48);
  EXPECT_EQ(kCornernessBits, 34);  // table 6.2 / 6.12
  // The table's formulas for another signal width.
  EXPECT_EQ(prewitt_product_bits(10), 24);
  EXPECT_EQ(window_sum_bits(10), 28);
  EXPECT_EQ(cornerness_full_bits(10), 56);
}

TEST(BitWidths, Table65PeAccumulators) {
  const struct { int n, acc, macc; } rows[] = {{7, 14, 22}, {9, 15, 23}, {11, 15, 23}, {13, 16, 24}, {15, 16, 24}};
  for (const auto& r : rows) {
    EXPECT_EQ(acc_bits(r.n), r.acc) << r.n;
    EXPECT_EQ(macc_bits(r.n), r.macc) << r.n;
  }
}

TEST(BitWidths, Table66PpeOperators) {
  const struct { int n, m1, m2, m3, sq, div; } rows[] = {
      {7, 28, 28, 56, 28, 48}, {9, 29, 29, 58, 29, 49}, {11, 30, 30, 60, 30, 50},
      {13, 31, 31, 62, 31, 51}, {15, 32, 32, 64, 32, 52}};
  for (const auto& r : rows) {
    EXPECT_EQ(m1_bits(r.n), r.m1) << r.n;
    EXPECT_EQ(m2_bits(r.n), r.m2) << r.n;
    EXPECT_EQ(m3_bits(r.n), r.m3) << r.n;
    EXPECT_EQ(sqrt_bits(r.n), r.sq) << r.n;
    EXPECT_EQ(div_bits(r.n), r.div) << r.n;
  }
  EXPECT_EQ(kScoreOne, 1 << 20);
}

TEST(BitWidths, Helpers) {
  EXPECT_EQ(bits_for(0), 1);
  EXPECT_EQ(bits_for(1), 1);
  EXPECT_EQ(bits_for(2), 2);
  EXPECT_EQ(bits_for(255), 8);
  EXPECT_EQ(bits_for(256), 9);
  EXPECT_EQ(bits_for(~0ull), 64);
  EXPECT_EQ(ceil_log2(1), 0);
  EXPECT_EQ(ceil_log2(2), 1);
  EXPECT_EQ(ceil_log2(3), 2);
  EXPECT_EQ(ceil_log2(1024), 10);
  EXPECT_EQ(ceil_log2(1025), 11);
}

}  // namespace
