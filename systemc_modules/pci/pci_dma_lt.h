#pragma once
// Loosely-timed (TLM-2.0) view of the board's PCI bus-master DMA (thesis 6.3.4; RTL view
// in pci_dma.h) as a b_transport target on the board side: a transaction is one DMA
// block between the board and host RAM. The payload's address is the host byte address;
// TLM_WRITE_COMMAND moves the payload's bytes up into host RAM (pairs, current image),
// TLM_READ_COMMAND fills it from host RAM (prediction, reference image). The annotated
// time is the RTL's burst protocol in closed form (reference_model/timing.h
// pci_block_clocks: one clock for the registered start, then per burst of at most
// burst_bytes its data phases and 4 clocks of arbitration, address and turnaround),
// exact as long as the board keeps the DMA's FIFO fed (the RTL's wait_clocks() = 0).
#include <cstdint>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "systemc_modules/pci/pci_dma.h"

namespace uwme::tlmv {

class PciDmaLt : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<PciDmaLt> socket{"socket"};

  PciDmaLt(const sc_core::sc_module_name& name, const rtl::PciParams& params);

  std::vector<std::uint8_t>& host() { return host_; }  // the host RAM the DMA reads and writes
  std::uint64_t block_clocks(std::size_t bytes) const;  // PCI clocks of one block
  sc_core::sc_time clock_period() const { return period_; }
  std::uint64_t transfers() const { return transfers_; }
  std::uint64_t bytes_moved() const { return bytes_; }

 private:
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);

  rtl::PciParams params_;
  sc_core::sc_time period_;
  std::vector<std::uint8_t> host_;
  std::uint64_t transfers_ = 0, bytes_ = 0;
};

}  // namespace uwme::tlmv
