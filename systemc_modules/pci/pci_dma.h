// PCI bus-master DMA of the accelerator board (thesis 6.3.4, fig. 6.15;
// docs/design.md#pci): a 33 MHz, 32-bit PCI interface that moves blocks between host memory (a byte buffer
// inside the model, the host side) and the accelerator (a 32-bit word stream, the
// device side), in bursts.
//
// ---- PCI timing (clk_i = the PCI clock, 33 MHz) ------------------------------------
// A block of B bytes is cut into bursts of at most burst_bytes (default 256 = 64 data
// phases, what a host bridge / latency timer typically grants). Each burst costs
//   arbitration_clocks (2: REQ# -> GNT#, bus parking lost)
// + address_clocks     (1: address phase, FRAME# asserted)
// + data clocks        ceil(burst bytes / bytes_per_clock)
// + turnaround_clocks  (1: idle clock after the last data phase, FRAME#/IRDY# released)
// bytes_per_clock (1, 2 or 4) is the sustained data rate: 4 is a zero-wait-state burst
// (one 32-bit data phase per clock); the thesis' 3.66 ms per 420x288 image is one
// byte per PCI clock (120960 / 33 MHz = 3.665 ms), the default: each data phase then
// carries 3 wait states. A partial last word (B not a multiple of 4) is one data
// phase with byte enables, ceil(bytes / bytes_per_clock) clocks.
//   So with the defaults a block costs B / bytes_per_clock + 4 * ceil(B / 256) clocks:
//   420x288 = 120960 bytes, 473 bursts: 120960 + 1892 = 122852 clocks = 3.7228 ms
//   (1.6 % over the thesis' figure); at 4 bytes/clock 30240 + 1892 = 32132 clocks =
//   0.9737 ms (3.8x faster; the per-burst overhead does not shrink).
// A data phase waits (a wait state, counted) when the device side cannot take the
// word (host -> device, FIFO full) or has not delivered it (device -> host, FIFO empty).
//
// ---- Control (clk_i, registered) ---------------------------------------------------
// start_i = 1 at an edge while busy_o = 0 starts a transfer of len_i bytes between host
// byte address host_addr_i and the device; dir_i = 0: host -> device (down, e.g. the
// reference image), 1: device -> host (up: the current image, the point pairs). The
// transfer's first clock is the period that starts at that edge; busy_o is 1 until
// done_o pulses for one clock. With T the clocks of the formula above, done_o is
// sampled 1 at edge start + T (when the device side keeps up).
// Device side, both ways a valid/ready word stream (a word moves at an edge where both
// are 1, as sampled there), lane 0 = bits 7..0 = the lowest host byte address:
//   down_data_o/down_valid_o -> down_ready_i ;  up_data_i/up_valid_i -> up_ready_o.
// A down transfer is done when its last word has been taken by the device.
//
// ---- Sleeping ----------------------------------------------------------------------
// While idle the process sleeps until start_i changes, releasing its demand on clk_i
// when that is a GatedClock (systemc_modules/clock/gated_clock.h).
// Within a transfer (sleep_in_transfer, the default, when clk_i is an sc_clock or a
// GatedClock) it also sleeps through the clocks in which nothing at its ports can
// change: the arbitration, address and turnaround clocks, the clocks inside a data
// phase and wait states. From each edge it looks ahead, with its inputs as they are, to
// the next edge at which a device-side word moves, a data phase completes or the
// transfer ends, and when that is 3 or more edges ahead (a sleep through one edge
// would cost the activation it saves) sleeps until half a clock before it, or until the
// input that can make a word move changes (down_ready_i while down_valid_o is 1,
// up_valid_i while up_ready_o is 1; a wait state sleeps on that alone). At one byte per
// clock with a device that keeps up, a word then costs 3 activations instead of 4 (its
// completion edge, the device's take at the next edge, the timed wake). On waking at time t it catches up the edges slept through up to the last
// edge at or before t (they had the inputs of the sleep: a change at t is sampled from
// the next edge on), counting their wait states, and plans again. So every output
// changes at the same edge, in the same delta, as with sleep_in_transfer = false (the
// process then runs on every clock of a transfer, the previous model), and the
// counters (wait_clocks(), bursts(), last_transfer_clocks()) are the same; edge
// numbers come from time (edge k at the first edge seen + k periods).
// While asleep in a transfer it keeps demanding a GatedClock unless
// release_clock_in_transfer is set: a device side that numbers edges by time without
// demanding the clock itself (a passive monitor) relies on the clock running through a
// transfer. With release_clock_in_transfer the PCI clock runs only at the edges the DMA
// or the device side demand, so the device side must demand the clock for every edge
// at which it changes an output or moves a word (wake on the DMA's outputs, timed wakes
// for its own changes, as the DMA does).
// last_transfer_time() = clocks x the period of clk_i (sc_clock or GatedClock;
// 1 / clock_hz for other channels).
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include <systemc>

#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"

namespace uwme::rtl {

struct PciParams {
  double clock_hz = 33.0e6;     // documentation; the clock is clk_i
  int bytes_per_clock = 1;      // 1, 2 or 4 (4 = one 32-bit data phase per clock)
  int burst_bytes = 256;        // longest burst, a multiple of 4
  int arbitration_clocks = 2;
  int address_clocks = 1;
  int turnaround_clocks = 1;
  int fifo_words = 16;          // device-side FIFO
  std::size_t host_bytes = std::size_t{1} << 20;  // host buffer
  bool sleep_in_transfer = true;          // see "Sleeping" above; false: every clock of a transfer
  bool release_clock_in_transfer = false; // release a GatedClock while asleep in a transfer
};

// Clocks of a transfer of `bytes` when the device side keeps up (the formula above).
std::uint64_t pci_transfer_clocks(const PciParams& params, std::uint64_t bytes);

class PciDma : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  sc_core::sc_in<bool> start_i{"start_i"};
  sc_core::sc_in<bool> dir_i{"dir_i"};                  // 0: host -> device, 1: device -> host
  sc_core::sc_in<std::uint32_t> host_addr_i{"host_addr_i"};
  sc_core::sc_in<std::uint32_t> len_i{"len_i"};         // bytes
  sc_core::sc_out<bool> busy_o{"busy_o"};
  sc_core::sc_out<bool> done_o{"done_o"};
  sc_core::sc_out<std::uint32_t> down_data_o{"down_data_o"};
  sc_core::sc_out<bool> down_valid_o{"down_valid_o"};
  sc_core::sc_in<bool> down_ready_i{"down_ready_i"};
  sc_core::sc_in<std::uint32_t> up_data_i{"up_data_i"};
  sc_core::sc_in<bool> up_valid_i{"up_valid_i"};
  sc_core::sc_out<bool> up_ready_o{"up_ready_o"};

  UWME_SC_HAS_PROCESS(PciDma);
  PciDma(const sc_core::sc_module_name& name, const PciParams& params = {});

  std::vector<std::uint8_t>& host() { return host_; }
  const std::vector<std::uint8_t>& host() const { return host_; }
  const PciParams& params() const { return params_; }

  std::uint64_t transfers() const { return transfers_; }
  std::uint64_t bursts() const { return bursts_; }
  std::uint64_t wait_clocks() const { return wait_clocks_; }
  std::uint64_t last_transfer_clocks() const { return last_clocks_; }  // start to done, in clocks
  sc_core::sc_time last_transfer_time() const { return last_time_; }
  std::uint64_t activations() const { return activations_; }  // process runs

  void trace(sc_core::sc_trace_file* tf) const;

 private:
  enum class Phase { idle, arbitration, address, data, turnaround, drain };
  struct Bus {                      // the PCI side of a transfer
    Phase phase = Phase::idle;
    std::uint64_t left = 0;         // bytes not yet moved on PCI
    std::uint64_t burst_left = 0;   // bytes left in the burst
    int phase_clocks = 0;           // clocks left in arbitration/address/turnaround
    int word_clocks = 0;            // clocks left in the current data phase
  };
  static constexpr std::uint64_t kNever = ~std::uint64_t{0};

  void start_of_simulation() override;
  void on_clock();
  void clock_edge(std::uint64_t e);
  void start_burst(Bus& b, std::uint64_t& bursts) const;
  std::uint64_t bus_clock(Bus& b, bool can_complete, std::uint64_t& waits, std::uint64_t& bursts) const;
  bool can_complete() const;
  bool done_now() const;
  std::uint64_t edge_index();
  std::uint64_t last_edge_now() const;
  std::uint64_t edges_to_event() const;
  void sleep(std::uint64_t last, std::uint64_t d);
  void wake();

  PciParams params_;
  std::vector<std::uint8_t> host_;
  std::deque<std::uint32_t> fifo_;

  Bus bus_;
  bool up_ = false;
  std::uint32_t addr_ = 0;          // next host byte
  std::uint64_t up_words_left_ = 0; // device words still to accept (up)
  std::uint64_t start_cycle_ = 0;
  std::uint64_t cycle_ = 0;         // edges seen (edge numbers when clk_i has no known period)
  sc_core::sc_time period_ = sc_core::SC_ZERO_TIME;  // zero: no sleeping within a transfer
  sc_core::sc_time origin_;         // time of edge 0 (the first edge seen)
  bool origin_set_ = false;
  bool wake_only_ = false;
  bool asleep_ = false;             // asleep within a transfer, edges from next_edge_ on to catch up
  std::uint64_t next_edge_ = 0;
  ClockDemand clk_demand_;          // on while awake (GatedClock only)
  std::uint64_t activations_ = 0;

  bool busy_ = false, done_ = false, down_valid_ = false, up_ready_ = false;
  std::uint64_t transfers_ = 0, bursts_ = 0, wait_clocks_ = 0, last_clocks_ = 0;
  sc_core::sc_time last_time_;
};

}  // namespace uwme::rtl
