// The texture unit's loosely-timed view (systemc_modules/texture_unit/texture_unit_lt.h)
// with three SdramLt memories: the values of run_texture_unit bit for bit, the compute
// clocks of texture_frame_cycles, the words of texture_patch_words, the frame memory the
// message selects, the patch rows' reads as SdramLt annotates them (a twin SdramLt per
// memory given the same row reads, in the same order, from the closed form's patch
// rectangles), and the time: the stage's closed form texture_stage_clocks(...).total() · T
// exactly (the double-buffered fetch: only the first patch's is on the time line).
#include <gtest/gtest.h>

#include <climits>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "reference_model/texture_unit.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/frame_buffer/sdram_lt.h"
#include "systemc_modules/texture_unit/texture_unit_lt.h"
#include "tests/systemc/lt_rig.h"
#include "tests/systemc/texture_unit/texture_scenes.h"

namespace {

using namespace uwme::tlmv;
using uwme::TextureUnitInput;

struct Driver : sc_core::sc_module {
  std::function<void()> body;
  UWME_SC_HAS_PROCESS(Driver);
  explicit Driver(const sc_core::sc_module_name& name) : sc_core::sc_module(name) { SC_THREAD(run); }
  void run() {
    if (body) body();
  }
};

void load(SdramLt& m, std::uint32_t base, const cv::Mat& img) {
  ASSERT_TRUE(img.isContinuous());
  std::memcpy(m.data() + base, img.data, img.total());
}

// The reads the unit should make for one patch, given to a twin memory: its clocks.
std::uint64_t patch_clocks(SdramLt& twin, cv::Point p, const TextureUnitLtConfig& c, std::uint32_t base) {
  const int half = uwme::texture_unit_geometry(c.texture).patch_half;
  const int y0 = std::max(0, p.y - half), y1 = std::min(c.height - 1, p.y + half);
  const int x0 = std::max(0, p.x - half), x1 = std::min(c.width - 1, p.x + half);
  std::uint64_t clocks = 0;
  for (int y = y0; y <= y1; ++y) {
    const std::uint64_t row = base + static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(c.width);
    const std::uint64_t w0 = (row + x0) / 4, w1 = (row + x1) / 4;
    clocks += twin.access_clocks(4 * w0, static_cast<std::size_t>(4 * (w1 - w0 + 1)), false);
  }
  return clocks;
}

TEST(TextureUnitLt, RefusesAConfigurationAbove64Bits) {
  TextureUnitLtConfig c;
  c.texture.energy_window = 41;
  EXPECT_THROW(TextureUnitLt("refused", c), std::invalid_argument);
}

TEST(TextureUnitLt, ReferenceValuesClosedFormClocksAndTheMemoriesTime) {
  const uwme::test::Scene a = uwme::test::aero_scene(420, 288, 23);
  if (a.cur.empty()) GTEST_SKIP() << "opencv-doc's aero1.jpg not found in " << UWME_OPENCV_SAMPLES_DIR;
  TextureUnitLtConfig cfg;
  cfg.width = a.cur.cols;
  cfg.height = a.cur.rows;
  cfg.cur_base = 4096;
  cfg.ref_base = 8192;
  const uwme::rtl::SdramParams sp;
  const std::size_t bytes = 16384 + a.cur.total();
  SdramLt m0("m0", sp, bytes), m1("m1", sp, bytes), ref("ref", sp, bytes);
  SdramLt twin0("twin0", sp, 4), twin1("twin1", sp, 4), twin_ref("twin_ref", sp, 4);
  uwme::tlmv::test::Initiator board("board"), d0("d0"), d1("d1"), d2("d2");
  TextureUnitLt tu("tu", cfg);
  board.socket.bind(tu.frame);
  tu.cur_mem.bind(m0.socket);
  tu.cur_mem.bind(m1.socket);
  tu.ref_mem.bind(ref.socket);
  d0.socket.bind(twin0.socket);
  d1.socket.bind(twin1.socket);
  d2.socket.bind(twin_ref.socket);
  load(m0, cfg.cur_base, a.cur);
  load(ref, cfg.ref_base, a.ref);
  // Frame memory 1 holds the current image upside down: a frame that reads the wrong
  // memory gets other values.
  cv::Mat flipped;
  cv::flip(a.cur, flipped, 0);
  load(m1, cfg.cur_base, flipped);

  const uwme::TextureUnitGeometry g = uwme::texture_unit_geometry(cfg.texture);
  const sc_core::sc_time t(1.0 / cfg.clock_hz, sc_core::SC_SEC);
  std::vector<TextureFrameLt> got;
  std::vector<sc_core::sc_time> start, end;
  const std::vector<int> memory = {0, 0, 1, 1};  // frame k's frame memory
  Driver driver("driver");
  driver.body = [&] {
    for (std::size_t k = 0; k < a.frames.size(); ++k) {
      wait(sc_core::sc_time(1, sc_core::SC_US));
      TextureFrameLt f;
      f.pairs = &a.frames[k];
      f.memory = memory[k];
      sc_core::sc_time zero = sc_core::SC_ZERO_TIME;
      start.push_back(sc_core::sc_time_stamp());
      send(board.socket, f, zero);
      end.push_back(sc_core::sc_time_stamp());
      got.push_back(f);
    }
    // A frame with a point outside the image is refused.
    const std::vector<TextureUnitInput> bad = {{420, 0, 0, 0, {200, 140}}};
    TextureFrameLt f;
    f.pairs = &bad;
    tlm::tlm_generic_payload trans;
    trans.set_command(tlm::TLM_WRITE_COMMAND);
    trans.set_data_length(0);
    trans.set_streaming_width(0);
    trans.set_extension(&f);
    sc_core::sc_time zero = sc_core::SC_ZERO_TIME;
    board.socket->b_transport(trans, zero);
    trans.clear_extension(&f);
    EXPECT_EQ(trans.get_response_status(), tlm::TLM_GENERIC_ERROR_RESPONSE);
  };
  sc_core::sc_start();
  ASSERT_EQ(got.size(), a.frames.size());

  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    const cv::Mat& cur = memory[k] == 0 ? a.cur : flipped;
    const uwme::TextureUnitFrame ex = uwme::run_texture_unit(cur, a.ref, a.frames[k], cfg.texture);
    const TextureFrameLt& f = got[k];
    ASSERT_EQ(f.result.pairs.size(), ex.pairs.size());
    std::uint64_t words = 0, clocks = 0;
    for (std::size_t i = 0; i < ex.pairs.size(); ++i) {
      EXPECT_EQ(f.result.pairs[i].similarity, ex.pairs[i].similarity) << i;
      EXPECT_EQ(f.result.pairs[i].kept, ex.pairs[i].kept) << i;
      EXPECT_EQ(f.result.pairs[i].outside, ex.pairs[i].outside) << i;
      EXPECT_EQ(f.result.pairs[i].zero_variance, ex.pairs[i].zero_variance) << i;
      if (ex.pairs[i].outside) continue;
      const TextureUnitInput& in = a.frames[k][i];
      words += static_cast<std::uint64_t>(uwme::texture_patch_words({in.cx, in.cy}, cfg.width, cfg.height, g.patch_half) +
                                          uwme::texture_patch_words({in.rx, in.ry}, cfg.width, cfg.height, g.patch_half));
      clocks += patch_clocks(memory[k] == 0 ? twin0 : twin1, {in.cx, in.cy}, cfg, cfg.cur_base);
      clocks += patch_clocks(twin_ref, {in.rx, in.ry}, cfg, cfg.ref_base);
    }
    EXPECT_EQ(f.result.threshold, ex.threshold);
    EXPECT_EQ(f.result.in_set, ex.in_set);
    EXPECT_EQ(f.compute_cycles,
              static_cast<std::uint64_t>(uwme::texture_frame_cycles(g, static_cast<int>(ex.pairs.size()), ex.in_set)));
    // The time: the stage's closed form (the double-buffered fetch), exactly.
    const uwme::TextureStageClocks stage = uwme::texture_stage_clocks(g, a.frames[k], ex, cfg.width, cfg.height);
    EXPECT_EQ(f.stage_cycles, static_cast<std::uint64_t>(stage.total()));
    EXPECT_EQ(f.compute_cycles, static_cast<std::uint64_t>(stage.compute));
    EXPECT_EQ(f.first_fetch_cycles, static_cast<std::uint64_t>(stage.first_fetch));
    EXPECT_EQ(f.transfer_cycles, static_cast<std::uint64_t>(stage.other));
    EXPECT_EQ(f.fetch_words, words);
    EXPECT_EQ(f.fetch_time, t * static_cast<double>(clocks));  // the memories' time, hidden
    EXPECT_EQ(f.first_pair, start[k]);
    EXPECT_EQ(end[k] - start[k], t * static_cast<double>(stage.total()));
    if (k == 0) {
      EXPECT_GT(ex.in_set, 20);
    }
    std::printf("[frame %zu] %zu pairs, %d in the set: stage %llu clocks (compute %llu), %llu words read in %.0f clocks\n",
                k, ex.pairs.size(), ex.in_set, static_cast<unsigned long long>(f.stage_cycles),
                static_cast<unsigned long long>(f.compute_cycles),
                static_cast<unsigned long long>(f.fetch_words), f.fetch_time / t);
  }
  EXPECT_TRUE(got[1].result.pairs.empty());
  EXPECT_EQ(got[1].result.threshold, INT32_MIN);
  EXPECT_EQ(tu.frames(), a.frames.size());
  EXPECT_EQ(m0.words_read() + m1.words_read() + ref.words_read(),
            got[0].fetch_words + got[2].fetch_words + got[3].fetch_words);
  EXPECT_GT(m1.words_read(), 0u);
}

}  // namespace
