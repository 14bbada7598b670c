// The host's watchdog names the block that holds the frame it waits for. A controlled
// hang: at fc = 3 MHz 100 points take 113 ms of matching (test_chip_overrun), longer
// than a watchdog of 1.5 frame periods (60 ms) after frame 0, which has no reference and
// is not matched: frame 1 is still in the matcher when the watchdog ends the run.
#include "chip_check.h"

namespace {

TEST(ChipWatchdog, AHangIsAnErrorNamingTheBlockThatHoldsTheFrame) {
  uwme::tb::ChipTestbenchConfig cfg;
  cfg.clocks.compute_hz = 3.0e6;
  cfg.watchdog_frames = 1.5;
  chip_check::ChipRun run("tb", cfg, chip_check::default_sequence(3), uwme::FixedHomography::identity());
  sc_core::sc_start();
  const std::string& error = run.bench->error();
  std::printf("%s\n", error.c_str());
  EXPECT_NE(error.find("frame 1 stuck in tb.accelerator.matcher ("), std::string::npos) << error;
  EXPECT_NE(error.find("points started, no last result"), std::string::npos) << error;
  EXPECT_NE(error.find("no frame finished in 60 ms"), std::string::npos) << error;
  // What finished before the hang was delivered.
  ASSERT_EQ(run.got.size(), 1u);
  EXPECT_EQ(run.got[0].frame, 0);
  EXPECT_FALSE(run.got[0].dropped);
}

}  // namespace
