// Memory switch: connects the masters of the board (frame grabber ports, address
// generator, image uploader, reference loader) to the SDRAM channels (thesis fig. 6.1:
// the multiplexers in front of the external memories). Each SDRAM (slave) is given to
// one master at a time by the board controller (sel_i[s] = master index); the
// controller changes a selection only while the masters concerned are idle (no burst
// in flight), so the switch needs no arbitration and adds no clock of latency: it is
// combinational. Its multiplexers are the bus lines themselves (SdramBusSignal,
// frame_buffer/sdram_bus.h): a master's request lines are followed by the controller
// serving it, the controller's response lines by that master, so a change crosses the
// switch in the update phase in which it is made, with no process run and no delta
// cycle of its own (the ~40 lines carry every word of every SDRAM transfer). One method
// reconnects the lines when the selection changes; the switch's ports must be bound to
// SdramBusSignal lines (SdramBuses).
//
// A master no slave selects sees ack = 0 (it waits), except a "sink" master (the frame
// grabber's ports: video cannot wait), which sees ack = 1 and whose writes are dropped
// (counted): the board controller marks that frame as dropped.
#pragma once

#include <cstdint>
#include <vector>

#include <systemc>

#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/frame_buffer/sdram_bus.h"

namespace uwme::rtl {

class MemorySwitch : public sc_core::sc_module {
 public:
  // Master side (the switch is the memory for them): m_req_i_<m> .. m_rdata_o_<m>.
  SdramSlavePortVector masters_side;
  // Slave side (the switch is the master for the SDRAM controllers): s_req_o_<s> .. s_rdata_i_<s>.
  SdramMasterPortVector slaves_side;
  sc_core::sc_vector<sc_core::sc_in<std::uint32_t>> sel_i;  // per slave: the master it serves

  UWME_SC_HAS_PROCESS(MemorySwitch);
  // sink[m]: master m sees ack = 1 when no slave selects it (its writes are dropped).
  MemorySwitch(const sc_core::sc_module_name& name, int masters, int slaves, std::vector<bool> sink);

  int masters() const { return masters_; }
  int slaves() const { return slaves_; }
  std::uint64_t dropped_transfers() const { return dropped_; }  // sink transfers (counted at request changes)

 private:
  // The lines of one bus, on either side of the switch.
  struct Lines {
    SdramBusSignal<bool>*req, *we;
    SdramBusSignal<std::uint32_t>*addr, *wdata, *burst;
    SdramBusSignal<bool>*ack, *rvalid;
    SdramBusSignal<std::uint32_t>* rdata;
    // f(&Lines::line) for each request line (requests) or each response line.
    template <class F>
    static void for_lines(bool requests, F&& f) {
      if (requests) {
        f(&Lines::req), f(&Lines::we), f(&Lines::addr), f(&Lines::wdata), f(&Lines::burst);
      } else {
        f(&Lines::ack), f(&Lines::rvalid), f(&Lines::rdata);
      }
    }
    // requests: this (a master's) bus's request lines are followed by `other`'s; else
    // this (a controller's) bus's response lines by `other`'s. nullptr: by none.
    void follow(const Lines* other, bool requests) {
      for_lines(requests, [&](auto line) { (this->*line)->set_follower(other ? other->*line : nullptr); });
    }
    // Those lines' followers take their values now (in this delta's update).
    void copy_to_followers(bool requests) const {
      for_lines(requests, [this](auto line) { (this->*line)->copy_to_follower(); });
    }
  };

  void end_of_elaboration() override;
  void start_of_simulation() override;
  void select();           // sel_i changed: the lines reconnected, the new paths' values copied
  void connect();          // the followers as sel_i has them
  void check_selection() const;
  void count_drop(int m);  // a sink master's request rising while no controller serves it
  int served_by(int m) const;  // the slave whose sel_i is m, -1 none

  int masters_, slaves_;
  std::vector<bool> sink_;
  std::vector<Lines> master_lines_, slave_lines_;
  std::uint64_t dropped_ = 0;
};

}  // namespace uwme::rtl
