// PCI bus-master DMA: see pci_dma.h for the timing and the protocol.
#include "systemc_modules/pci/pci_dma.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace uwme::rtl {

namespace {

std::uint64_t ceil_div(std::uint64_t a, std::uint64_t b) { return (a + b - 1) / b; }

std::uint64_t word_clocks(std::uint64_t bytes, int bytes_per_clock) {
  return ceil_div(bytes, static_cast<std::uint64_t>(bytes_per_clock));
}

void check(const PciParams& p) {
  if (p.bytes_per_clock != 1 && p.bytes_per_clock != 2 && p.bytes_per_clock != 4)
    throw std::invalid_argument("PciDma: bytes_per_clock must be 1, 2 or 4");
  if (p.burst_bytes < 4 || p.burst_bytes % 4 != 0)
    throw std::invalid_argument("PciDma: burst_bytes must be a positive multiple of 4");
  if (p.arbitration_clocks < 0 || p.address_clocks < 1 || p.turnaround_clocks < 1 || p.fifo_words < 1)
    throw std::invalid_argument("PciDma: arbitration >= 0, address >= 1, turnaround >= 1 clocks, fifo >= 1 word");
}

}  // namespace

std::uint64_t pci_transfer_clocks(const PciParams& p, std::uint64_t bytes) {
  check(p);
  std::uint64_t clocks = 0;
  const auto burst = static_cast<std::uint64_t>(p.burst_bytes);
  for (std::uint64_t left = bytes; left > 0;) {
    const std::uint64_t b = std::min(left, burst);
    clocks += static_cast<std::uint64_t>(p.arbitration_clocks + p.address_clocks + p.turnaround_clocks);
    clocks += (b / 4) * word_clocks(4, p.bytes_per_clock) + (b % 4 ? word_clocks(b % 4, p.bytes_per_clock) : 0);
    left -= b;
  }
  return clocks;
}

PciDma::PciDma(const sc_core::sc_module_name& name, const PciParams& params)
    : sc_core::sc_module(name), params_(params), host_(params.host_bytes, 0) {
  check(params_);
  SC_METHOD(on_clock);
  sensitive << clk_i.pos();
  dont_initialize();
}

void PciDma::trace(sc_core::sc_trace_file* tf) const {
  if (tf == nullptr) return;
  sc_core::sc_trace(tf, clk_i, clk_i.name());
  sc_core::sc_trace(tf, start_i, start_i.name());
  sc_core::sc_trace(tf, dir_i, dir_i.name());
  sc_core::sc_trace(tf, host_addr_i, host_addr_i.name());
  sc_core::sc_trace(tf, len_i, len_i.name());
  sc_core::sc_trace(tf, busy_o, busy_o.name());
  sc_core::sc_trace(tf, done_o, done_o.name());
  sc_core::sc_trace(tf, down_data_o, down_data_o.name());
  sc_core::sc_trace(tf, down_valid_o, down_valid_o.name());
  sc_core::sc_trace(tf, down_ready_i, down_ready_i.name());
  sc_core::sc_trace(tf, up_data_i, up_data_i.name());
  sc_core::sc_trace(tf, up_valid_i, up_valid_i.name());
  sc_core::sc_trace(tf, up_ready_o, up_ready_o.name());
}

void PciDma::start_of_simulation() {
  clk_demand_.attach(clk_i);
  if (params_.sleep_in_transfer) period_ = clock_period(clk_i);
}

void PciDma::start_burst(Bus& b, std::uint64_t& bursts) const {
  b.phase = Phase::arbitration;
  b.phase_clocks = params_.arbitration_clocks;
  b.burst_left = std::min<std::uint64_t>(b.left, static_cast<std::uint64_t>(params_.burst_bytes));
  b.word_clocks = 0;
  ++bursts;
}

// One PCI clock of the bus side of a transfer, on the live state or (look-ahead) on a
// copy. Returns the bytes of the data phase completing in this clock (0: none); the
// caller moves that word. can_complete: the device side can take (down) / has delivered
// (up) the word, fixed for the clock (the FIFO changes only by that word).
std::uint64_t PciDma::bus_clock(Bus& b, bool can_complete, std::uint64_t& waits, std::uint64_t& bursts) const {
  for (;;) {
    switch (b.phase) {
      case Phase::arbitration:
        if (b.phase_clocks == 0) {
          b.phase = Phase::address;
          b.phase_clocks = params_.address_clocks;
          continue;
        }
        --b.phase_clocks;
        return 0;
      case Phase::address:
        if (b.phase_clocks == 0) {
          b.phase = Phase::data;
          continue;
        }
        --b.phase_clocks;
        return 0;
      case Phase::data: {
        if (b.burst_left == 0) {
          b.phase = Phase::turnaround;
          b.phase_clocks = params_.turnaround_clocks;
          continue;
        }
        const std::uint64_t n = std::min<std::uint64_t>(4, b.burst_left);
        if (b.word_clocks == 0) b.word_clocks = static_cast<int>(word_clocks(n, params_.bytes_per_clock));
        if (b.word_clocks == 1 && !can_complete) {
          ++waits;  // wait state: the device side is not ready
          return 0;
        }
        if (--b.word_clocks > 0) return 0;
        b.burst_left -= n;
        b.left -= n;
        return n;
      }
      case Phase::turnaround:
        if (b.phase_clocks == 0) {
          if (b.left > 0) {
            start_burst(b, bursts);
            continue;
          }
          b.phase = Phase::drain;
          continue;
        }
        --b.phase_clocks;
        if (b.phase_clocks == 0 && b.left == 0) b.phase = Phase::drain;
        return 0;
      case Phase::drain:
      case Phase::idle:
        return 0;
    }
  }
}

bool PciDma::can_complete() const {
  return up_ ? !fifo_.empty() : fifo_.size() < static_cast<std::size_t>(params_.fifo_words);
}

bool PciDma::done_now() const { return bus_.phase == Phase::drain && (up_ || fifo_.empty()); }

std::uint64_t PciDma::edge_index() {
  if (period_ == sc_core::SC_ZERO_TIME) return cycle_++;  // runs on every edge of a transfer
  if (!origin_set_) {
    origin_ = sc_core::sc_time_stamp();
    origin_set_ = true;
  }
  return last_edge_now();
}

std::uint64_t PciDma::last_edge_now() const {
  // The edge at now itself counts as past: an input change or a timed wake is seen at
  // the earliest in the delta after the edge's processes (docs/clocks.md).
  return static_cast<std::uint64_t>((sc_core::sc_time_stamp() - origin_).value() / period_.value());
}

void PciDma::on_clock() {
  ++activations_;
  if (wake_only_) {  // start_i changed: look at it on the next edge (static sensitivity)
    wake_only_ = false;
    clk_demand_.set(true);
    return;
  }
  if (asleep_) {  // within a transfer: a timed wake or a device-side input changed
    wake();
    return;
  }
  const std::uint64_t e = edge_index();
  if (bus_.phase == Phase::idle && !done_ && !start_i.read()) {
    wake_only_ = true;  // idle: sleep until start_i changes
    clk_demand_.set(false);
    next_trigger(start_i.value_changed_event());
    return;
  }
  clock_edge(e);
  if (period_ != sc_core::SC_ZERO_TIME && bus_.phase != Phase::idle) {
    // Sleeping through a single edge would cost as many activations as it saves.
    const std::uint64_t d = edges_to_event();
    if (d > 2) sleep(e, d);
  }
}

void PciDma::clock_edge(std::uint64_t e) {
  // Device-side words moved at this edge.
  if (down_valid_ && down_ready_i.read()) fifo_.pop_front();
  if (up_ready_ && up_valid_i.read()) {
    fifo_.push_back(up_data_i.read());
    --up_words_left_;
  }

  bool done = false;
  if (bus_.phase == Phase::idle && start_i.read()) {
    up_ = dir_i.read();
    addr_ = host_addr_i.read();
    bus_.left = len_i.read();
    start_cycle_ = e;
    if (static_cast<std::uint64_t>(addr_) + bus_.left > host_.size()) {
      std::ostringstream msg;
      msg << "transfer of " << bus_.left << " bytes at host address " << addr_ << " beyond the host buffer ("
          << host_.size() << " bytes) ignored";
      SC_REPORT_ERROR("uwme/rtl/pci", msg.str().c_str());
      bus_.left = 0;
    }
    ++transfers_;
    up_words_left_ = up_ ? ceil_div(bus_.left, 4) : 0;
    if (bus_.left > 0) start_burst(bus_, bursts_);
    else bus_.phase = Phase::drain;
  }

  // This clock period on the PCI side.
  if (const std::uint64_t n = bus_clock(bus_, can_complete(), wait_clocks_, bursts_); n > 0) {
    if (up_) {
      const std::uint32_t w = fifo_.front();
      fifo_.pop_front();
      for (std::uint64_t k = 0; k < n; ++k) host_[addr_ + k] = static_cast<std::uint8_t>(w >> (8 * k));
    } else {
      std::uint32_t w = 0;
      for (std::uint64_t k = 0; k < n; ++k) w |= static_cast<std::uint32_t>(host_[addr_ + k]) << (8 * k);
      fifo_.push_back(w);
    }
    addr_ += static_cast<std::uint32_t>(n);
  }
  if (done_now()) {
    done = true;
    bus_.phase = Phase::idle;
    last_clocks_ = e - start_cycle_ + 1;
    const sc_core::sc_time clock = clock_period(clk_i);
    const sc_core::sc_time period =
        clock != sc_core::SC_ZERO_TIME ? clock : sc_core::sc_time(1.0 / params_.clock_hz, sc_core::SC_SEC);
    last_time_ = period * static_cast<double>(last_clocks_);
  }

  // Registered outputs.
  const bool valid = !up_ && !fifo_.empty();
  if (valid) down_data_o.write(fifo_.front());
  if (valid != down_valid_) down_valid_o.write(down_valid_ = valid);
  const bool ready = up_ && up_words_left_ > 0 && fifo_.size() < static_cast<std::size_t>(params_.fifo_words);
  if (ready != up_ready_) up_ready_o.write(up_ready_ = ready);
  const bool busy = bus_.phase != Phase::idle;
  if (busy != busy_) busy_o.write(busy_ = busy);
  if (done != done_) done_o.write(done_ = done);
}

// ---- Sleeping within a transfer ------------------------------------------------------
// After edge e (outputs registered for e + 1) and with the inputs as they are now, the
// next edge at which anything at the ports can change: a device-side word moving
// (valid and ready both 1: the next edge), a data phase completing (the FIFO and with
// it down_valid_o/down_data_o/up_ready_o change), the transfer ending (busy_o, done_o).
// Nothing else reaches the ports: arbitration, address, turnaround and the data
// phases' wait states only count clocks. Returns the distance in edges (1: the next
// edge) or kNever when only an input change can end the wait (a wait state, or the
// drain of a down transfer, while the device side does not move).
std::uint64_t PciDma::edges_to_event() const {
  if (done_ || bus_.phase == Phase::idle) return 1;
  if ((down_valid_ && down_ready_i.read()) || (up_ready_ && up_valid_i.read())) return 1;
  const bool cc = can_complete();
  Bus b = bus_;
  std::uint64_t waits = 0, bursts = 0;
  for (std::uint64_t d = 1;; ++d) {
    if (b.phase == Phase::drain) return kNever;
    if (bus_clock(b, cc, waits, bursts) > 0) return d;
    if (waits > 0) return kNever;  // a wait state lasts until the device side moves
    if (b.phase == Phase::drain && (up_ || fifo_.empty())) return d;
  }
}

// Sleep after edge `last` (processed) until half a clock before edge last + d, or until
// the one input that can make a word move changes: down_ready_i while down_valid_o is
// 1, up_valid_i while up_ready_o is 1. The other inputs need no wake: start_i, dir_i,
// host_addr_i and len_i are looked at only in the idle state, up_data_i only at an edge
// where up_ready_o and up_valid_i are both 1, and such an edge is never slept through.
void PciDma::sleep(std::uint64_t last, std::uint64_t d) {
  const sc_core::sc_event* input = down_valid_ ? &down_ready_i.value_changed_event()
                                   : up_ready_ ? &up_valid_i.value_changed_event()
                                               : nullptr;
  if (d == kNever && input == nullptr) return;  // (cannot happen) stay on the clock
  asleep_ = true;
  next_edge_ = last + 1;
  if (params_.release_clock_in_transfer) clk_demand_.set(false);
  if (d == kNever) {
    next_trigger(*input);
    return;
  }
  const sc_core::sc_time wake_at = origin_ + sc_core::sc_time::from_value(period_.value() * (last + d)) - period_ / 2.0;
  const sc_core::sc_time delay = wake_at - sc_core::sc_time_stamp();
  if (input != nullptr) next_trigger(delay, *input);
  else next_trigger(delay);
}

// Woken within a transfer at time t: the edges slept through, next_edge_ up to the last
// edge at or before t, had the inputs the sleep began with (an input change at t is
// sampled from the next edge on), so no word moved and no data phase completed in
// them; they only counted clocks (phase clocks, wait states, burst starts). Catch those
// up, then plan again from the inputs as they are now.
void PciDma::wake() {
  asleep_ = false;
  const std::uint64_t k = last_edge_now();
  const bool cc = can_complete();
  for (std::uint64_t j = next_edge_; j <= k && bus_.phase != Phase::drain; ++j) {
    const std::uint64_t waits = wait_clocks_;
    if (bus_clock(bus_, cc, wait_clocks_, bursts_) > 0 || done_now())
      SC_REPORT_FATAL("uwme/rtl/pci", "internal error: a data phase completed in a clock slept through");
    if (wait_clocks_ != waits) {  // the wait state lasts through edge k
      wait_clocks_ += k - j;
      break;
    }
  }
  next_edge_ = k + 1;
  const std::uint64_t d = edges_to_event();
  if (d > 2) {
    sleep(k, d);
    if (asleep_) return;
  }
  clk_demand_.set(true);  // static sensitivity: edge k + 1
}

}  // namespace uwme::rtl
