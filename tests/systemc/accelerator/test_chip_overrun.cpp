// An accelerator too slow for the video (fc = 3 MHz: 100 points take 113 ms of the
// 40 ms frame): a field whose frame memory still holds an unfinished frame is dropped
// instead of overwriting it, and every frame that is processed equals the reference
// model against the last processed frame. The drop rule is checked from the measured
// times: a frame is dropped exactly when the earlier frame in its memory (frames
// alternate between the two memories) had not finished its image upload when the
// field began.
#include "chip_check.h"

namespace {

TEST(ChipOverrun, FramesThatFindTheirMemoryBusyAreDroppedTheOthersAreExact) {
  uwme::tb::ChipTestbenchConfig cfg;
  cfg.clocks.compute_hz = 3.0e6;
  cfg.accelerator.algorithm.corner.margin = uwme::required_corner_margin(cfg.accelerator.algorithm.match);
  cfg.accelerator.algorithm.match.min_score_fixed = 1 << 19;
  chip_check::ChipRun run("tb", cfg, chip_check::default_sequence(7), uwme::FixedHomography::identity());
  sc_core::sc_start();
  ASSERT_TRUE(run.bench->error().empty()) << run.bench->error();
  ASSERT_EQ(run.got.size(), 7u);
  chip_check::expect_equal_to_reference(run, cfg.accelerator.algorithm);

  int dropped = 0;
  for (const auto& f : run.got) {
    SCOPED_TRACE("frame " + std::to_string(f.frame));
    bool memory_busy = false;
    for (const auto& g : run.got)
      if (g.frame < f.frame && g.frame % 2 == f.frame % 2 && !g.dropped &&
          g.monitor.image_up_end_us >= f.monitor.capture_start_us)
        memory_busy = true;
    EXPECT_EQ(f.dropped, memory_busy);
    if (f.dropped) {
      ++dropped;
      EXPECT_EQ(f.monitor.drop_reason, "frame memory still in use (accelerator behind)");
      EXPECT_TRUE(f.pairs.empty());
    } else {
      EXPECT_EQ(f.image.size(), cv::Size(420, 288));
    }
  }
  EXPECT_GE(dropped, 2);
  std::printf("%d of %zu frames dropped at fc = 3 MHz\n", dropped, run.got.size());
}

}  // namespace
