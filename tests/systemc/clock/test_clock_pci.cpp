// PCI DMA (systemc_modules/pci/pci_dma.h) on a gated 33 MHz clock against its twin on a
// free-running sc_clock, five transfer rigs each twice in one elaboration:
//   A  420x288 image host -> device, 1 byte/clock        (start at edge 5)
//   C  420x288 image device -> host, 1 byte/clock        (start at edge 5)
//   D  4099 bytes host -> device, a device that takes a word every 8th clock (edge 7)
//   E  4099 bytes device -> host, a device that gives a word every 8th clock (edge 9)
//   F  1001 bytes host -> device at 4 bytes/clock, three times (edges 5, 2000, 50001),
//      the clock stopped in between
// The driver demands the clock only to raise and drop start_i (asleep in between, with a
// timed wake half a clock before the edge it needs, as the blocks do); its device side is
// passive (numbers the edges by time), so on the gated clock it runs only while the DMA
// is awake. Expected from the free-running twin: the same start and done edges, the
// same words both ways, the same DMA counters (transfers, bursts, wait clocks, transfer
// clocks and time, process activations).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <systemc>

#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/pci/pci_dma.h"
#include "tests/systemc/pci/pci_rig.h"
#include "tests/systemc/clock/clock_report.h"

namespace {

using uwme::rtl::ClockDemand;
using uwme::rtl::GatedClock;
using uwme::rtl::PciDma;
using uwme::rtl::PciParams;

class Driver : public uwme::test::PciDriverPorts {
 public:

  bool up = false;
  std::uint32_t len = 0;
  std::vector<std::uint64_t> start_at;  // edges at which the DMA samples start_i = 1
  std::uint64_t every = 1;              // the device moves a word at edges e % every == 0
  std::vector<std::uint32_t> source;    // up: the device's words
  std::vector<std::uint32_t> received;  // down: the words the device took
  std::vector<std::uint64_t> starts, dones;
  bool busy_seen = false;
  std::uint64_t device_runs = 0;

  UWME_SC_HAS_PROCESS(Driver);
  explicit Driver(const sc_core::sc_module_name& n) : PciDriverPorts(n) {
    SC_METHOD(control);
    sensitive << clk_i.pos();
    dont_initialize();
    SC_METHOD(device);
    sensitive << clk_i.pos();
    dont_initialize();
  }

 private:
  void start_of_simulation() override {
    period_ = uwme::rtl::clock_period(clk_i);
    demand_.attach(clk_i);
  }
  std::uint64_t edge() const {
    return static_cast<std::uint64_t>(std::llround(sc_core::sc_time_stamp() / period_));
  }
  // start_i: raised at the edge before each start, dropped at the start edge; asleep
  // (no demand) from there to half a clock before the edge before the next start.
  void control() {
    if (asleep_) {
      asleep_ = false;
      demand_.set(true);
      return;  // static sensitivity: the next edge
    }
    const std::uint64_t e = edge();
    const bool raise = next_ < start_at.size() && e + 1 == start_at[next_];
    start_o.write(raise);
    dir_o.write(up);
    host_addr_o.write(0);
    len_o.write(len);
    if (raise) {
      ++next_;
      return;  // awake: start_i drops at the next edge
    }
    if (next_ < start_at.size() && e + 2 == start_at[next_]) return;  // raises at the next edge
    asleep_ = true;
    demand_.set(false);
    if (next_ >= start_at.size()) {
      next_trigger(never_);
    } else {  // wake half a clock before the edge that raises start_i (start - 1 > e + 1)
      const std::uint64_t raise_edge = start_at[next_] - 1;
      next_trigger(period_ * static_cast<double>(raise_edge - e - 1) + period_ / 2.0);
    }
  }
  // The device side and the monitor: passive, every edge the clock gives.
  void device() {
    ++device_runs;
    const std::uint64_t e = edge();
    if (start_o.read()) starts.push_back(e);  // the DMA samples start at this edge
    if (busy_i.read()) busy_seen = true;
    if (done_i.read()) dones.push_back(e);
    if (down_valid_i.read() && down_ready_o.read()) received.push_back(down_data_i.read());
    down_ready_o.write((e + 1) % every == 0);
    if (up_valid_o.read() && up_ready_i.read()) ++next_word_;
    const bool valid = next_word_ < source.size() && (e + 1) % every == 0;
    up_valid_o.write(valid);
    if (valid) up_data_o.write(source[next_word_]);
  }

  sc_core::sc_time period_;
  ClockDemand demand_;
  bool asleep_ = false;
  std::size_t next_ = 0, next_word_ = 0;
  sc_core::sc_event never_;
};

using Rig = uwme::test::PciRig<Driver>;

struct Transfer {
  std::string name;
  PciParams params;
  bool up;
  std::uint32_t len;
  std::vector<std::uint64_t> starts;
  std::uint64_t every;
};

struct Twin {
  Transfer transfer;
  std::unique_ptr<GatedClock> clock;
  std::unique_ptr<Rig> free, gated;
};

TEST(GatedClocks, PciDmaAsOnAFreeRunningClock) {
  constexpr std::uint32_t kImage = 420 * 288;
  const sc_core::sc_time period(1.0 / 33e6, sc_core::SC_SEC);
  sc_core::sc_clock pci("pci_clk", period);
  PciParams p1, p4;
  p4.bytes_per_clock = 4;
  const std::vector<Transfer> transfers = {
      {"a", p1, false, kImage, {5}, 1},  {"c", p1, true, kImage, {5}, 1},
      {"d", p1, false, 4099, {7}, 8},    {"e", p1, true, 4099, {9}, 8},
      {"f", p4, false, 1001, {5, 2000, 50001}, 1},
  };
  std::mt19937 gen(7);
  std::vector<Twin> twins;
  for (const Transfer& s : transfers) {
    Twin t;
    t.transfer = s;
    t.clock = std::make_unique<GatedClock>((s.name + "_clk").c_str(), period);
    t.free = std::make_unique<Rig>(s.name + "_free", pci, s.params);
    t.gated = std::make_unique<Rig>(s.name + "_gated", *t.clock, s.params);
    std::vector<std::uint8_t> host(s.len);
    for (auto& b : host) b = static_cast<std::uint8_t>(gen());
    std::vector<std::uint32_t> words((s.len + 3) / 4);
    for (auto& w : words) w = static_cast<std::uint32_t>(gen());
    for (Rig* r : {t.free.get(), t.gated.get()}) {
      std::copy(host.begin(), host.end(), r->dma.host().begin());
      r->drv.up = s.up;
      r->drv.len = s.len;
      r->drv.start_at = s.starts;
      r->drv.every = s.every;
      if (s.up) r->drv.source = words;
    }
    twins.push_back(std::move(t));
  }

  sc_core::sc_start(4, sc_core::SC_MS);

  for (const Twin& t : twins) {
    SCOPED_TRACE(t.transfer.name);
    const Rig& f = *t.free;
    const Rig& g = *t.gated;
    // The free-running twin did what the setup asks (the premise).
    ASSERT_EQ(f.drv.starts, t.transfer.starts);
    ASSERT_EQ(f.drv.dones.size(), t.transfer.starts.size());
    EXPECT_EQ(f.dma.transfers(), t.transfer.starts.size());
    if (t.transfer.every == 1) {
      EXPECT_EQ(f.drv.dones.back() - f.drv.starts.back(),
                uwme::rtl::pci_transfer_clocks(t.transfer.params, t.transfer.len));
    }
    // The gated twin: the same, edge for edge.
    EXPECT_EQ(g.drv.starts, f.drv.starts);
    EXPECT_EQ(g.drv.dones, f.drv.dones);
    EXPECT_EQ(g.drv.busy_seen, f.drv.busy_seen);
    EXPECT_EQ(g.drv.received, f.drv.received);
    EXPECT_TRUE(g.dma.host() == f.dma.host()) << "host buffer";
    EXPECT_EQ(g.dma.transfers(), f.dma.transfers());
    EXPECT_EQ(g.dma.bursts(), f.dma.bursts());
    EXPECT_EQ(g.dma.wait_clocks(), f.dma.wait_clocks());
    EXPECT_EQ(g.dma.last_transfer_clocks(), f.dma.last_transfer_clocks());
    EXPECT_EQ(g.dma.last_transfer_time(), f.dma.last_transfer_time());
    EXPECT_EQ(g.dma.activations(), f.dma.activations());
    // The clock ran for the transfers (and the driver's start edges) only.
    EXPECT_LT(g.drv.device_runs, f.drv.device_runs);
    EXPECT_EQ(t.clock->posedges(), g.drv.device_runs) << "the passive device side saw every edge there was";
    // Edge 0, then stopped until the edge that raises start_i, once per transfer.
    EXPECT_EQ(t.clock->restarts(), t.transfer.starts.size());
    std::printf("PCI rig %s: %zu transfer(s) of %u bytes, last %llu clocks\n", t.transfer.name.c_str(),
                t.transfer.starts.size(), t.transfer.len,
                static_cast<unsigned long long>(g.dma.last_transfer_clocks()));
    uwme::test::print_posedges(*t.clock);
  }
}

}  // namespace
