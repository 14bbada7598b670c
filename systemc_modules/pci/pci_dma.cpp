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

void PciDma::start_of_simulation() { clk_demand_.attach(clk_i); }

void PciDma::start_burst() {
  phase_ = Phase::arbitration;
  phase_clocks_ = params_.arbitration_clocks;
  burst_left_ = std::min<std::uint64_t>(left_, static_cast<std::uint64_t>(params_.burst_bytes));
  word_clocks_ = 0;
  ++bursts_;
}

void PciDma::on_clock() {
  ++activations_;
  if (wake_only_) {  // start_i changed: look at it on the next edge (static sensitivity)
    wake_only_ = false;
    clk_demand_.set(true);
    return;
  }
  const std::uint64_t e = cycle_++;  // counts the edges the process saw (busy: all of them)
  if (phase_ == Phase::idle && !done_ && !start_i.read()) {
    wake_only_ = true;  // idle: sleep until start_i changes
    clk_demand_.set(false);
    next_trigger(start_i.value_changed_event());
    return;
  }

  // Device-side words moved at this edge.
  if (down_valid_ && down_ready_i.read()) fifo_.pop_front();
  if (up_ready_ && up_valid_i.read()) {
    fifo_.push_back(up_data_i.read());
    --up_words_left_;
  }

  bool done = false;
  if (phase_ == Phase::idle && start_i.read()) {
    up_ = dir_i.read();
    addr_ = host_addr_i.read();
    left_ = len_i.read();
    start_cycle_ = e;
    start_time_ = sc_core::sc_time_stamp();
    if (static_cast<std::uint64_t>(addr_) + left_ > host_.size()) {
      std::ostringstream msg;
      msg << "transfer of " << left_ << " bytes at host address " << addr_ << " beyond the host buffer ("
          << host_.size() << " bytes) ignored";
      SC_REPORT_ERROR("uwme/rtl/pci", msg.str().c_str());
      left_ = 0;
    }
    ++transfers_;
    up_words_left_ = up_ ? ceil_div(left_, 4) : 0;
    if (left_ > 0) start_burst();
    else phase_ = Phase::drain;
  }

  // This clock period on the PCI side.
  for (bool consumed = false; !consumed && phase_ != Phase::idle;) {
    switch (phase_) {
      case Phase::arbitration:
        if (phase_clocks_ == 0) {
          phase_ = Phase::address;
          phase_clocks_ = params_.address_clocks;
          continue;
        }
        --phase_clocks_;
        consumed = true;
        break;
      case Phase::address:
        if (phase_clocks_ == 0) {
          phase_ = Phase::data;
          continue;
        }
        --phase_clocks_;
        consumed = true;
        break;
      case Phase::data: {
        if (burst_left_ == 0) {
          phase_ = Phase::turnaround;
          phase_clocks_ = params_.turnaround_clocks;
          continue;
        }
        const std::uint64_t n = std::min<std::uint64_t>(4, burst_left_);
        if (word_clocks_ == 0) word_clocks_ = static_cast<int>(word_clocks(n, params_.bytes_per_clock));
        consumed = true;
        const bool can_complete = up_ ? !fifo_.empty() : fifo_.size() < static_cast<std::size_t>(params_.fifo_words);
        if (word_clocks_ == 1 && !can_complete) {
          ++wait_clocks_;  // wait state: the device side is not ready
          break;
        }
        if (--word_clocks_ > 0) break;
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
        burst_left_ -= n;
        left_ -= n;
        break;
      }
      case Phase::turnaround:
        if (phase_clocks_ == 0) {
          if (left_ > 0) {
            start_burst();
            continue;
          }
          phase_ = Phase::drain;
          continue;
        }
        --phase_clocks_;
        consumed = true;
        if (phase_clocks_ == 0 && left_ == 0) phase_ = Phase::drain;
        break;
      case Phase::drain:
        consumed = true;
        break;
      case Phase::idle:
        break;
    }
  }
  if (phase_ == Phase::drain && (up_ || fifo_.empty())) {
    done = true;
    phase_ = Phase::idle;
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
  const bool busy = phase_ != Phase::idle;
  if (busy != busy_) busy_o.write(busy_ = busy);
  if (done != done_) done_o.write(done_ = done);
}

}  // namespace uwme::rtl
