#include "systemc_modules/pci/pci_dma_lt.h"

#include <cmath>
#include <cstring>

#include "reference_model/timing.h"

namespace uwme::tlmv {

PciDmaLt::PciDmaLt(const sc_core::sc_module_name& name, const rtl::PciParams& params)
    : sc_core::sc_module(name),
      params_(params),
      period_(sc_core::sc_time(1.0 / params.clock_hz, sc_core::SC_SEC)),
      host_(params.host_bytes, 0) {
  socket.register_b_transport(this, &PciDmaLt::b_transport);
}

std::uint64_t PciDmaLt::block_clocks(std::size_t bytes) const {
  // The RTL's per-burst overhead is its arbitration, address and turnaround clocks.
  static_assert(timing::kPciBurstOverheadClocks == 4, "pci_dma.h: 2 + 1 + 1 clocks per burst");
  return static_cast<std::uint64_t>(std::llround(timing::pci_block_clocks(
      static_cast<std::int64_t>(bytes), static_cast<double>(params_.bytes_per_clock), params_.burst_bytes)));
}

void PciDmaLt::b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  const std::uint64_t addr = trans.get_address();
  const std::size_t len = trans.get_data_length();
  if (addr + len > host_.size()) {
    trans.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  if (trans.is_write()) std::memcpy(host_.data() + addr, trans.get_data_ptr(), len);
  else if (trans.is_read()) std::memcpy(trans.get_data_ptr(), host_.data() + addr, len);
  else {
    trans.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
    return;
  }
  ++transfers_;
  bytes_ += len;
  delay += period_ * static_cast<double>(block_clocks(len));
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace uwme::tlmv
