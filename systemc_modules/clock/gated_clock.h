#pragma once
// Gated clocks: a clock domain stops toggling while every block in it sleeps
// (docs/clocks.md). An idle sc_clock still costs two process activations and two
// signal updates per cycle (measured 70-83 ns of wall time per cycle); the 133 MHz
// memory clock alone would cost ~0.4 s per 40 ms video frame.
//
// ---- GatedClock ----------------------------------------------------------------------
// A clock channel (an sc_signal<bool> driven by its own two spawned method processes,
// like sc_clock): blocks bind their sc_in<bool> clk_i to it as to an sc_clock. Edges lie
// exactly where an sc_clock(name, period) (duty 0.5, start time = origin, posedge first)
// puts them, in the same delta cycles:
//   posedge k at origin + k*period          (the clock's process runs in the first
//   negedge k at origin + k*period + high     evaluation phase of that time, the value
//   high = period * 0.5 rounded as sc_clock    changes in its update phase, processes
//                                              sensitive to the edge run one delta later)
// but only while demanded:
//   - demand(true)/demand(false) count up/down (ClockDemand below is the per-block switch).
//   - Posedge k happens iff the demand is > 0 when the clock's process runs at that time;
//     otherwise the clock stops (at low level: the cycle in progress always completes
//     its negedge).
//   - Restart: demand rising 0 -> 1 while stopped, at time t, gives the posedge at
//       t itself when t is a posedge grid time and the demand comes in the first
//         evaluation phase at t (sc_delta_count_at_current_time() == 0: a timed wake
//         exactly on the grid, or the initialisation phase at time 0). That is the phase
//         in which a free-running clock's posedge process runs, so the demanding process
//         would still see that edge; it is also the phase in which this clock decides
//         whether to toggle, and either order of the two gives the edge;
//       else the first posedge grid time strictly after t.
//     A block that wakes between edges, or at an edge time after that edge's delta
//     (a wake by a signal written at that edge), hence sees the same next posedge as on
//     an sc_clock: cycle numbers computed from time (llround((now - origin) / period))
//     are the same. (One case is not tracked: a wake notified from outside the
//     simulation, between two sc_start() calls, when the first one ended exactly on a
//     posedge grid time of a stopped clock with nothing else happening then, gets that
//     edge where an sc_clock gives the next.)
// Level only when observed: nothing in the chip reads a clock's level or waits for its
// negedge, so by default the negedge is not scheduled at all (the value is silently
// returned low at the next posedge time, just before it rises again): one timed event,
// one process run and one signal update less per cycle (docs/clocks.md). The first call
// of anything that looks at the level -- read() (so sc_trace), negedge(),
// negedge_event(), value_changed_event(), default_event() (plain `sensitive << clk`)
// -- switches the clock to modelling both edges for good, from that moment on: the
// negedge of a cycle in its high phase is still given, at its grid time. posedge() and
// posedge_event() are exact either way.
// Counters: posedges() produced so far; free_running_posedges() the posedge grid times
// <= now (what an sc_clock has produced by now, when now is not itself an edge time);
// restarts().
//
// ---- Look-ups for blocks ------------------------------------------------------------
// clock_period(port): the period of the sc_clock or GatedClock bound to the port, zero
// for any other channel; gated_clock(port): the GatedClock bound to it, or nullptr.
// Valid from end of elaboration on (the port must be bound).
#include <cstdint>

#include <systemc>

namespace uwme::rtl {

class GatedClock : public sc_core::sc_signal<bool> {
 public:
  GatedClock(const char* name, const sc_core::sc_time& period,
             const sc_core::sc_time& origin = sc_core::SC_ZERO_TIME);

  const sc_core::sc_time& period() const { return period_; }
  const sc_core::sc_time& origin() const { return origin_; }
  const sc_core::sc_time& high_time() const { return high_; }  // posedge to negedge

  // +1 (true) or -1 (false) on the demand count; see the header comment.
  void demand(bool on);
  int demand_count() const { return demand_; }
  bool running() const { return running_; }  // an edge is scheduled (not stopped)

  std::uint64_t posedges() const { return posedges_; }
  std::uint64_t free_running_posedges() const;
  std::uint64_t restarts() const { return restarts_; }  // starts after a gap of >= 1 cycle

  // Whether the negedges (the level) are modelled; see the header comment.
  bool level_modelled() const { return level_modelled_; }

  const char* kind() const override { return "uwme_gated_clock"; }
  // Anything that observes the level switches the clock to modelling it.
  const bool& read() const override;
  bool negedge() const override;
  const sc_core::sc_event& negedge_event() const override;
  const sc_core::sc_event& value_changed_event() const override;
  const sc_core::sc_event& default_event() const override;
  // Like an sc_clock, a GatedClock is driven by itself only.
  void write(const bool& value) override;
  void register_port(sc_core::sc_port_base& port, const char* if_typename) override;

 protected:
  void before_end_of_elaboration() override;

 private:
  void on_posedge_time();
  void on_negedge_time();
  void restart();
  void model_level() const;  // const: called from the observers above
  bool on_grid(const sc_core::sc_time& t) const;

  sc_core::sc_time period_, origin_, high_, low_;
  sc_core::sc_event posedge_time_, negedge_time_;  // timed notifications of the next edge
  int demand_ = 0;
  bool running_ = true;  // the first posedge (at origin) is scheduled at construction
  sc_core::sc_time stop_time_;  // when the clock last decided not to toggle
  sc_core::sc_time last_posedge_;
  std::uint64_t posedges_ = 0, restarts_ = 0;
  mutable bool level_modelled_ = false;
};

// The period of the clock bound to clk: sc_clock or GatedClock; zero for other channels.
sc_core::sc_time clock_period(const sc_core::sc_in<bool>& clk);
// The GatedClock bound to clk, nullptr for an sc_clock or any other channel.
GatedClock* gated_clock(const sc_core::sc_in<bool>& clk);

// A block's demand on the clock of one of its clock inputs, as an on/off switch (set()
// is idempotent, so a block can call it at every sleep and wake). attach() from
// start_of_simulation (or end_of_elaboration); a no-op unless the port is bound to a
// GatedClock. A block is awake when simulation starts, hence on by default.
class ClockDemand {
 public:
  void attach(const sc_core::sc_in<bool>& clk, bool on = true);
  void set(bool on) {
    if (on == on_) return;
    on_ = on;
    if (clock_ != nullptr) clock_->demand(on);
  }
  bool on() const { return on_; }
  GatedClock* clock() const { return clock_; }
  // Something (a waveform) looks at the clock's level: a block that could let the clock
  // stop where it has no work for it keeps the edges it had, so that a traced clock
  // shows the same edges whether or not its blocks skip them.
  bool clock_observed() const { return clock_ != nullptr && clock_->level_modelled(); }

 private:
  GatedClock* clock_ = nullptr;
  bool on_ = false;
};

}  // namespace uwme::rtl
