// Memory switch: connects the masters of the board (frame grabber ports, address
// generator, image uploader, reference loader) to the SDRAM channels (thesis fig. 6.1:
// the multiplexers in front of the external memories). Each SDRAM (slave) is given to
// one master at a time by the board controller (sel_i[s] = master index); the
// controller changes a selection only while the masters concerned are idle (no burst
// in flight), so the switch needs no arbitration and adds no clock of latency: it is
// combinational (a delta cycle, not a clock): one method per source -- per master its
// request lines to the controller serving it, per controller its response lines to the
// master it serves -- so that an activation touches one path (the ~40 lines changing
// one at a time), and one method for the selection.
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
  void start_of_simulation() override;
  void select();           // sel_i changed: paths without a source released, the others rerun
  void check_selection() const;
  void forward(int m);     // master m's request lines -> the controller serving it
  void backward(int s);    // controller s's response lines -> the master it serves
  void count_drop(int m);  // a sink master's request rising while no controller serves it
  int served_by(int m) const;  // the slave whose sel_i is m, -1 none

  int masters_, slaves_;
  std::vector<bool> sink_;
  std::uint64_t dropped_ = 0;
  sc_core::sc_event reselect_;  // notified (immediate) by select(): every path method reruns
};

}  // namespace uwme::rtl
