// Whole chip with the texture unit on the board (partition.texture = board; thesis 4.4
// in hardware): on a generated scene, every frame's texture words as the host received
// them (each pair record's fourth word) equal the reference model's run_texture_unit on
// the same frame, reference, pairs and predicted centres, bit for bit; the frame
// monitor's texture clocks equal the closed form texture_frame_cycles; the texture stage
// lies between the last match result and the pairs going up.
#include "chip_check.h"

#include "reference_model/texture_unit.h"
#include "stimuli/generator.h"

namespace {

TEST(ChipTexture, TextureWordsAndClocksEqualTheReference) {
  uwme::tb::ChipTestbenchConfig cfg;
  cfg.accelerator.algorithm.corner.margin = uwme::required_corner_margin(cfg.accelerator.algorithm.match);
  cfg.accelerator.algorithm.match.min_score_fixed = 1 << 19;  // 0.5
  cfg.accelerator.texture_on_board = true;
  const uwme::TextureUnitParams& tp = cfg.accelerator.texture;
  uwme::stimuli::SequenceParams sp = uwme::stimuli::scene_defaults("rocks");
  sp.frames = 4;
  sp.seed = 3;
  // A prediction 14 px to the right: points near the right border are predicted outside
  // the window check's bounds, so that every flag of the word is exercised.
  const auto prediction = uwme::FixedHomography::from_double({1, 0, 14.0, 0, 1, -3.0, 0, 0, 1});
  chip_check::ChipRun run("tb", cfg, uwme::stimuli::generate_sequence(sp).frames, prediction);
  sc_core::sc_start();
  ASSERT_TRUE(run.bench->error().empty()) << run.bench->error();
  ASSERT_EQ(run.got.size(), 4u);
  chip_check::expect_equal_to_reference(run, cfg.accelerator.algorithm);

  const uwme::TextureUnitGeometry g = uwme::texture_unit_geometry(tp);
  int last_ok = -1, kept = 0, rejected = 0, outside = 0;
  for (const uwme::tb::ChipFrame& f : run.got) {
    SCOPED_TRACE("frame " + std::to_string(f.frame));
    ASSERT_FALSE(f.dropped);
    const cv::Mat& cur = run.frames[static_cast<std::size_t>(f.frame)];
    if (last_ok < 0) {  // no reference: no matching, no texture phase
      EXPECT_LT(f.monitor.texture_start_us, 0.0);
      EXPECT_EQ(f.monitor.texture_cycles, 0u);
      last_ok = f.frame;
      continue;
    }
    const cv::Mat& ref = run.frames[static_cast<std::size_t>(last_ok)];
    std::vector<uwme::TextureUnitInput> in;
    for (const uwme::tb::ReceivedPair& p : f.pairs) in.push_back({p.cx, p.cy, p.rx, p.ry, prediction.project(p.cx, p.cy)});
    const uwme::TextureUnitFrame ex = uwme::run_texture_unit(cur, ref, in, tp);
    ASSERT_EQ(ex.pairs.size(), f.pairs.size());
    for (std::size_t i = 0; i < f.pairs.size(); ++i) {
      ASSERT_TRUE(f.pairs[i].texture.has_value()) << "pair " << i << ": no texture word";
      const uwme::rtl::PairTextureWord w = *f.pairs[i].texture;
      const uwme::TexturePairResult& e = ex.pairs[i];
      EXPECT_TRUE(w.similarity() == e.similarity && w.kept() == e.kept && w.outside() == e.outside &&
                  w.zero_variance() == e.zero_variance)
          << "pair " << i << " (" << f.pairs[i].cx << "," << f.pairs[i].cy << "): got C " << w.similarity() << " kept "
          << w.kept() << " outside " << w.outside() << " zv " << w.zero_variance() << ", expected C " << e.similarity
          << " kept " << e.kept << " outside " << e.outside << " zv " << e.zero_variance;
      kept += e.kept;
      outside += e.outside;
      rejected += !e.kept && !e.outside;
    }
    EXPECT_EQ(f.monitor.texture_cycles,
              static_cast<std::uint64_t>(uwme::texture_frame_cycles(g, static_cast<int>(in.size()), ex.in_set)));
    EXPECT_GT(f.monitor.texture_fetch_cycles, 0u);
    EXPECT_GE(f.monitor.texture_start_us, f.monitor.last_result_us);
    EXPECT_GT(f.monitor.texture_end_us, f.monitor.texture_start_us);
    EXPECT_GE(f.monitor.pairs_up_start_us, f.monitor.texture_end_us);
    std::printf("frame %d: %zu pairs, %d in the set, texture %llu compute + %llu fetch clocks, %.1f us\n", f.frame,
                f.pairs.size(), ex.in_set, static_cast<unsigned long long>(f.monitor.texture_cycles),
                static_cast<unsigned long long>(f.monitor.texture_fetch_cycles),
                f.monitor.texture_end_us - f.monitor.last_result_us);
    last_ok = f.frame;
  }
  // Every flag seen at least once over the frames.
  EXPECT_GT(kept, 0);
  EXPECT_GT(rejected, 0);
  EXPECT_GT(outside, 0);
}

}  // namespace
