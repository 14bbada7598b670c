// GatedClock's level-only-when-observed rule (gated_clock.h): a clock whose level nobody
// looks at schedules no negedges; the first observer switches it to modelling both edges.
// Every GatedClock here has an sc_clock twin of the same period with the same observers,
// and what the observers see must be the same (time and delta cycle) on both:
//   - posedges only (a block that also sleeps and wakes): same edges, level never modelled;
//   - a process statically sensitive to the negedge: modelled from the start, same negedges;
//   - a thread that first waits for the negedge in the high phase of a cycle: that
//     cycle's negedge already, then every one after it;
//   - a thread that first reads the level in the low phase (false), then in the high phase.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <systemc>

#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"

namespace {

using uwme::rtl::ClockDemand;
using uwme::rtl::GatedClock;

struct Seen {
  sc_dt::uint64 ps = 0, delta = 0;
  bool value = false;
  bool operator==(const Seen& o) const { return ps == o.ps && delta == o.delta && value == o.value; }
};

void PrintTo(const Seen& s, std::ostream* os) { *os << s.ps << " ps/delta " << s.delta << (s.value ? " high" : " low"); }

Seen now(bool value = false) { return {sc_core::sc_time_stamp().value(), sc_core::sc_delta_count(), value}; }

// Records every posedge it sees; asleep (clock not demanded) from cycle 10 to a timed
// wake at 20.5 periods, then awake again.
class PosedgeBlock : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  std::vector<Seen> seen;
  UWME_SC_HAS_PROCESS(PosedgeBlock);
  PosedgeBlock(const sc_core::sc_module_name& n, sc_core::sc_time period) : sc_core::sc_module(n), period_(period) {
    SC_METHOD(on_edge);
    sensitive << clk_i.pos();
    dont_initialize();
  }

 private:
  void start_of_simulation() override { demand_.attach(clk_i); }
  void on_edge() {
    if (asleep_) {
      asleep_ = false;
      demand_.set(true);
      return;
    }
    seen.push_back(now());
    if (std::llround(sc_core::sc_time_stamp() / period_) == 10 && !slept_) {
      slept_ = asleep_ = true;
      demand_.set(false);
      next_trigger(period_ * 10.5);
    }
  }
  sc_core::sc_time period_;
  ClockDemand demand_;
  bool asleep_ = false, slept_ = false;
};

// Statically sensitive to the negedge (an event finder: resolved at elaboration).
class NegedgeBlock : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  std::vector<Seen> seen;
  UWME_SC_HAS_PROCESS(NegedgeBlock);
  explicit NegedgeBlock(const sc_core::sc_module_name& n) : sc_core::sc_module(n) {
    SC_METHOD(on_edge);
    sensitive << clk_i.neg();
    dont_initialize();
  }

 private:
  void on_edge() { seen.push_back(now(clk_i.read())); }
};

// Looks at the level only from `first_look` on: waits for three negedges (wait_negedges)
// or reads the level at first_look and one period later (read_level).
class LateObserver : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  std::vector<Seen> seen;
  UWME_SC_HAS_PROCESS(LateObserver);
  LateObserver(const sc_core::sc_module_name& n, sc_core::sc_time first_look, sc_core::sc_time period, bool read_level)
      : sc_core::sc_module(n), first_look_(first_look), period_(period), read_level_(read_level) {
    SC_THREAD(run);
  }

 private:
  void run() {
    wait(first_look_);
    if (read_level_) {
      seen.push_back(now(clk_i.read()));
      wait(period_ * 0.5);
      seen.push_back(now(clk_i.read()));
      wait(period_);
      seen.push_back(now(clk_i.read()));
      return;
    }
    for (int i = 0; i < 3; ++i) {
      wait(clk_i.negedge_event());
      seen.push_back(now(clk_i.read()));
    }
  }
  sc_core::sc_time first_look_, period_;
  bool read_level_;
};

// A GatedClock and its sc_clock twin, each demanded throughout by a ClockDemand.
struct Twins {
  GatedClock gated;
  sc_core::sc_clock free;
  Twins(const std::string& name, sc_core::sc_time period)
      : gated((name + "_gated").c_str(), period), free((name + "_free").c_str(), period) {}
};

class AlwaysOn : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  explicit AlwaysOn(const sc_core::sc_module_name& n) : sc_core::sc_module(n) {}

 private:
  void start_of_simulation() override { demand_.attach(clk_i); }
  ClockDemand demand_;
};

TEST(GatedClockLevel, NegedgesOnlyWhenObservedAndThenOnTheGrid) {
  const sc_core::sc_time p(1.0 / 15.0, sc_core::SC_US);  // 66667 ps: high 33334, low 33333
  ASSERT_EQ(p.value(), 66667u);

  Twins pos("pos", p), neg("neg", p), late_neg("late_neg", p), late_read("late_read", p);
  PosedgeBlock pos_g("pos_g", p), pos_f("pos_f", p);
  pos_g.clk_i(pos.gated);
  pos_f.clk_i(pos.free);

  NegedgeBlock neg_g("neg_g"), neg_f("neg_f");
  neg_g.clk_i(neg.gated);
  neg_f.clk_i(neg.free);
  AlwaysOn neg_on("neg_on");
  neg_on.clk_i(neg.gated);

  // 5.25 P: in the high phase of cycle 5 (its negedge at 5 P + 33334 ps is still to come).
  LateObserver late_neg_g("late_neg_g", p * 5.25, p, false), late_neg_f("late_neg_f", p * 5.25, p, false);
  late_neg_g.clk_i(late_neg.gated);
  late_neg_f.clk_i(late_neg.free);
  PosedgeBlock late_neg_pos_g("late_neg_pos_g", p), late_neg_pos_f("late_neg_pos_f", p);
  late_neg_pos_g.clk_i(late_neg.gated);
  late_neg_pos_f.clk_i(late_neg.free);

  // 7.75 P: in the low phase of cycle 7; then 8.25 P (high) and 9.25 P (high).
  LateObserver late_read_g("late_read_g", p * 7.75, p, true), late_read_f("late_read_f", p * 7.75, p, true);
  late_read_g.clk_i(late_read.gated);
  late_read_f.clk_i(late_read.free);
  AlwaysOn late_read_on("late_read_on");
  late_read_on.clk_i(late_read.gated);

  sc_core::sc_start(p * 30.25);

  // Posedges only: nothing observed the level, so it was never modelled.
  EXPECT_FALSE(pos.gated.level_modelled());
  ASSERT_FALSE(pos_f.seen.empty());
  EXPECT_EQ(pos_g.seen, pos_f.seen);
  EXPECT_EQ(pos_f.seen.size(), 11u + 10u);  // edges 0..10, 21..30 (woken at 20.5: from 21)

  // Static negedge sensitivity: modelled from the start, every negedge where sc_clock has it.
  EXPECT_TRUE(neg.gated.level_modelled());
  ASSERT_EQ(neg_f.seen.size(), 30u);
  EXPECT_EQ(neg_g.seen, neg_f.seen);

  // First look in a high phase: that cycle's negedge is given (at 5 P + high), on the grid.
  EXPECT_TRUE(late_neg.gated.level_modelled());
  ASSERT_EQ(late_neg_f.seen.size(), 3u);
  EXPECT_EQ(late_neg_f.seen.front().ps, (p * 5).value() + 33334u);
  EXPECT_EQ(late_neg_g.seen, late_neg_f.seen);
  EXPECT_EQ(late_neg_pos_g.seen, late_neg_pos_f.seen);  // posedges unchanged by the switch

  // First look in a low phase: low; then high in the following high phases.
  EXPECT_TRUE(late_read.gated.level_modelled());
  ASSERT_EQ(late_read_f.seen.size(), 3u);
  EXPECT_FALSE(late_read_f.seen[0].value);
  EXPECT_TRUE(late_read_f.seen[1].value);
  EXPECT_EQ(late_read_g.seen, late_read_f.seen);
}

}  // namespace
