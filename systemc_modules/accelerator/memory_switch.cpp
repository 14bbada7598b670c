#include "systemc_modules/accelerator/memory_switch.h"

#include <stdexcept>

namespace uwme::rtl {

MemorySwitch::MemorySwitch(const sc_core::sc_module_name& name, int masters, int slaves, std::vector<bool> sink)
    : sc_core::sc_module(name),
      masters_side("m_", masters),
      slaves_side("s_", slaves),
      sel_i("sel_i", slaves),
      masters_(masters), slaves_(slaves), sink_(std::move(sink)) {
  if (masters < 1 || slaves < 1 || static_cast<int>(sink_.size()) != masters)
    throw std::invalid_argument("MemorySwitch: one sink flag per master, at least one master and one slave");
  SC_METHOD(route);
  for (int m = 0; m < masters; ++m)
    sensitive << masters_side.req[m] << masters_side.we[m] << masters_side.addr[m] << masters_side.wdata[m]
              << masters_side.burst[m];
  for (int s = 0; s < slaves; ++s)
    sensitive << slaves_side.ack[s] << slaves_side.rvalid[s] << slaves_side.rdata[s] << sel_i[s];
}

void MemorySwitch::route() {
  // Only the paths whose inputs changed in this delta are rewritten (the switch is
  // sensitive to ~40 signals and most activations are one master's request or one
  // SDRAM's read data); a selection change rewrites everything.
  bool sel_changed = false;
  for (int s = 0; s < slaves_; ++s) sel_changed = sel_changed || sel_i[s].event();
  std::vector<int>& served_by = served_by_;
  if (sel_changed || served_by.empty()) {
    served_by.assign(static_cast<std::size_t>(masters_), -1);
    for (int s = 0; s < slaves_; ++s) {
      const std::uint32_t m = sel_i[s].read();
      if (m >= static_cast<std::uint32_t>(masters_)) continue;
      if (served_by[m] >= 0) SC_REPORT_ERROR("uwme/rtl/memory_switch", "two memories selected for one master");
      served_by[m] = s;
    }
  }
  for (int s = 0; s < slaves_; ++s) {
    const std::uint32_t m = sel_i[s].read();
    if (m >= static_cast<std::uint32_t>(masters_)) {
      if (sel_changed) slaves_side.req[s].write(false);
      continue;
    }
    if (sel_changed || masters_side.req[m].event() || masters_side.we[m].event() || masters_side.addr[m].event() ||
        masters_side.wdata[m].event() || masters_side.burst[m].event()) {
      slaves_side.req[s].write(masters_side.req[m].read());
      slaves_side.we[s].write(masters_side.we[m].read());
      slaves_side.addr[s].write(masters_side.addr[m].read());
      slaves_side.wdata[s].write(masters_side.wdata[m].read());
      slaves_side.burst[s].write(masters_side.burst[m].read());
    }
  }
  for (int m = 0; m < masters_; ++m) {
    const int s = served_by[static_cast<std::size_t>(m)];
    if (s >= 0) {
      if (sel_changed || slaves_side.ack[s].event() || slaves_side.rvalid[s].event() || slaves_side.rdata[s].event()) {
        masters_side.ack[m].write(slaves_side.ack[s].read());
        masters_side.rvalid[m].write(slaves_side.rvalid[s].read());
        masters_side.rdata[m].write(slaves_side.rdata[s].read());
      }
    } else {
      if (sel_changed) {
        masters_side.ack[m].write(sink_[static_cast<std::size_t>(m)]);
        masters_side.rvalid[m].write(false);
      }
      if (sink_[static_cast<std::size_t>(m)] && masters_side.req[m].read() && masters_side.req[m].event()) ++dropped_;
    }
  }
}

}  // namespace uwme::rtl
