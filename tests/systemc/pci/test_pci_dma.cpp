// PCI DMA (systemc_modules/pci/pci_dma.h): transfer times per block measured from the
// signals (start_i sampled -> done_o sampled) on a 33 MHz clock, five DMAs side by
// side:
//   A  420x288 image host -> device, 1 byte/clock (the thesis' 3.66 ms figure)
//   B  the same at 4 bytes/clock (about 4x faster)
//   C  420x288 image device -> host, 1 byte/clock
//   D  4099 bytes host -> device into a slow device (takes a word every 8th clock)
//   E  4099 bytes device -> host from a slow device (a word every 8th clock)
//   F  1001 bytes host -> device at 4 bytes/clock, twice (state reset between transfers)
// Expected: T = bytes / bytes_per_clock + 4 clocks per 256-byte burst (2 arbitration,
// 1 address, 1 turnaround) when the device keeps up; data equal both ways.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include <systemc>

#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/pci/pci_dma.h"
#include "tests/systemc/pci/pci_rig.h"

namespace {

using uwme::rtl::PciDma;
using uwme::rtl::PciParams;

// Starts one transfer at edge `start_at` and acts as the device side: a sink (down) or
// a source (up) that moves a word only at edges e with e % every == 0.
class Driver : public uwme::test::PciDriverPorts {
 public:

  bool up = false;
  std::uint32_t len = 0;
  std::uint64_t start_at = 5, every = 1;
  std::uint64_t restart_at = 0;  // a second transfer (0: none)
  std::vector<std::uint64_t> starts, dones;
  std::vector<std::uint32_t> source;    // up: the device's words
  std::vector<std::uint32_t> received;  // down: the words the device took
  std::uint64_t start_edge = 0, done_edge = 0, edges = 0;
  int done_pulses = 0;
  bool busy_seen = false;

  UWME_SC_HAS_PROCESS(Driver);
  explicit Driver(const sc_core::sc_module_name& n) : PciDriverPorts(n) {
    SC_METHOD(on_edge);
    sensitive << clk_i.pos();
    dont_initialize();
  }

 private:
  void on_edge() {
    const std::uint64_t e = edges++;
    if (start_o.read()) {  // the DMA samples start at this edge
      start_edge = e;
      starts.push_back(e);
    }
    start_o.write(e + 1 == start_at || (restart_at != 0 && e + 1 == restart_at));
    dir_o.write(up);
    host_addr_o.write(0);
    len_o.write(len);
    if (busy_i.read()) busy_seen = true;
    if (done_i.read()) {
      ++done_pulses;
      done_edge = e;
      dones.push_back(e);
    }
    if (down_valid_i.read() && down_ready_o.read()) received.push_back(down_data_i.read());
    down_ready_o.write((e + 1) % every == 0);
    if (up_valid_o.read() && up_ready_i.read()) ++next_;
    const bool valid = next_ < source.size() && (e + 1) % every == 0;
    up_valid_o.write(valid);
    if (valid) up_data_o.write(source[next_]);
  }
  std::size_t next_ = 0;
};

using Rig = uwme::test::PciRig<Driver>;

std::vector<std::uint8_t> bytes_of(const std::vector<std::uint32_t>& words, std::size_t n) {
  std::vector<std::uint8_t> b;
  for (std::uint32_t w : words)
    for (int k = 0; k < 4 && b.size() < n; ++k) b.push_back(static_cast<std::uint8_t>(w >> (8 * k)));
  return b;
}

TEST(PciDmaFormula, ThesisImageAndOverheads) {
  PciParams p;
  EXPECT_EQ(uwme::rtl::pci_transfer_clocks(p, 120960), 120960u + 473u * 4u);
  p.bytes_per_clock = 4;
  EXPECT_EQ(uwme::rtl::pci_transfer_clocks(p, 120960), 30240u + 473u * 4u);
  EXPECT_EQ(uwme::rtl::pci_transfer_clocks(p, 4099), 1025u + 17u * 4u);  // 4096/4 + 1 partial data phase
  p.bytes_per_clock = 3;
  EXPECT_THROW(uwme::rtl::pci_transfer_clocks(p, 1), std::invalid_argument);
}

TEST(PciDma, TransferTimesPerBlockMeasured) {
  constexpr std::uint32_t kImage = 420 * 288;  // 120960 bytes
  sc_core::sc_clock clk("pci_clk", sc_core::sc_time(1.0 / 33e6, sc_core::SC_SEC));
  std::mt19937 gen(3);
  auto random_bytes = [&](std::vector<std::uint8_t>& host, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) host[i] = static_cast<std::uint8_t>(gen());
  };
  auto random_words = [&](std::size_t n) {
    std::vector<std::uint32_t> w(n);
    for (auto& x : w) x = static_cast<std::uint32_t>(gen());
    return w;
  };

  PciParams p1, p4;
  p4.bytes_per_clock = 4;
  Rig a("a", clk, p1), b("b", clk, p4), c("c", clk, p1), d("d", clk, p1), e("e", clk, p1), f("f", clk, p4);
  f.drv.len = 1001;  // two transfers in a row, 4 bytes/clock, 4 bursts each
  f.drv.restart_at = 2000;
  random_bytes(f.dma.host(), 1001);
  a.drv.len = b.drv.len = c.drv.len = kImage;
  d.drv.len = e.drv.len = 4099;
  c.drv.up = e.drv.up = true;
  d.drv.every = e.drv.every = 8;
  random_bytes(a.dma.host(), kImage);
  b.dma.host() = a.dma.host();
  random_bytes(d.dma.host(), 4099);
  c.drv.source = random_words(kImage / 4);
  e.drv.source = random_words(1025);

  sc_core::sc_start(4, sc_core::SC_MS);

  const std::uint64_t t_a = uwme::rtl::pci_transfer_clocks(p1, kImage);  // 122852
  const std::uint64_t t_b = uwme::rtl::pci_transfer_clocks(p4, kImage);  // 32132
  for (Rig* r : {&a, &b, &c, &d, &e}) {  // (F: two transfers, below)
    SCOPED_TRACE(r->dma.name());
    EXPECT_EQ(r->drv.done_pulses, 1);
    EXPECT_TRUE(r->drv.busy_seen);
    EXPECT_EQ(r->drv.start_edge, 5u);
    EXPECT_EQ(r->dma.transfers(), 1u);
    EXPECT_EQ(r->dma.last_transfer_clocks(), r->drv.done_edge - r->drv.start_edge);
  }
  // F: the second transfer like the first.
  ASSERT_EQ(f.drv.dones.size(), 2u);
  ASSERT_EQ(f.drv.starts.size(), 2u);
  EXPECT_EQ(f.drv.starts[1], 2000u);
  for (int k = 0; k < 2; ++k) EXPECT_EQ(f.drv.dones[k] - f.drv.starts[k], uwme::rtl::pci_transfer_clocks(p4, 1001));
  EXPECT_EQ(uwme::rtl::pci_transfer_clocks(p4, 1001), 250u + 1u + 4u * 4u);  // 3 x 256 + 233 bytes
  EXPECT_EQ(f.dma.transfers(), 2u);
  EXPECT_EQ(f.dma.bursts(), 8u);
  ASSERT_EQ(f.drv.received.size(), 2u * 251u);
  std::vector<std::uint32_t> first(f.drv.received.begin(), f.drv.received.begin() + 251);
  std::vector<std::uint32_t> second(f.drv.received.begin() + 251, f.drv.received.end());
  EXPECT_EQ(first, second);
  EXPECT_EQ(bytes_of(first, 1001), std::vector<std::uint8_t>(f.dma.host().begin(), f.dma.host().begin() + 1001));
  // Idle DMAs sleep: D and E finish within ~8200 clocks of the 132000 simulated.
  EXPECT_LT(d.dma.activations(), 9000u);
  EXPECT_LT(e.dma.activations(), 9000u);
  // A: the image at one byte per clock.
  EXPECT_EQ(a.drv.done_edge - a.drv.start_edge, t_a);
  EXPECT_EQ(t_a, 120960u + 1892u);
  EXPECT_EQ(a.dma.bursts(), 473u);
  EXPECT_EQ(a.dma.wait_clocks(), 0u);
  const double ms_a = a.dma.last_transfer_time().to_seconds() * 1e3;
  EXPECT_NEAR(ms_a, 122852 / 33e3, 1e-5);
  EXPECT_NEAR(ms_a, 3.66, 0.07);  // thesis 6.3.4: "about 3.66 ms"; + 1.6 % burst overhead
  EXPECT_EQ(bytes_of(a.drv.received, kImage),
            std::vector<std::uint8_t>(a.dma.host().begin(), a.dma.host().begin() + kImage));
  // B: 4 bytes per clock.
  EXPECT_EQ(b.drv.done_edge - b.drv.start_edge, t_b);
  const double speedup = static_cast<double>(t_a) / static_cast<double>(t_b);
  EXPECT_GT(speedup, 3.7);
  EXPECT_LT(speedup, 4.0);
  EXPECT_EQ(b.drv.received, a.drv.received);
  // C: up, the same time as A.
  EXPECT_EQ(c.drv.done_edge - c.drv.start_edge, t_a);
  EXPECT_EQ(std::vector<std::uint8_t>(c.dma.host().begin(), c.dma.host().begin() + kImage),
            bytes_of(c.drv.source, kImage));
  // D, E: a slow device: wait states, longer than the formula, data intact (partial word).
  EXPECT_GT(d.dma.wait_clocks(), 0u);
  EXPECT_GT(d.drv.done_edge - d.drv.start_edge, uwme::rtl::pci_transfer_clocks(p1, 4099));
  EXPECT_EQ(bytes_of(d.drv.received, 4099), std::vector<std::uint8_t>(d.dma.host().begin(), d.dma.host().begin() + 4099));
  EXPECT_EQ(d.drv.received.size(), 1025u);
  EXPECT_GT(e.dma.wait_clocks(), 0u);
  EXPECT_EQ(std::vector<std::uint8_t>(e.dma.host().begin(), e.dma.host().begin() + 4099), bytes_of(e.drv.source, 4099));
  EXPECT_EQ(e.dma.host()[4099], 0u);  // the partial word wrote 3 bytes only

  std::printf("PCI 420x288: %.4f ms at 1 byte/clock (%llu clocks, %llu bursts), %.4f ms at 4 bytes/clock (%.2fx)\n",
              ms_a, static_cast<unsigned long long>(t_a), static_cast<unsigned long long>(a.dma.bursts()),
              b.dma.last_transfer_time().to_seconds() * 1e3, speedup);
  std::printf("slow device 4099 B: down %llu clocks (%llu wait), up %llu clocks (%llu wait); formula %llu\n",
              static_cast<unsigned long long>(d.dma.last_transfer_clocks()),
              static_cast<unsigned long long>(d.dma.wait_clocks()),
              static_cast<unsigned long long>(e.dma.last_transfer_clocks()),
              static_cast<unsigned long long>(e.dma.wait_clocks()),
              static_cast<unsigned long long>(uwme::rtl::pci_transfer_clocks(p1, 4099)));
}

}  // namespace
