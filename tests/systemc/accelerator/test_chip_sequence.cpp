// Whole chip on the default sequence: PAL source -> board -> PCI -> host driver, the
// configuration of table 6.15 (420x288, N = 100, 15x15 in 29x29, fc = 15 MHz). Every
// pair and score equal the reference model, the image comes back unchanged, and the
// cycle anchors eq. 6.13 / 6.14 come out of the simulation; the frame fits 40 ms.
#include "chip_check.h"

namespace {

TEST(ChipSequence, PairsImagesAndCycleAnchorsEqualTheReference) {
  uwme::tb::ChipTestbenchConfig cfg;
  cfg.accelerator.algorithm.corner.margin = uwme::required_corner_margin(cfg.accelerator.algorithm.match);
  cfg.accelerator.algorithm.match.min_score_fixed = 1 << 19;  // 0.5
  // A small shift as the host's prediction (eq. 4.3 through the board's Q39.24 registers).
  chip_check::ChipRun run("tb", cfg, chip_check::default_sequence(4),
                          uwme::FixedHomography::from_double({1, 0, 1.5, 0, 1, -2.0, 0, 0, 1}));
  sc_core::sc_start();
  ASSERT_TRUE(run.bench->error().empty()) << run.bench->error();
  ASSERT_EQ(run.got.size(), 4u);
  chip_check::expect_equal_to_reference(run, cfg.accelerator.algorithm);

  const auto t_pe = static_cast<std::uint64_t>(uwme::timing::pe_cycles_per_point(15, 29));
  for (const auto& f : run.got) {
    SCOPED_TRACE("frame " + std::to_string(f.frame));
    EXPECT_FALSE(f.dropped);
    EXPECT_EQ(f.monitor.corner_latency, static_cast<std::uint64_t>(uwme::timing::corner_latency_cycles(420)));  // 2534
    ASSERT_EQ(f.monitor.corners, 100u);
    if (f.frame == 0) continue;
    EXPECT_EQ(f.monitor.array_cycles, 99 * t_pe);  // starts T_PE = 3389 apart (eq. 6.14)
    // PPE: the last result follows the last start by T_PE + the PPE pipeline (table 6.13: b_SQRT + a few).
    const auto ppe = f.monitor.match_cycles - f.monitor.array_cycles - t_pe;
    EXPECT_GE(ppe, 32u);
    EXPECT_LE(ppe, 40u);
    const double frame_us = f.monitor.corner_cycles / 8.0 + (f.monitor.fetch_cycles + f.monitor.match_cycles) / 15.0 +
                            f.monitor.pci_us;
    EXPECT_LT(frame_us, 40000.0);  // table 6.15's case fits the frame
    std::printf("frame %d: corner %llu px clocks, fetch %llu + match %llu fc clocks (PPE %llu), pci %.1f us, "
                "frame %.1f us\n",
                f.frame, static_cast<unsigned long long>(f.monitor.corner_cycles),
                static_cast<unsigned long long>(f.monitor.fetch_cycles),
                static_cast<unsigned long long>(f.monitor.match_cycles), static_cast<unsigned long long>(ppe),
                f.monitor.pci_us, frame_us);
  }
}

}  // namespace
