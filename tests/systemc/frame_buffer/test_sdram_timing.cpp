// SDRAM channel timing (systemc_modules/frame_buffer/sdram.h), measured by a master on
// the controller interface: row hit = CL, closed bank = tRCD + CL, row conflict =
// tRP + tRCD + CL, tRAS honoured, bursts one word per clock after the first, refresh
// every tREFI stalls a request by tRFC (tRP + tRFC when banks are open: precharge-
// all, then the refresh), written data read back, counters matching the access pattern.
// Expected values from the SdramParams defaults (PC133 CL3 at 133.33 MHz).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "systemc_modules/frame_buffer/sdram.h"
#include "tests/systemc/frame_buffer/sdram_master.h"

namespace {

using uwme::rtl::Sdram;
using uwme::rtl::SdramParams;
using uwme::rtl::test::SdramOp;

SdramOp read(std::uint32_t addr, std::uint32_t len, std::uint64_t not_before) {
  SdramOp op;
  op.addr = addr;
  op.len = len;
  op.not_before = not_before;
  return op;
}

TEST(SdramTiming, LatenciesBurstsRefreshAndCounters) {
  const SdramParams p;
  uwme::rtl::test::SdramRig<Sdram, SdramParams> rig(p);
  Sdram& m = rig.mem;
  const std::uint64_t cl = p.cas_latency, rcd = p.t_rcd, rp = p.t_rp, ras = p.t_ras, rfc = p.t_rfc;
  const std::uint64_t refi = p.t_refi;

  // The mapping of the header: 8 column bits, 2 bank bits, 12 row bits.
  const auto d = m.decode(0b0101'10'00000011u);
  EXPECT_EQ(d.col, 3u);
  EXPECT_EQ(d.bank, 2u);
  EXPECT_EQ(d.row, 5u);
  EXPECT_EQ(m.encode(2, 5, 3), 0b0101'10'00000011u);
  EXPECT_EQ(m.words(), 1u << 22);  // 16 MB
  EXPECT_EQ(uwme::rtl::pixel_address(1000, 7, 3, 420), 1000u + 3u * 420u + 7u);  // eq. 6.11

  auto& ops = rig.master.ops;
  SdramOp w;  // 0: write 8 words into bank 0 row 0 (closed bank)
  w.write = true;
  w.addr = m.encode(0, 0, 0);
  w.len = 8;
  for (std::uint32_t i = 0; i < 8; ++i) w.data.push_back(0xA5000000u + i * 0x010203u);
  w.not_before = 10;
  ops.push_back(w);
  ops.push_back(read(m.encode(0, 0, 0), 1, 40));   // 1: row hit
  ops.push_back(read(m.encode(0, 0, 0), 8, 60));   // 2: row hit, burst of 8
  ops.push_back(read(m.encode(0, 1, 0), 1, 80));   // 3: row conflict in bank 0
  ops.push_back(read(m.encode(1, 0, 5), 1, 100));  // 4: closed bank 1
  ops.push_back(read(m.encode(0, 1, 3), 1, 120));  // 5: row hit (row 1 now open)
  ops.push_back(read(m.encode(2, 0, 0), 1, 140));  // 6: closed bank 2, then at once
  ops.push_back(read(m.encode(2, 1, 0), 1, 0));    // 7: a conflict in bank 2: waits for tRAS
  ops.push_back(read(m.encode(3, 0, 0), 1, refi)); // 8: seen exactly when refresh is due
  ops.push_back(read(m.encode(0, 0, 0), 8, 3 * refi + 500));  // 9: after 3 more refreshes
  ops.insert(ops.end() - 1, read(m.encode(1, 2, 0), 1, 3 * refi));  // 10 (played before 9):
  // seen when the third refresh is due, all banks closed since the second
  const std::uint64_t run = 5000;
  // The ports traced under their hierarchical names.
  const std::string vcd = ::testing::TempDir() + "uwme_sdram_timing";
  sc_core::sc_trace_file* tf = sc_core::sc_create_vcd_trace_file(vcd.c_str());
  m.trace(tf);
  sc_core::sc_start(sc_core::sc_time(7.5 * run, sc_core::SC_NS));
  sc_core::sc_close_vcd_trace_file(tf);
  ASSERT_TRUE(rig.master.finished());
  EXPECT_EQ(rig.master.unexpected_rvalid, 0);
  {
    std::ifstream in(vcd + ".vcd");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("rvalid_o"), std::string::npos);
    EXPECT_NE(text.find("$scope module sdram"), std::string::npos);
    std::remove((vcd + ".vcd").c_str());
  }

  // 0: the first word is taken at once, the bank opens (tRCD), then one word per clock.
  EXPECT_EQ(ops[0].accept_edge, 10u);
  EXPECT_EQ(ops[0].last_accept_edge - ops[0].accept_edge, 7 + rcd);
  // 1: row hit: CL.
  ASSERT_EQ(ops[1].data_edges.size(), 1u);
  EXPECT_EQ(ops[1].accept_edge, ops[1].req_edge);
  EXPECT_EQ(ops[1].data_edges[0] - ops[1].accept_edge, cl);
  EXPECT_EQ(ops[1].rdata[0], w.data[0]);
  // 2: burst: CL, then one word per clock.
  ASSERT_EQ(ops[2].data_edges.size(), 8u);
  EXPECT_EQ(ops[2].data_edges[0] - ops[2].accept_edge, cl);
  for (int i = 1; i < 8; ++i) EXPECT_EQ(ops[2].data_edges[i] - ops[2].data_edges[i - 1], 1u);
  EXPECT_EQ(ops[2].rdata, w.data);
  // 3: conflict: tRP + tRCD + CL.
  EXPECT_EQ(ops[3].data_edges[0] - ops[3].accept_edge, rp + rcd + cl);
  // 4: closed bank: tRCD + CL.
  EXPECT_EQ(ops[4].data_edges[0] - ops[4].accept_edge, rcd + cl);
  // 5: hit.
  EXPECT_EQ(ops[5].data_edges[0] - ops[5].accept_edge, cl);
  // 6/7: ACT at 140; 7 is requested at 141, accepted once 6's READ is out (140 + tRCD + 1);
  // its PRECHARGE waits for ACT + tRAS, then tRP + tRCD + CL.
  EXPECT_EQ(ops[6].data_edges[0] - ops[6].accept_edge, rcd + cl);
  EXPECT_EQ(ops[7].req_edge, 141u);
  EXPECT_EQ(ops[7].accept_edge, 140u + rcd + 1);
  EXPECT_EQ(ops[7].data_edges[0], 140u + ras + rp + rcd + cl);
  // 8: refresh due at tREFI with banks 0..2 open: PRECHARGE ALL, tRP, AUTO REFRESH, tRFC;
  // the request waits tRP + tRFC, then opens bank 3 (tRCD + CL).
  EXPECT_EQ(ops[8].req_edge, refi);
  EXPECT_EQ(ops[8].accept_edge - ops[8].req_edge, rp + rfc);
  EXPECT_EQ(ops[8].data_edges[0] - ops[8].req_edge, rp + rfc + rcd + cl);
  // 10 (ops[9]): refresh with every bank closed: the request waits exactly tRFC.
  EXPECT_EQ(ops[9].req_edge, 3 * refi);
  EXPECT_EQ(ops[9].accept_edge - ops[9].req_edge, rfc);
  EXPECT_EQ(ops[9].data_edges[0] - ops[9].req_edge, rfc + rcd + cl);
  // 9 (ops[10]): the refreshes closed every row; the data survive.
  EXPECT_EQ(ops[10].data_edges[0] - ops[10].accept_edge, rcd + cl);
  EXPECT_EQ(ops[10].rdata, w.data);

  // Counters.
  EXPECT_EQ(m.cycle(), run);
  EXPECT_LT(m.activations(), run / 4) << "the idle controller ran on every clock";
  std::printf("%llu process activations in %llu clocks\n", static_cast<unsigned long long>(m.activations()),
              static_cast<unsigned long long>(run));
  EXPECT_EQ(m.requests(), 11u);
  EXPECT_EQ(m.write_words(), 8u);
  EXPECT_EQ(m.read_words(), 1u + 8u + 1u + 1u + 1u + 1u + 1u + 1u + 1u + 8u);
  EXPECT_EQ(m.row_hits(), 3u);     // 1, 2, 5
  EXPECT_EQ(m.row_misses(), 2u);   // 3, 7
  EXPECT_EQ(m.row_empties(), 6u);  // 0, 4, 6, 8, 10, 9
  EXPECT_EQ(m.refreshes(), run / refi);  // at tREFI, 2 tREFI, ...: 4 in 5000 clocks
  EXPECT_EQ(m.refresh_collisions(), 2u);
  EXPECT_EQ(m.stall_cycles(), rcd + 3u + (rp + rfc) + rfc);  // write bank open, 7 behind 6, refreshes
}

}  // namespace
