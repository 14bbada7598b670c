// SDR SDRAM channel + controller: see sdram.h for the timing, mapping and protocol.
#include "systemc_modules/frame_buffer/sdram.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace uwme::rtl {

Sdram::Sdram(const sc_core::sc_module_name& name, const SdramParams& params)
    : sc_core::sc_module(name), params_(params) {
  const int bits = params_.banks_bits + params_.row_bits + params_.col_bits;
  if (params_.banks_bits < 0 || params_.row_bits < 0 || params_.col_bits < 2 || bits > 30)
    throw std::invalid_argument("Sdram: bank/row/column bits out of range");
  if (params_.cas_latency < 1 || params_.t_rcd < 1 || params_.t_rp < 1 || params_.t_ras < 1 || params_.t_rrd < 1 ||
      params_.t_wr < 1 || params_.t_rfc < 1 || params_.t_refi <= params_.t_rfc + params_.t_rp || params_.max_burst < 1)
    throw std::invalid_argument("Sdram: timing parameters must be >= 1 clock and tREFI > tRFC + tRP");
  mem_.assign(std::size_t{1} << bits);
  banks_.resize(std::size_t{1} << params_.banks_bits);
  refresh_due_ = params_.refresh_enabled ? static_cast<std::uint64_t>(params_.t_refi) : ~std::uint64_t{0};
  SC_METHOD(on_clock);
  sensitive << clk_i.pos();
  dont_initialize();
}

Sdram::Decoded Sdram::decode(std::uint32_t a) const {
  const std::uint32_t col_mask = (1u << params_.col_bits) - 1u;
  const std::uint32_t bank_mask = (1u << params_.banks_bits) - 1u;
  return Decoded{(a >> params_.col_bits) & bank_mask, a >> (params_.col_bits + params_.banks_bits), a & col_mask};
}

std::uint32_t Sdram::encode(std::uint32_t bank, std::uint32_t row, std::uint32_t col) const {
  return (row << (params_.col_bits + params_.banks_bits)) | (bank << params_.col_bits) | col;
}

void Sdram::load_image(std::uint32_t base, const cv::Mat& gray) {
  if (gray.type() != CV_8UC1) throw std::invalid_argument("Sdram::load_image: CV_8UC1 expected");
  const std::uint64_t last = static_cast<std::uint64_t>(base) + gray.total();
  if (last > 4ull * mem_.size()) throw std::out_of_range("Sdram::load_image: image beyond the memory");
  for (int y = 0; y < gray.rows; ++y) {
    const std::uint8_t* row = gray.ptr<std::uint8_t>(y);
    for (int x = 0; x < gray.cols; ++x) {
      const std::uint32_t p = pixel_address(base, x, y, gray.cols);
      const unsigned shift = 8u * (p & 3u);
      std::uint32_t& w = mem_[p >> 2];
      w = (w & ~(0xFFu << shift)) | (static_cast<std::uint32_t>(row[x]) << shift);
    }
  }
}

cv::Mat Sdram::read_image(std::uint32_t base, int width, int height) const {
  const std::uint64_t last = static_cast<std::uint64_t>(base) + static_cast<std::uint64_t>(width) * height;
  if (width < 0 || height < 0 || last > 4ull * mem_.size())
    throw std::out_of_range("Sdram::read_image: image beyond the memory");
  cv::Mat out(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y) {
    std::uint8_t* row = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < width; ++x) {
      const std::uint32_t p = pixel_address(base, x, y, width);
      row[x] = static_cast<std::uint8_t>(mem_[p >> 2] >> (8u * (p & 3u)));
    }
  }
  return out;
}

void Sdram::trace(sc_core::sc_trace_file* tf) const {
  if (tf == nullptr) return;
  sc_core::sc_trace(tf, clk_i, clk_i.name());
  sc_core::sc_trace(tf, bus.req, bus.req.name());
  sc_core::sc_trace(tf, bus.we, bus.we.name());
  sc_core::sc_trace(tf, bus.addr, bus.addr.name());
  sc_core::sc_trace(tf, bus.wdata, bus.wdata.name());
  sc_core::sc_trace(tf, bus.burst, bus.burst.name());
  sc_core::sc_trace(tf, bus.ack, bus.ack.name());
  sc_core::sc_trace(tf, bus.rdata, bus.rdata.name());
  sc_core::sc_trace(tf, bus.rvalid, bus.rvalid.name());
}

void Sdram::start_refresh(std::uint64_t at) {
  std::uint64_t pre = std::max(at, cmd_free_);
  bool open = false;
  for (const Bank& b : banks_) {
    if (b.open_row >= 0) {
      open = true;
      pre = std::max(pre, b.pre_ready);
    }
  }
  std::uint64_t ref = open ? pre + static_cast<std::uint64_t>(params_.t_rp) : pre;
  for (const Bank& b : banks_) ref = std::max(ref, b.act_ready);
  const std::uint64_t end = ref + static_cast<std::uint64_t>(params_.t_rfc);
  for (Bank& b : banks_) {
    b.open_row = -1;
    b.act_ready = end;
  }
  cmd_free_ = std::max(cmd_free_, end);
  refresh_start_ = at;
  refresh_end_ = end;
  ++refreshes_;
  refresh_due_ += static_cast<std::uint64_t>(params_.t_refi);
}

std::uint64_t Sdram::schedule_word(std::uint32_t address, bool write, std::uint64_t earliest, bool first) {
  const Decoded d = decode(address);
  Bank& b = banks_[d.bank];
  std::uint64_t c = std::max(earliest, cmd_free_);
  if (b.open_row != static_cast<std::int64_t>(d.row)) {
    std::uint64_t act;
    if (b.open_row >= 0) {  // conflict: PRECHARGE, then ACTIVATE
      ++row_misses_;
      const std::uint64_t pre = std::max(c, b.pre_ready);
      act = pre + static_cast<std::uint64_t>(params_.t_rp);
    } else {
      ++row_empties_;
      act = c;
    }
    act = std::max(act, b.act_ready);
    if (any_act_) act = std::max(act, last_act_ + static_cast<std::uint64_t>(params_.t_rrd));
    last_act_ = act;
    any_act_ = true;
    b.open_row = d.row;
    b.rw_ready = act + static_cast<std::uint64_t>(params_.t_rcd);
    b.pre_ready = act + static_cast<std::uint64_t>(params_.t_ras);
  } else if (first) {
    ++row_hits_;
  }
  c = std::max(c, b.rw_ready);
  if (write) {
    if (has_read_) c = std::max(c, last_read_data_ + 1);  // DQ turnaround after read data
    last_write_ = c;
    has_write_ = true;
    b.pre_ready = std::max(b.pre_ready, c + static_cast<std::uint64_t>(params_.t_wr));
  } else {
    last_read_data_ = c + static_cast<std::uint64_t>(params_.cas_latency);
    has_read_ = true;
    b.pre_ready = std::max(b.pre_ready, c + 1);
  }
  cmd_free_ = c + 1;
  return c;
}

void Sdram::start_of_simulation() {
  if (params_.sleep_when_idle) period_ = clock_period(clk_i);
  clk_demand_.attach(clk_i);
}

std::uint64_t Sdram::cycle() const {
  if (period_ == sc_core::SC_ZERO_TIME || cycle_ == 0) return cycle_;
  const double edges = (sc_core::sc_time_stamp() - origin_) / period_;
  return std::max<std::uint64_t>(cycle_, static_cast<std::uint64_t>(std::ceil(edges - 1e-9)));
}

std::uint64_t Sdram::last_edge_now() const {
  // Index of the last edge at or before now: an edge at now itself has happened (a
  // req_i change is seen at the earliest in the delta after the edge's processes).
  return static_cast<std::uint64_t>((sc_core::sc_time_stamp() - origin_).value() / period_.value());
}

void Sdram::wake_lazily() {
  lazy_asleep_ = false;
  const std::uint64_t k = last_edge_now();
  // Edges cycle_ .. k had req_i = 0 and nothing in flight: the clocked model only ran
  // the refresh engine there, each refresh started exactly at its due edge.
  while (refresh_due_ <= k) start_refresh(refresh_due_);
  cycle_ = std::max(cycle_, k + 1);
  // ack_o as the clocked model registered it at edge k, for edge k + 1 (low during a
  // refresh in progress and from the edge before a due refresh on).
  const bool ack = cmd_free_ <= cycle_ && cycle_ < refresh_due_;
  if (ack != ack_) bus.ack.write(ack_ = ack);
  clk_demand_.set(true);
}

std::uint64_t Sdram::pending_refreshes() const {
  if (!lazy_asleep_) return 0;
  const std::uint64_t k = last_edge_now();
  if (refresh_due_ > k) return 0;
  return (k - refresh_due_) / static_cast<std::uint64_t>(params_.t_refi) + 1;
}

void Sdram::on_clock() {
  ++activations_;
  if (wake_only_) {  // woken between edges: work on the next edge (static sensitivity)
    wake_only_ = false;
    clk_demand_.set(true);
    return;
  }
  if (lazy_asleep_) {  // req_i changed: catch up the refresh engine, then the next edge
    wake_lazily();
    return;
  }
  std::uint64_t t = cycle_;
  if (period_ != sc_core::SC_ZERO_TIME) {
    if (t == 0) origin_ = sc_core::sc_time_stamp();
    else t = static_cast<std::uint64_t>(std::llround((sc_core::sc_time_stamp() - origin_) / period_));
  }
  cycle_ = t + 1;
  const bool req = bus.req.read();
  const bool lazy = params_.lazy_refresh && period_ != sc_core::SC_ZERO_TIME;
  // Clocked refresh, nothing to do: no request, no data in flight, ready, no refresh
  // about to start.
  if (!lazy && !req && returns_.empty() && !rvalid_ && ack_ && t + 1 < refresh_due_) {
    if (period_ != sc_core::SC_ZERO_TIME) {
      // Sleep until req_i changes or the edge before the refresh (to drop ack_o).
      const std::uint64_t target = refresh_due_ - 1;  // > t
      wake_only_ = true;
      clk_demand_.set(false);
      if (target == ~std::uint64_t{0} - 1) {
        next_trigger(bus.req.value_changed_event());
      } else {
        next_trigger(period_ * static_cast<double>(target - t - 1) + period_ / 2.0, bus.req.value_changed_event());
      }
    }
    return;
  }

  if (t >= refresh_due_) start_refresh(t);

  if (lazy && !req && returns_.empty() && !rvalid_) {
    // Lazy refresh: nothing a master can see happens before req_i rises (ack_o only
    // matters with req_i = 1), so sleep on req_i alone, even through refreshes; the
    // wake catches up edges t + 1 .. now. ack_o keeps its value meanwhile.
    lazy_asleep_ = true;
    clk_demand_.set(false);
    next_trigger(bus.req.value_changed_event());
    return;
  }

  if (req && bus.ack.read()) {  // a transfer at this edge
    if (write_left_ > 0) write_next_word(t);
    else accept_request(t);
  } else if (req) {
    ++stall_cycles_;
    if (!refresh_waited_ && refreshes_ > 0 && t >= refresh_start_ && t < refresh_end_) {
      ++refresh_collisions_;
      refresh_waited_ = true;
    }
  }
  drive_outputs(t);
}

void Sdram::write_next_word(std::uint64_t t) {
  // The next word of a write burst.
  const std::uint32_t a = write_addr_++;
  schedule_word(a, true, t, false);
  mem_[a] = bus.wdata.read();
  ++write_words_;
  --write_left_;
}

void Sdram::accept_request(std::uint64_t t) {
  // A new request: a write takes its first word now, a read schedules every word's return.
  ++requests_;
  refresh_waited_ = false;
  std::uint32_t len = bus.burst.read();
  const std::uint32_t addr = bus.addr.read();
  if (len < 1 || len > static_cast<std::uint32_t>(params_.max_burst) ||
      static_cast<std::uint64_t>(addr) + len > mem_.size()) {
    std::ostringstream msg;
    msg << "request at word address " << addr << " with burst " << len << " (1.." << params_.max_burst
        << ", memory of " << mem_.size() << " words) ignored";
    SC_REPORT_ERROR("uwme/rtl/sdram", msg.str().c_str());
  } else if (bus.we.read()) {
    schedule_word(addr, true, t, true);
    mem_[addr] = bus.wdata.read();
    ++write_words_;
    write_left_ = len - 1;
    write_addr_ = addr + 1;
  } else {
    for (std::uint32_t i = 0; i < len; ++i) {
      const std::uint64_t c = schedule_word(addr + i, false, t, i == 0);
      returns_.push_back(ReadReturn{c + static_cast<std::uint64_t>(params_.cas_latency), mem_[addr + i]});
      ++read_words_;
    }
  }
}

void Sdram::drive_outputs(std::uint64_t t) {
  // Read data the master samples at the next edge.
  const bool valid = !returns_.empty() && returns_.front().cycle == t + 1;
  if (valid) {
    bus.rdata.write(returns_.front().data);
    returns_.pop_front();
  }
  if (valid != rvalid_) bus.rvalid.write(rvalid_ = valid);
  // Ready for a transfer at the next edge?
  const bool ack = cmd_free_ <= t + 1 && t + 1 < refresh_due_;
  if (ack != ack_) bus.ack.write(ack_ = ack);
}

}  // namespace uwme::rtl
