// The address generator frame bench (tests/systemc/address_generator/ag_bench.h: two
// SDRAMs -> AddressGenerator -> Matcher, 100 corners of stimuli/default frame_0001
// against frame_0000) in two configurations, each twice in one elaboration: on
// free-running sc_clocks and on GatedClocks of its own (memory 133.33 MHz, fc):
//   - 15x15 / 29x29 at fc = 15 MHz (the thesis' design point);
//   - the stress bench of test_address_generator_frame: 7x7 / 13x13 at fc = 120 MHz
//     (fc edges coincide with memory edges now and then: wakes across the domains at
//     the same time step), slow projection, small FIFOs, odd frame bases.
// The gated twin must give the same results, the same start / done edges and the same
// cycle counters (frame, fetch, load, stall, SDRAM wait, array busy), the same SDRAM
// counters and the same process activations. Prints the posedges of each gated clock.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "reference_model/corner_detector.h"
#include "systemc_modules/clock/gated_clock.h"
#include "tests/systemc/address_generator/ag_bench.h"
#include "tests/systemc/clock/twin_checks.h"

namespace {

using uwme::rtl::GatedClock;
using uwme::test::AgBench;
using uwme::test::AgConfig;

struct Twin {
  AgConfig cfg;
  std::unique_ptr<AgBench> free, gated;
  std::unique_ptr<GatedClock> fc, mem;  // the gated twin's clocks
};

void expect_same(const AgBench& g, const AgBench& f) {
  SCOPED_TRACE(g.name());
  ASSERT_EQ(g.results.size(), f.results.size());
  for (std::size_t i = 0; i < f.results.size(); ++i) {
    const auto& a = g.results[i];
    const auto& b = f.results[i];
    EXPECT_TRUE(a.cx == b.cx && a.cy == b.cy && a.rx == b.rx && a.ry == b.ry && a.score == b.score &&
                a.found == b.found && a.kept == b.kept)
        << "result " << i;
  }
  EXPECT_EQ(g.centres, f.centres);
  uwme::test::expect_same_schedule(g, f);
  EXPECT_EQ(g.first_start_edge, f.first_start_edge);
  EXPECT_EQ(g.last_done_edge, f.last_done_edge);
  EXPECT_EQ(g.array_busy_clocks, f.array_busy_clocks);
  EXPECT_EQ(g.ag.load_cycles(), f.ag.load_cycles());
  EXPECT_EQ(g.ag.words_read(), f.ag.words_read());
  EXPECT_EQ(g.ag.points_started(), f.ag.points_started());
  EXPECT_EQ(g.ag.mem_activations(), f.ag.mem_activations());
  EXPECT_EQ(g.ag.fc_activations(), f.ag.fc_activations());
  EXPECT_EQ(g.dut.active_cycles(), f.dut.active_cycles());
  uwme::test::expect_same_sdram(g.cur_mem, f.cur_mem);
  uwme::test::expect_same_sdram(g.ref_mem, f.ref_mem);
}

TEST(GatedClocks, AddressGeneratorAndMatcherAsOnFreeRunningClocks) {
  const std::filesystem::path dir = std::filesystem::path(UWME_SOURCE_DIR) / "stimuli" / "default";
  const cv::Mat ref = cv::imread((dir / "frame_0000.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat cur = cv::imread((dir / "frame_0001.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(ref.empty());
  ASSERT_FALSE(cur.empty());

  const sc_core::sc_time mem_period(7.5, sc_core::SC_NS);
  sc_core::sc_clock mem("mem", mem_period);
  sc_core::sc_clock fc("fc", sc_core::sc_time(1.0 / 15.0, sc_core::SC_US));
  sc_core::sc_clock fc_fast("fc_fast", sc_core::sc_time(1.0 / 120.0, sc_core::SC_US));
  const AgConfig design{15, 29};
  const AgConfig stress{7, 13, 120.0, 8, 3, 3, 500, 1000003u, 2000001u};
  std::vector<Twin> twins;
  for (const AgConfig& cfg : {design, stress}) {
    uwme::MatchParams match;
    match.corr_window = cfg.n;
    match.search_window = cfg.side;
    uwme::CornerParams cp;
    cp.n_points = 100;
    cp.margin = (cfg.side - 1) / 2;
    const auto corners = uwme::detect_corners(cur, cp);
    ASSERT_EQ(corners.size(), 100u);
    const auto ap = uwme::test::ag_params(cfg, match, cur.cols, cur.rows);
    uwme::rtl::MatcherParams mp;
    mp.match = match;
    const std::string name = "bench_" + std::to_string(cfg.n) + "x" + std::to_string(cfg.side);
    Twin t;
    t.cfg = cfg;
    t.free = std::make_unique<AgBench>((name + "_free").c_str(), ap, mp);
    t.gated = std::make_unique<AgBench>((name + "_gated").c_str(), ap, mp);
    sc_core::sc_clock& free_fc = cfg.fc_mhz == 15.0 ? fc : fc_fast;
    t.fc = std::make_unique<GatedClock>((name + "_fc").c_str(), free_fc.period());
    t.mem = std::make_unique<GatedClock>((name + "_mem").c_str(), mem_period);
    t.free->clk_i(free_fc);
    t.free->clk_mem_i(mem);
    t.gated->clk_i(*t.fc);
    t.gated->clk_mem_i(*t.mem);
    for (AgBench* b : {t.free.get(), t.gated.get()}) {
      b->cur_mem.load_image(ap.cur_base, cur);
      b->ref_mem.load_image(ap.ref_base, ref);
      b->set_prediction(nullptr);
      for (const auto& c : corners) b->corners.push_back(c.address);
    }
    twins.push_back(std::move(t));
  }

  const sc_core::sc_time limit(200, sc_core::SC_MS);
  auto all_done = [&] {
    for (const Twin& t : twins)
      if (!t.free->finished() || !t.gated->finished()) return false;
    return true;
  };
  while (!all_done() && sc_core::sc_time_stamp() < limit) sc_core::sc_start(sc_core::sc_time(0.5, sc_core::SC_MS));

  for (const Twin& t : twins) {
    ASSERT_TRUE(t.free->finished());
    ASSERT_EQ(t.free->results.size(), 100u);
    expect_same(*t.gated, *t.free);
    // Between the points the memory clock is needed only for the window fetches (and the
    // refreshes); the fc clock for loading and the matcher's work.
    EXPECT_LT(t.mem->posedges() * 4, t.mem->free_running_posedges()) << t.mem->name();
    EXPECT_LE(t.fc->posedges(), t.fc->free_running_posedges()) << t.fc->name();
    std::printf("%s: %zu points, fc %.0f MHz: frame %llu fc clocks, fetch busy %llu memory clocks\n",
                t.gated->name(), t.gated->results.size(), t.cfg.fc_mhz,
                static_cast<unsigned long long>(t.gated->ag.frame_cycles()),
                static_cast<unsigned long long>(t.gated->ag.fetch_cycles()));
    uwme::test::print_posedges(*t.mem);
    uwme::test::print_posedges(*t.fc);
  }
}

}  // namespace
