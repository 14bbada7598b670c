#define SC_INCLUDE_DYNAMIC_PROCESSES  // sc_spawn: the sink masters' drop counters
#include "systemc_modules/accelerator/memory_switch.h"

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
  for (int m = 0; m < masters; ++m) {
    if (!sink_[static_cast<std::size_t>(m)]) continue;
    sc_core::sc_spawn_options drop;
    drop.spawn_method();
    drop.dont_initialize();
    drop.set_sensitivity(&masters_side.req[m].pos());
    sc_core::sc_spawn([this, m] { count_drop(m); }, ("count_drop_" + std::to_string(m)).c_str(), &drop);
  }
}

namespace {
template <class T, class Port>
SdramBusSignal<T>* bus_line(Port& port) {
  auto* line = dynamic_cast<SdramBusSignal<T>*>(port.get_interface());
  if (line == nullptr)
    SC_REPORT_ERROR("uwme/rtl/memory_switch",
                    (std::string(port.name()) + ": not bound to an SdramBusSignal (sdram_bus.h)").c_str());
  return line;
}
}  // namespace

void MemorySwitch::end_of_elaboration() {
  for (int m = 0; m < masters_; ++m)
    master_lines_.push_back({bus_line<bool>(masters_side.req[m]), bus_line<bool>(masters_side.we[m]),
                             bus_line<std::uint32_t>(masters_side.addr[m]),
                             bus_line<std::uint32_t>(masters_side.wdata[m]),
                             bus_line<std::uint32_t>(masters_side.burst[m]), bus_line<bool>(masters_side.ack[m]),
                             bus_line<bool>(masters_side.rvalid[m]), bus_line<std::uint32_t>(masters_side.rdata[m])});
  for (int s = 0; s < slaves_; ++s)
    slave_lines_.push_back({bus_line<bool>(slaves_side.req[s]), bus_line<bool>(slaves_side.we[s]),
                            bus_line<std::uint32_t>(slaves_side.addr[s]), bus_line<std::uint32_t>(slaves_side.wdata[s]),
                            bus_line<std::uint32_t>(slaves_side.burst[s]), bus_line<bool>(slaves_side.ack[s]),
                            bus_line<bool>(slaves_side.rvalid[s]), bus_line<std::uint32_t>(slaves_side.rdata[s])});
}

void MemorySwitch::start_of_simulation() {
  // Every line starts at 0 on both sides: the initial selection connects them without
  // writing anything.
  check_selection();
  connect();
}

int MemorySwitch::served_by(int m) const {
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

void MemorySwitch::connect() {
  // The multiplexers as sel_i has them: master m's request lines followed by the
  // controller serving it, that controller's response lines by master m.
  for (Lines& l : master_lines_) l.follow(nullptr, true);
  for (Lines& l : slave_lines_) l.follow(nullptr, false);
  for (int s = 0; s < slaves_; ++s) {
    const std::uint32_t m = sel_i[s].read();
    if (m >= static_cast<std::uint32_t>(masters_)) continue;
    master_lines_[m].follow(&slave_lines_[static_cast<std::size_t>(s)], true);
    slave_lines_[static_cast<std::size_t>(s)].follow(&master_lines_[m], false);
  }
}

void MemorySwitch::select() {
  // A new selection: the lines that gain a source take its value now (in this delta's
  // update, as a multiplexer's output follows its select input); an unselected
  // controller sees req low, an unserved master ack at its sink value and rvalid low.
  check_selection();
  connect();
  for (int s = 0; s < slaves_; ++s) {
    Lines& l = slave_lines_[static_cast<std::size_t>(s)];
    if (sel_i[s].read() >= static_cast<std::uint32_t>(masters_)) {
      l.req->write(false);
      continue;
    }
    master_lines_[sel_i[s].read()].copy_to_followers(true);
    l.copy_to_followers(false);
  }
  for (int m = 0; m < masters_; ++m) {
    if (served_by(m) >= 0) continue;
    master_lines_[static_cast<std::size_t>(m)].ack->write(sink_[static_cast<std::size_t>(m)]);
    master_lines_[static_cast<std::size_t>(m)].rvalid->write(false);
  }
}

void MemorySwitch::count_drop(int m) {
  if (served_by(m) < 0) ++dropped_;
}

}  // namespace uwme::rtl
