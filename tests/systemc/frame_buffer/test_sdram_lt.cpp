// The loosely-timed SDRAM (systemc_modules/frame_buffer/sdram_lt.h) against the RTL
// controller (sdram.h) it annotates: the same isolated accesses (refresh off, far enough
// apart that tRAS never holds a precharge) cost the same number of memory clocks in both
// views — row hits, accesses to a closed bank and row conflicts, single words and
// bursts, reads and writes — and open the same rows (hit / empty / miss counters).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "systemc_modules/frame_buffer/sdram.h"
#include "systemc_modules/frame_buffer/sdram_lt.h"
#include "tests/systemc/frame_buffer/sdram_master.h"

#include <tlm_utils/simple_initiator_socket.h>

namespace {

using uwme::rtl::Sdram;
using uwme::rtl::SdramParams;
using uwme::rtl::test::SdramOp;

// Memory clocks of an access in the RTL as the LT view counts them: reads from the
// request to the last data word, writes from the request to the last word taken
// (inclusive both ways).
std::uint64_t rtl_clocks(const SdramOp& op) {
  const std::uint64_t last = op.write ? op.last_accept_edge : op.data_edges.back();
  return last - op.req_edge + 1;
}

// An initiator for the LT memories (a target socket must be bound to elaborate).
struct Probe : sc_core::sc_module {
  tlm_utils::simple_initiator_socket<Probe> socket{"socket"};
  explicit Probe(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {}
};

// Bytes written by b_transport are read back through DMI and by b_transport; an access
// beyond the memory is an address error.
void check_bytes(Probe& probe) {
  std::vector<std::uint8_t> line(420);
  for (std::size_t i = 0; i < line.size(); ++i) line[i] = static_cast<std::uint8_t>(i * 7);
  tlm::tlm_generic_payload t;
  sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
  t.set_command(tlm::TLM_WRITE_COMMAND);
  t.set_address(421);
  t.set_data_ptr(line.data());
  t.set_data_length(static_cast<unsigned int>(line.size()));
  t.set_streaming_width(static_cast<unsigned int>(line.size()));
  probe.socket->b_transport(t, delay);
  ASSERT_EQ(t.get_response_status(), tlm::TLM_OK_RESPONSE);
  EXPECT_GT(delay, sc_core::SC_ZERO_TIME);
  tlm::tlm_dmi dmi;
  ASSERT_TRUE(probe.socket->get_direct_mem_ptr(t, dmi));
  EXPECT_EQ(std::memcmp(dmi.get_dmi_ptr() + 421, line.data(), line.size()), 0);
  std::vector<std::uint8_t> back(line.size());
  t.set_command(tlm::TLM_READ_COMMAND);
  t.set_data_ptr(back.data());
  probe.socket->b_transport(t, delay);
  EXPECT_EQ(back, line);
  t.set_address(4000);  // beyond the memory
  probe.socket->b_transport(t, delay);
  EXPECT_EQ(t.get_response_status(), tlm::TLM_ADDRESS_ERROR_RESPONSE);
}

TEST(SdramLt, AccessTimesAndRowStateEqualTheRtlControllerAndBytesRoundTrip) {
  SdramParams p;
  p.refresh_enabled = false;
  uwme::rtl::test::SdramRig<Sdram, SdramParams> rig(p);
  uwme::tlmv::SdramLt lt("sdram_lt", p, std::size_t{1} << 22);
  uwme::tlmv::SdramLt small("sdram_bytes", p, 4096);
  Probe probe("probe"), probe_small("probe_small");
  probe.socket.bind(lt.socket);
  probe_small.socket.bind(small.socket);
  Sdram& m = rig.mem;
  struct Access {
    bool write;
    std::uint32_t bank, row, col, len;
  };
  const Access accesses[] = {
      {true, 0, 0, 0, 8},   // closed bank, burst write
      {false, 0, 0, 0, 1},  // row hit
      {false, 0, 0, 4, 8},  // row hit, burst
      {false, 0, 1, 0, 1},  // row conflict
      {false, 1, 0, 5, 1},  // closed bank 1
      {false, 0, 1, 3, 8},  // hit in the row now open
      {true, 1, 0, 9, 4},   // write, row hit
      {true, 1, 7, 0, 8},   // write, row conflict
      {false, 2, 3, 100, 6},
      {false, 2, 4, 100, 6},
  };
  std::uint64_t at = 10;
  for (const Access& a : accesses) {
    SdramOp op;
    op.write = a.write;
    op.addr = m.encode(a.bank, a.row, a.col);
    op.len = a.len;
    for (std::uint32_t i = 0; i < a.len; ++i) op.data.push_back(0x01020304u * (i + 1));
    op.not_before = at;
    at += 60;
    rig.master.ops.push_back(op);
  }
  sc_core::sc_start(sc_core::sc_time(7.5 * static_cast<double>(at + 60), sc_core::SC_NS));
  ASSERT_TRUE(rig.master.finished());
  for (std::size_t i = 0; i < rig.master.ops.size(); ++i) {
    const SdramOp& op = rig.master.ops[i];
    const std::uint64_t lt_clocks = lt.access_clocks(std::uint64_t{op.addr} * 4, op.len * 4u, op.write);
    EXPECT_EQ(lt_clocks, rtl_clocks(op)) << "access " << i;
  }
  EXPECT_EQ(lt.row_hits(), m.row_hits());
  EXPECT_EQ(lt.row_misses(), m.row_misses());
  EXPECT_EQ(lt.row_empties(), m.row_empties());
  check_bytes(probe_small);
}

}  // namespace
