// Lazy refresh (systemc_modules/frame_buffer/sdram.h, "Idle"): an idle SDRAM that
// sleeps through its refreshes and catches them up when req_i changes, against its
// twin with lazy_refresh = false (wakes for every refresh and runs it on the clock),
// side by side in one elaboration, each pair on its own free-running clock with the
// same master script. Scripts:
//   timing   the requests of test_sdram_timing (hits, misses, tRAS, at a refresh)
//   edges    one request per refresh interval, seen at each offset from 3 edges before
//            to 2 edges after a refresh (due edge R .. R + tRP + tRFC + 2), alternately
//            with a bank left open and with every bank closed, reads and writes
//   random   random reads and writes (bursts 1..8, some crossing into the next row /
//            bank), back to back, short gaps, near refreshes, long idle (many refreshes)
//   dense    the random script with tREFI = 120 (a refresh every few requests)
// Expected: the same (edge, value) trace of rvalid_o and rdata_o (every change) and of
// ack_o at every edge where req_i is 1, the same master log (request, transfer and data
// edges, read data), the same counters and memory; refreshes() and next_refresh_cycle()
// equal at probe times while the lazy twin sleeps; the lazy twin runs far fewer times.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <systemc>

#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/frame_buffer/sdram.h"
#include "tests/systemc/frame_buffer/sdram_master.h"

namespace {

using uwme::rtl::Sdram;
using uwme::rtl::SdramParams;
using uwme::rtl::test::SdramOp;
using Rig = uwme::rtl::test::SdramRig<Sdram, SdramParams>;

const sc_core::sc_time kPeriod(7.5, sc_core::SC_NS);

std::uint64_t edge_at(const sc_core::sc_time& t) { return t.value() / kPeriod.value(); }

using Trace = std::vector<std::pair<std::uint64_t, std::uint64_t>>;  // (edge, value)

// What a master can observe: rvalid_o/rdata_o changes (edge = the last edge at or
// before the change) and ack_o sampled at every edge where req_i is 1.
class Monitor : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"}, req_i{"req_i"}, ack_i{"ack_i"}, rvalid_i{"rvalid_i"};
  sc_core::sc_in<std::uint32_t> rdata_i{"rdata_i"};
  Trace rvalid, rdata, ack_with_req;

  UWME_SC_HAS_PROCESS(Monitor);
  explicit Monitor(const sc_core::sc_module_name& n) : sc_core::sc_module(n) {
    SC_METHOD(on_edge);
    sensitive << clk_i.pos();
    dont_initialize();
    SC_METHOD(on_change);
    sensitive << rvalid_i << rdata_i;
    dont_initialize();
  }

 private:
  void on_edge() {
    if (req_i.read()) ack_with_req.emplace_back(edge_at(sc_core::sc_time_stamp()), ack_i.read());
  }
  void on_change() {
    const std::uint64_t e = edge_at(sc_core::sc_time_stamp());
    if (rvalid_i.event()) rvalid.emplace_back(e, rvalid_i.read());
    if (rdata_i.event()) rdata.emplace_back(e, rdata_i.read());
  }
};

struct Side {
  std::unique_ptr<Rig> rig;
  std::unique_ptr<Monitor> mon;
  Side(const std::string& name, const SdramParams& p)
      : rig(std::make_unique<Rig>(p, name)), mon(std::make_unique<Monitor>((name + "_mon").c_str())) {
    mon->clk_i(rig->clk);
    mon->req_i(rig->bus.req);
    mon->ack_i(rig->bus.ack);
    mon->rvalid_i(rig->bus.rvalid);
    mon->rdata_i(rig->bus.rdata);
  }
};

struct Pair {
  std::string name;
  std::unique_ptr<Side> lazy, clocked;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> probes_lazy, probes_clocked;  // refreshes, next due
};

SdramOp op(bool write, std::uint32_t addr, std::uint32_t len, std::uint64_t not_before, std::mt19937& gen) {
  SdramOp o;
  o.write = write;
  o.addr = addr;
  o.len = len;
  o.not_before = not_before;
  if (write)
    for (std::uint32_t i = 0; i < len; ++i) o.data.push_back(static_cast<std::uint32_t>(gen()));
  return o;
}

// The requests of test_sdram_timing.
std::vector<SdramOp> timing_script(const Sdram& m, const SdramParams& p, std::mt19937& gen) {
  const std::uint64_t refi = p.t_refi;
  std::vector<SdramOp> ops;
  ops.push_back(op(true, m.encode(0, 0, 0), 8, 10, gen));
  ops.push_back(op(false, m.encode(0, 0, 0), 1, 40, gen));
  ops.push_back(op(false, m.encode(0, 0, 0), 8, 60, gen));
  ops.push_back(op(false, m.encode(0, 1, 0), 1, 80, gen));
  ops.push_back(op(false, m.encode(1, 0, 5), 1, 100, gen));
  ops.push_back(op(false, m.encode(0, 1, 3), 1, 120, gen));
  ops.push_back(op(false, m.encode(2, 0, 0), 1, 140, gen));
  ops.push_back(op(false, m.encode(2, 1, 0), 1, 0, gen));
  ops.push_back(op(false, m.encode(3, 0, 0), 1, refi, gen));
  ops.push_back(op(false, m.encode(1, 2, 0), 1, 3 * refi, gen));
  ops.push_back(op(false, m.encode(0, 0, 0), 8, 3 * refi + 500, gen));
  return ops;
}

// One request per refresh interval k, seen at R_k + offset, offsets -3 .. tRP + tRFC + 2;
// before every other one a request opens a bank (left open over the refresh).
std::vector<SdramOp> edges_script(const Sdram& m, const SdramParams& p, std::mt19937& gen) {
  std::vector<SdramOp> ops;
  const std::int64_t refi = p.t_refi;
  std::int64_t k = 1;
  for (int open = 0; open < 2; ++open) {
    for (std::int64_t off = -3; off <= p.t_rp + p.t_rfc + 2; ++off, ++k) {
      const std::int64_t due = k * refi;
      const std::uint32_t bank = static_cast<std::uint32_t>(k % 4);
      if (open == 1) ops.push_back(op(k % 3 == 0, m.encode(bank, 7, 9), 2, static_cast<std::uint64_t>(due - 60), gen));
      ops.push_back(op(k % 2 == 0, m.encode((bank + 1) % 4, static_cast<std::uint32_t>(k), 250), 8,
                       static_cast<std::uint64_t>(due + off), gen));
    }
  }
  // After a long idle stretch (many refreshes skipped), at a due edge and just before.
  k += 12;
  ops.push_back(op(false, m.encode(1, 7, 9), 1, static_cast<std::uint64_t>(k * refi), gen));
  k += 30;
  ops.push_back(op(true, m.encode(2, 3, 4), 3, static_cast<std::uint64_t>(k * refi - 1), gen));
  return ops;
}

std::vector<SdramOp> random_script(const Sdram& m, const SdramParams& p, std::mt19937& gen, int n) {
  std::vector<SdramOp> ops;
  const std::uint64_t refi = p.t_refi;
  std::uniform_int_distribution<int> kind(0, 9), len(1, p.max_burst), bank(0, 3), row(0, 20), col(0, 255),
      small(1, 40), near(-4, p.t_rp + p.t_rfc + 3), far(2, 12);
  std::uint64_t at = 20;
  for (int i = 0; i < n; ++i) {
    const int k = kind(gen);
    std::uint64_t nb = at;
    if (k <= 2) {
      nb = 0;  // back to back
    } else if (k <= 5) {
      at += static_cast<std::uint64_t>(small(gen));
      nb = at;
    } else if (k <= 8) {  // near the next refresh but one
      const std::uint64_t due = (at / refi + 2) * refi;
      at = static_cast<std::uint64_t>(static_cast<std::int64_t>(due) + near(gen));
      nb = at;
    } else {  // long idle: several refreshes slept through
      at += refi * static_cast<std::uint64_t>(far(gen)) + static_cast<std::uint64_t>(small(gen));
      nb = at;
    }
    std::uint32_t c = static_cast<std::uint32_t>(col(gen));
    if (i % 5 == 0) c = 252;  // a burst of 8 crossing into the next bank (and row)
    const std::uint32_t l = static_cast<std::uint32_t>(len(gen));
    std::uint32_t a = m.encode(static_cast<std::uint32_t>(bank(gen)), static_cast<std::uint32_t>(row(gen)), c);
    if (a + l > m.words()) a = 0;
    ops.push_back(op(gen() % 2 == 0, a, l, nb, gen));
  }
  return ops;
}

std::uint64_t script_end(const std::vector<SdramOp>& ops) {
  std::uint64_t end = 0;
  for (const SdramOp& o : ops) end = std::max(end, o.not_before);
  return end;
}

TEST(SdramLazyRefresh, SameAsTheClockedRefreshForEveryMaster) {
  SdramParams lazy_p, clocked_p;
  clocked_p.lazy_refresh = false;
  SdramParams dense_lazy = lazy_p, dense_clocked = clocked_p;
  dense_lazy.t_refi = dense_clocked.t_refi = 120;
  struct Setup {
    const char* name;
    SdramParams lazy, clocked;
  };
  const Setup setups[] = {{"timing", lazy_p, clocked_p},
                          {"edges", lazy_p, clocked_p},
                          {"random", lazy_p, clocked_p},
                          {"dense", dense_lazy, dense_clocked}};
  std::vector<Pair> pairs;
  std::uint64_t end = 0;
  for (const Setup& s : setups) {
    Pair pr;
    pr.name = s.name;
    pr.lazy = std::make_unique<Side>(std::string(s.name) + "_lazy", s.lazy);
    pr.clocked = std::make_unique<Side>(std::string(s.name) + "_clocked", s.clocked);
    std::mt19937 gen(11);
    const Sdram& m = pr.lazy->rig->mem;
    std::vector<SdramOp> ops;
    if (pr.name == "timing") ops = timing_script(m, s.lazy, gen);
    else if (pr.name == "edges") ops = edges_script(m, s.lazy, gen);
    else if (pr.name == "random") ops = random_script(m, s.lazy, gen, 400);
    else ops = random_script(m, s.lazy, gen, 400);
    end = std::max(end, script_end(ops));
    pr.lazy->rig->master.ops = ops;
    pr.clocked->rig->master.ops = ops;
    pairs.push_back(std::move(pr));
  }
  // Run in steps to probe the refresh counters while the lazy twins sleep (off the
  // clock grid: a quarter clock after an edge).
  const std::uint64_t run = end + 3000;
  const std::uint64_t step = 777;
  sc_core::sc_start(kPeriod * 0.25);
  for (std::uint64_t e = 0; e < run; e += step) {
    sc_core::sc_start(kPeriod * static_cast<double>(step));
    for (Pair& pr : pairs) {
      pr.probes_lazy.emplace_back(pr.lazy->rig->mem.refreshes(), pr.lazy->rig->mem.next_refresh_cycle());
      pr.probes_clocked.emplace_back(pr.clocked->rig->mem.refreshes(), pr.clocked->rig->mem.next_refresh_cycle());
    }
  }

  for (const Pair& pr : pairs) {
    SCOPED_TRACE(pr.name);
    const Rig& l = *pr.lazy->rig;
    const Rig& c = *pr.clocked->rig;
    ASSERT_TRUE(c.master.finished());
    ASSERT_TRUE(l.master.finished());
    EXPECT_EQ(c.master.unexpected_rvalid, 0);
    EXPECT_EQ(l.master.unexpected_rvalid, 0);
    // Observable traces.
    EXPECT_EQ(pr.lazy->mon->rvalid, pr.clocked->mon->rvalid);
    EXPECT_EQ(pr.lazy->mon->rdata, pr.clocked->mon->rdata);
    EXPECT_EQ(pr.lazy->mon->ack_with_req, pr.clocked->mon->ack_with_req);
    EXPECT_FALSE(pr.clocked->mon->ack_with_req.empty());
    // The master's log, op by op.
    ASSERT_EQ(l.master.ops.size(), c.master.ops.size());
    for (std::size_t i = 0; i < c.master.ops.size(); ++i) {
      const SdramOp& a = l.master.ops[i];
      const SdramOp& b = c.master.ops[i];
      EXPECT_EQ(a.req_edge, b.req_edge) << "op " << i;
      EXPECT_EQ(a.accept_edge, b.accept_edge) << "op " << i;
      EXPECT_EQ(a.last_accept_edge, b.last_accept_edge) << "op " << i;
      EXPECT_EQ(a.data_edges, b.data_edges) << "op " << i;
      EXPECT_EQ(a.rdata, b.rdata) << "op " << i;
    }
    // Counters and memory.
    const Sdram& lm = l.mem;
    const Sdram& cm = c.mem;
    EXPECT_EQ(lm.requests(), cm.requests());
    EXPECT_EQ(lm.read_words(), cm.read_words());
    EXPECT_EQ(lm.write_words(), cm.write_words());
    EXPECT_EQ(lm.row_hits(), cm.row_hits());
    EXPECT_EQ(lm.row_misses(), cm.row_misses());
    EXPECT_EQ(lm.row_empties(), cm.row_empties());
    EXPECT_EQ(lm.refreshes(), cm.refreshes());
    EXPECT_EQ(lm.refresh_collisions(), cm.refresh_collisions());
    EXPECT_EQ(lm.stall_cycles(), cm.stall_cycles());
    EXPECT_EQ(lm.next_refresh_cycle(), cm.next_refresh_cycle());
    EXPECT_EQ(lm.cycle(), cm.cycle());
    EXPECT_EQ(pr.probes_lazy, pr.probes_clocked);
    std::uint32_t differing = 0;
    for (std::uint32_t a = 0; a < lm.words(); ++a) differing += lm.peek(a) != cm.peek(a) ? 1u : 0u;
    EXPECT_EQ(differing, 0u) << "memory words";
    // The premises: refreshes met requests; the lazy twin slept through refreshes.
    EXPECT_GT(cm.refresh_collisions(), 0u);
    EXPECT_GE(cm.refreshes(), run / static_cast<std::uint64_t>(cm.params().t_refi) - 1);
    EXPECT_LT(lm.activations(), cm.activations());
    std::printf("%-7s %4llu requests, %5llu refreshes (%llu collisions, %llu stall cycles): activations lazy %llu, "
                "clocked %llu\n",
                pr.name.c_str(), static_cast<unsigned long long>(cm.requests()),
                static_cast<unsigned long long>(cm.refreshes()), static_cast<unsigned long long>(cm.refresh_collisions()),
                static_cast<unsigned long long>(cm.stall_cycles()), static_cast<unsigned long long>(lm.activations()),
                static_cast<unsigned long long>(cm.activations()));
  }
}

}  // namespace
