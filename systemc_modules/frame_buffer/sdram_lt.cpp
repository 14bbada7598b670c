#include "systemc_modules/frame_buffer/sdram_lt.h"

#include <algorithm>
#include <cstring>
#include <new>

namespace uwme::tlmv {

SdramLt::SdramLt(const sc_core::sc_module_name& name, const rtl::SdramParams& params, std::size_t bytes)
    : sc_core::sc_module(name),
      params_(params),
      period_(sc_core::sc_time(1.0 / params.clock_hz, sc_core::SC_SEC)),
      size_((bytes + 3) & ~std::size_t{3}),
      open_row_(std::size_t{1} << params.banks_bits, -1) {
  data_.reset(static_cast<std::uint8_t*>(std::calloc(size_ == 0 ? 1 : size_, 1)));
  if (!data_) throw std::bad_alloc();
  socket.register_b_transport(this, &SdramLt::b_transport);
  socket.register_get_direct_mem_ptr(this, &SdramLt::get_direct_mem_ptr);
  socket.register_transport_dbg(this, &SdramLt::transport_dbg);
}

std::uint64_t SdramLt::access_clocks(std::uint64_t addr, std::size_t bytes, bool write) {
  if (bytes == 0) return 0;
  ++requests_;
  const std::uint64_t first = addr >> 2, last = (addr + bytes - 1) >> 2;
  const std::uint64_t cols = std::uint64_t{1} << params_.col_bits;
  const std::uint64_t bank_mask = (std::uint64_t{1} << params_.banks_bits) - 1;
  std::uint64_t clocks = 0;
  bool first_read = !write;
  for (std::uint64_t w = first; w <= last;) {
    // One burst: up to max_burst words, not across the end of the row.
    const std::uint64_t row_end = (w / cols + 1) * cols;
    const std::uint64_t n = std::min<std::uint64_t>({last + 1 - w, static_cast<std::uint64_t>(params_.max_burst),
                                                     row_end - w});
    const std::uint64_t bank = (w >> params_.col_bits) & bank_mask;
    const auto row = static_cast<std::int64_t>(w >> (params_.col_bits + params_.banks_bits));
    std::int64_t& open = open_row_[bank];
    if (open == row) {
      ++row_hits_;
    } else {
      if (open < 0) ++row_empties_;
      else {
        ++row_misses_;
        clocks += static_cast<std::uint64_t>(params_.t_rp);
      }
      clocks += static_cast<std::uint64_t>(params_.t_rcd);
      open = row;
    }
    if (first_read) clocks += static_cast<std::uint64_t>(params_.cas_latency);
    first_read = false;
    clocks += n;
    (write ? words_written_ : words_read_) += n;
    w += n;
  }
  return clocks;
}

void SdramLt::b_transport(int /*master*/, tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  const std::uint64_t addr = trans.get_address();
  const std::size_t len = trans.get_data_length();
  if (trans.get_byte_enable_ptr() != nullptr || trans.get_streaming_width() < len) {
    trans.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    return;
  }
  if (addr + len > size_) {
    trans.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  const bool write = trans.is_write();
  if (!write && !trans.is_read()) {
    trans.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
    return;
  }
  if (write) std::memcpy(data_.get() + addr, trans.get_data_ptr(), len);
  else std::memcpy(trans.get_data_ptr(), data_.get() + addr, len);
  delay += period_ * static_cast<double>(access_clocks(addr, len, write));
  trans.set_dmi_allowed(true);
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

bool SdramLt::get_direct_mem_ptr(int /*master*/, tlm::tlm_generic_payload& /*trans*/, tlm::tlm_dmi& dmi) {
  dmi.set_dmi_ptr(data_.get());
  dmi.set_start_address(0);
  dmi.set_end_address(size_ - 1);
  dmi.allow_read_write();
  // Streaming a row: one 4-byte word per clock (the initiator annotates row changes).
  dmi.set_read_latency(period_ / 4.0);
  dmi.set_write_latency(period_ / 4.0);
  return true;
}

unsigned int SdramLt::transport_dbg(int /*master*/, tlm::tlm_generic_payload& trans) {
  const std::uint64_t addr = trans.get_address();
  if (addr >= size_) return 0;
  const std::size_t len = std::min<std::size_t>(trans.get_data_length(), size_ - addr);
  if (trans.is_write()) std::memcpy(data_.get() + addr, trans.get_data_ptr(), len);
  else std::memcpy(trans.get_data_ptr(), data_.get() + addr, len);
  return static_cast<unsigned int>(len);
}

}  // namespace uwme::tlmv
