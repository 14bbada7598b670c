// The chip on gated clocks (docs/clocks.md) and on free-running sc_clocks, side by side
// in one simulation on the same frames: identical pairs, images and every measured
// cycle count and time of every frame. Gating saves wall time only.
#include "chip_check.h"

namespace {

TEST(ChipClocks, GatedAndFreeRunningClocksGiveIdenticalFrames) {
  const auto frames = chip_check::default_sequence(3);
  const auto prediction = uwme::FixedHomography::from_double({1, 0.002, -1.0, -0.001, 1, 2.5, 0, 0, 1});
  std::unique_ptr<chip_check::ChipRun> runs[2];
  uwme::AcceleratorParams algorithm;
  for (int gated = 0; gated < 2; ++gated) {
    uwme::tb::ChipTestbenchConfig cfg = chip_check::twin_config();
    cfg.gated_clocks = gated == 1;
    algorithm = cfg.accelerator.algorithm;
    runs[gated] = std::make_unique<chip_check::ChipRun>(gated ? "gated" : "free", cfg, frames, prediction);
  }
  chip_check::simulate_until_all_done(runs);
  for (auto& r : runs) {
    ASSERT_TRUE(r->bench->error().empty()) << r->bench->error();
    ASSERT_EQ(r->got.size(), frames.size());
    chip_check::expect_equal_to_reference(*r, algorithm);
  }
  for (std::size_t k = 0; k < frames.size(); ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    chip_check::expect_same_monitor(runs[0]->got[k].monitor, runs[1]->got[k].monitor);
  }
  const auto* mem = dynamic_cast<const uwme::rtl::GatedClock*>(runs[1]->bench->memory_clock.get());
  ASSERT_NE(mem, nullptr);
  std::printf("gated memory clock: %llu of %llu posedges (%.1f %%)\n", static_cast<unsigned long long>(mem->posedges()),
              static_cast<unsigned long long>(mem->free_running_posedges()),
              100.0 * static_cast<double>(mem->posedges()) / static_cast<double>(mem->free_running_posedges()));
  EXPECT_LT(mem->posedges(), mem->free_running_posedges() / 2);
}

}  // namespace
