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

}  // namespace
