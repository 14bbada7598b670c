// Address generator + matcher + two SDRAMs on one frame of stimuli/default (frame_0001
// current, frame_0000 reference, 420×288), N = 100 corners of detect_corners (margin p),
// for 15×15/29×29 and 7×7/13×13 side by side, plus a stress bench, always-clocked twins
// of the 7×7 and the stress bench (sleeping must move no clock) and a twin of the 7×7
// bench whose fetch is clocked at every read-pointer change while it waits for room.
// UWME_AG_PREDICTION = 0: no prediction; 1: a prediction homography (translation, rotation, slight perspective) in Q39.24.
// Every result (cx, cy, sx, sy, rx, ry, score, found, kept) must equal
// run_accelerator(...).matches; the cycle counts are printed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "reference_model/accelerator.h"
#include "reference_model/timing.h"
#include "tests/systemc/address_generator/ag_bench.h"

#ifndef UWME_AG_PREDICTION
#define UWME_AG_PREDICTION 0
#endif

namespace {

using Bench = uwme::test::AgBench;
using Config = uwme::test::AgConfig;

TEST(AddressGeneratorFrame, MatchesRunAccelerator) {
  const std::filesystem::path dir = std::filesystem::path(UWME_SOURCE_DIR) / "stimuli" / "default";
  const cv::Mat ref = cv::imread((dir / "frame_0000.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat cur = cv::imread((dir / "frame_0001.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(ref.empty());
  ASSERT_FALSE(cur.empty());
  ASSERT_EQ(cur.cols, 420);
  ASSERT_EQ(cur.rows, 288);

#if UWME_AG_PREDICTION
  // Rotation by 1.5° about the image centre, translation (+3, −2) px, slight perspective.
  const double th = 1.5 * 3.14159265358979323846 / 180.0, c = std::cos(th), s = std::sin(th);
  const double ox = 210, oy = 144, tx = 3, ty = -2;
  const uwme::FixedHomography pred = uwme::FixedHomography::from_double(
      {c, -s, ox - c * ox + s * oy + tx, s, c, oy - s * ox - c * oy + ty, 2.0e-6, -1.0e-6, 1.0});
  const uwme::FixedHomography* prediction = &pred;
  const char* mode = "prediction";
#else
  const uwme::FixedHomography* prediction = nullptr;
  const char* mode = "no prediction";
#endif

  // The two rows of table 6.13 asked for at fc = 15 MHz, and a stress bench: 7×7/13×13
  // with fc = 120 MHz (edges coinciding with the memory clock's now and then), a slow
  // projection (the fetch becomes the bottleneck: the matcher stalls), a small crossing
  // FIFO with short bursts, a 3-entry corner FIFO and frames at odd pixel bases (every
  // straddle phase of the window rows).
  Config stress{7, 13, 120.0, 8, 3, 3, 500, 1000003u, 2000001u};
  // Last, the 7×7/13×13 bench again with both processes clocked on every edge: sleeping
  // must not move a single clock.
  Config awake{7, 13};
  awake.sleep = false;
  // The stress bench clocked on every edge: its fc edges coincide with memory edges now
  // and then, so the read pointer the sleeping fetch follows by time changes at edge times.
  Config stress_awake = stress;
  stress_awake.sleep = false;
  // The 7×7 bench with the fetch woken onto the clock at every read-pointer change while
  // it waits for FIFO room, as before follow_rptr_asleep.
  Config clocked_per_pop{7, 13};
  clocked_per_pop.follow_rptr = false;
  const std::vector<Config> configs = {{15, 29}, {7, 13}, stress, awake, stress_awake, clocked_per_pop};
  std::vector<uwme::AcceleratorFrame> expected;
  std::vector<std::unique_ptr<Bench>> benches;
  const sc_core::sc_time fc_period(1.0 / 15.0, sc_core::SC_US);
  const sc_core::sc_time mem_period(7.5, sc_core::SC_NS);
  sc_core::sc_clock fc("fc", fc_period);
  sc_core::sc_clock fc_fast("fc_fast", sc_core::sc_time(1.0 / 120.0, sc_core::SC_US));
  sc_core::sc_clock mem("mem", mem_period);
  for (const Config& cfg : configs) {
    uwme::AcceleratorParams p;
    p.match.corr_window = cfg.n;
    p.match.search_window = cfg.side;
    p.corner.n_points = 100;
    p.corner.margin = (cfg.side - 1) / 2;
    expected.push_back(uwme::run_accelerator(cur, ref, prediction, p));
    const auto& ex = expected.back();
    ASSERT_EQ(ex.matches.size(), ex.corners.size());
    ASSERT_EQ(ex.corners.size(), 100u);
    // Same corners as detect_corners with margin p.
    const auto dc = uwme::detect_corners(cur, p.corner);
    ASSERT_EQ(dc.size(), ex.corners.size());

    const uwme::rtl::AddressGeneratorParams ap = uwme::test::ag_params(cfg, p.match, cur.cols, cur.rows);
    uwme::rtl::MatcherParams mp;
    mp.match = p.match;
    const std::string name = "bench_" + std::to_string(cfg.n) + "x" + std::to_string(cfg.side) +
                             (cfg.fc_mhz != 15.0 ? "_stress" : "") + (cfg.sleep ? "" : "_awake") +
                             (cfg.follow_rptr ? "" : "_per_pop");
    benches.push_back(std::make_unique<Bench>(name.c_str(), ap, mp));
    Bench& b = *benches.back();
    b.clk_i(cfg.fc_mhz == 15.0 ? fc : fc_fast);
    b.clk_mem_i(mem);
    b.cur_mem.load_image(ap.cur_base, cur);
    b.ref_mem.load_image(ap.ref_base, ref);
    b.set_prediction(prediction);
    for (std::size_t i = 0; i < dc.size(); ++i) {
      EXPECT_EQ(dc[i].address, ex.corners[i].address);
      b.corners.push_back(ex.corners[i].address);
    }
  }

  sc_core::sc_trace_file* tf = nullptr;
  if (const char* vcd = std::getenv("UWME_AG_VCD")) {
    tf = sc_core::sc_create_vcd_trace_file(vcd);
    benches[0]->ag.trace(tf);
    benches[0]->dut.trace(tf);
    benches[0]->cur_mem.trace(tf);
    benches[0]->ref_mem.trace(tf);
  }

  const sc_core::sc_time limit(200, sc_core::SC_MS);
  auto all_done = [&] {
    for (const auto& b : benches)
      if (!b->finished()) return false;
    return true;
  };
  while (!all_done() && sc_core::sc_time_stamp() < limit) sc_core::sc_start(sc_core::sc_time(0.5, sc_core::SC_MS));
  if (tf != nullptr) sc_core::sc_close_vcd_trace_file(tf);

  // A bench and its twin that differs only in how it sleeps: the same schedule and the
  // same SDRAM stalls.
  auto expect_same_schedule = [](const Bench& a, const Bench& b) {
    uwme::test::expect_same_schedule(a, b);
    EXPECT_EQ(a.cur_mem.stall_cycles(), b.cur_mem.stall_cycles()) << b.name();
    EXPECT_EQ(a.ref_mem.stall_cycles(), b.ref_mem.stall_cycles()) << b.name();
  };
  // Sleeping moves no clock: the always-clocked twins of bench 1 and of the stress bench
  // (every result is checked below as well).
  expect_same_schedule(*benches[1], *benches[3]);
  EXPECT_LT(benches[1]->ag.mem_activations() * 10, benches[3]->ag.mem_activations());
  EXPECT_LT(benches[1]->ag.fc_activations(), benches[3]->ag.fc_activations());
  expect_same_schedule(*benches[2], *benches[4]);
  EXPECT_LT(benches[2]->ag.mem_activations(), benches[4]->ag.mem_activations());
  // Following the read pointer asleep moves no clock either, and saves the fetch's runs
  // on the edges where the pointer only went through the synchroniser.
  expect_same_schedule(*benches[1], *benches[5]);
  EXPECT_LT(benches[1]->ag.mem_activations() * 5, benches[5]->ag.mem_activations() * 4)
      << "waiting for room, the fetch should stay off the clock between read-pointer changes";
  for (std::size_t k = 0; k < benches.size(); ++k) {
    Bench& b = *benches[k];
    const auto& ex = expected[k].matches;
    const Config cfg = configs[k];
    SCOPED_TRACE(b.name());
    ASSERT_EQ(b.results.size(), ex.size());
    ASSERT_EQ(b.centres.size(), ex.size());
    int moved = 0;
    unsigned phases_cur = 0, phases_ref = 0;  // pixel-address phase (mod 4) of the window rows
    for (std::size_t i = 0; i < ex.size(); ++i) {
      const auto& r = b.results[i];
      const auto& e = ex[i];
      EXPECT_EQ(r.cx, e.cx) << i;
      EXPECT_EQ(r.cy, e.cy) << i;
      EXPECT_EQ(b.centres[i].x, e.sx) << i;
      EXPECT_EQ(b.centres[i].y, e.sy) << i;
      EXPECT_EQ(r.found, e.found) << i;
      EXPECT_EQ(r.kept, e.kept) << i;
      EXPECT_EQ(r.rx, e.rx) << i;
      EXPECT_EQ(r.ry, e.ry) << i;
      EXPECT_EQ(r.score, e.score) << i;
      if (e.sx != e.cx || e.sy != e.cy) ++moved;
      const int a = (cfg.n - 1) / 2, p = (cfg.side - 1) / 2;
      phases_cur |= 1u << ((cfg.cur_base + static_cast<std::uint32_t>((e.cy - a) * cur.cols + e.cx - a)) & 3u);
      phases_ref |= 1u << ((cfg.ref_base + static_cast<std::uint32_t>((e.sy - p) * ref.cols + e.sx - p)) & 3u);
    }
    EXPECT_EQ(phases_cur, 15u) << "every straddle phase of the correlation window";
    EXPECT_EQ(phases_ref, 15u) << "every straddle phase of the search window";
#if UWME_AG_PREDICTION
    EXPECT_GT(moved, 90) << "the prediction should move (almost) every search centre";
#else
    EXPECT_EQ(moved, 0);
#endif
    const std::uint64_t t_pe = static_cast<std::uint64_t>(uwme::timing::pe_cycles_per_point(cfg.n, cfg.side));
    const std::uint64_t total = b.last_done_edge + 1;  // fc clocks from the corner hand-over to the last result
    // Load clocks: one write per SDRAM word of a window row (4 pixels a word), i.e. a row
    // of w pixels starting at pixel address r takes ceil((r mod 4 + w) / 4) writes; rows
    // from the reference model's point and clamped search centre and the frame bases.
    auto row_words = [&](std::uint32_t base, int x0, int y, int w) {
      const std::uint32_t r = base + static_cast<std::uint32_t>(y * cur.cols + x0);
      return static_cast<std::uint64_t>((r % 4 + static_cast<std::uint32_t>(w) + 3) / 4);
    };
    auto point_words = [&](const uwme::MatchResult& e) {
      const int a = (cfg.n - 1) / 2, p = (cfg.side - 1) / 2;
      std::uint64_t words = 0;
      for (int i = 0; i < cfg.n; ++i) words += row_words(cfg.cur_base, e.cx - a, e.cy - a + i, cfg.n);
      for (int i = 0; i < cfg.side; ++i) words += row_words(cfg.ref_base, e.sx - p, e.sy - p + i, cfg.side);
      return words;
    };
    std::uint64_t load_total = 0, load_min = ~0ull, load_max = 0;
    for (const auto& e : ex) {
      const std::uint64_t w = point_words(e);
      load_total += w;
      load_min = std::min(load_min, w);
      load_max = std::max(load_max, w);
    }
    const std::uint64_t load = point_words(ex.front());  // the first point's
    EXPECT_EQ(b.ag.load_cycles(), load_total);
    EXPECT_EQ(b.ag.words_read(), load_total);
    EXPECT_EQ(b.ag.points_started(), ex.size());
    EXPECT_EQ(b.array_busy_clocks, ex.size() * t_pe);
    const bool is_stress = cfg.fc_mhz != 15.0;
    if (!is_stress) {
      // Fetch and load hide behind the array: the matcher waits only for the first point.
      EXPECT_EQ(b.ag.stall_cycles(), load);
      EXPECT_EQ(total, b.first_start_edge + ex.size() * t_pe +
                           static_cast<std::uint64_t>(uwme::timing::ppe_latency_cycles(cfg.n)) + 3);
    } else {
      EXPECT_GT(b.ag.stall_cycles(), ex.size() * 10) << "the slow fetch should stall the matcher";
      EXPECT_GT(b.ref_mem.stall_cycles() + b.cur_mem.stall_cycles(), 0u);
    }
    std::printf(
        "[ %-13s] %s %2dx%-2d/%2dx%-2d  %zu points  search centres moved: %d\n"
        "    fc = %.0f MHz: total %llu clocks = %.3f ms (first start at %llu, last result at %llu)\n"
        "    matcher: T_PE %llu, array busy %llu, array idle %llu clocks; AG stall (ready, next point not loaded) %llu\n"
        "    AG load port: %llu fc clocks (first point %llu, per point %llu…%llu), AG frame span %llu fc clocks\n"
        "    SDRAM clock 133.33 MHz: fetch busy %llu clocks (%.1f per point = %.2f fc clocks), SDRAM wait (req, no ack) %llu,\n"
        "        %llu requests, %llu words read (%.1f per point), fetch process runs %llu, load process runs %llu\n"
        "    SDRAM cur: hits %llu empties %llu misses %llu refreshes %llu; ref: hits %llu empties %llu misses %llu refreshes %llu\n",
        mode, is_stress ? "STRESS" : (cfg.sleep ? "" : "AWAKE "), cfg.n, cfg.n, cfg.side, cfg.side, ex.size(), moved, cfg.fc_mhz, static_cast<unsigned long long>(total),
        static_cast<double>(total) / (cfg.fc_mhz * 1e3), static_cast<unsigned long long>(b.first_start_edge),
        static_cast<unsigned long long>(b.last_done_edge), static_cast<unsigned long long>(t_pe),
        static_cast<unsigned long long>(b.array_busy_clocks),
        static_cast<unsigned long long>(b.last_done_edge + 1 - b.array_busy_clocks),
        static_cast<unsigned long long>(b.ag.stall_cycles()), static_cast<unsigned long long>(b.ag.load_cycles()),
        static_cast<unsigned long long>(load), static_cast<unsigned long long>(load_min),
        static_cast<unsigned long long>(load_max), static_cast<unsigned long long>(b.ag.frame_cycles()),
        static_cast<unsigned long long>(b.ag.fetch_cycles()),
        static_cast<double>(b.ag.fetch_cycles()) / static_cast<double>(ex.size()),
        static_cast<double>(b.ag.fetch_cycles()) / static_cast<double>(ex.size()) * cfg.fc_mhz / 133.333,
        static_cast<unsigned long long>(b.ag.sdram_wait_cycles()), static_cast<unsigned long long>(b.ag.requests()),
        static_cast<unsigned long long>(b.ag.words_read()),
        static_cast<double>(b.ag.words_read()) / static_cast<double>(ex.size()),
        static_cast<unsigned long long>(b.ag.mem_activations()), static_cast<unsigned long long>(b.ag.fc_activations()),
        static_cast<unsigned long long>(b.cur_mem.row_hits()), static_cast<unsigned long long>(b.cur_mem.row_empties()),
        static_cast<unsigned long long>(b.cur_mem.row_misses()), static_cast<unsigned long long>(b.cur_mem.refreshes()),
        static_cast<unsigned long long>(b.ref_mem.row_hits()), static_cast<unsigned long long>(b.ref_mem.row_empties()),
        static_cast<unsigned long long>(b.ref_mem.row_misses()), static_cast<unsigned long long>(b.ref_mem.refreshes()));
  }
}

}  // namespace
