// Simulation speed of one 15×15 / 29×29 matcher without probes (the configuration of
// the default run), fed through the back door (zero-time window loads) by a minimal
// driver; its results are checked against match_point, and the matcher must run only a
// few activations per point (bulk steps). Then the idle matcher is clocked on: it must
// not run its process at all (it sleeps until an input changes).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "reference_model/corner_detector.h"
#include "reference_model/mncc.h"
#include "systemc_modules/matcher/matcher.h"
#include "tests/systemc/matcher/matcher_wires.h"

namespace {

class Driver : public sc_core::sc_module, public uwme::test::MatcherWires {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  uwme::rtl::Matcher dut;
  const cv::Mat* cur = nullptr;
  const cv::Mat* ref = nullptr;
  std::vector<cv::Point> points;
  std::vector<uwme::rtl::MatcherResult> results;

  UWME_SC_HAS_PROCESS(Driver);
  Driver(const sc_core::sc_module_name& name, const uwme::rtl::MatcherParams& p) : sc_core::sc_module(name), dut("dut", p) {
    dut.clk_i(clk_i);
    bind(dut);
    SC_METHOD(on_clock);
    sensitive << clk_i.pos();
    dont_initialize();
  }

 void restart() { next_ = 0; }
  void skip(std::size_t to) { next_ = to; }

 private:
  void on_clock() {
    if (rst.read()) {
      start.write(false);
      return;
    }
    if (res_valid.read() && res_ready.read()) {
      results.push_back(result());
    }
    res_ready.write(true);
    start.write(false);
    if (next_ < points.size() && ready.read() && !start.read()) {
      const int n = dut.params().match.corr_window, a = (n - 1) / 2, side = dut.params().match.search_window,
                p = (side - 1) / 2;
      const cv::Point pt = points[next_];
      const cv::Point c = uwme::clamp_search_centre(pt, p, cur->cols, cur->rows);
      std::vector<std::uint8_t> cw(static_cast<std::size_t>(n * n)), sw(static_cast<std::size_t>(side * side));
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) cw[static_cast<std::size_t>(y * n + x)] = cur->at<std::uint8_t>(pt.y - a + y, pt.x - a + x);
      for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x)
          sw[static_cast<std::size_t>(y * side + x)] = ref->at<std::uint8_t>(c.y - p + y, c.x - p + x);
      dut.backdoor_load(cw.data(), sw.data());
      start.write(true);
      cx.write(static_cast<std::uint16_t>(pt.x));
      cy.write(static_cast<std::uint16_t>(pt.y));
      sx.write(static_cast<std::uint16_t>(c.x));
      sy.write(static_cast<std::uint16_t>(c.y));
      ++next_;
    }
  }
  std::size_t next_ = 0;
};

TEST(MatcherRtlSpeed, OneMatcher15x29AndIdle) {
  const std::filesystem::path dir = std::filesystem::path(UWME_SOURCE_DIR) / "stimuli" / "default";
  const cv::Mat ref = cv::imread((dir / "frame_0002.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat cur = cv::imread((dir / "frame_0003.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(ref.empty());
  ASSERT_FALSE(cur.empty());
  uwme::CornerParams cp;
  cp.n_points = 100;
  cp.margin = 14;
  const auto corners = uwme::detect_corners(cur, cp);
  ASSERT_GE(corners.size(), 50u);

  uwme::rtl::MatcherParams mp;  // defaults: 15×15 / 29×29
  mp.fifo_depth = 4;
  const sc_core::sc_time period(1.0 / 15.0, sc_core::SC_US);
  sc_core::sc_clock clk("clk", period);
  Driver drv("drv", mp);
  drv.clk_i(clk);
  drv.cur = &cur;
  drv.ref = &ref;
  for (const auto& c : corners) drv.points.emplace_back(c.x, c.y);

  const double cycles = static_cast<double>(drv.points.size()) * 3391 + 100;
  const auto t0 = std::chrono::steady_clock::now();
  sc_core::sc_start(period * cycles);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(drv.results.size(), drv.points.size());
  for (std::size_t i = 0; i < drv.points.size(); ++i) {
    const cv::Point pt = drv.points[i];
    const auto e = uwme::match_point(cur, ref, pt, uwme::clamp_search_centre(pt, 14, cur.cols, cur.rows), mp.match);
    const auto& r = drv.results[i];
    EXPECT_EQ(r.found, e.found);
    EXPECT_EQ(r.kept, e.kept);
    EXPECT_EQ(r.rx, e.rx) << i;
    EXPECT_EQ(r.ry, e.ry) << i;
    EXPECT_EQ(r.score, e.score) << i;
  }
  std::printf("[ speed    ] one 15x15/29x29 matcher: %zu points, %.0f cycles in %.3f s: %.0f cycles/s "
              "(%.1f points per wall second; the clock and the driver run on every edge)\n",
              drv.points.size(), cycles, wall, cycles / wall, static_cast<double>(drv.points.size()) / wall);
  // Bulk steps: with the back door nothing reaches the inputs while a point computes, so
  // the matcher runs a handful of activations per point (start, PPE tail / done, FIFO
  // pop, ready_o), not one per clock.
  std::printf("[ bulk     ] %llu matcher activations for %llu matcher steps (%.1f per point)\n",
              static_cast<unsigned long long>(drv.dut.activations()),
              static_cast<unsigned long long>(drv.dut.active_cycles()),
              static_cast<double>(drv.dut.activations()) / static_cast<double>(drv.points.size()));
  EXPECT_LT(drv.dut.activations(), drv.points.size() * 20);

  // Idle: 10^6 more cycles, no input change: the matcher's process must stay asleep.
  const std::uint64_t before = drv.dut.active_cycles();
  const auto t1 = std::chrono::steady_clock::now();
  sc_core::sc_start(period * 1e6);
  const double idle_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  const std::uint64_t idle_steps = drv.dut.active_cycles() - before;
  EXPECT_LE(idle_steps, 2u);
  // Synchronous reset in the middle of a point: nothing of it comes out, and the next
  // point is matched correctly.
  drv.points.assign({drv.points[0], drv.points[1]});
  drv.restart();
  sc_core::sc_start(period * 1000.0);  // point 0 is inside the array
  drv.rst.write(true);
  sc_core::sc_start(period * 2.0);
  drv.rst.write(false);
  drv.results.clear();
  drv.skip(1);  // the driver goes on with point 1
  sc_core::sc_start(period * 3391.0 * 2);
  ASSERT_EQ(drv.results.size(), 1u);
  {
    const cv::Point pt = drv.points[1];
    const auto e = uwme::match_point(cur, ref, pt, uwme::clamp_search_centre(pt, 14, cur.cols, cur.rows), mp.match);
    EXPECT_EQ(drv.results[0].rx, e.rx);
    EXPECT_EQ(drv.results[0].ry, e.ry);
    EXPECT_EQ(drv.results[0].score, e.score);
  }
  std::printf("[ idle     ] 1e6 idle cycles: %llu matcher steps, %.3f s wall (the clock and driver still run)\n",
              static_cast<unsigned long long>(idle_steps), idle_wall);
}

}  // namespace
