#pragma once
// Loosely-timed (TLM-2.0) view of one frame-buffer SDRAM (thesis 6.2.6; RTL view in
// sdram.h). A b_transport target holding bytes (pixel address y·W + x, eq. 6.11, the
// RTL's words as 4 little-endian bytes), with the access time annotated from an
// open-row model of the RTL controller, and DMI to the whole array for the blocks that
// read frames directly (address generator, board controller). Several masters reach one
// memory (the frame grabber, the address generator, the board's uploader or loader: the
// RTL's memory switch), each on its own binding of the one target socket.
//
// Timing of one transaction of B bytes at byte address a (memory clock, SdramParams):
//   words  = the 32-bit words touched, split into bursts of at most max_burst words
//            that never cross a row (256 columns);
//   a burst in the row open in its bank: its words (1 per clock), plus CL for the first
//            burst of a read transaction (later reads are pipelined behind it);
//   a burst that opens a row: + t_rcd, and + t_rp when another row was open.
// What it leaves out, and the RTL has: refresh (t_rfc every t_refi; a refresh that
// collides with an access delays it by up to t_rfc + t_rp clocks), bank interleaving of
// two masters through the memory switch, and the controller's request handshake
// (docs/performance.md, "TLM timing").
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/multi_passthrough_target_socket.h>

#include "systemc_modules/frame_buffer/sdram.h"

namespace uwme::tlmv {

class SdramLt : public sc_core::sc_module {
 public:
  tlm_utils::multi_passthrough_target_socket<SdramLt> socket{"socket"};

  // `bytes`: the part of the memory the board uses (allocated zero-filled on first touch).
  SdramLt(const sc_core::sc_module_name& name, const rtl::SdramParams& params, std::size_t bytes);

  // Memory clocks of an access of `bytes` bytes at byte address `addr` (updates the open
  // rows as the access does).
  std::uint64_t access_clocks(std::uint64_t addr, std::size_t bytes, bool write);
  sc_core::sc_time clock_period() const { return period_; }

  std::uint8_t* data() { return data_.get(); }
  std::size_t size() const { return size_; }

  std::uint64_t requests() const { return requests_; }
  std::uint64_t words_read() const { return words_read_; }
  std::uint64_t words_written() const { return words_written_; }
  std::uint64_t row_hits() const { return row_hits_; }
  std::uint64_t row_misses() const { return row_misses_; }
  std::uint64_t row_empties() const { return row_empties_; }

 private:
  struct Free {
    void operator()(std::uint8_t* p) const { std::free(p); }
  };
  // (the first argument: which master's binding; all see the same memory)
  void b_transport(int master, tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  bool get_direct_mem_ptr(int master, tlm::tlm_generic_payload& trans, tlm::tlm_dmi& dmi);
  unsigned int transport_dbg(int master, tlm::tlm_generic_payload& trans);

  rtl::SdramParams params_;
  sc_core::sc_time period_;
  std::unique_ptr<std::uint8_t, Free> data_;
  std::size_t size_ = 0;
  std::vector<std::int64_t> open_row_;  // per bank, -1: precharged
  std::uint64_t requests_ = 0, words_read_ = 0, words_written_ = 0, row_hits_ = 0, row_misses_ = 0,
                row_empties_ = 0;
};

}  // namespace uwme::tlmv
