// The chip with the simulation's shortcuts -- the PAL source posting whole rows to the
// pixel line (the pixel domain sleeps through each row, systemc_modules/common/
// video_sample_signal.h) and the board's PCI side looking again in the delta after a
// word whether the next edge has work (board_params.h) -- and without them (one pixel
// written per clock, the PCI side deciding in the edge's delta: the previous model),
// side by side in one simulation on the same frames, with
// and without a video-timing fault: identical images, pairs, drops and every measured
// cycle count and time of every frame; the posted rows take fewer process runs and
// pixel clock edges (the grabber's pixel side sleeps through them too).
#include "chip_check.h"

namespace {

TEST(ChipVideoRows, PostedRowsGiveTheFramesOfOnePixelPerClock) {
  const auto frames = chip_check::default_sequence(4);
  const auto prediction = uwme::FixedHomography::from_double({1, 0.002, -1.0, -0.001, 1, 2.5, 0, 0, 1});
  // [fault][shortcuts]: no fault, and a vsync glitch in the middle of image 1's row 144;
  // without (one pixel per clock, the PCI side deciding in the edge's delta) and with the
  // simulation's shortcuts (posted rows, the PCI side's recheck after a word).
  std::unique_ptr<chip_check::ChipRun> runs[4];
  uwme::AcceleratorParams algorithm;
  for (int k = 0; k < 4; ++k) {
    const bool fault = k >= 2, posted = k % 2 == 1;
    uwme::tb::ChipTestbenchConfig cfg = chip_check::twin_config();
    cfg.posted_video_rows = posted;
    cfg.accelerator.pci_recheck_after_word = posted;
    if (fault) {
      cfg.video.fault = uwme::tb::PalFault::vsync_glitch;
      cfg.video.fault_frame = 1;
    }
    algorithm = cfg.accelerator.algorithm;
    runs[k] = std::make_unique<chip_check::ChipRun>(std::string(fault ? "glitch_" : "clean_") + (posted ? "posted" : "per_pixel"),
                                                    cfg, frames, prediction);
  }
  chip_check::simulate_until_all_done(runs);
  for (int pair = 0; pair < 2; ++pair) {
    const chip_check::ChipRun& per_pixel = *runs[2 * pair];
    const chip_check::ChipRun& posted = *runs[2 * pair + 1];
    SCOPED_TRACE(pair == 0 ? "no fault" : "vsync glitch in image 1");
    for (const auto* r : {&per_pixel, &posted}) {
      ASSERT_TRUE(r->bench->error().empty()) << r->bench->error();
      ASSERT_EQ(r->got.size(), frames.size());
    }
    chip_check::expect_equal_to_reference(posted, algorithm);
    for (std::size_t k = 0; k < frames.size(); ++k) {
      SCOPED_TRACE("frame " + std::to_string(k));
      const uwme::tb::ChipFrame& a = per_pixel.got[k];
      const uwme::tb::ChipFrame& b = posted.got[k];
      EXPECT_EQ(a.dropped, b.dropped);
      EXPECT_EQ(a.image.empty(), b.image.empty());
      if (!a.image.empty() && !b.image.empty()) {
        EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
      }
      ASSERT_EQ(a.pairs.size(), b.pairs.size());
      for (std::size_t i = 0; i < a.pairs.size(); ++i) {
        EXPECT_EQ(a.pairs[i].point, b.pairs[i].point);
        EXPECT_EQ(a.pairs[i].cx, b.pairs[i].cx);
        EXPECT_EQ(a.pairs[i].cy, b.pairs[i].cy);
        EXPECT_EQ(a.pairs[i].rx, b.pairs[i].rx);
        EXPECT_EQ(a.pairs[i].ry, b.pairs[i].ry);
        EXPECT_EQ(a.pairs[i].score, b.pairs[i].score);
      }
      chip_check::expect_same_monitor(a.monitor, b.monitor);
    }
    if (pair == 1) {
      EXPECT_TRUE(per_pixel.got[1].dropped) << "the glitch drops image 1";
    }
    // The pixel domain slept through the rows: the pixel clock stopped there (the same
    // edges as a free-running clock's for every block, far fewer simulated), and the
    // source, the corner detector and the grabber's pixel side ran far less.
    const auto* clk_a = dynamic_cast<const uwme::rtl::GatedClock*>(per_pixel.bench->pixel_clock.get());
    const auto* clk_b = dynamic_cast<const uwme::rtl::GatedClock*>(posted.bench->pixel_clock.get());
    ASSERT_NE(clk_a, nullptr);
    ASSERT_NE(clk_b, nullptr);
    EXPECT_EQ(clk_a->free_running_posedges(), clk_b->free_running_posedges());
    EXPECT_LT(clk_b->posedges() * 10, clk_a->posedges());
    const std::uint64_t ca = per_pixel.bench->accelerator.corner_detector.activations();
    const std::uint64_t cb = posted.bench->accelerator.corner_detector.activations();
    const std::uint64_t va = per_pixel.bench->video.activations(), vb = posted.bench->video.activations();
    const std::uint64_t ga = per_pixel.bench->accelerator.frame_grabber.pixel_activations();
    const std::uint64_t gb = posted.bench->accelerator.frame_grabber.pixel_activations();
    std::printf("corner detector %llu -> %llu process runs, PAL source %llu -> %llu, grabber pixel side %llu -> %llu, "
                "pixel clock %llu -> %llu posedges\n",
                static_cast<unsigned long long>(ca), static_cast<unsigned long long>(cb),
                static_cast<unsigned long long>(va), static_cast<unsigned long long>(vb),
                static_cast<unsigned long long>(ga), static_cast<unsigned long long>(gb),
                static_cast<unsigned long long>(clk_a->posedges()), static_cast<unsigned long long>(clk_b->posedges()));
    EXPECT_LT(cb * 10, ca);
    EXPECT_LT(vb * 10, va);
    EXPECT_LT(gb * 8, ga);
    // The PCI side's recheck: the no-op edge after each word is not simulated.
    const auto* pci_a = dynamic_cast<const uwme::rtl::GatedClock*>(per_pixel.bench->pci_clock.get());
    const auto* pci_b = dynamic_cast<const uwme::rtl::GatedClock*>(posted.bench->pci_clock.get());
    ASSERT_NE(pci_a, nullptr);
    ASSERT_NE(pci_b, nullptr);
    std::printf("PCI clock %llu -> %llu posedges\n", static_cast<unsigned long long>(pci_a->posedges()),
                static_cast<unsigned long long>(pci_b->posedges()));
    EXPECT_EQ(pci_a->free_running_posedges(), pci_b->free_running_posedges());
    EXPECT_LT(pci_b->posedges() * 5, pci_a->posedges() * 4) << "at least a fifth fewer PCI edges";
  }
}

}  // namespace
