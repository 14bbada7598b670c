// PCI bus-master DMA of the accelerator board (thesis 6.3.4, fig. 6.15; SPEC §5): a
// 33 MHz, 32-bit PCI interface that moves blocks between host memory (a byte buffer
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
// While idle the process sleeps until start_i changes, releasing its demand on clk_i
// when that is a GatedClock (systemc_modules/clock/gated_clock.h): the PCI clock then
// runs only during transfers. last_transfer_time() = clocks x the period of clk_i
// (sc_clock or GatedClock; 1 / clock_hz for other channels).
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

  void start_of_simulation() override;
  void on_clock();
  void start_burst();

  PciParams params_;
  std::vector<std::uint8_t> host_;
  std::deque<std::uint32_t> fifo_;

  Phase phase_ = Phase::idle;
  bool up_ = false;
  std::uint32_t addr_ = 0;          // next host byte
  std::uint64_t left_ = 0;          // bytes not yet moved on PCI
  std::uint64_t burst_left_ = 0;    // bytes left in the burst
  int phase_clocks_ = 0;            // clocks left in arbitration/address/turnaround
  int word_clocks_ = 0;             // clocks left in the current data phase
  std::uint64_t up_words_left_ = 0; // device words still to accept (up)
  std::uint64_t start_cycle_ = 0;
  sc_core::sc_time start_time_;
  std::uint64_t cycle_ = 0;
  bool wake_only_ = false;
  ClockDemand clk_demand_;          // on while awake (GatedClock only)
  std::uint64_t activations_ = 0;

  bool busy_ = false, done_ = false, down_valid_ = false, up_ready_ = false;
  std::uint64_t transfers_ = 0, bursts_ = 0, wait_clocks_ = 0, last_clocks_ = 0;
  sc_core::sc_time last_time_;
};

}  // namespace uwme::rtl
