// The matcher's RTL view against the reference model, for the five window pairs of
// table 6.13 side by side (plus the 3×3/5×5 example of appendix A and the 3×3/7×7 of
// table 6.4) with Yang's array, three of them with the AB1 and AS1 arrays (fig. 6.6),
// and two matchers of several lanes (match.arrays), each with its own driver/monitor. One simulation (Simulate), then
// non-simulating checks of what it recorded:
//   (2) every PE result (array output register) equals window_sums for its candidate;
//   (3) every PPE score equals ppe_score, incl. flat / zero-variance windows;
//   (4) every point's (rx, ry, score, found, kept) equals match_point;
//   (5) the array cycles per point, counted from the array_busy signal, equal eq. 6.14
//       (Yang) and table 5.2 (AB1, AS1), and the PPE latency is measured per candidate;
//   (6) lanes: every point takes a single lane's time, and lanes overlap.
// (2), (3) read the probes, which show lane 0 only: not for the benches with lanes.
// Stimuli: real pixels (stimuli/default frame_0001 as current, frame_0000 as reference,
// at the corners the reference detector finds, search centred on the point and on a
// shifted prediction) and synthetic windows (random, low-contrast with ties, periodic,
// flat current, flat reference, partly flat reference).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "reference_model/bit_widths.h"
#include "reference_model/corner_detector.h"
#include "reference_model/mncc.h"
#include "reference_model/timing.h"
#include "systemc_modules/matcher/matcher.h"
#include "tests/systemc/matcher/matcher_wires.h"

namespace {

using uwme::rtl::Matcher;

struct Job {
  std::shared_ptr<const cv::Mat> cur, ref;
  cv::Point point, centre;
  std::string what;
};

struct ArrayRec {
  int u, v;
  uwme::rtl::PeSums s;
  std::int64_t edge;
};
struct PpeRec {
  int u, v;
  std::int32_t score;
  bool zero;
  std::int64_t edge;
};
struct ResultRec {
  uwme::rtl::MatcherResult r;
  std::int64_t edge;
};

// Driver and monitor of one matcher, one clocked method: samples the matcher's signals
// (the values written at the previous edge), then drives its inputs.
class Bench : public sc_core::sc_module, public uwme::test::MatcherWires {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};

  Matcher dut;
  std::vector<Job> jobs;
  // Recorded by the monitor.
  std::vector<ArrayRec> array_recs;
  std::vector<PpeRec> ppe_recs;
  std::vector<ResultRec> results;
  std::vector<std::int64_t> start_edges, busy_runs, busy_run_end, done_edges;
  std::vector<std::int64_t> load_clocks;  // write-port clocks of each point (1 to 4 pixels each)
  unsigned write_kinds = 0;               // bit 4·(count − 1) + addr mod 4 of every write seen
  std::int64_t edge = 0, last_edge_active = 0;
  bool finished = false;

  UWME_SC_HAS_PROCESS(Bench);
  Bench(const sc_core::sc_module_name& name, const uwme::rtl::MatcherParams& p)
      : sc_core::sc_module(name), dut("dut", p), rng_(p.match.corr_window * 1000 + p.match.search_window) {
    dut.clk_i(clk_i);
    bind(dut);
    SC_METHOD(on_clock);
    sensitive << clk_i.pos();
    dont_initialize();
  }

 private:
  void on_clock() {
    ++edge;
    monitor();
    drive();
  }

  void monitor() {
    if (dut.array_busy.read()) {
      ++run_;
    } else if (run_ > 0) {
      busy_runs.push_back(run_);
      busy_run_end.push_back(edge - 1);
      run_ = 0;
    }
    if (start.read()) start_edges.push_back(edge);
    if (done.read()) done_edges.push_back(edge - 1);  // written at the previous edge
    if (dut.array_valid.read())
      array_recs.push_back({dut.array_u.read(), dut.array_v.read(),
                            {dut.array_sum1.read(), dut.array_sum2.read(), dut.array_sum3.read(), dut.array_sum4.read(),
                             dut.array_sum5.read()},
                            edge - 1});  // written at the previous edge
    if (dut.ppe_valid.read())
      ppe_recs.push_back({dut.ppe_u.read(), dut.ppe_v.read(), dut.ppe_score.read(), dut.ppe_zero.read(), edge - 1});
    if (res_valid.read() && res_ready.read()) {
      results.push_back({result(), edge});
    }
    if (results.size() == jobs.size() && !finished) {
      finished = true;
      last_edge_active = edge;
    }
  }

  void drive() {
    start.write(false);
    we.write(false);
    // Consumer: mostly ready, sometimes stalls (exercises the FIFO and ready_o).
    res_ready.write(rng_() % 8 != 0);
    if (job_ >= jobs.size()) return;
    const Job& j = jobs[job_];
    if (writes_.empty()) {  // this point's windows, cut into word writes as the address generator does
      const int n = dut.params().match.corr_window, a = (n - 1) / 2;
      const int side = dut.params().match.search_window, p = (side - 1) / 2;
      uwme::test::append_window_writes(writes_, *j.cur, j.point.x - a, j.point.y - a, n, false);
      uwme::test::append_window_writes(writes_, *j.ref, j.centre.x - p, j.centre.y - p, side, true);
      load_clocks.push_back(static_cast<std::int64_t>(writes_.size()));
    }
    if (write_ < writes_.size()) {  // load the window buffers through the write port
      const uwme::test::BufWrite& w = writes_[write_++];
      write_kinds |= 1u << (4 * (w.count - 1) + w.addr % 4);
      we.write(true);
      sel.write(w.sel);
      addr.write(w.addr);
      data.write(w.data);
      count.write(w.count);
      return;
    }
    if (ready.read()) {
      start.write(true);
      cx.write(static_cast<std::uint16_t>(j.point.x));
      cy.write(static_cast<std::uint16_t>(j.point.y));
      sx.write(static_cast<std::uint16_t>(j.centre.x));
      sy.write(static_cast<std::uint16_t>(j.centre.y));
      ++job_;
      writes_.clear();
      write_ = 0;
    }
  }

  std::mt19937 rng_;
  std::size_t job_ = 0;
  std::vector<uwme::test::BufWrite> writes_;  // the current point's port writes
  std::size_t write_ = 0;                     // next of them
  std::int64_t run_ = 0;
};

using uwme::ArrayKind;
struct Pair {
  int n, side;
  ArrayKind array = ArrayKind::Yang;
  int lanes = 1;
};
// Table 6.13 (p = 2α), appendix A's 3×3 / 5×5, table 6.4's 3×3 / 7×7 (p ≠ 2α); the
// other arrays; lanes.
const Pair kPairs[] = {{7, 13},
                       {9, 17},
                       {11, 21},
                       {13, 25},
                       {15, 29},
                       {3, 5},
                       {3, 7},
                       {7, 13, ArrayKind::AB1},
                       {15, 29, ArrayKind::AB1},
                       {3, 7, ArrayKind::AB1},
                       {7, 13, ArrayKind::AS1},
                       {15, 29, ArrayKind::AS1},
                       {3, 7, ArrayKind::AS1},
                       {7, 13, ArrayKind::Yang, 3},
                       {15, 29, ArrayKind::AB1, 2}};
constexpr int kTable613 = 5;

// Table 5.2 with the FSBMA displacement p' = p − α: n·(2p'+1)·(2p'+n), written out here.
std::int64_t table_5_2(int n, int side) {
  const std::int64_t a = (n - 1) / 2, pp = (side - 1) / 2 - a;
  return n * (2 * pp + 1) * (2 * pp + n);
}

std::vector<std::unique_ptr<Bench>> g_benches;
bool g_simulated = false;
double g_wall_s = 0;
std::int64_t g_sim_cycles = 0;

std::int64_t eq_6_14(int n, int side) {  // the thesis' formula, written out here
  const std::int64_t a = (n - 1) / 2, p = (side - 1) / 2;
  return (2 * a + 1) * (p + 1) * (2 * p + 1 - 2 * a) + 2 * a;
}

using uwme::test::random_image;

std::vector<Job> make_jobs(const Pair& pr, const std::shared_ptr<cv::Mat>& cur, const std::shared_ptr<cv::Mat>& ref,
                           const std::vector<uwme::Corner>& corners) {
  std::vector<Job> jobs;
  std::mt19937 rng(static_cast<unsigned>(pr.n * 100 + pr.side));
  const int p = (pr.side - 1) / 2;
  const int size = pr.side + 12, mid = size / 2;
  const cv::Point c0(mid, mid);
  // Synthetic windows.
  for (int i = 0; i < 4; ++i) {
    auto a = random_image(rng, size, 0, 255), b = random_image(rng, size, 0, 255);
    jobs.push_back({a, b, c0, cv::Point(mid + i % 3 - 1, mid - i % 2), "random"});
  }
  {
    auto a = random_image(rng, size, 100, 102), b = random_image(rng, size, 100, 102);
    jobs.push_back({a, b, c0, c0, "low-contrast"});
  }
  {  // periodic reference: many candidates share the best score (ties → first in scan order)
    auto b = std::make_shared<cv::Mat>(size, size, CV_8UC1);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) b->at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(((x % 2) ^ (y % 2)) * 200 + 20);
    jobs.push_back({b, b, c0, c0, "periodic (ties)"});
  }
  {  // true match: reference is the current image shifted by (2, −1)
    auto a = random_image(rng, size, 0, 255);
    auto b = std::make_shared<cv::Mat>(size, size, CV_8UC1, cv::Scalar(0));
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) b->at<std::uint8_t>(y, x) = a->at<std::uint8_t>((y + 1 + size) % size, (x - 2 + size) % size);
    jobs.push_back({a, b, c0, c0, "shifted copy"});
  }
  {
    auto flat = std::make_shared<cv::Mat>(size, size, CV_8UC1, cv::Scalar(77));
    auto b = random_image(rng, size, 0, 255);
    jobs.push_back({flat, b, c0, c0, "flat current"});
    jobs.push_back({b, flat, c0, c0, "flat reference"});
    auto part = std::make_shared<cv::Mat>(b->clone());
    (*part)(cv::Rect(0, 0, size, mid)).setTo(cv::Scalar(200));  // top half flat
    jobs.push_back({b, part, c0, c0, "partly flat reference"});
  }
  // Real pixels: the detector's corners of the current frame; search window on the point
  // and on a shifted prediction (clamped into the image).
  const std::size_t want = 200;  // every corner the detector found
  std::size_t used = 0;
  for (std::size_t i = 0; i < corners.size() && used < want; ++i) {
    const cv::Point pt(corners[i].x, corners[i].y);
    const cv::Point pred = (i % 3 == 2) ? pt + cv::Point(static_cast<int>(i % 7) - 3, static_cast<int>(i % 5) - 2) : pt;
    const cv::Point centre = uwme::clamp_search_centre(pred, p, cur->cols, cur->rows);
    jobs.push_back({cur, ref, pt, centre, "frame"});
    ++used;
  }
  return jobs;
}

TEST(MatcherRtl, Simulate) {
  const std::filesystem::path dir = std::filesystem::path(UWME_SOURCE_DIR) / "stimuli" / "default";
  auto ref = std::make_shared<cv::Mat>(cv::imread((dir / "frame_0000.png").string(), cv::IMREAD_GRAYSCALE));
  auto cur = std::make_shared<cv::Mat>(cv::imread((dir / "frame_0001.png").string(), cv::IMREAD_GRAYSCALE));
  ASSERT_FALSE(ref->empty());
  ASSERT_FALSE(cur->empty());
  ASSERT_EQ(cur->size(), ref->size());
  uwme::CornerParams cp;
  cp.n_points = 200;
  cp.margin = 14;  // largest p: every window fits
  const std::vector<uwme::Corner> corners = uwme::detect_corners(*cur, cp);
  ASSERT_GE(corners.size(), 16u);

  const double mhz = 15.0;
  const sc_core::sc_time period(1.0 / mhz, sc_core::SC_US);
  sc_core::sc_clock clk("clk", period);
  for (const Pair& pr : kPairs) {
    uwme::rtl::MatcherParams mp;
    mp.match.corr_window = pr.n;
    mp.match.search_window = pr.side;
    mp.match.array = pr.array;
    mp.match.arrays = pr.lanes;
    mp.match.min_score_fixed = static_cast<std::int32_t>(0.6 * (1 << 20));
    mp.fifo_depth = 2;
    mp.probes = true;
    if (pr.n == 3 && pr.side == 7) mp.sqrt_stages = 32;  // the fixed 64-bit root unit, on one bench
    std::string name = "m" + std::to_string(pr.n) + "x" + std::to_string(pr.side);
    if (pr.array != ArrayKind::Yang) name += uwme::array_kind_name(pr.array);
    if (pr.lanes > 1) name += "k" + std::to_string(pr.lanes);
    auto b = std::make_unique<Bench>(name.c_str(), mp);
    b->clk_i(clk);
    b->jobs = make_jobs(pr, cur, ref, corners);
    g_benches.push_back(std::move(b));
  }
  sc_core::sc_trace_file* tf = nullptr;
  if (const char* vcd = std::getenv("UWME_MATCHER_VCD")) {
    tf = sc_core::sc_create_vcd_trace_file(vcd);
    g_benches.front()->dut.trace(tf);
  }
  std::int64_t budget = 0;
  for (const auto& b : g_benches) {
    std::int64_t c = 0;
    const auto& m = b->dut.params().match;
    for (std::size_t i = 0; i < b->jobs.size(); ++i) c += table_5_2(m.corr_window, m.search_window) * 2 + 2000;
    budget = std::max(budget, c);
  }
  const auto t0 = std::chrono::steady_clock::now();
  // Run in slices until every bench has all its results (or the budget is exhausted).
  for (std::int64_t done = 0; done < budget; done += 5000) {
    sc_core::sc_start(period * 5000.0);
    bool all = true;
    for (const auto& b : g_benches) all = all && b->finished;
    if (all) break;
  }
  g_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  g_sim_cycles = static_cast<std::int64_t>(sc_core::sc_time_stamp() / period);
  if (tf != nullptr) sc_core::sc_close_vcd_trace_file(tf);
  for (const auto& b : g_benches) {
    EXPECT_TRUE(b->finished) << b->name();
    EXPECT_EQ(b->results.size(), b->jobs.size()) << b->name();
  }
  std::uint64_t steps = 0;
  for (const auto& b : g_benches) steps += b->dut.active_cycles();
  std::printf("[ speed    ] %lld clock cycles simulated in %.2f s wall: %.0f cycles/s for %zu matchers side by "
              "side (%llu matcher steps, %.0f steps/s)\n",
              static_cast<long long>(g_sim_cycles), g_wall_s, static_cast<double>(g_sim_cycles) / g_wall_s,
              g_benches.size(), static_cast<unsigned long long>(steps), static_cast<double>(steps) / g_wall_s);
  g_simulated = true;
}

cv::Point candidate_centre(const Job& j, int n, int side, int u, int v) {
  const int a = (n - 1) / 2, p = (side - 1) / 2;
  return {j.centre.x - p + a + u, j.centre.y - p + a + v};
}

TEST(MatcherRtl, ArraySumsEqualWindowSums) {
  ASSERT_TRUE(g_simulated);
  for (const auto& b : g_benches) {
    if (b->dut.lanes() > 1) continue;  // the probes show lane 0 only
    const int n = b->dut.params().match.corr_window, side = b->dut.params().match.search_window;
    const int k = side - (n - 1), per_point = k * k;
    ASSERT_EQ(b->array_recs.size(), b->jobs.size() * static_cast<std::size_t>(per_point)) << b->name();
    int bad = 0;
    for (std::size_t i = 0; i < b->array_recs.size(); ++i) {
      const Job& j = b->jobs[i / per_point];
      const int idx = static_cast<int>(i % per_point);
      const ArrayRec& r = b->array_recs[i];
      EXPECT_EQ(r.u, idx % k);  // scan order out of the array
      EXPECT_EQ(r.v, idx / k);
      const cv::Point c = candidate_centre(j, n, side, r.u, r.v);
      const uwme::WindowSums w = uwme::window_sums(*j.cur, j.point.x, j.point.y, *j.ref, c.x, c.y, n);
      const bool ok = w.sum1 == r.s.sum1 && w.sum2 == r.s.sum2 && w.sum3 == r.s.sum3 && w.sum4 == r.s.sum4 &&
                      w.sum5 == r.s.sum5;
      if (!ok && ++bad <= 5)
        ADD_FAILURE() << b->name() << " " << j.what << " candidate (" << r.u << "," << r.v << "): sums " << r.s.sum1
                      << " " << r.s.sum2 << " " << r.s.sum3 << " " << r.s.sum4 << " " << r.s.sum5 << " expected "
                      << w.sum1 << " " << w.sum2 << " " << w.sum3 << " " << w.sum4 << " " << w.sum5;
      EXPECT_LT(r.s.sum1, 1u << uwme::widths::acc_bits(n));
      EXPECT_LT(r.s.sum5, 1u << uwme::widths::acc_bits(n));
      EXPECT_LT(r.s.sum2, 1u << uwme::widths::macc_bits(n));
      EXPECT_LT(r.s.sum3, 1u << uwme::widths::macc_bits(n));
      EXPECT_LT(r.s.sum4, 1u << uwme::widths::macc_bits(n));
    }
    EXPECT_EQ(bad, 0) << b->name();
  }
}

TEST(MatcherRtl, PpeScoresEqualPpeScore) {
  ASSERT_TRUE(g_simulated);
  for (const auto& b : g_benches) {
    if (b->dut.lanes() > 1) continue;  // the probes show lane 0 only
    const int n = b->dut.params().match.corr_window, side = b->dut.params().match.search_window;
    const int k = side - (n - 1), per_point = k * k;
    ASSERT_EQ(b->ppe_recs.size(), b->jobs.size() * static_cast<std::size_t>(per_point)) << b->name();
    int bad = 0, flagged = 0;
    for (std::size_t jn = 0; jn < b->jobs.size(); ++jn) {
      const Job& j = b->jobs[jn];
      uwme::MatchParams mp = b->dut.params().match;
      const std::vector<uwme::PpeResult> expect = uwme::candidate_scores(*j.cur, *j.ref, j.point, j.centre, mp);
      for (int idx = 0; idx < per_point; ++idx) {
        const PpeRec& r = b->ppe_recs[jn * per_point + idx];
        EXPECT_EQ(r.u, idx % k);
        EXPECT_EQ(r.v, idx / k);
        const uwme::PpeResult& e = expect[static_cast<std::size_t>(idx)];
        if ((e.score != r.score || e.zero_variance != r.zero) && ++bad <= 5)
          ADD_FAILURE() << b->name() << " " << j.what << " candidate " << idx << ": score " << r.score << " flag "
                        << r.zero << ", expected " << e.score << " flag " << e.zero_variance;
        flagged += r.zero;
      }
    }
    EXPECT_EQ(bad, 0) << b->name();
    EXPECT_GT(flagged, 0) << b->name() << ": the flat windows must raise the zero-variance flag";
  }
}

TEST(MatcherRtl, ResultsEqualMatchPoint) {
  ASSERT_TRUE(g_simulated);
  for (const auto& b : g_benches) {
    ASSERT_EQ(b->results.size(), b->jobs.size()) << b->name();
    int kept = 0, not_found = 0;
    for (std::size_t i = 0; i < b->jobs.size(); ++i) {
      const Job& j = b->jobs[i];
      const uwme::MatchResult e = uwme::match_point(*j.cur, *j.ref, j.point, j.centre, b->dut.params().match);
      const uwme::rtl::MatcherResult& r = b->results[i].r;
      EXPECT_EQ(r.cx, j.point.x);
      EXPECT_EQ(r.cy, j.point.y);
      EXPECT_EQ(r.found, e.found) << b->name() << " job " << i << " " << j.what;
      EXPECT_EQ(r.kept, e.kept) << b->name() << " job " << i << " " << j.what;
      if (e.found) {
        EXPECT_EQ(r.rx, e.rx) << b->name() << " job " << i << " " << j.what;
        EXPECT_EQ(r.ry, e.ry) << b->name() << " job " << i << " " << j.what;
        EXPECT_EQ(r.score, e.score) << b->name() << " job " << i << " " << j.what;
      }
      kept += r.kept;
      not_found += !r.found;
    }
    EXPECT_GT(kept, 0) << b->name();
    EXPECT_GE(not_found, 2) << b->name() << ": flat current and flat reference";
    std::printf("[ results  ] %-8s %3zu points, %3d kept (score ≥ 0.6), %d without an unflagged candidate\n",
                b->name(), b->jobs.size(), kept, not_found);
  }
}

TEST(MatcherRtl, CyclesPerPointEqualEq614AndTable52) {
  ASSERT_TRUE(g_simulated);
  for (std::size_t bi = 0; bi < g_benches.size(); ++bi) {
    const auto& b = g_benches[bi];
    const int n = b->dut.params().match.corr_window, side = b->dut.params().match.search_window;
    const ArrayKind kind = b->dut.array_kind();
    const std::int64_t schedule = uwme::timing::array_cycles_per_point(kind, n, side);
    ASSERT_EQ(b->start_edges.size(), b->jobs.size()) << b->name();
    ASSERT_EQ(b->done_edges.size(), b->jobs.size()) << b->name();
    if (b->dut.lanes() > 1) {
      // Every point takes one lane's time from its start to its result (schedule, PPE,
      // max block), and the lanes overlap: the whole batch takes far less than one
      // array would, and no less than the points per lane need.
      const std::int64_t one = schedule + uwme::timing::ppe_latency_cycles(n) + 1;
      for (std::size_t i = 0; i < b->jobs.size(); ++i)
        EXPECT_EQ(b->done_edges[i] - b->start_edges[i], one) << b->name() << " point " << i;
      const auto points = static_cast<std::int64_t>(b->jobs.size());
      const std::int64_t lanes = b->dut.lanes(), total = b->done_edges.back() - b->start_edges.front();
      EXPECT_LT(total, points * schedule * 2 / (lanes + 1)) << b->name();
      EXPECT_GE(total, (points + lanes - 1) / lanes * schedule) << b->name();
      std::printf("[ cycles   ] %-10s %d lanes: %lld points in %lld cycles (one array: %lld)\n", b->name(),
                  b->dut.lanes(), static_cast<long long>(points), static_cast<long long>(total),
                  static_cast<long long>(points * schedule));
      continue;
    }
    const int per_point = (side - n + 1) * (side - n + 1);
    // Count 1: from the edge sampling start_i to the edge writing the point's last PE
    // result into the array output register.
    const std::int64_t measured = b->array_recs[per_point - 1].edge - b->start_edges[0];
    for (std::size_t i = 0; i < b->jobs.size(); ++i) {
      const std::int64_t last_pe = b->array_recs[(i + 1) * per_point - 1].edge;
      EXPECT_EQ(last_pe - b->start_edges[i], measured) << b->name() << " point " << i;
    }
    // Count 2: clocks with array_busy high (runs merge when points follow back to back).
    std::int64_t busy_total = 0;
    for (std::int64_t r : b->busy_runs) busy_total += r;
    EXPECT_EQ(busy_total, measured * static_cast<std::int64_t>(b->jobs.size())) << b->name();
    for (std::int64_t r : b->busy_runs) EXPECT_EQ(r % measured, 0) << b->name() << ": a run of whole points";
    std::int64_t min_period = 1 << 30;
    for (std::size_t i = 1; i < b->start_edges.size(); ++i)
      min_period = std::min(min_period, b->start_edges[i] - b->start_edges[i - 1]);
    const std::int64_t load = *std::max_element(b->load_clocks.begin(), b->load_clocks.end());
    if (load + 2 <= measured) {
      EXPECT_EQ(min_period, measured) << b->name() << ": back to back, no bubble";
    }
    EXPECT_EQ(measured, schedule) << b->name();
    const std::int64_t formula = kind == ArrayKind::Yang ? eq_6_14(n, side) : table_5_2(n, side);
    if (kind != ArrayKind::Yang || bi < kTable613 || (side - 1) / 2 == n - 1) {
      EXPECT_EQ(measured, formula) << b->name();
    }
    std::printf("[ cycles   ] %-10s array cycles/point measured %5lld, %s %5lld%s; shortest start-to-start %lld\n",
                b->name(), static_cast<long long>(measured), kind == ArrayKind::Yang ? "eq. 6.14" : "table 5.2",
                static_cast<long long>(formula), measured == formula ? "" : " (p != 2α: see docs/rtl_matcher.md)",
                static_cast<long long>(min_period));
  }
}

TEST(MatcherRtl, WritePortCoverage) {
  // The drivers cut the window rows at word boundaries of their image addresses: every
  // count 1…4 occurs, and 2- to 4-pixel writes start at every bank (addr mod 4).
  ASSERT_TRUE(g_simulated);
  for (const auto& b : g_benches) {
    const unsigned k = b->write_kinds;
    for (int count = 1; count <= 4; ++count)
      EXPECT_NE((k >> (4 * (count - 1))) & 0xFu, 0u) << b->name() << ": no write of " << count << " pixels";
    EXPECT_EQ((k >> 12) & 0xFu, 0xFu) << b->name() << ": 4-pixel writes at every alignment";
    std::printf("[ writes   ] %-8s write kinds (count, addr mod 4): %04x, %lld…%lld writes per point\n", b->name(),
                k, static_cast<long long>(*std::min_element(b->load_clocks.begin(), b->load_clocks.end())),
                static_cast<long long>(*std::max_element(b->load_clocks.begin(), b->load_clocks.end())));
  }
}

TEST(MatcherRtl, PpeLatency) {
  ASSERT_TRUE(g_simulated);
  for (const auto& b : g_benches) {
    if (b->dut.lanes() > 1) continue;  // the probes show lane 0 only
    const int n = b->dut.params().match.corr_window;
    ASSERT_EQ(b->ppe_recs.size(), b->array_recs.size());
    const std::int64_t lat = b->ppe_recs.front().edge - b->array_recs.front().edge;
    for (std::size_t i = 0; i < b->ppe_recs.size(); ++i)
      ASSERT_EQ(b->ppe_recs[i].edge - b->array_recs[i].edge, lat) << b->name() << " candidate " << i;
    const int stages = b->dut.params().sqrt_stages > 0 ? b->dut.params().sqrt_stages : uwme::widths::sqrt_bits(n);
    EXPECT_EQ(lat, stages + 3) << b->name();
    if (b->dut.params().sqrt_stages == 0) {
      EXPECT_EQ(lat, uwme::timing::ppe_latency_cycles(n)) << b->name() << ": b_SQRT + 3";
    }
    // Last PE result of a point to its result at the FIFO head (max block + FIFO write).
    const int per_point = static_cast<int>(b->array_recs.size() / b->jobs.size());
    ASSERT_EQ(b->done_edges.size(), b->jobs.size());
    const std::int64_t to_fifo = b->done_edges.front() - b->array_recs[per_point - 1].edge;
    for (std::size_t i = 0; i < b->jobs.size(); ++i)
      EXPECT_EQ(b->done_edges[i] - b->array_recs[(i + 1) * per_point - 1].edge, to_fifo) << b->name();
    EXPECT_EQ(to_fifo, lat + 1) << b->name() << ": the max block writes the FIFO one clock after the PPE";
    std::printf("[ ppe      ] %-8s T_PPE measured %2lld cycles = %.2f us at 15 MHz (%d SQRT stages); last PE result "
                "-> result in FIFO (done_o) %lld cycles\n",
                b->name(), static_cast<long long>(lat), static_cast<double>(lat) / 15.0, stages,
                static_cast<long long>(to_fifo));
  }
}

}  // namespace
