// The thesis' timing anchors (docs/design.md#what-is-reproduced-from-the-thesis):
// eq. 6.13 / table 6.10, eq. 6.14 / table 6.13, table 6.15 and the PCI figure of 6.3.4.
#include "reference_model/timing.h"

#include <gtest/gtest.h>

#include <cmath>

#include "reference_model/bit_widths.h"

namespace {

using namespace uwme::timing;

TEST(Timing, CornerLatencyIsEq613) {
  EXPECT_EQ(corner_latency_cycles(420), 2534);
  EXPECT_DOUBLE_EQ(corner_latency_cycles(420) / 8.0, 316.75);  // µs at 8 MHz, table 6.10
  // Eq. 6.13 for the other widths of table 6.7 (the printed T of table 6.10 for those
  // rows does not follow eq. 6.13; the equation is the anchor).
  EXPECT_EQ(corner_latency_cycles(630), 3 * (2 * 630 + 3) + 5);
  EXPECT_EQ(corner_latency_cycles(524), 3158);
  EXPECT_EQ(corner_latency_cycles(210), 1274);
}

TEST(Timing, PeCyclesPerPointAreEq614ForTable613) {
  EXPECT_EQ(pe_cycles_per_point(7, 13), 349);
  EXPECT_EQ(pe_cycles_per_point(9, 17), 737);
  EXPECT_EQ(pe_cycles_per_point(11, 21), 1341);
  EXPECT_EQ(pe_cycles_per_point(13, 25), 2209);
  EXPECT_EQ(pe_cycles_per_point(15, 29), 3389);
  // Table 6.13's total for 15×15 / 29×29 at 15 MHz: 225.95 µs.
  EXPECT_NEAR(pe_cycles_per_point(15, 29) / 15.0, 225.95, 0.05);
  // Table 6.3 / fig. 6.6's example: 3×3 in 7×7.
  EXPECT_EQ(pe_cycles_per_point(3, 7), 3 * 4 * 5 + 2);
}

TEST(Timing, PpeLatencyIsCloseToTable613) {
  // T_PPE of table 6.13 at fc = 15 MHz, µs.
  const struct { int n; double us; } rows[] = {{7, 2.05}, {9, 2.11}, {11, 2.18}, {13, 2.24}, {15, 2.31}};
  for (const auto& r : rows) {
    const double cycles = r.us * 15.0;
    EXPECT_LE(std::fabs(ppe_latency_cycles(r.n) - cycles), 1.0) << r.n << "x" << r.n << ": " << ppe_latency_cycles(r.n)
                                                               << " cycles vs " << cycles;
    // "≈ bits(SQRT) + a few cycles"
    EXPECT_GE(ppe_latency_cycles(r.n), uwme::widths::sqrt_bits(r.n));
  }
}

// Table 6.13's printed times are these cycles × 66 ns (15.15 MHz), not × 1/15 MHz: eq.
// 6.14 gives every T_PE from 9×9 to 15×15 to the printed digits (88.506 printed
// truncated as 88.50), T_PPE = b_SQRT + 3 every T_PPE; the 7×7 T_PE (23.24) is a misprint
// (349 × 66 ns = 23.03).
TEST(Timing, Table613IsTheCyclesTimes66ns) {
  const struct { int n; double pe_us, ppe_us; } rows[] = {
      {9, 48.64, 2.11}, {11, 88.50, 2.18}, {13, 145.79, 2.24}, {15, 223.67, 2.31}, {7, 23.24, 2.05}};
  for (const auto& r : rows) {
    const double pe = pe_cycles_per_point(r.n, 2 * r.n - 1) * 0.066, ppe = ppe_latency_cycles(r.n) * 0.066;
    EXPECT_NEAR(ppe, r.ppe_us, 0.005) << r.n;
    if (r.n == 7)
      EXPECT_GT(std::fabs(pe - r.pe_us), 0.1);
    else
      EXPECT_NEAR(std::trunc(pe * 100) / 100, r.pe_us, 1e-9) << r.n;
  }
}

// Eq. 6.8 for the thesis' case (Np = 100, α = 7, p = 14, 25 frames/s): each factor as the
// equation defines it. The product is ≈ 1.02·10⁹ operations per second, not the printed
// "≈ 2036 GOPS" (docs/thesis.md, eq. 6.8).
TEST(Timing, MatchingOpsAreEq68) {
  const auto ops = matching_ops(15, 29, 100, 25.0);
  EXPECT_EQ(ops.per_candidate, (3 * 2 + 2) * 15 * 15 + 12);  // 1812
  EXPECT_EQ(ops.candidates, (29 - 14) * (29 - 14));           // 225
  EXPECT_EQ(ops.points, 100);
  EXPECT_DOUBLE_EQ(ops.per_second(), 1812.0 * 225 * 100 * 25);
  EXPECT_NEAR(ops.per_second() / 1e9, 1.02, 0.005);
}

TEST(Timing, PciTimeOfOneImageIs366ms) {
  FrameTimingInputs in;  // 420×288, 33 MHz, one byte per clock
  in.has_reference = false;
  in.pairs_sent = 0;
  in.matched_points = 0;
  const std::int64_t one_image = 420 * 288;  // 120960 data pixels (thesis 6.3.4)
  // First frame: only the current image goes up (a few bytes of framing, e.g. a pair
  // count, are tolerated; they are not in the thesis' figure).
  EXPECT_GE(pci_bytes(in), one_image);
  EXPECT_LE(pci_bytes(in), one_image + 8);
  EXPECT_NEAR(one_image / 33.0, 3665.45, 0.01);  // the thesis' "about 3.66 ms"
  // As built, every 256-byte burst costs 4 clocks more (pci_dma.h) and every block one
  // clock for its start: 473 bursts of the image, 1 of the pair count.
  const FrameTiming t = frame_timing(in);
  EXPECT_NEAR(t.pci_us, (one_image + 4 * 473 + 4 + 4 + 2) / 33.0, 1e-9);
  EXPECT_DOUBLE_EQ(pci_block_clocks(256, 1.0), 1 + 260.0);
  EXPECT_DOUBLE_EQ(pci_block_clocks(257, 1.0), 1 + 265.0);
  EXPECT_DOUBLE_EQ(pci_block_clocks(120960, 4.0), 1 + 30240.0 + 1892.0);  // pci_dma.h: 32132 clocks
}

TEST(Timing, PciBytesPerFrame) {
  FrameTimingInputs in;
  in.has_reference = true;
  in.pairs_sent = 0;
  const std::int64_t base = pci_bytes(in);
  // Reference down, current up, and the prediction: 9 words (32- or 64-bit), plus at
  // most 8 bytes of framing.
  FrameTimingInputs first = in;
  first.has_reference = false;
  const std::int64_t framing = pci_bytes(first) - 120960;
  EXPECT_TRUE(base - framing == 2 * 120960 + 9 * 4 || base - framing == 2 * 120960 + 9 * 8) << base;
  for (int k : {1, 10, 100}) {
    in.pairs_sent = k;
    EXPECT_EQ(pci_bytes(in) - base, 12 * k) << "4 × 16-bit coordinates + 32-bit score per pair";
  }
  in.pci_bytes_per_clock = 4.0;  // a 32-bit burst
  in.pairs_sent = 100;
  // Prediction, reference, pairs (4 + 1200 bytes: 5 bursts), image.
  const double bursts = 1 + 473 + 5 + 473;
  // + one wait state: the image's first word is not in the DMA's FIFO when a 4-byte data
  // phase could take it (clock 5 of the job; it arrives in clock 6).
  EXPECT_NEAR(frame_timing(in).pci_us, (pci_bytes(in) / 4.0 + 4 * bursts + 4 + 1) / 33.0, 1e-9);  // whole words
  EXPECT_EQ(image_up_wait_clocks(4.0), 1);
  EXPECT_EQ(image_up_wait_clocks(2.0), 0);
  EXPECT_EQ(image_up_wait_clocks(1.0), 0);
}

TEST(Timing, FrameOfTable615FitsTheBudget) {
  FrameTimingInputs in;  // 100 points, 15×15 / 29×29, fc = 15 MHz
  in.matched_points = 100;
  in.pairs_sent = 100;
  const FrameTiming t = frame_timing(in);
  EXPECT_EQ(t.match_cycles, 100 * 3389 + ppe_latency_cycles(15) + kPairHandOverCycles);
  EXPECT_NEAR(t.match_us, t.match_cycles / 15.0, 1e-6);
  // After the last pixel: drain, N clocks of read-out (table 6.10's 12.5 µs), hand-over.
  EXPECT_EQ(t.corner_cycles, kCornerDrainCycles + 100 + kSpeHandOverCycles);
  EXPECT_NEAR(t.corner_us, t.corner_cycles / 8.0, 1e-6);
  // Table 6.10's "Total" (latency + N cycles of the SPE array): 329.75 µs.
  EXPECT_NEAR((corner_latency_cycles(420) + 100) / 8.0, 329.75, 1.0);
  EXPECT_GE(t.frame_us, t.match_us);
  EXPECT_GE(t.frame_us, t.pci_us);
  EXPECT_LT(t.frame_us, kFramePeriodUs);
  // At 30 MHz matching takes about a third of the 40 ms (thesis 6.3.4).
  in.match_clock_mhz = 30.0;
  EXPECT_LT(frame_timing(in).match_us, kFramePeriodUs / 3.0);
  // With no reference (first frame) nothing is matched: at most the PPE's latency.
  in.has_reference = false;
  in.matched_points = 0;
  EXPECT_EQ(frame_timing(in).match_cycles, 0);
}

}  // namespace
