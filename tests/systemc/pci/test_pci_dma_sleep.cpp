// PCI DMA sleeping within a transfer (systemc_modules/pci/pci_dma.h, "Sleeping"): three
// variants of each scenario side by side in one elaboration, with the same transfers and
// the same device-side behaviour (a function of the edge number):
//   clocked   sleep_in_transfer = false (runs on every clock of a transfer, the previous
//             model) on a free-running sc_clock, the driver and device side passive
//   sleeping  the default (sleeps through the clocks in which nothing can change) on the
//             same sc_clock, the same passive driver and device side
//   gated     sleeping with release_clock_in_transfer on its own GatedClock, with a driver
//             and device side that demand the clock only for the edges at which they
//             change an output or a word moves (so the PCI clock stops in between)
// Scenarios: down and up, devices that keep up, stall for windows, move every n-th clock
// or at random, bytes_per_clock 1, 2 and 4, bursts of 32..256 bytes, FIFOs of 1..16 words,
// partial last words, 0- and 1-byte transfers, back-to-back starts (start_i sampled at
// the edge after done_o).
// Expected: every DMA output has the same (edge, value) trace of changes; the same start
// and done edges, words both ways (with the edges they moved at), host buffer, counters
// (transfers, bursts, wait clocks, last transfer clocks and time).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <systemc>

#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/pci/pci_dma.h"
#include "tests/systemc/pci/pci_rig.h"

namespace {

using uwme::rtl::ClockDemand;
using uwme::rtl::GatedClock;
using uwme::rtl::PciDma;
using uwme::rtl::PciParams;

const sc_core::sc_time kPeriod(1.0 / 33e6, sc_core::SC_SEC);

std::uint64_t edge_at(const sc_core::sc_time& t) { return t.value() / kPeriod.value(); }

using Trace = std::vector<std::pair<std::uint64_t, std::uint64_t>>;  // (edge, value)

struct Job {
  bool up;
  std::uint32_t len;
  std::uint64_t gap;  // start_i sampled `gap` edges after the previous done (first: at edge gap)
};

// The device side moves a word only at edges e where pattern(e) is true.
using Pattern = std::function<bool(std::uint64_t)>;

// Driver (start_i pulses, one job after the other) and device side (sink for down,
// source for up). Passive: runs on every edge. Gated: demands the clock only for the
// edges it needs, as the blocks do.
class Driver : public uwme::test::PciDriverPorts {
 public:

  bool gated = false;
  std::vector<Job> jobs;
  Pattern pattern;
  std::vector<std::uint32_t> source;  // up: the device's words, all jobs in a row
  // Log.
  std::vector<std::uint64_t> starts, dones;
  Trace received, taken;  // down: (edge, word) taken; up: (edge, index) given
  std::uint64_t runs = 0;

  UWME_SC_HAS_PROCESS(Driver);
  explicit Driver(const sc_core::sc_module_name& n) : PciDriverPorts(n) {
    SC_METHOD(control);
    sensitive << clk_i.pos();
    dont_initialize();
    SC_METHOD(device);
    sensitive << clk_i.pos();
    dont_initialize();
  }

  bool finished() const { return dones.size() == jobs.size(); }

 private:
  void start_of_simulation() override {
    control_demand_.attach(clk_i);
    device_demand_.attach(clk_i);
    if (!jobs.empty()) next_start_ = jobs[0].gap;
  }
  static std::uint64_t edge() { return edge_at(sc_core::sc_time_stamp()); }
  void sleep_until_edge(ClockDemand& demand, bool& asleep, std::uint64_t now, std::uint64_t edge,
                        const sc_core::sc_event_or_list& events) {
    asleep = true;
    demand.set(false);
    if (edge == kNever) {
      next_trigger(events);
    } else {  // half a clock before `edge` (> now + 1)
      next_trigger(kPeriod * static_cast<double>(edge - now - 1) + kPeriod / 2.0, events);
    }
  }

  // start_i: raised at the edge before the start edge, dropped at the start edge.
  void control() {
    if (control_asleep_) {
      control_asleep_ = false;
      control_demand_.set(true);
      return;  // the next edge
    }
    ++runs;
    const std::uint64_t e = edge();
    if (start_o.read()) starts.push_back(e);  // the DMA samples start_i = 1 here
    if (done_i.read()) {
      dones.push_back(e);
      if (job_ < jobs.size()) next_start_ = e + jobs[job_].gap;
    }
    const bool raise = job_ < jobs.size() && next_start_ != kNever && e + 1 == next_start_;
    start_o.write(raise);
    if (raise) {
      dir_o.write(jobs[job_].up);
      host_addr_o.write(offset_);
      len_o.write(jobs[job_].len);
      offset_ += jobs[job_].len;
      ++job_;
      next_start_ = kNever;  // until this job's done
      return;                // awake: drops start_i at the next edge
    }
    if (!gated) return;
    if (next_start_ != kNever && e + 2 == next_start_) return;  // raises at the next edge
    // Asleep until the edge before the start, or until done_o changes (a job ended).
    const std::uint64_t raise_edge = next_start_ == kNever ? kNever : next_start_ - 1;
    sleep_until_edge(control_demand_, control_asleep_, e, raise_edge, done_i.value_changed_event() | never_);
  }

  bool out_ready(std::uint64_t e) const { return pattern(e); }
  bool out_valid(std::uint64_t e, std::size_t word) const { return word < source.size() && pattern(e); }

  void device() {
    if (device_asleep_) {
      device_asleep_ = false;
      device_demand_.set(true);
      return;  // the next edge
    }
    ++runs;
    const std::uint64_t e = edge();
    if (down_valid_i.read() && down_ready_o.read()) received.emplace_back(e, down_data_i.read());
    if (up_valid_o.read() && up_ready_i.read()) taken.emplace_back(e, next_word_++);
    const bool ready = out_ready(e + 1);
    const bool valid = out_valid(e + 1, next_word_);
    down_ready_o.write(ready);
    up_valid_o.write(valid);
    if (valid) up_data_o.write(source[next_word_]);
    if (!gated) return;
    // A word can move at the next edge: stay.
    if ((down_valid_i.read() && ready) || (up_ready_i.read() && valid)) return;
    // Else the first edge j > e at which an output changes for j + 1.
    std::uint64_t j = e + 1;
    const std::uint64_t limit = e + 4096;  // (then plan again)
    while (j < limit && out_ready(j + 1) == out_ready(j) && out_valid(j + 1, next_word_) == out_valid(j, next_word_)) ++j;
    if (j == e + 1) return;
    sleep_until_edge(device_demand_, device_asleep_, e, j,
                     down_valid_i.value_changed_event() | up_ready_i.value_changed_event());
  }

  static constexpr std::uint64_t kNever = ~std::uint64_t{0};
  ClockDemand control_demand_, device_demand_;
  bool control_asleep_ = false, device_asleep_ = false;
  std::size_t job_ = 0, next_word_ = 0;
  std::uint64_t next_start_ = kNever;
  std::uint32_t offset_ = 0;
  sc_core::sc_event never_;
};

// Every change of every DMA output, (edge, value).
class Monitor : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> busy_i{"busy_i"}, done_i{"done_i"}, down_valid_i{"down_valid_i"}, up_ready_i{"up_ready_i"};
  sc_core::sc_in<std::uint32_t> down_data_i{"down_data_i"};
  Trace busy, done, down_valid, up_ready, down_data;

  UWME_SC_HAS_PROCESS(Monitor);
  explicit Monitor(const sc_core::sc_module_name& n) : sc_core::sc_module(n) {
    SC_METHOD(on_change);
    sensitive << busy_i << done_i << down_valid_i << up_ready_i << down_data_i;
    dont_initialize();
  }

 private:
  void on_change() {
    const std::uint64_t e = edge_at(sc_core::sc_time_stamp());
    if (busy_i.event()) busy.emplace_back(e, busy_i.read());
    if (done_i.event()) done.emplace_back(e, done_i.read());
    if (down_valid_i.event()) down_valid.emplace_back(e, down_valid_i.read());
    if (up_ready_i.event()) up_ready.emplace_back(e, up_ready_i.read());
    if (down_data_i.event()) down_data.emplace_back(e, down_data_i.read());
  }
};

struct Rig : uwme::test::PciRig<Driver> {
  Monitor mon;
  Rig(const std::string& n, sc_core::sc_signal_in_if<bool>& clk, const PciParams& p)
      : PciRig(n, clk, p), mon((n + "_mon").c_str()) {
    mon.busy_i(busy);
    mon.done_i(done);
    mon.down_valid_i(down_valid);
    mon.up_ready_i(up_ready);
    mon.down_data_i(down_data);
  }
};

struct Scenario {
  std::string name;
  PciParams params;
  std::vector<Job> jobs;
  Pattern pattern;
  // Sleeping saves activations: data phases of several clocks, or long stalls. (A device
  // side that toggles valid/ready every few clocks can cost a wake per toggle: the DMA
  // plans from the values sampled at an edge while the device may be changing them.)
  bool fewer_activations;
};

struct Triple {
  Scenario s;
  std::unique_ptr<GatedClock> clock;
  std::unique_ptr<Rig> clocked, sleeping, gated;
};

PciParams params(int bytes_per_clock, int burst, int fifo = 16, int arbitration = 2, int turnaround = 1) {
  PciParams p;
  p.bytes_per_clock = bytes_per_clock;
  p.burst_bytes = burst;
  p.fifo_words = fifo;
  p.arbitration_clocks = arbitration;
  p.turnaround_clocks = turnaround;
  p.host_bytes = 1 << 16;
  return p;
}

bool always(std::uint64_t) { return true; }
// Low for 300 edges out of every 2000, and for 40 out of every 333.
bool stalls(std::uint64_t e) { return e % 2000 >= 300 && e % 333 >= 40; }
bool every3(std::uint64_t e) { return e % 3 == 0; }
bool every8(std::uint64_t e) { return e % 8 == 0; }
bool random70(std::uint64_t e) {
  std::uint64_t x = e * 0x9E3779B97F4A7C15ull;
  x ^= x >> 29;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 32;
  return x % 100 < 70;
}

TEST(PciDmaSleep, SameEdgesAsOnEveryClock) {
  sc_core::sc_clock pci("pci_clk", kPeriod);
  const std::vector<Scenario> scenarios = {
      {"down_1B_keeps_up", params(1, 256), {{false, 4099, 5}, {false, 1001, 1}, {false, 600, 30}}, always, true},
      {"up_1B_keeps_up", params(1, 256), {{true, 4099, 5}, {true, 1001, 1}, {true, 600, 30}}, always, true},
      {"down_1B_stalls", params(1, 256), {{false, 20000, 7}, {false, 3003, 2}}, stalls, true},
      {"up_1B_stalls", params(1, 256), {{true, 20000, 7}, {true, 3003, 2}}, stalls, true},
      {"down_2B_random", params(2, 64), {{false, 3001, 9}, {true, 3001, 1}}, random70, false},
      {"up_4B_every3", params(4, 128), {{true, 3001, 3}, {false, 3001, 4}}, every3, false},
      {"down_4B_keeps_up", params(4, 32), {{false, 2047, 5}, {true, 2047, 1}}, always, true},
      {"up_2B_random", params(2, 256), {{true, 5000, 11}, {false, 777, 17}}, random70, false},
      {"small_fifo", params(1, 16, 2, 0, 2),
       {{true, 1, 5}, {false, 0, 3}, {false, 5, 1}, {true, 256, 1}, {false, 257, 40}}, random70, false},
      {"fifo1_slow", params(1, 64, 1), {{false, 1000, 6}, {true, 1000, 1}}, every8, true},
      {"fifo1_fast", params(4, 256, 1), {{false, 1000, 6}, {true, 1000, 1}}, always, false},
  };
  std::mt19937 gen(5);
  std::vector<Triple> triples;
  for (const Scenario& s : scenarios) {
    Triple t;
    t.s = s;
    PciParams clocked = s.params, sleeping = s.params, gated = s.params;
    clocked.sleep_in_transfer = false;
    gated.release_clock_in_transfer = true;
    t.clock = std::make_unique<GatedClock>((s.name + "_clk").c_str(), kPeriod);
    t.clocked = std::make_unique<Rig>(s.name + "_clocked", pci, clocked);
    t.sleeping = std::make_unique<Rig>(s.name + "_sleeping", pci, sleeping);
    t.gated = std::make_unique<Rig>(s.name + "_gated", *t.clock, gated);
    std::vector<std::uint8_t> host(s.params.host_bytes);
    for (auto& b : host) b = static_cast<std::uint8_t>(gen());
    std::size_t up_words = 0;
    for (const Job& j : s.jobs)
      if (j.up) up_words += (j.len + 3) / 4;
    std::vector<std::uint32_t> words(up_words);
    for (auto& w : words) w = static_cast<std::uint32_t>(gen());
    for (Rig* r : {t.clocked.get(), t.sleeping.get(), t.gated.get()}) {
      r->dma.host() = host;
      r->drv.jobs = s.jobs;
      r->drv.pattern = s.pattern;
      r->drv.source = words;
    }
    t.gated->drv.gated = true;
    triples.push_back(std::move(t));
  }

  sc_core::sc_start(4, sc_core::SC_MS);

  for (const Triple& t : triples) {
    SCOPED_TRACE(t.s.name);
    const Rig& c = *t.clocked;
    ASSERT_TRUE(c.drv.finished()) << "the clocked DMA did not finish its jobs";
    EXPECT_EQ(c.dma.transfers(), t.s.jobs.size());
    for (const Rig* r : {t.sleeping.get(), t.gated.get()}) {
      SCOPED_TRACE(r->dma.name());
      EXPECT_TRUE(r->drv.finished());
      EXPECT_EQ(r->mon.busy, c.mon.busy);
      EXPECT_EQ(r->mon.done, c.mon.done);
      EXPECT_EQ(r->mon.down_valid, c.mon.down_valid);
      EXPECT_EQ(r->mon.up_ready, c.mon.up_ready);
      EXPECT_EQ(r->mon.down_data, c.mon.down_data);
      EXPECT_EQ(r->drv.starts, c.drv.starts);
      EXPECT_EQ(r->drv.dones, c.drv.dones);
      EXPECT_EQ(r->drv.received, c.drv.received);
      EXPECT_EQ(r->drv.taken, c.drv.taken);
      EXPECT_TRUE(r->dma.host() == c.dma.host()) << "host buffer";
      EXPECT_EQ(r->dma.transfers(), c.dma.transfers());
      EXPECT_EQ(r->dma.bursts(), c.dma.bursts());
      EXPECT_EQ(r->dma.wait_clocks(), c.dma.wait_clocks());
      EXPECT_EQ(r->dma.last_transfer_clocks(), c.dma.last_transfer_clocks());
      EXPECT_EQ(r->dma.last_transfer_time(), c.dma.last_transfer_time());
    }
    // The premises: the device moved words; the sleeping DMAs ran less often.
    EXPECT_FALSE(c.drv.received.empty() && c.drv.taken.empty());
    if (t.s.fewer_activations) {
      EXPECT_LT(t.sleeping->dma.activations(), c.dma.activations());
    }
    EXPECT_LT(t.clock->posedges(), t.clock->free_running_posedges());
    std::printf("%-17s %5llu wait clocks, last %6llu clocks: DMA activations clocked %7llu, sleeping %7llu, gated "
                "%7llu; gated clock %7llu posedges in a span of %7llu (gated driver runs %llu)\n",
                t.s.name.c_str(), static_cast<unsigned long long>(c.dma.wait_clocks()),
                static_cast<unsigned long long>(c.dma.last_transfer_clocks()),
                static_cast<unsigned long long>(c.dma.activations()),
                static_cast<unsigned long long>(t.sleeping->dma.activations()),
                static_cast<unsigned long long>(t.gated->dma.activations()),
                static_cast<unsigned long long>(t.clock->posedges()),
                static_cast<unsigned long long>(c.drv.dones.back() - c.drv.starts.front() + 1),
                static_cast<unsigned long long>(t.gated->drv.runs));
  }
}

}  // namespace
