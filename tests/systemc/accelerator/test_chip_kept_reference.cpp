// Whole chip with a host that keeps its reference (thesis 4.2.2: I_r(k+1) = I_r(k)): frame
// 0's image goes down once, every later command is the prediction alone (cmd_keep_ref).
// The board must match every frame against the image still in its reference SDRAM —
// every pair and score equal to the reference model's with frame 0 as the reference —
// and move only the prediction's 72 bytes down, in the DMA's burst rule's clocks.
#include "chip_check.h"

namespace {

TEST(ChipKeptReference, OnlyThePredictionGoesDownAndTheBoardMatchesAgainstTheImageItKept) {
  uwme::tb::ChipTestbenchConfig cfg;
  cfg.accelerator.algorithm.corner.margin = uwme::required_corner_margin(cfg.accelerator.algorithm.match);
  cfg.accelerator.algorithm.match.min_score_fixed = 1 << 19;  // 0.5
  const std::vector<cv::Mat> frames = chip_check::default_sequence(4);
  const uwme::FixedHomography prediction = uwme::FixedHomography::from_double({1, 0, 2.0, 0, 1, -1.0, 0, 0, 1});
  std::vector<uwme::tb::ChipFrame> got;
  int next = 0, commands = 0;
  uwme::tb::ChipTestbench bench(
      "tb", cfg,
      [&](cv::Mat& out) {
        if (next >= static_cast<int>(frames.size())) return false;
        out = frames[static_cast<std::size_t>(next++)];
        return true;
      },
      [&](const uwme::tb::ChipFrame& f) {
        got.push_back(f);
        uwme::tb::HostReply r;
        r.has_reference = true;
        r.reference = frames[0];
        r.prediction = prediction;
        r.keep_reference = commands++ > 0;  // frame 0's image went down with the first command
        return r;
      });
  sc_core::sc_start();
  ASSERT_TRUE(bench.error().empty()) << bench.error();
  ASSERT_EQ(got.size(), frames.size());

  const std::uint32_t image = 420 * 288, prediction_bytes = 72;  // nine Q39.24 words
  // One DMA block at one byte per clock: a start clock, then per 256-byte burst its bytes
  // and 4 clocks of arbitration, address and turnaround (33 MHz).
  auto block_us = [](std::uint32_t bytes) { return (1.0 + bytes + 4.0 * ((bytes + 255) / 256)) / 33.0; };
  for (const uwme::tb::ChipFrame& f : got) {
    SCOPED_TRACE("frame " + std::to_string(f.frame));
    ASSERT_FALSE(f.dropped);
    const cv::Mat& cur = frames[static_cast<std::size_t>(f.frame)];
    const bool matched = f.frame > 0;
    const uwme::AcceleratorFrame ex = uwme::run_accelerator(cur, matched ? frames[0] : cv::Mat(),
                                                            matched ? &prediction : nullptr, cfg.accelerator.algorithm);
    std::vector<uwme::tb::ReceivedPair> expected;
    for (std::size_t i = 0; i < ex.matches.size(); ++i)
      if (ex.matches[i].kept) {
        const uwme::MatchResult& m = ex.matches[i];
        expected.push_back({static_cast<int>(i), m.cx, m.cy, m.rx, m.ry, m.score, std::nullopt});
      }
    ASSERT_EQ(f.pairs.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i)
      EXPECT_TRUE(f.pairs[i].point == expected[i].point && f.pairs[i].rx == expected[i].rx &&
                  f.pairs[i].ry == expected[i].ry && f.pairs[i].score == expected[i].score)
          << "pair " << i;
    if (!matched) continue;
    if (f.frame == 1) {
      EXPECT_EQ(f.monitor.pci_bytes_down, prediction_bytes + image);
    } else {
      EXPECT_EQ(f.monitor.pci_bytes_down, prediction_bytes) << "a kept reference sends the prediction alone";
      EXPECT_NEAR(f.monitor.ref_down_end_us - f.monitor.ref_down_start_us, block_us(prediction_bytes), 0.04);
    }
  }
}

}  // namespace
