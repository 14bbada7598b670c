#define SC_INCLUDE_DYNAMIC_PROCESSES  // sc_spawn: one method per path
#include "systemc_modules/accelerator/memory_switch.h"

#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace uwme::rtl {

MemorySwitch::MemorySwitch(const sc_core::sc_module_name& name, int masters, int slaves, std::vector<bool> sink)
    : sc_core::sc_module(name),
      masters_side("m_", masters),
      slaves_side("s_", slaves),
      sel_i("sel_i", slaves),
      masters_(masters), slaves_(slaves), sink_(std::move(sink)) {
  if (masters < 1 || slaves < 1 || static_cast<int>(sink_.size()) != masters)
    throw std::invalid_argument("MemorySwitch: one sink flag per master, at least one master and one slave");
  SC_METHOD(select);
  for (int s = 0; s < slaves; ++s) sensitive << sel_i[s];
  dont_initialize();
  // The path methods, statically sensitive to their source's lines and to reselect_.
  // Like the selection they do not run at initialisation: every line starts at 0 on
  // both sides.
  auto spawn_path = [this](const std::string& name, std::initializer_list<sc_core::sc_port_base*> lines,
                           std::function<void()> path) {
    sc_core::sc_spawn_options opt;
    opt.spawn_method();
    opt.dont_initialize();
    for (sc_core::sc_port_base* line : lines) opt.set_sensitivity(line);
    opt.set_sensitivity(&reselect_);
    sc_core::sc_spawn(std::move(path), name.c_str(), &opt);
  };
  for (int m = 0; m < masters; ++m)
    spawn_path("forward_" + std::to_string(m),
               {&masters_side.req[m], &masters_side.we[m], &masters_side.addr[m], &masters_side.wdata[m],
                &masters_side.burst[m]},
               [this, m] { forward(m); });
  for (int s = 0; s < slaves; ++s)
    spawn_path("backward_" + std::to_string(s), {&slaves_side.ack[s], &slaves_side.rvalid[s], &slaves_side.rdata[s]},
               [this, s] { backward(s); });
  for (int m = 0; m < masters; ++m) {
    if (!sink_[static_cast<std::size_t>(m)]) continue;
    sc_core::sc_spawn_options drop;
    drop.spawn_method();
    drop.dont_initialize();
    drop.set_sensitivity(&masters_side.req[m].pos());
    sc_core::sc_spawn([this, m] { count_drop(m); }, ("count_drop_" + std::to_string(m)).c_str(), &drop);
  }
}

void MemorySwitch::start_of_simulation() { check_selection(); }

int MemorySwitch::served_by(int m) const {
  // Read from sel_i itself (not a copy kept by select()): a path method may run in the
  // delta in which the selection changes, before or after select().
  for (int s = 0; s < slaves_; ++s)
    if (sel_i[s].read() == static_cast<std::uint32_t>(m)) return s;
  return -1;
}

void MemorySwitch::check_selection() const {
  std::vector<bool> served(static_cast<std::size_t>(masters_), false);
  for (int s = 0; s < slaves_; ++s) {
    const std::uint32_t m = sel_i[s].read();
    if (m >= static_cast<std::uint32_t>(masters_)) continue;
    if (served[m]) SC_REPORT_ERROR("uwme/rtl/memory_switch", "two memories selected for one master");
    served[m] = true;
  }
}

void MemorySwitch::select() {
  // The paths that lose their source: an unselected controller's req low, an unserved
  // master's ack to its sink value. The paths with a (new) source are rewritten by their
  // methods in this delta (reselect_, immediate).
  check_selection();
  for (int s = 0; s < slaves_; ++s)
    if (sel_i[s].read() >= static_cast<std::uint32_t>(masters_)) slaves_side.req[s].write(false);
  for (int m = 0; m < masters_; ++m) {
    if (served_by(m) >= 0) continue;
    masters_side.ack[m].write(sink_[static_cast<std::size_t>(m)]);
    masters_side.rvalid[m].write(false);
  }
  reselect_.notify();
}

// Master m's request lines to the controller serving it (if any).
void MemorySwitch::forward(int m) {
  const int s = served_by(m);
  if (s < 0) return;
  slaves_side.req[s].write(masters_side.req[m].read());
  slaves_side.we[s].write(masters_side.we[m].read());
  slaves_side.addr[s].write(masters_side.addr[m].read());
  slaves_side.wdata[s].write(masters_side.wdata[m].read());
  slaves_side.burst[s].write(masters_side.burst[m].read());
}

// Controller s's response lines to the master it serves (if any).
void MemorySwitch::backward(int s) {
  const std::uint32_t m = sel_i[s].read();
  if (m >= static_cast<std::uint32_t>(masters_)) return;
  masters_side.ack[m].write(slaves_side.ack[s].read());
  masters_side.rvalid[m].write(slaves_side.rvalid[s].read());
  masters_side.rdata[m].write(slaves_side.rdata[s].read());
}

void MemorySwitch::count_drop(int m) {
  if (served_by(m) < 0) ++dropped_;
}

}  // namespace uwme::rtl
