// GatedClock alone (systemc_modules/clock/gated_clock.h), beside an sc_clock of the same
// period, for an even period (7.5 ns = 7500 ps) and an odd one (1/15 us = 66667 ps: high
// 33334 ps, low 33333 ps, as sc_clock rounds it).
//
// Two "sleepers" (blocks that sleep and wake the ways the RTL blocks do: a timed wake
// half a cycle before an edge, a timed wake exactly on an edge time, an event in the
// delta after an edge time, an immediate event at an edge time, an event between edges)
// run on the sc_clock and, as twins with the same script, on the GatedClock, which they
// demand only while awake. Expected, all from the sc_clock side:
//   - every twin sees the same edges: same cycle numbers, times and delta cycles;
//   - every value change of the GatedClock is one of the sc_clock's (time, delta, value);
//   - the GatedClock's posedges are exactly the edges some sleeper saw (it toggles only
//     while demanded, and gives every demanded edge), each followed by its negedge;
//   - it restarts once per gap, and stops for good when both sleep forever.
// A late starter per domain, on clocks of its own, demands nothing when simulation
// starts and demands in its initialisation run (the phase of the first posedge): edge 0.
// A third GatedClock with raw demand(true/false) calls from a thread checks the counting:
// its posedges are those of the sc_clock between the first raise and the last release.
// A fourth, never demanded, never toggles; a fifth checks the ClockDemand switch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <systemc>

#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"

namespace {

using uwme::rtl::ClockDemand;
using uwme::rtl::GatedClock;

struct Change {
  sc_dt::uint64 ps = 0, delta = 0;
  bool value = false;
  bool operator<(const Change& o) const {
    return ps != o.ps ? ps < o.ps : (delta != o.delta ? delta < o.delta : value < o.value);
  }
  bool operator==(const Change& o) const { return ps == o.ps && delta == o.delta && value == o.value; }
};

// Every value change of a clock, demanding nothing.
class ClockProbe : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  std::vector<Change> changes;
  UWME_SC_HAS_PROCESS(ClockProbe);
  explicit ClockProbe(const sc_core::sc_module_name& n) : sc_core::sc_module(n) {
    SC_METHOD(on_change);
    sensitive << clk_i;
    dont_initialize();
  }
  std::vector<sc_dt::uint64> posedges() const {
    std::vector<sc_dt::uint64> out;
    for (const Change& c : changes)
      if (c.value) out.push_back(c.ps);
    return out;
  }

 private:
  void on_change() { changes.push_back({sc_core::sc_time_stamp().value(), sc_core::sc_delta_count(), clk_i.read()}); }
};

enum class Wake { mid_cycle, on_grid, event, never };

// At the edge of cycle `at`, go to sleep; wake `cycles` later: mid_cycle at T(at+cycles)
// + P/2, on_grid at T(at+cycles) exactly, event: notified at T(at+cycles) + offset_ps
// (immediately or in the next delta).
struct Nap {
  std::uint64_t at = 0;
  Wake wake = Wake::never;
  std::uint64_t cycles = 0;
  sc_dt::uint64 offset_ps = 0;
  bool immediate = false;
  // The first edge an sc_clock gives after the wake (the premise the test checks on the
  // sc_clock twin): the wake's own time when the waking process runs in the first delta
  // of an edge time (timed wake or immediate event on the grid), else the next edge.
  std::uint64_t first_edge() const {
    const bool same = (wake == Wake::on_grid) || (wake == Wake::event && offset_ps == 0 && immediate);
    return at + cycles + (same ? 0 : 1);
  }
};

struct Seen {
  std::uint64_t cycle;
  sc_dt::uint64 ps, delta;
  bool operator==(const Seen& o) const { return cycle == o.cycle && ps == o.ps && delta == o.delta; }
};

// A block that sleeps by a script, demanding its clock while awake (GatedClock only).
class Sleeper : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  std::vector<Seen> seen;

  // late_start: no demand when simulation starts; demands in its initialisation run,
  // the evaluation phase in which the clocks' first posedge processes run too.
  UWME_SC_HAS_PROCESS(Sleeper);
  Sleeper(const sc_core::sc_module_name& n, sc_core::sc_time period, std::vector<Nap> naps, bool late_start = false)
      : sc_core::sc_module(n), period_(period), naps_(std::move(naps)), late_start_(late_start) {
    SC_METHOD(on_edge);
    sensitive << clk_i.pos();
    if (!late_start_) dont_initialize();
    SC_THREAD(poke);
  }
  const std::vector<Nap>& naps() const { return naps_; }

 private:
  void start_of_simulation() override { demand_.attach(clk_i, !late_start_); }
  void on_edge() {
    if (late_start_ && !started_) {  // the initialisation run: ask for edges from now on
      started_ = true;
      demand_.set(true);
      return;
    }
    if (asleep_) {  // woken: work from the next edge, as the RTL blocks do
      asleep_ = false;
      demand_.set(true);
      return;
    }
    const auto cycle = static_cast<std::uint64_t>(std::llround(sc_core::sc_time_stamp() / period_));
    seen.push_back({cycle, sc_core::sc_time_stamp().value(), sc_core::sc_delta_count()});
    if (next_ >= naps_.size() || naps_[next_].at != cycle) return;
    const Nap& nap = naps_[next_++];
    asleep_ = true;
    demand_.set(false);
    const sc_dt::uint64 p = period_.value();
    switch (nap.wake) {
      case Wake::mid_cycle:
        next_trigger(sc_core::sc_time::from_value(nap.cycles * p + p / 2));
        break;
      case Wake::on_grid:
        next_trigger(sc_core::sc_time::from_value(nap.cycles * p));
        break;
      case Wake::event:
      case Wake::never:
        next_trigger(wake_);
        break;
    }
  }
  // The event wakes of the script, at absolute times.
  void poke() {
    const sc_dt::uint64 p = period_.value();
    for (const Nap& nap : naps_) {
      if (nap.wake != Wake::event) continue;
      wait(sc_core::sc_time::from_value((nap.at + nap.cycles) * p + nap.offset_ps) - sc_core::sc_time_stamp());
      if (nap.immediate) wake_.notify();
      else wake_.notify(sc_core::SC_ZERO_TIME);
    }
  }

  sc_core::sc_time period_;
  std::vector<Nap> naps_;
  std::size_t next_ = 0;
  bool late_start_ = false, started_ = false;
  bool asleep_ = false;
  ClockDemand demand_;
  sc_core::sc_event wake_;
};

// Raw demand(true/false) calls at given times (the counting check).
class Demander : public sc_core::sc_module {
 public:
  struct Call {
    sc_core::sc_time at;
    bool on;
  };
  UWME_SC_HAS_PROCESS(Demander);
  Demander(const sc_core::sc_module_name& n, GatedClock& clock, std::vector<Call> calls)
      : sc_core::sc_module(n), clock_(clock), calls_(std::move(calls)) {
    SC_THREAD(run);
  }
  std::vector<int> counts;  // demand_count() after each call

 private:
  void run() {
    for (const Call& c : calls_) {
      wait(c.at - sc_core::sc_time_stamp());
      clock_.demand(c.on);
      counts.push_back(clock_.demand_count());
    }
  }
  GatedClock& clock_;
  std::vector<Call> calls_;
};

// Two ClockDemand switches on one clock: set() is idempotent, each switch counts once.
class SwitchCheck : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  std::vector<int> counts;  // demand_count() after each set()
  explicit SwitchCheck(const sc_core::sc_module_name& n) : sc_core::sc_module(n) {}

 private:
  void start_of_simulation() override {
    ClockDemand d1, d2;
    d1.attach(clk_i, false);
    d2.attach(clk_i, false);
    GatedClock* c = d1.clock();
    if (c == nullptr || c != uwme::rtl::gated_clock(clk_i)) return;
    for (auto [d, on] : {std::pair{&d1, true}, {&d1, true}, {&d2, true}, {&d1, false}, {&d1, false}, {&d2, false}}) {
      d->set(on);
      counts.push_back(c->demand_count());
    }
  }
};

std::vector<Nap> script_a(sc_dt::uint64 period_ps) {
  return {
      {4, Wake::mid_cycle, 10},                    // wake half a cycle before edge 15
      {17, Wake::on_grid, 5},                      // timed wake exactly at edge time 22
      {24, Wake::event, 16, 0, false},             // event in the delta after edge time 40
      {43, Wake::event, 7, 0, true},               // immediate event at edge time 50 (B awake)
      {52, Wake::event, 8, period_ps / 3, false},  // event between edges 60 and 61
      {63, Wake::on_grid, 1},                      // sleep one cycle: wake on the very next edge time
      {66, Wake::mid_cycle, 0},                    // released and demanded again within one cycle
      {70, Wake::event, 10, 0, true},              // immediate event at edge time 80, clock stopped
      {82, Wake::never},
  };
}
std::vector<Nap> script_b() { return {{2, Wake::mid_cycle, 43}, {56, Wake::never}}; }

struct Domain {
  sc_core::sc_time period;
  std::unique_ptr<sc_core::sc_clock> free;
  std::unique_ptr<GatedClock> gated;
  std::unique_ptr<ClockProbe> free_probe, gated_probe;
  std::unique_ptr<Sleeper> a_free, b_free, a_gated, b_gated;
  std::unique_ptr<Sleeper> late_free, late_gated;  // on clocks of their own
  std::unique_ptr<sc_core::sc_clock> late_free_clock;
  std::unique_ptr<GatedClock> late_gated_clock;

  Domain(const std::string& n, sc_core::sc_time p) : period(p) {
    free = std::make_unique<sc_core::sc_clock>((n + "_free").c_str(), p);
    gated = std::make_unique<GatedClock>((n + "_gated").c_str(), p);
    free_probe = std::make_unique<ClockProbe>((n + "_free_probe").c_str());
    gated_probe = std::make_unique<ClockProbe>((n + "_gated_probe").c_str());
    free_probe->clk_i(*free);
    gated_probe->clk_i(*gated);
    a_free = std::make_unique<Sleeper>((n + "_a_free").c_str(), p, script_a(p.value()));
    b_free = std::make_unique<Sleeper>((n + "_b_free").c_str(), p, script_b());
    a_gated = std::make_unique<Sleeper>((n + "_a_gated").c_str(), p, script_a(p.value()));
    b_gated = std::make_unique<Sleeper>((n + "_b_gated").c_str(), p, script_b());
    a_free->clk_i(*free);
    b_free->clk_i(*free);
    a_gated->clk_i(*gated);
    b_gated->clk_i(*gated);
    const std::vector<Nap> late_naps = {{3, Wake::mid_cycle, 4}, {9, Wake::never}};
    late_free = std::make_unique<Sleeper>((n + "_late_free").c_str(), p, late_naps, true);
    late_gated = std::make_unique<Sleeper>((n + "_late_gated").c_str(), p, late_naps, true);
    late_free_clock = std::make_unique<sc_core::sc_clock>((n + "_late_free_clock").c_str(), p);
    late_gated_clock = std::make_unique<GatedClock>((n + "_late_gated_clock").c_str(), p);
    late_free->clk_i(*late_free_clock);
    late_gated->clk_i(*late_gated_clock);
  }
};

// The first edge a sleeper saw after each of its naps.
void expect_first_edges(const Sleeper& s) {
  for (const Nap& nap : s.naps()) {
    if (nap.wake == Wake::never) continue;
    const auto after = std::find_if(s.seen.begin(), s.seen.end(), [&](const Seen& e) { return e.cycle > nap.at; });
    ASSERT_NE(after, s.seen.end()) << s.name() << ": nap at " << nap.at;
    EXPECT_EQ(after->cycle, nap.first_edge()) << s.name() << ": first edge after the nap at " << nap.at;
  }
}

void check_domain(const Domain& d) {
  SCOPED_TRACE(d.gated->name());
  const sc_dt::uint64 p = d.period.value();
  // The premise, on the sc_clock side: the wakes give the edges the script says.
  expect_first_edges(*d.a_free);
  expect_first_edges(*d.b_free);
  ASSERT_FALSE(d.late_free->seen.empty());
  EXPECT_EQ(d.late_free->seen.front().cycle, 0u) << "a demand in the first posedge's delta gets edge 0";
  // Twins see the same edges (cycle, time, delta).
  EXPECT_EQ(d.a_gated->seen, d.a_free->seen);
  EXPECT_EQ(d.b_gated->seen, d.b_free->seen);
  EXPECT_EQ(d.late_gated->seen, d.late_free->seen);
  EXPECT_EQ(d.late_gated_clock->posedges(), d.late_gated->seen.size());
  // Every change of the GatedClock is one of the sc_clock's; posedge / negedge alternate.
  const std::set<Change> free_changes(d.free_probe->changes.begin(), d.free_probe->changes.end());
  const std::vector<Change>& g = d.gated_probe->changes;
  ASSERT_FALSE(g.empty());
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_EQ(free_changes.count(g[i]), 1u) << "change " << i << " at " << g[i].ps << " ps";
    EXPECT_EQ(g[i].value, i % 2 == 0) << "change " << i;
    if (i % 2 == 1) {
      EXPECT_EQ(g[i].ps - g[i - 1].ps, d.gated->high_time().value()) << "high time, change " << i;
    }
  }
  EXPECT_EQ(g.size() % 2, 0u) << "the last cycle ends low";
  // Posedges = exactly the edges the sleepers saw.
  std::set<sc_dt::uint64> demanded;
  for (const Sleeper* s : {d.a_gated.get(), d.b_gated.get()})
    for (const Seen& e : s->seen) demanded.insert(e.ps);
  const std::vector<sc_dt::uint64> pos = d.gated_probe->posedges();
  EXPECT_EQ(std::vector<sc_dt::uint64>(demanded.begin(), demanded.end()), pos);
  EXPECT_EQ(d.gated->posedges(), pos.size());
  // One restart per gap; nothing after both sleep for good.
  std::uint64_t gaps = 0;
  for (std::size_t i = 1; i < pos.size(); ++i) gaps += pos[i] - pos[i - 1] > p ? 1 : 0;
  EXPECT_GT(gaps, 3u);
  EXPECT_EQ(d.gated->restarts(), gaps);
  EXPECT_EQ(pos.back(), d.a_gated->seen.back().ps);
  EXPECT_FALSE(d.gated->running());
  EXPECT_EQ(d.gated->demand_count(), 0);
  const std::uint64_t free_pos = d.free_probe->posedges().size();
  EXPECT_EQ(d.gated->free_running_posedges(), free_pos);
  EXPECT_LT(pos.size() * 2, free_pos);
  std::printf("%s: period %llu ps (high %llu): %zu posedges of %llu, %llu restarts\n", d.gated->name(),
              static_cast<unsigned long long>(p), static_cast<unsigned long long>(d.gated->high_time().value()),
              pos.size(), static_cast<unsigned long long>(free_pos),
              static_cast<unsigned long long>(d.gated->restarts()));
}

TEST(GatedClock, EdgesOnTheGridOnlyWhileDemanded) {
  Domain even("even", sc_core::sc_time(7.5, sc_core::SC_NS));
  Domain odd("odd", sc_core::sc_time(1.0 / 15.0, sc_core::SC_US));
  ASSERT_EQ(even.period.value(), 7500u);
  ASSERT_EQ(odd.period.value(), 66667u);
  ASSERT_EQ(odd.gated->high_time(), odd.period * 0.5);

  // Counting: raised at 10.3 P, again at 20.5 P, released at 30.2 P and 40.7 P (all off
  // the grid): edges from the first raise to the last release.
  const sc_core::sc_time p = odd.period;
  GatedClock counted("counted", p);
  ClockProbe counted_probe("counted_probe");
  counted_probe.clk_i(counted);
  Demander demander("demander", counted, {{p * 10.3, true}, {p * 20.5, true}, {p * 30.2, false}, {p * 40.7, false}});
  GatedClock unused("unused", p);  // nobody demands it
  ClockProbe unused_probe("unused_probe");
  unused_probe.clk_i(unused);
  GatedClock switched("switched", p);  // two ClockDemand switches, all off by time 0
  SwitchCheck switches("switches");
  switches.clk_i(switched);

  // End off the grid: at an end exactly on an edge time the kernel has triggered that
  // edge's processes but not run them yet (free_running_posedges() would count it).
  sc_core::sc_start(p * 100.25);

  check_domain(even);
  check_domain(odd);

  EXPECT_EQ(demander.counts, (std::vector<int>{1, 2, 1, 0}));
  std::vector<sc_dt::uint64> expected;
  for (sc_dt::uint64 t : odd.free_probe->posedges())
    if (t > (p * 10.3).value() && t < (p * 40.7).value()) expected.push_back(t);
  EXPECT_EQ(counted_probe.posedges(), expected);
  EXPECT_EQ(counted_probe.changes.size(), 2 * expected.size());
  EXPECT_EQ(counted.restarts(), 1u);
  EXPECT_EQ(unused.posedges(), 0u);
  EXPECT_TRUE(unused_probe.changes.empty());
  EXPECT_EQ(switches.counts, (std::vector<int>{1, 1, 2, 1, 1, 0}));
  EXPECT_EQ(switched.posedges(), 0u);
}

}  // namespace
