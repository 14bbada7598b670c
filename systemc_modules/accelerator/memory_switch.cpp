#include "systemc_modules/accelerator/memory_switch.h"

#include <stdexcept>

namespace uwme::rtl {

MemorySwitch::MemorySwitch(const sc_core::sc_module_name& name, int masters, int slaves, std::vector<bool> sink)
    : sc_core::sc_module(name),
      m_req_i("m_req_i", masters), m_we_i("m_we_i", masters),
      m_addr_i("m_addr_i", masters), m_wdata_i("m_wdata_i", masters), m_burst_i("m_burst_i", masters),
      m_ack_o("m_ack_o", masters), m_rvalid_o("m_rvalid_o", masters), m_rdata_o("m_rdata_o", masters),
      s_req_o("s_req_o", slaves), s_we_o("s_we_o", slaves),
      s_addr_o("s_addr_o", slaves), s_wdata_o("s_wdata_o", slaves), s_burst_o("s_burst_o", slaves),
      s_ack_i("s_ack_i", slaves), s_rvalid_i("s_rvalid_i", slaves), s_rdata_i("s_rdata_i", slaves),
      sel_i("sel_i", slaves),
      masters_(masters), slaves_(slaves), sink_(std::move(sink)) {
  if (masters < 1 || slaves < 1 || static_cast<int>(sink_.size()) != masters)
    throw std::invalid_argument("MemorySwitch: one sink flag per master, at least one master and one slave");
  SC_METHOD(route);
  for (int m = 0; m < masters; ++m) sensitive << m_req_i[m] << m_we_i[m] << m_addr_i[m] << m_wdata_i[m] << m_burst_i[m];
  for (int s = 0; s < slaves; ++s) sensitive << s_ack_i[s] << s_rvalid_i[s] << s_rdata_i[s] << sel_i[s];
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
      if (sel_changed) s_req_o[s].write(false);
      continue;
    }
    if (sel_changed || m_req_i[m].event() || m_we_i[m].event() || m_addr_i[m].event() || m_wdata_i[m].event() ||
        m_burst_i[m].event()) {
      s_req_o[s].write(m_req_i[m].read());
      s_we_o[s].write(m_we_i[m].read());
      s_addr_o[s].write(m_addr_i[m].read());
      s_wdata_o[s].write(m_wdata_i[m].read());
      s_burst_o[s].write(m_burst_i[m].read());
    }
  }
  for (int m = 0; m < masters_; ++m) {
    const int s = served_by[static_cast<std::size_t>(m)];
    if (s >= 0) {
      if (sel_changed || s_ack_i[s].event() || s_rvalid_i[s].event() || s_rdata_i[s].event()) {
        m_ack_o[m].write(s_ack_i[s].read());
        m_rvalid_o[m].write(s_rvalid_i[s].read());
        m_rdata_o[m].write(s_rdata_i[s].read());
      }
    } else {
      if (sel_changed) {
        m_ack_o[m].write(sink_[static_cast<std::size_t>(m)]);
        m_rvalid_o[m].write(false);
      }
      if (sink_[static_cast<std::size_t>(m)] && m_req_i[m].read() && m_req_i[m].event()) ++dropped_;
    }
  }
}

}  // namespace uwme::rtl
