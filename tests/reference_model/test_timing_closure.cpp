// The timing-closure model (reference_model/timing_closure.h) against thesis §6.3.3's
// figures, typed in here: the corner detector's computations up to 87.07 MHz (P = 34
// bits), the PE array and PPE at most 19.47 MHz (15×15 / 29×29). The other windows'
// maxima are checked against the divider's length computed here by hand from eq. 6.10
// (b_SQRT = 28, 29, 30, 31, 32 bits for n = 7 … 15; table 6.6 prints 32 for 15×15).
#include "reference_model/timing_closure.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>

namespace {

using uwme::check_timing_closure;
using uwme::clock_limits;
using uwme::ClockLimits;
using uwme::ConfiguredClocks;
using uwme::ResourceInputs;
using uwme::TimingClosure;

ResourceInputs with_window(int n) {
  ResourceInputs in;  // the thesis' design point (table 6.15)
  in.corr_window = n;
  in.search_window = 2 * n - 1;  // p = 2α (table 6.13)
  return in;
}

TEST(TimingClosure, ThesisFiguresAtTheThesisDesignPoint) {
  const ClockLimits l = clock_limits(ResourceInputs{});
  EXPECT_DOUBLE_EQ(l.corner_detector.max_mhz, 87.07);  // §6.3.3, P = 34 bits
  EXPECT_DOUBLE_EQ(l.matcher.max_mhz, 19.47);          // §6.3.3, 15×15 / 29×29
  EXPECT_EQ(l.matcher.path_cells, 21 * 33);            // 21 quotient rows of b_SQRT + 1 = 33 bits
  EXPECT_EQ(l.corner_detector.path_cells, 49);         // 2·24 + 1 (table 6.1)
}

TEST(TimingClosure, ThesisClocksMeetItAndThe30MhzOfSection634DoesNot) {
  const ClockLimits l = clock_limits(ResourceInputs{});
  // Table 6.10's pixel clocks and table 6.13's fc = 15 MHz: met.
  for (double pixel : {4.0, 8.0, 10.0, 12.0}) {
    const TimingClosure t = check_timing_closure(l, ConfiguredClocks{pixel, 15.0});
    EXPECT_TRUE(t.corner_detector.met) << pixel;
    EXPECT_TRUE(t.matcher.met);
    EXPECT_TRUE(t.met);
    EXPECT_DOUBLE_EQ(t.corner_detector.clock_mhz, pixel);
  }
  // §6.3.4 "by clocking the computation at 30 MHz": above the 19.47 MHz of §6.3.3.
  const TimingClosure fast = check_timing_closure(l, ConfiguredClocks{8.0, 30.0});
  EXPECT_FALSE(fast.matcher.met);
  EXPECT_TRUE(fast.corner_detector.met);
  EXPECT_FALSE(fast.met);
  EXPECT_DOUBLE_EQ(fast.matcher.clock_mhz, 30.0);
  EXPECT_DOUBLE_EQ(fast.matcher.max_mhz, 19.47);
  // Exactly at the maximum is met; just above it is not; a pixel clock above 87.07 fails.
  EXPECT_TRUE(check_timing_closure(l, ConfiguredClocks{87.07, 19.47}).met);
  EXPECT_FALSE(check_timing_closure(l, ConfiguredClocks{8.0, 19.48}).met);
  EXPECT_FALSE(check_timing_closure(l, ConfiguredClocks{87.1, 15.0}).corner_detector.met);
}

TEST(TimingClosure, MatcherMaximumFollowsTheDividerWidthOfEq610) {
  const struct { int n, sqrt_bits; } rows[] = {{7, 28}, {9, 29}, {11, 30}, {13, 31}, {15, 32}};
  double previous = 1e9;
  for (const auto& row : rows) {
    const ClockLimits l = clock_limits(with_window(row.n));
    const double expected = 19.47 * (21.0 * 33) / (21.0 * (row.sqrt_bits + 1));
    std::printf("  %2d×%-2d  matcher %6.2f MHz  corner detector %6.2f MHz\n", row.n, row.n, l.matcher.max_mhz,
                l.corner_detector.max_mhz);
    EXPECT_EQ(l.matcher.path_cells, 21 * (row.sqrt_bits + 1)) << row.n;
    EXPECT_NEAR(l.matcher.max_mhz, expected, 1e-9) << row.n;
    EXPECT_LT(l.matcher.max_mhz, previous) << row.n;  // a wider window, a slower matcher
    previous = l.matcher.max_mhz;
    EXPECT_DOUBLE_EQ(l.corner_detector.max_mhz, 87.07) << row.n;  // the detector does not see n
  }
  // 7×7: 19.47 · 693 / 609.
  EXPECT_NEAR(clock_limits(with_window(7)).matcher.max_mhz, 22.156, 0.001);
}

TEST(TimingClosure, ArraysAndPWidthDoNotMoveTheLimits) {
  const ClockLimits thesis = clock_limits(ResourceInputs{});
  for (int k : {1, 2, 3, 4}) {
    ResourceInputs in;
    in.arrays = k;
    EXPECT_DOUBLE_EQ(clock_limits(in).matcher.max_mhz, thesis.matcher.max_mhz) << k;
  }
  for (int p : {30, 34, 45, 48}) {  // table 6.12's widths
    ResourceInputs in;
    in.p_bits = p;
    EXPECT_DOUBLE_EQ(clock_limits(in).corner_detector.max_mhz, 87.07) << p;
  }
}

TEST(TimingClosure, InputsOutsideTheModelAreRefused) {
  EXPECT_THROW(clock_limits(with_window(17)), std::invalid_argument);
  EXPECT_THROW(clock_limits(with_window(8)), std::invalid_argument);
  ResourceInputs in;
  in.p_bits = 49;
  EXPECT_THROW(clock_limits(in), std::invalid_argument);
  in = ResourceInputs{};
  in.arrays = 0;
  EXPECT_THROW(clock_limits(in), std::invalid_argument);
}


// ---- The board's texture unit (docs/resources.md "Texture unit: timing closure") ------
// Default widths by hand (docs/texture_unit.md): root_bits = ⌈55/2⌉ = 28, so the divider's
// row is 2·28 + 1 = 57 cells, longer than num's 56, the 2·28 = 56 of the products of sums
// and the 47 of Σa²; f_max = 19.47 · 693 / 57 with the matcher's constant.
TEST(TimingClosure, TextureUnitOffByDefaultChangesNothing) {
  const ClockLimits l = clock_limits(ResourceInputs{});
  EXPECT_FALSE(l.texture_on_board);
  EXPECT_EQ(l.texture_unit.max_mhz, 0);
  ConfiguredClocks clocks;
  clocks.memory_clock_mhz = 1000;  // not checked without the unit
  const TimingClosure t = check_timing_closure(l, clocks);
  EXPECT_FALSE(t.texture_checked);
  EXPECT_TRUE(t.met);
  EXPECT_DOUBLE_EQ(l.corner_detector.max_mhz, 87.07);
  EXPECT_DOUBLE_EQ(l.matcher.max_mhz, 19.47);
}

TEST(TimingClosure, TextureUnitMaximumByHand) {
  ResourceInputs in;
  in.texture_on_board = true;
  const ClockLimits l = clock_limits(in);
  EXPECT_TRUE(l.texture_on_board);
  EXPECT_EQ(l.texture_unit.path_cells, 2 * 28 + 1);
  EXPECT_NEAR(l.texture_unit.max_mhz, 19.47 * 693.0 / 57.0, 1e-9);
  EXPECT_NEAR(l.texture_unit.max_mhz, 236.71, 0.005);
  std::printf("  texture unit %6.2f MHz (%d cells: %s)\n", l.texture_unit.max_mhz, l.texture_unit.path_cells,
              l.texture_unit.critical_path);
  // The thesis' blocks do not move.
  EXPECT_DOUBLE_EQ(l.corner_detector.max_mhz, 87.07);
  EXPECT_DOUBLE_EQ(l.matcher.max_mhz, 19.47);
  // Checked against the memory clock: the default 133.33 MHz is met, 240 MHz is not.
  ConfiguredClocks clocks;  // 8, 15, 133.333333 MHz
  TimingClosure t = check_timing_closure(l, clocks);
  EXPECT_TRUE(t.texture_checked);
  EXPECT_TRUE(t.texture_unit.met);
  EXPECT_DOUBLE_EQ(t.texture_unit.clock_mhz, 133.333333);
  EXPECT_TRUE(t.met);
  clocks.memory_clock_mhz = 240;
  t = check_timing_closure(l, clocks);
  EXPECT_FALSE(t.texture_unit.met);
  EXPECT_FALSE(t.met);
  EXPECT_TRUE(t.corner_detector.met && t.matcher.met);
  // The matcher's 30 MHz still fails on its own with the unit on.
  clocks = ConfiguredClocks{8.0, 30.0};
  EXPECT_FALSE(check_timing_closure(l, clocks).met);
  EXPECT_TRUE(check_timing_closure(l, clocks).texture_unit.met);
}

TEST(TimingClosure, TextureUnitOtherConfigurations) {
  ResourceInputs in;
  in.texture_on_board = true;
  // E3E3: γ = 4, energy_max = 49·1020 = 49980, n·energy_max = 8446620 < 2^23 → variance
  // 2·23 + 1 = 47 bits (169² · 49980² = 7.13e13, 2^46 < it < 2^47), root 24, divider 49;
  // sum_bits = 24 → 48; num 48.
  in.texture.mask = uwme::LawsMask::E3E3;
  EXPECT_EQ(clock_limits(in).texture_unit.path_cells, 49);
  EXPECT_NEAR(clock_limits(in).texture_unit.max_mhz, 19.47 * 693.0 / 49.0, 1e-9);
  // The widest that fits: m = 73, s = 1: n = 5329, 5329·799680 = 4261494720 < 2^32 →
  // variance 64, root 32, divider 65 cells: 207.58 MHz, above any memory clock the
  // configuration allows (≤ 200 MHz).
  in.texture = uwme::TextureUnitParams{};
  in.texture.neighbourhood = 73;
  in.texture.subsample = 1;
  const ClockLimits wide = clock_limits(in);
  EXPECT_EQ(wide.texture_unit.path_cells, 65);
  EXPECT_NEAR(wide.texture_unit.max_mhz, 19.47 * 693.0 / 65.0, 1e-9);
  EXPECT_GT(wide.texture_unit.max_mhz, 200.0);
  // One more (m = 75: 5625·799680 ≥ 2^32) cannot go on the board.
  in.texture.neighbourhood = 75;
  EXPECT_THROW(clock_limits(in), std::invalid_argument);
}

}  // namespace
