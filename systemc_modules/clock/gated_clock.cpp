// Gated clock: see gated_clock.h for the edge grid and the demand / restart rules.
#define SC_INCLUDE_DYNAMIC_PROCESSES  // sc_spawn
#include "systemc_modules/clock/gated_clock.h"

#include <sstream>
#include <string>
#include <typeinfo>

namespace uwme::rtl {

namespace {
constexpr const char* kMsg = "uwme/rtl/gated_clock";
}

GatedClock::GatedClock(const char* name, const sc_core::sc_time& period, const sc_core::sc_time& origin)
    : sc_core::sc_signal<bool>(name, false), period_(period), origin_(origin) {
  // The same arithmetic as sc_clock (high = period * duty, duty 0.5), so that the
  // negedges fall on the same picoseconds when the period is odd in resolution units.
  high_ = period_ * 0.5;
  low_ = period_ - high_;
  if (high_ == sc_core::SC_ZERO_TIME || low_ == sc_core::SC_ZERO_TIME) {
    std::ostringstream msg;
    msg << "clock '" << this->name() << "': period " << period_ << " must be at least two time resolution units";
    SC_REPORT_ERROR(kMsg, msg.str().c_str());
  }
  // As sc_clock: the first posedge at origin (a delta notification when origin is 0),
  // produced only if demanded then.
  posedge_time_.notify(origin_);
}

void GatedClock::before_end_of_elaboration() {
  // The two edge processes, spawned as sc_clock spawns its own.
  const std::string base = basename();
  sc_core::sc_spawn_options pos;
  pos.spawn_method();
  pos.dont_initialize();
  pos.set_sensitivity(&posedge_time_);
  sc_core::sc_spawn([this] { on_posedge_time(); }, sc_core::sc_gen_unique_name((base + "_posedge").c_str()), &pos);
  sc_core::sc_spawn_options neg;
  neg.spawn_method();
  neg.dont_initialize();
  neg.set_sensitivity(&negedge_time_);
  sc_core::sc_spawn([this] { on_negedge_time(); }, sc_core::sc_gen_unique_name((base + "_negedge").c_str()), &neg);
}

void GatedClock::on_posedge_time() {
  if (demand_ == 0) {  // nobody needs this edge: stay low until demanded again
    running_ = false;
    stop_time_ = sc_core::sc_time_stamp();
    return;
  }
  running_ = true;
  ++posedges_;
  last_posedge_ = sc_core::sc_time_stamp();
  // Level not modelled: the previous cycle's negedge happens here, unseen (no update, no
  // event), so that the rise below is a change.
  if (!level_modelled_) m_cur_val = false;
  m_new_val = true;  // as sc_clock: the value changes in this delta's update phase
  request_update();
  if (level_modelled_) {
    negedge_time_.notify(high_);
  } else {
    posedge_time_.notify(period_);  // the next grid point; on_posedge_time decides
  }
}

void GatedClock::on_negedge_time() {
  m_new_val = false;
  request_update();
  posedge_time_.notify(low_);  // the next grid point; on_posedge_time decides
}

bool GatedClock::on_grid(const sc_core::sc_time& t) const {
  return t >= origin_ && (t - origin_).value() % period_.value() == 0;
}

void GatedClock::demand(bool on) {
  if (!on) {
    if (demand_ == 0) {
      SC_REPORT_ERROR(kMsg, (std::string("clock '") + name() + "': demand released more often than raised").c_str());
      return;
    }
    --demand_;  // the clock stops at its next posedge time if nobody demands it then
    return;
  }
  if (demand_++ == 0 && !running_) restart();
}

void GatedClock::restart() {
  running_ = true;
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  const bool in_process = sc_core::sc_get_status() == sc_core::SC_RUNNING;
  if (in_process && on_grid(now) && sc_core::sc_delta_count_at_current_time() == 0) {
    // A free-running clock's posedge process for `now` runs in the first evaluation
    // phase at this time (the timed phase; at time 0 the initialisation phase), so a
    // process demanding in that phase (a timed wake on the grid, or one running after
    // this clock's process decided not to toggle) would still see the edge.
    if (now != stop_time_) ++restarts_;  // else stopped and demanded in one phase: no gap
    posedge_time_.notify();  // immediate: the posedge process runs in this phase
    return;
  }
  ++restarts_;
  // Otherwise the edge at `now` (if any) is past: the first grid posedge strictly later.
  const sc_dt::uint64 p = period_.value();
  const sc_dt::uint64 k = now < origin_ ? 0 : (now - origin_).value() / p + 1;
  posedge_time_.notify(origin_ + sc_core::sc_time::from_value(k * p) - now);
}

void GatedClock::model_level() const {
  if (level_modelled_) return;
  level_modelled_ = true;
  auto& self = const_cast<GatedClock&>(*this);  // the observers are const interface calls
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  const sc_core::sc_time negedge = last_posedge_ + high_;
  if (running_ && posedges_ > 0 && now <= negedge && sc_core::sc_get_status() == sc_core::SC_RUNNING) {
    // In the high phase of a cycle (or at the posedge, before its update): that cycle's
    // negedge is still to come; it schedules the next posedge, which was scheduled
    // directly.
    self.posedge_time_.cancel();
    self.negedge_time_.notify(negedge - now);  // zero: one delta late, at the negedge time itself
    return;
  }
  // Past the negedge time (or stopped, or not simulating yet): the level is low now.
  self.m_cur_val = false;
  self.m_new_val = false;
}

const bool& GatedClock::read() const {
  model_level();
  return sc_core::sc_signal<bool>::read();
}

bool GatedClock::negedge() const {
  model_level();
  return sc_core::sc_signal<bool>::negedge();
}

const sc_core::sc_event& GatedClock::negedge_event() const {
  model_level();
  return sc_core::sc_signal<bool>::negedge_event();
}

const sc_core::sc_event& GatedClock::value_changed_event() const {
  model_level();
  return sc_core::sc_signal<bool>::value_changed_event();
}

const sc_core::sc_event& GatedClock::default_event() const {
  model_level();
  return sc_core::sc_signal<bool>::default_event();
}

std::uint64_t GatedClock::free_running_posedges() const {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  if (now < origin_) return 0;
  return (now - origin_).value() / period_.value() + 1;
}

void GatedClock::write(const bool& /*value*/) {
  SC_REPORT_ERROR(kMsg, (std::string("clock '") + name() + "' is driven by itself only").c_str());
}

void GatedClock::register_port(sc_core::sc_port_base& port, const char* if_typename) {
  if (std::string(if_typename) == typeid(sc_core::sc_signal_inout_if<bool>).name()) {
    SC_REPORT_ERROR(kMsg, (std::string("clock '") + name() + "' bound to an output port").c_str());
  }
  sc_core::sc_signal<bool>::register_port(port, if_typename);
}

sc_core::sc_time clock_period(const sc_core::sc_in<bool>& clk) {
  const sc_core::sc_interface* ifc = clk.get_interface();
  if (const auto* c = dynamic_cast<const sc_core::sc_clock*>(ifc)) return c->period();
  if (const auto* g = dynamic_cast<const GatedClock*>(ifc)) return g->period();
  return sc_core::SC_ZERO_TIME;
}

GatedClock* gated_clock(const sc_core::sc_in<bool>& clk) {
  // The port only reads the channel; asking it for edges does not write it.
  return const_cast<GatedClock*>(dynamic_cast<const GatedClock*>(clk.get_interface()));
}

void ClockDemand::attach(const sc_core::sc_in<bool>& clk, bool on) {
  if (clock_ != nullptr && on_) clock_->demand(false);
  clock_ = gated_clock(clk);
  on_ = false;
  set(on);
}

}  // namespace uwme::rtl
