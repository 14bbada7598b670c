// The matcher's bulk steps (MatcherParams::bulk_steps, docs/rtl_matcher.md) against the
// matcher clocked on every edge while a point is in flight (bulk_steps = false), side by
// side in one elaboration. Each scenario runs two copies of a bench (clock, driver,
// matcher): the same deterministic driver (its own random generator, same seed) feeds
// each copy; the copies differ only in bulk_steps. Required: every output port (and the
// array_busy signal) changes at the same time, in the same delta cycle, to the same
// value in both copies; the same results; the same busy_cycles(). The bulk copy must
// run its process far fewer times.
//
// Scenarios: window loads through the write port (with random idle clocks) or the back
// door; starts at once or after a random delay; a consumer that stalls 1/8 of the clocks
// or goes away for long stretches (FIFO full, ready_o low, points waiting in the PPE);
// synchronous resets at random clocks (inside points, in the PPE tail, during loads);
// on sc_clocks with drivers clocked on every edge, and on GatedClocks with drivers that
// sleep too (the bulk copy's clock then stops while the matcher computes).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "reference_model/corner_detector.h"
#include "reference_model/mncc.h"
#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/matcher/matcher.h"
#include "tests/systemc/matcher/matcher_wires.h"

namespace {

using uwme::rtl::Matcher;
using uwme::rtl::MatcherParams;

struct Scenario {
  std::string name;
  int n = 15, side = 29;
  int fifo_depth = 4;
  int sqrt_stages = 0;
  int points = 40;
  bool port_load = true;      // windows through the write port, 1–4 pixels a clock (else the back door)
  double gap_p = 0.0;         // chance of an idle clock before a written byte
  int max_start_delay = 0;    // clocks between seeing ready_o and start_i: 0 … max
  bool random_stalls = true;  // consumer: res_ready low 1/8 of the clocks (needs every edge)
  int away_max = 0;           // else: res_ready alternates high / low runs of 1 … away_max clocks
  int resets = 0;             // reset pulses (1 … 3 clocks) at random clocks
  bool gated = false;         // GatedClocks and sleeping drivers
};

struct Job {
  std::shared_ptr<const cv::Mat> cur, ref;
  cv::Point point, centre;
};

// One change of the outputs, as a recorder saw it.
struct Change {
  std::int64_t cycle;        // edge index (time / period)
  std::int64_t offset_ps;    // time after that edge (0: on the edge)
  std::uint64_t delta;       // delta cycle within the time step
  bool ready, busy, done, valid, found, kept, array_busy;
  std::uint16_t cx, cy, rx, ry;
  std::int32_t score;
  bool operator==(const Change& o) const {
    return cycle == o.cycle && offset_ps == o.offset_ps && delta == o.delta && ready == o.ready && busy == o.busy &&
           done == o.done && valid == o.valid && found == o.found && kept == o.kept && array_busy == o.array_busy &&
           cx == o.cx && cy == o.cy && rx == o.rx && ry == o.ry && score == o.score;
  }
};

// Clock + driver + matcher + output recorder. The driver reads only this copy's outputs,
// so two copies with equal outputs get equal inputs.
class Copy : public sc_core::sc_module, public uwme::test::MatcherWires {
 public:
  Matcher dut;
  std::unique_ptr<sc_core::sc_signal<bool>> clk;  // sc_clock or GatedClock
  std::vector<Change> changes;
  std::vector<uwme::rtl::MatcherResult> results;
  std::uint64_t driver_activations = 0;

  UWME_SC_HAS_PROCESS(Copy);
  Copy(const sc_core::sc_module_name& name, const Scenario& s, const MatcherParams& p, const std::vector<Job>& jobs,
       const sc_core::sc_time& period)
      : sc_core::sc_module(name), dut("dut", p), s_(s), jobs_(jobs), period_(period), rng_(12345) {
    const std::string cn = std::string(basename()) + "_clk";
    if (s.gated)
      clk = std::make_unique<uwme::rtl::GatedClock>(cn.c_str(), period);
    else
      clk = std::make_unique<sc_core::sc_clock>(cn.c_str(), period);
    clk_i(*clk);
    dut.clk_i(clk_i);
    bind(dut);
    SC_METHOD(on_clock);
    sensitive << clk_i.pos();
    dont_initialize();
    SC_METHOD(record);
    sensitive << ready << busy << done << res_valid << rcx << rcy << rrx << rry << score << found << kept
              << dut.array_busy;
    dont_initialize();
    // The consumer's and the reset's schedules (cycles at which the driver changes them).
    std::mt19937 r(777);
    if (!s.random_stalls) {
      std::int64_t c = 1;
      while (c < 50'000'000) {
        c += 1 + static_cast<std::int64_t>(r() % static_cast<unsigned>(std::max(1, s.away_max)));
        ready_toggles_.push_back(c);
      }
    }
    for (int i = 0; i < s.resets; ++i) {
      const std::int64_t c = 50 + static_cast<std::int64_t>(r() % 400000u);
      resets_.push_back(c);
    }
    std::sort(resets_.begin(), resets_.end());
  }

  sc_core::sc_in<bool> clk_i{"clk_i"};
  bool finished() const { return job_ >= jobs_.size() && !busy.read() && !res_valid.read(); }

 private:
  static constexpr std::int64_t kHorizon = 1'000'000'000;

  std::int64_t cycle() const { return static_cast<std::int64_t>(sc_core::sc_time_stamp().value() / period_.value()); }

  void record() {
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    Change c;
    c.cycle = static_cast<std::int64_t>(now.value() / period_.value());
    c.offset_ps = static_cast<std::int64_t>(now.value() % period_.value());
    c.delta = sc_core::sc_delta_count_at_current_time();
    c.ready = ready.read();
    c.busy = busy.read();
    c.done = done.read();
    c.valid = res_valid.read();
    c.found = found.read();
    c.kept = kept.read();
    c.array_busy = dut.array_busy.read();
    c.cx = rcx.read();
    c.cy = rcy.read();
    c.rx = rrx.read();
    c.ry = rry.read();
    c.score = score.read();
    changes.push_back(c);
  }

  // res_ready at edge c (written at c, sampled by the matcher at c + 1).
  bool consumer_ready(std::int64_t c) {
    if (s_.random_stalls) return rng_() % 8 != 0;
    const auto it = std::upper_bound(ready_toggles_.begin(), ready_toggles_.end(), c);
    return (it - ready_toggles_.begin()) % 2 == 0;
  }
  bool reset_at(std::int64_t c) const {
    for (std::int64_t r : resets_)
      if (c >= r && c < r + 1 + (r % 3)) return true;
    return false;
  }
  // The first cycle > c at which the schedules change a driven value.
  std::int64_t next_scheduled(std::int64_t c) const {
    std::int64_t next = kHorizon;
    const auto it = std::upper_bound(ready_toggles_.begin(), ready_toggles_.end(), c);
    if (it != ready_toggles_.end()) next = *it;
    for (std::int64_t r : resets_) {
      if (r > c) next = std::min(next, r);
      if (r + 1 + (r % 3) > c) next = std::min(next, r + 1 + (r % 3));
    }
    return next;
  }

  void on_clock() {
    ++driver_activations;
    if (wake_only_) {  // woken between edges: act on the next edge
      wake_only_ = false;
      demand_.set(true);
      return;
    }
    const std::int64_t c = cycle();
    if (res_valid.read() && res_ready.read()) results.push_back(result());
    const bool rst_now = reset_at(c);
    rst.write(rst_now);
    const bool consumer = consumer_ready(c);
    res_ready.write(consumer);
    start.write(false);
    we.write(false);
    const bool started_last = started_;
    started_ = false;
    bool need_next = s_.random_stalls;  // a random consumer changes res_ready on every edge
    if (job_ < jobs_.size()) {
      const Job& j = jobs_[job_];
      const int n = s_.n, a = (n - 1) / 2, side = s_.side, p = (side - 1) / 2;
      const int corr = n * n;
      if (!planned_) {  // this point's port writes, cut at word boundaries as the address generator does
        writes_.clear();
        if (s_.port_load) {
          uwme::test::append_window_writes(writes_, *j.cur, j.point.x - a, j.point.y - a, n, false);
          uwme::test::append_window_writes(writes_, *j.ref, j.centre.x - p, j.centre.y - p, side, true);
        }
        write_ = 0;
        planned_ = true;
        loaded_ = false;
      }
      if (!loaded_ && !s_.port_load && !started_last) {
        // (Not on the edge after a start: the matcher swaps the banks on that edge, and
        // the back door writes the load bank in zero time, so the order would matter.)
        std::vector<std::uint8_t> cw(static_cast<std::size_t>(corr)), sw(static_cast<std::size_t>(side * side));
        for (int y = 0; y < n; ++y)
          for (int x = 0; x < n; ++x)
            cw[static_cast<std::size_t>(y * n + x)] = j.cur->at<std::uint8_t>(j.point.y - a + y, j.point.x - a + x);
        for (int y = 0; y < side; ++y)
          for (int x = 0; x < side; ++x)
            sw[static_cast<std::size_t>(y * side + x)] = j.ref->at<std::uint8_t>(j.centre.y - p + y, j.centre.x - p + x);
        dut.backdoor_load(cw.data(), sw.data());
        loaded_ = true;
      }
      if (!loaded_ && !s_.port_load) {
        need_next = true;
      } else if (!loaded_) {  // load through the write port (up to 4 pixels a clock), with idle clocks
        need_next = true;
        if (!(s_.gap_p > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < s_.gap_p)) {
          const uwme::test::BufWrite& w = writes_[write_++];
          we.write(true);
          sel.write(w.sel);
          addr.write(w.addr);
          data.write(w.data);
          count.write(w.count);
          loaded_ = write_ == writes_.size();
        }
      } else if (ready.read() && !started_last && !rst_now) {
        if (start_at_ < 0)
          start_at_ = c + (s_.max_start_delay > 0 ? static_cast<std::int64_t>(rng_() % (s_.max_start_delay + 1u)) : 0);
        if (c >= start_at_) {
          start.write(true);
          cx.write(static_cast<std::uint16_t>(j.point.x));
          cy.write(static_cast<std::uint16_t>(j.point.y));
          sx.write(static_cast<std::uint16_t>(j.centre.x));
          sy.write(static_cast<std::uint16_t>(j.centre.y));
          ++job_;
          planned_ = false;
          start_at_ = -1;
          started_ = true;
          need_next = true;  // start_i falls on the next edge; the next load begins
        }
      } else if (started_last) {
        need_next = true;  // ready_o is stale on the clock after a start
      }
    }
    // A result leaves the FIFO at the next edge if res_ready is high: recorded then.
    if (res_valid.read() && consumer) need_next = true;
    if (!s_.gated || need_next || rst_now) return;
    // Sleep until the matcher's outputs change or the next scheduled edge (the planned
    // start, the consumer's / the reset's schedule); then act on the next edge.
    std::int64_t target = next_scheduled(c);
    if (start_at_ > c) target = std::min(target, start_at_);
    wake_only_ = true;
    demand_.set(false);
    // (Event lists as expressions: next_trigger keeps a pointer to the list.)
    if (target >= kHorizon)
      next_trigger(ready.value_changed_event() | res_valid.value_changed_event());
    else
      next_trigger(period_ * static_cast<double>(target - c - 1) + period_ / 2.0,
                   ready.value_changed_event() | res_valid.value_changed_event());
  }

  void start_of_simulation() override { demand_.attach(clk_i); }

  Scenario s_;
  const std::vector<Job>& jobs_;
  sc_core::sc_time period_;
  std::mt19937 rng_;
  std::vector<std::int64_t> ready_toggles_, resets_;
  std::size_t job_ = 0;
  std::vector<uwme::test::BufWrite> writes_;  // the current point's port writes (port_load)
  std::size_t write_ = 0;                     // next of them
  bool planned_ = false;                      // writes_ made for job_
  bool loaded_ = false;                       // job_'s windows are in the load bank
  std::int64_t start_at_ = -1;
  bool started_ = false;
  bool wake_only_ = false;
  uwme::rtl::ClockDemand demand_;
};

std::string describe(const Change& c) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "cycle %lld+%lldps delta %llu: ready %d busy %d done %d array_busy %d valid %d (%u,%u)->(%u,%u) "
                "score %d found %d kept %d",
                static_cast<long long>(c.cycle), static_cast<long long>(c.offset_ps),
                static_cast<unsigned long long>(c.delta), c.ready, c.busy, c.done, c.array_busy, c.valid, c.cx, c.cy,
                c.rx, c.ry, c.score, c.found, c.kept);
  return buf;
}

struct Twin {
  Scenario s;
  std::vector<Job> jobs;
  std::unique_ptr<Copy> bulk, clocked;
};

using uwme::test::random_image;

std::vector<Job> make_jobs(const Scenario& s, const std::shared_ptr<cv::Mat>& cur, const std::shared_ptr<cv::Mat>& ref,
                           const std::vector<uwme::Corner>& corners) {
  std::vector<Job> jobs;
  std::mt19937 rng(static_cast<unsigned>(s.n * 100 + s.side));
  const int p = (s.side - 1) / 2, size = s.side + 12, mid = size / 2;
  const cv::Point c0(mid, mid);
  auto flat = std::make_shared<cv::Mat>(size, size, CV_8UC1, cv::Scalar(90));
  for (std::size_t i = 0; jobs.size() < static_cast<std::size_t>(s.points); ++i) {
    switch (i % 5) {
      case 0: jobs.push_back({random_image(rng, size, 0, 255), random_image(rng, size, 0, 255), c0, c0}); break;
      case 1: jobs.push_back({flat, random_image(rng, size, 0, 255), c0, c0}); break;  // zero variance
      default: {
        const uwme::Corner& k = corners[i % corners.size()];
        const cv::Point pt(k.x, k.y);
        const cv::Point pred = pt + cv::Point(static_cast<int>(i % 7) - 3, static_cast<int>(i % 5) - 2);
        jobs.push_back({cur, ref, pt, uwme::clamp_search_centre(pred, p, cur->cols, cur->rows)});
      }
    }
  }
  return jobs;
}

TEST(MatcherBulk, SameOutputsAtTheSameEdgesAsClockedOnEveryEdge) {
  const std::filesystem::path dir = std::filesystem::path(UWME_SOURCE_DIR) / "stimuli" / "default";
  auto ref = std::make_shared<cv::Mat>(cv::imread((dir / "frame_0000.png").string(), cv::IMREAD_GRAYSCALE));
  auto cur = std::make_shared<cv::Mat>(cv::imread((dir / "frame_0001.png").string(), cv::IMREAD_GRAYSCALE));
  ASSERT_FALSE(ref->empty());
  ASSERT_FALSE(cur->empty());
  uwme::CornerParams cp;
  cp.n_points = 100;
  cp.margin = 14;
  const auto corners = uwme::detect_corners(*cur, cp);
  ASSERT_GE(corners.size(), 50u);

  std::vector<Scenario> scenarios;
  {
    Scenario s;  // the chip's configuration: port loads, reactive starts, a stalling consumer
    s.name = "p15x29_port";
    s.gap_p = 0.05;
    scenarios.push_back(s);
    s.name = "p15x29_gated_away";  // gated, consumer away for long runs: FIFO full, ready_o low
    s.gated = true;
    s.random_stalls = false;
    s.away_max = 12000;
    s.max_start_delay = 3000;
    s.fifo_depth = 2;
    scenarios.push_back(s);
    s.name = "p15x29_gated_backdoor_resets";  // back door: nothing at the inputs for whole points
    s.port_load = false;
    s.away_max = 5000;
    s.resets = 12;
    s.fifo_depth = 3;
    scenarios.push_back(s);
  }
  {
    Scenario s;
    s.name = "p7x13_resets";
    s.n = 7;
    s.side = 13;
    s.points = 150;
    s.fifo_depth = 2;
    s.gap_p = 0.2;
    s.max_start_delay = 40;
    s.resets = 20;
    scenarios.push_back(s);
    s.name = "p7x13_gated_backdoor";
    s.gated = true;
    s.port_load = false;
    s.random_stalls = false;
    s.away_max = 700;
    s.fifo_depth = 1;
    s.resets = 10;
    scenarios.push_back(s);
  }
  {
    Scenario s;  // T_PE = 29 < load: never back to back; short windows near the wake edge
    s.name = "p3x5_gated";
    s.n = 3;
    s.side = 5;
    s.points = 300;
    s.gated = true;
    s.random_stalls = false;
    s.away_max = 60;
    s.port_load = false;
    s.max_start_delay = 5;
    s.resets = 15;
    s.fifo_depth = 1;
    scenarios.push_back(s);
    s.name = "p3x7_sqrt32";  // p != 2α, 64-bit root unit
    s.side = 7;
    s.sqrt_stages = 32;
    s.gated = false;
    s.random_stalls = true;
    s.port_load = true;
    s.gap_p = 0.1;
    s.resets = 5;
    s.fifo_depth = 2;
    scenarios.push_back(s);
  }

  const sc_core::sc_time period(1.0 / 15.0, sc_core::SC_US);
  std::vector<std::unique_ptr<Twin>> twins;
  for (const Scenario& s : scenarios) {
    auto t = std::make_unique<Twin>();
    t->s = s;
    t->jobs = make_jobs(s, cur, ref, corners);
    MatcherParams mp;
    mp.match.corr_window = s.n;
    mp.match.search_window = s.side;
    mp.match.min_score_fixed = static_cast<std::int32_t>(0.5 * (1 << 20));
    mp.fifo_depth = s.fifo_depth;
    mp.sqrt_stages = s.sqrt_stages;
    mp.bulk_steps = true;
    t->bulk = std::make_unique<Copy>((s.name + "_bulk").c_str(), s, mp, t->jobs, period);
    mp.bulk_steps = false;
    t->clocked = std::make_unique<Copy>((s.name + "_clocked").c_str(), s, mp, t->jobs, period);
    twins.push_back(std::move(t));
  }
  const sc_core::sc_time limit(400, sc_core::SC_MS);
  auto all_done = [&] {
    for (const auto& t : twins)
      if (!t->bulk->finished() || !t->clocked->finished()) return false;
    return true;
  };
  while (!all_done() && sc_core::sc_time_stamp() < limit) sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_MS));
  sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_MS));  // settle: every matcher idle

  for (const auto& t : twins) {
    SCOPED_TRACE(t->s.name);
    const Copy& b = *t->bulk;
    const Copy& c = *t->clocked;
    EXPECT_TRUE(b.finished() && c.finished());
    if (t->s.resets == 0) {
      EXPECT_EQ(c.results.size(), t->jobs.size());
      // The reference model agrees (the clocked copy is checked by test_matcher_rtl).
      for (std::size_t i = 0; i < std::min<std::size_t>(c.results.size(), 8); ++i) {
        uwme::MatchParams mp;
        mp.corr_window = t->s.n;
        mp.search_window = t->s.side;
        mp.min_score_fixed = static_cast<std::int32_t>(0.5 * (1 << 20));
        const auto e = uwme::match_point(*t->jobs[i].cur, *t->jobs[i].ref, t->jobs[i].point, t->jobs[i].centre, mp);
        EXPECT_EQ(c.results[i].found, e.found) << i;
        if (e.found) {
          EXPECT_EQ(c.results[i].score, e.score) << i;
        }
      }
    } else {
      EXPECT_GT(c.results.size(), 0u);
    }
    ASSERT_EQ(b.results.size(), c.results.size());
    for (std::size_t i = 0; i < c.results.size(); ++i) {
      const auto& x = b.results[i];
      const auto& y = c.results[i];
      EXPECT_TRUE(x.cx == y.cx && x.cy == y.cy && x.rx == y.rx && x.ry == y.ry && x.score == y.score &&
                  x.found == y.found && x.kept == y.kept)
          << "result " << i;
    }
    // Output traces: same changes at the same edges and deltas.
    EXPECT_EQ(b.changes.size(), c.changes.size());
    const std::size_t n = std::min(b.changes.size(), c.changes.size());
    std::size_t first = 0;
    while (first < n && b.changes[first] == c.changes[first]) ++first;
    if (first < n) {
      const Change& x = b.changes[first];
      const Change& y = c.changes[first];
      ADD_FAILURE() << "first difference at change " << first << ": bulk " << describe(x) << "; clocked "
                    << describe(y);
    }
    EXPECT_EQ(b.dut.busy_cycles(), c.dut.busy_cycles());
    EXPECT_LE(b.dut.active_cycles(), c.dut.active_cycles());  // no more edges processed
    // The bulk copy runs its process far less often (15×15 / 29×29: fewer than half the
    // activations; the small windows load for longer than a point computes).
    if (t->s.n == 15) {
      EXPECT_LT(b.dut.activations() * 2, c.dut.activations());
    }
    EXPECT_LT(b.dut.activations(), c.dut.activations());
    std::uint64_t posedges = 0, free_running = 0;
    if (const auto* g = dynamic_cast<const uwme::rtl::GatedClock*>(b.clk.get())) {
      posedges = g->posedges();
      free_running = g->free_running_posedges();
    }
    std::printf("[ bulk     ] %-30s %3zu points, %6zu output changes, %8llu busy clocks: activations bulk %7llu, "
                "clocked %8llu (%.1f %%)",
                t->s.name.c_str(), c.results.size(), c.changes.size(),
                static_cast<unsigned long long>(c.dut.busy_cycles()),
                static_cast<unsigned long long>(b.dut.activations()),
                static_cast<unsigned long long>(c.dut.activations()),
                100.0 * static_cast<double>(b.dut.activations()) / static_cast<double>(c.dut.activations()));
    if (free_running > 0)
      std::printf("; bulk copy's clock %llu of %llu posedges", static_cast<unsigned long long>(posedges),
                  static_cast<unsigned long long>(free_running));
    std::printf("\n");
  }
}

}  // namespace
