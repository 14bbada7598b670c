// Address generator / window prefetch: see address_generator.h.
#include "systemc_modules/address_generator/address_generator.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "systemc_modules/common/register_write.h"

namespace uwme::rtl {

namespace {
constexpr const char* kMsg = "uwme/rtl/address_generator";

// round(num / den), den > 0, halves away from zero (the projection divider).
std::int64_t div_round(std::int64_t num, std::int64_t den) {
  const std::int64_t mag = num < 0 ? -num : num;
  const std::int64_t q = (2 * mag + den) / (2 * den);
  return num < 0 ? -q : q;
}
}  // namespace

AddressGenerator::AddressGenerator(const sc_core::sc_module_name& name, const AddressGeneratorParams& params)
    : sc_core::sc_module(name),
      params_(params),
      n_(params.match.corr_window),
      a_((params.match.corr_window - 1) / 2),
      p_((params.match.search_window - 1) / 2),
      side_(params.match.search_window) {
  if (params_.cdc_depth < 4) SC_REPORT_FATAL(kMsg, "cdc_depth must be >= 4");
  if (params_.max_burst < 1) SC_REPORT_FATAL(kMsg, "max_burst must be >= 1");
  if (params_.cdc_depth < params_.max_burst + 2) SC_REPORT_FATAL(kMsg, "cdc_depth must be >= max_burst + 2");
  if (params_.corner_fifo_depth < 1) SC_REPORT_FATAL(kMsg, "corner_fifo_depth must be >= 1");
  if (params_.width < side_ || params_.height < side_) SC_REPORT_FATAL(kMsg, "image smaller than the search window");
  fifo_.resize(static_cast<std::size_t>(params_.cdc_depth));
  corner_ready_ = true;
  SC_METHOD(on_mem_clock);
  sensitive << clk_mem_i.pos();
  dont_initialize();
  SC_METHOD(on_fc_clock);
  sensitive << clk_i.pos();
  dont_initialize();
  if (params_.keep_predicted) {
    predicted = std::make_unique<PredictedCentrePorts>();
    predicted_.assign(static_cast<std::size_t>(params_.corner_fifo_depth), {0, 0});
    SC_METHOD(read_predicted);
    sensitive << predicted->point_i << predicted_written_;
  }
}

void AddressGenerator::read_predicted() {
  const std::uint32_t i = predicted->point_i.read();
  const auto& e = i < predicted_.size() ? predicted_[i] : predicted_.front();
  predicted->px_o.write(e.first);
  predicted->py_o.write(e.second);
}

void AddressGenerator::add_window(bool ref, std::uint32_t base, int x0, int y0, int side) {
  std::deque<Pending>& pend = ref ? pend_ref_ : pend_cur_;
  for (int i = 0; i < side; ++i) {
    // eq. 6.11: pixel address of the row's first pixel; its words w0 … w1.
    const std::uint32_t p0 = base + static_cast<std::uint32_t>(y0 + i) * static_cast<std::uint32_t>(params_.width) +
                             static_cast<std::uint32_t>(x0);
    const std::uint32_t p1 = p0 + static_cast<std::uint32_t>(side) - 1;
    const std::uint32_t w0 = p0 >> 2, w1 = p1 >> 2;
    for (std::uint32_t w = w0; w <= w1; ++w) {
      Pending d;
      d.sel = ref;
      d.lo = static_cast<std::uint8_t>(w == w0 ? (p0 & 3u) : 0u);
      d.hi = static_cast<std::uint8_t>(w == w1 ? (p1 & 3u) : 3u);
      d.addr = static_cast<std::uint16_t>(i * side + static_cast<int>(4 * w + d.lo - p0));
      pend.push_back(d);
    }
    for (std::uint32_t w = w0; w <= w1; w += static_cast<std::uint32_t>(params_.max_burst))
      bursts_.push_back(Burst{ref, w, std::min<std::uint32_t>(static_cast<std::uint32_t>(params_.max_burst), w1 - w + 1)});
  }
}

void AddressGenerator::plan_point() {
  const int W = params_.width, H = params_.height;
  const int x = static_cast<int>(point_addr_ % static_cast<std::uint32_t>(W));
  const int y = static_cast<int>(point_addr_ / static_cast<std::uint32_t>(W));
  if (x < a_ || y < a_ || x > W - 1 - a_ || y > H - 1 - a_)
    SC_REPORT_ERROR(kMsg, "corner too close to the border for its correlation window");
  int px = x, py = y;
  if (predict_i.read()) {
    std::array<std::int64_t, 9> h;
    for (std::size_t i = 0; i < h.size(); ++i) h[i] = prediction_i[i].read();
    const std::int64_t X = h[0] * x + h[1] * y + h[2];
    const std::int64_t Y = h[3] * x + h[4] * y + h[5];
    const std::int64_t Wh = h[6] * x + h[7] * y + h[8];
    if (Wh > 0) {
      constexpr std::int64_t kLimit = 1 << 24;
      px = static_cast<int>(std::clamp(div_round(X, Wh), -kLimit, kLimit));
      py = static_cast<int>(std::clamp(div_round(Y, Wh), -kLimit, kLimit));
    }
  }
  if (params_.keep_predicted) {
    // The unclamped centre for the texture unit's window check, saturated (see the header).
    if (point_index_ < predicted_.size())
    {
      predicted_[point_index_] = {std::clamp(px, -1, W), std::clamp(py, -1, H)};
      predicted_written_.notify(sc_core::SC_ZERO_TIME);  // the read port follows a write to its entry
    }
    else
      SC_REPORT_ERROR(kMsg, "more points in a frame than the predicted-centre register file holds");
    point_index_ = point_last_ ? 0 : point_index_ + 1;
  }
  // Clamp: the whole (2p+1)² window inside the image.
  cx_ = x;
  cy_ = y;
  sx_ = std::clamp(px, p_, std::max(p_, W - 1 - p_));
  sy_ = std::clamp(py, p_, std::max(p_, H - 1 - p_));
  add_window(false, params_.cur_base, x - a_, y - a_, n_);
  add_window(true, params_.ref_base, sx_ - p_, sy_ - p_, side_);
}

void AddressGenerator::start_of_simulation() {
  // The load pipeline sleeps only on a real clock (frame_cycles() is measured in its periods).
  fc_period_ = clock_period(clk_i);
  mem_period_ = clock_period(clk_mem_i);
  mem_demand_.attach(clk_mem_i);
  fc_demand_.attach(clk_i);
  wake_fetch_ |= corner_valid_i.value_changed_event();
  wake_fetch_ |= cdc_rptr.value_changed_event();
  wake_load_ |= cdc_wptr.value_changed_event();
  wake_load_ |= ready_i.value_changed_event();
}

void AddressGenerator::on_mem_clock() {
  if (!mem_clocked_) {  // woken by an input change: resume at the next edge
    if (room_asleep_) {
      // Waiting for FIFO room: a read-pointer change that still leaves too little room
      // would only move through the synchroniser on the coming edges. Stay asleep.
      const std::uint32_t r = cdc_rptr.read();
      if (r != rptr_changes_.back().value) rptr_changes_.push_back({sc_core::sc_time_stamp(), r});
      follow_rptr_sync();
      if (corner_valid_i.read() == corner_valid_asleep_ && !room_with(r)) {
        next_trigger(wake_fetch_);
        return;
      }
      room_asleep_ = false;
    }
    mem_clocked_ = true;
    mem_demand_.set(true);
    next_trigger(clk_mem_i.posedge_event());
    return;
  }
  ++mem_activations_;
  const std::uint32_t depth = static_cast<std::uint32_t>(params_.cdc_depth);
  // Read-pointer synchroniser (two registers).
  rptr_sync_[1] = rptr_sync_[0];
  rptr_sync_[0] = cdc_rptr.read();

  // Corner input FIFO.
  if (corner_ready_ && corner_valid_i.read()) corners_.emplace_back(corner_addr_i.read(), corner_last_i.read());
  take_request();
  // Read data into the crossing FIFO (room was reserved when the burst was issued).
  if (cur_mem.rvalid.read()) take_word(pend_cur_, outstanding_cur_, cur_mem.rdata.read());
  if (ref_mem.rvalid.read()) take_word(pend_ref_, outstanding_ref_, ref_mem.rdata.read());
  const bool blocked = sequence_point();
  if (fifo_used_mem() > depth) SC_REPORT_ERROR(kMsg, "crossing FIFO overflow");
  const bool busy = state_ == FetchState::Project || req_ || outstanding_cur_ + outstanding_ref_ > 0;
  if (busy) ++fetch_cycles_;

  write_if_changed(cdc_wptr, wptr_);
  write_if_changed(cur_mem.req, req_ && !req_ref_);
  write_if_changed(ref_mem.req, req_ && req_ref_);
  corner_ready_ = corners_.size() < static_cast<std::size_t>(params_.corner_fifo_depth);
  write_if_changed(corner_ready_o, corner_ready_);

  // Sleep: nothing to do, or waiting only for room in the FIFO; the synchroniser settled
  // and no corner transfer possible at the next edge.
  const bool settled = rptr_sync_[0] == rptr_sync_[1] && cdc_rptr.read() == rptr_sync_[0];
  const bool idle = state_ == FetchState::Idle && corners_.empty() && !req_ &&
                    outstanding_cur_ + outstanding_ref_ == 0;
  if (params_.sleep_when_idle && (idle || blocked) && settled && !(corner_ready_ && corner_valid_i.read())) {
    mem_clocked_ = false;
    mem_demand_.set(false);
    next_trigger(wake_fetch_);
    room_asleep_ = blocked && params_.follow_rptr_asleep && mem_period_ != sc_core::SC_ZERO_TIME &&
                   !mem_demand_.clock_observed();
    if (room_asleep_) {
      sync_edge_ = sc_core::sc_time_stamp();
      rptr_changes_.assign(1, RptrChange{sync_edge_, rptr_sync_[0]});
      corner_valid_asleep_ = corner_valid_i.read();
    }
  }
}

bool AddressGenerator::burst_fits(std::uint32_t rptr) const {
  // Room for every word in flight, the next burst and one command entry.
  return wptr_ - rptr + outstanding_cur_ + outstanding_ref_ + bursts_.front().len + 1 <=
         static_cast<std::uint32_t>(params_.cdc_depth);
}

bool AddressGenerator::command_fits(std::uint32_t rptr) const {
  return wptr_ - rptr + 1 <= static_cast<std::uint32_t>(params_.cdc_depth);
}

bool AddressGenerator::room_with(std::uint32_t rptr) const {
  if (state_ == FetchState::Fetch && !req_ && !bursts_.empty()) return burst_fits(rptr);
  if (state_ == FetchState::Command) return command_fits(rptr);
  return true;  // not blocked on room
}

void AddressGenerator::follow_rptr_sync() {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  const sc_dt::uint64 p = mem_period_.value(), since = (now - sync_edge_).value();
  std::uint64_t k = since / p;  // edges after sync_edge_ up to now
  // An edge at now itself has passed, unless this is the first delta of now: the edge's
  // processes run one delta after the clock's (docs/clocks.md).
  if (k > 0 && since % p == 0 && sc_core::sc_delta_count_at_current_time() == 0) --k;
  if (k == 0) return;
  // The change an edge samples: the last one before it (the list is in time order and
  // its first entry is dated sync_edge_, before every edge here).
  auto sampled_at = [this](const sc_core::sc_time& edge) {
    std::size_t last = 0;
    for (std::size_t i = 1; i < rptr_changes_.size(); ++i)
      if (rptr_changes_[i].at < edge) last = i;
    return last;
  };
  // A two-register synchroniser after k edges holds the samples of the last two.
  sc_core::sc_time edge;
  for (std::uint64_t j = k > 2 ? k - 1 : 1; j <= k; ++j) {
    edge = sync_edge_ + sc_core::sc_time::from_value(p * j);
    rptr_sync_[1] = rptr_sync_[0];
    rptr_sync_[0] = rptr_changes_[sampled_at(edge)].value;
  }
  // What later edges can sample: the value at `edge` (its change, now dated `edge`) and
  // the changes from `edge` on.
  rptr_changes_.erase(rptr_changes_.begin(), rptr_changes_.begin() + static_cast<std::ptrdiff_t>(sampled_at(edge)));
  rptr_changes_.front().at = edge;
  sync_edge_ = edge;
}

void AddressGenerator::take_request() {
  // SDRAM request transfer at this edge.
  if (!req_) return;
  const bool ack = req_ref_ ? ref_mem.ack.read() : cur_mem.ack.read();
  if (ack) {
    (req_ref_ ? outstanding_ref_ : outstanding_cur_) += bursts_.front().len;
    bursts_.pop_front();
    req_ = false;
    ++requests_;
  } else {
    ++sdram_wait_;
  }
}

void AddressGenerator::take_word(std::deque<Pending>& pend, std::uint32_t& outstanding, std::uint32_t data) {
  if (pend.empty() || outstanding == 0) {
    SC_REPORT_ERROR(kMsg, "unexpected read data");
    return;
  }
  const Pending d = pend.front();
  pend.pop_front();
  --outstanding;
  ++words_read_;
  Entry& e = fifo_[wptr_ % static_cast<std::uint32_t>(params_.cdc_depth)];
  e = Entry{};
  e.sel = d.sel;
  e.data = data;
  e.lo = d.lo;
  e.hi = d.hi;
  e.addr = d.addr;
  ++wptr_;
}

bool AddressGenerator::sequence_point() {
  // Point sequencer: next corner -> projection -> window bursts -> start command.
  bool blocked = false;
  if (state_ == FetchState::Idle && !corners_.empty()) {
    point_addr_ = corners_.front().first;
    point_last_ = corners_.front().second;
    corners_.pop_front();
    state_ = FetchState::Project;
    countdown_ = params_.project_latency;
  }
  if (state_ == FetchState::Project && --countdown_ <= 0) {
    plan_point();
    state_ = FetchState::Fetch;
  }
  if (state_ == FetchState::Fetch) {
    if (!req_ && !bursts_.empty()) blocked = issue_burst();
    if (!req_ && bursts_.empty() && outstanding_cur_ + outstanding_ref_ == 0) state_ = FetchState::Command;
  }
  if (state_ == FetchState::Command) {
    if (command_fits(rptr_sync_[1])) {
      Entry& e = fifo_[wptr_ % static_cast<std::uint32_t>(params_.cdc_depth)];
      e = Entry{};
      e.command = true;
      e.cx = static_cast<std::uint16_t>(cx_);
      e.cy = static_cast<std::uint16_t>(cy_);
      e.sx = static_cast<std::uint16_t>(sx_);
      e.sy = static_cast<std::uint16_t>(sy_);
      e.last = point_last_;
      ++wptr_;
      state_ = FetchState::Idle;
    } else {
      blocked = true;
    }
  }
  return blocked;
}

bool AddressGenerator::issue_burst() {
  // Returns whether the fetch is blocked (waiting only for FIFO room).
  const Burst& b = bursts_.front();
  // Switch memories only when the other one's data are all in (one FIFO write per clock).
  const bool other_busy = b.ref ? outstanding_cur_ > 0 : outstanding_ref_ > 0;
  if (!other_busy && burst_fits(rptr_sync_[1])) {
    req_ = true;
    req_ref_ = b.ref;
    sc_core::sc_out<std::uint32_t>& addr = b.ref ? ref_mem.addr : cur_mem.addr;
    sc_core::sc_out<std::uint32_t>& burst = b.ref ? ref_mem.burst : cur_mem.burst;
    addr.write(b.word);
    burst.write(b.len);
    return false;
  }
  return !other_busy && outstanding_cur_ + outstanding_ref_ == 0;
}

void AddressGenerator::on_fc_clock() {
  if (!fc_clocked_) {
    fc_clocked_ = true;
    fc_demand_.set(true);
    next_trigger(clk_i.posedge_event());
    return;
  }
  ++fc_activations_;
  const std::uint32_t depth = static_cast<std::uint32_t>(params_.cdc_depth);
  wptr_sync_[1] = wptr_sync_[0];
  wptr_sync_[0] = cdc_wptr.read();

  bool we = false, start = false, last = false;
  const bool ready = !started_last_ && ready_i.read();  // ready_o is stale right after a start
  if (rptr_ != wptr_sync_[1]) {
    in_frame_ = true;
    const Entry& e = fifo_[rptr_ % depth];
    if (!e.command) {
      // The whole entry in one write: lanes lo..hi shifted down to byte 0, the bytes
      // above count cleared.
      const unsigned count = static_cast<unsigned>(e.hi - e.lo) + 1u;
      const std::uint32_t mask = count >= 4 ? 0xFFFFFFFFu : (1u << (8 * count)) - 1u;
      we = true;
      buf_sel_o.write(e.sel);
      buf_addr_o.write(e.addr);
      buf_data_o.write((e.data >> (8 * e.lo)) & mask);
      buf_count_o.write(static_cast<std::uint8_t>(count));
      ++load_cycles_;
      ++rptr_;
    } else if (ready) {
      start = true;
      point_cx_o.write(e.cx);
      point_cy_o.write(e.cy);
      search_cx_o.write(e.sx);
      search_cy_o.write(e.sy);
      last = e.last;
      ++rptr_;
      ++points_started_;
    }
  }
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  if (in_frame_) {
    if (!frame_open_) {
      frame_open_ = true;
      frame_t0_ = now;
    }
    if (ready && !start) ++stall_cycles_;
    if (last) {
      in_frame_ = false;
      frame_open_ = false;
      frame_cycles_ += fc_period_ == sc_core::SC_ZERO_TIME
                           ? 0
                           : static_cast<std::uint64_t>(std::llround((now - frame_t0_) / fc_period_)) + 1;
    }
  }
  write_if_changed(cdc_rptr, rptr_);
  write_if_changed(buf_we_o, we);
  write_if_changed(start_o, start);
  write_if_changed(frame_done_o, last);
  started_last_ = start;

  // Sleep: outside a frame with nothing in the FIFO, or with a start command at the head
  // while the matcher is not ready (then also woken by ready_i). Only with the write
  // pointer synchroniser settled, so that sleeping changes no timing.
  const bool settled = wptr_sync_[0] == wptr_sync_[1] && cdc_wptr.read() == wptr_sync_[0];
  const bool head_command = rptr_ != wptr_sync_[1] && fifo_[rptr_ % depth].command;
  if (params_.sleep_when_idle && settled && !we && !start && fc_period_ != sc_core::SC_ZERO_TIME) {
    if (!in_frame_ && rptr_ == wptr_sync_[1]) {
      fc_clocked_ = false;
      fc_demand_.set(false);
      next_trigger(cdc_wptr.value_changed_event());
    } else if (head_command && !ready_i.read()) {
      fc_clocked_ = false;
      fc_demand_.set(false);
      next_trigger(wake_load_);
    }
  }
}

void AddressGenerator::trace(sc_core::sc_trace_file* tf) const {
  if (tf == nullptr) return;
  const std::string n = name();
  auto t = [&](const auto& obj, const char* leaf) { sc_core::sc_trace(tf, obj, n + "." + leaf); };
  t(clk_mem_i, "clk_mem_i");
  t(corner_valid_i, "corner_valid_i");
  t(corner_addr_i, "corner_addr_i");
  t(corner_last_i, "corner_last_i");
  t(corner_ready_o, "corner_ready_o");
  t(cur_mem.req, "cur_req_o");
  t(cur_mem.addr, "cur_addr_o");
  t(cur_mem.burst, "cur_burst_o");
  t(cur_mem.ack, "cur_ack_i");
  t(cur_mem.rvalid, "cur_rvalid_i");
  t(cur_mem.rdata, "cur_rdata_i");
  t(ref_mem.req, "ref_req_o");
  t(ref_mem.addr, "ref_addr_o");
  t(ref_mem.burst, "ref_burst_o");
  t(ref_mem.ack, "ref_ack_i");
  t(ref_mem.rvalid, "ref_rvalid_i");
  t(ref_mem.rdata, "ref_rdata_i");
  t(clk_i, "clk_i");
  t(buf_we_o, "buf_we_o");
  t(buf_sel_o, "buf_sel_o");
  t(buf_addr_o, "buf_addr_o");
  t(buf_data_o, "buf_data_o");
  t(buf_count_o, "buf_count_o");
  t(start_o, "start_o");
  t(point_cx_o, "point_cx_o");
  t(point_cy_o, "point_cy_o");
  t(search_cx_o, "search_cx_o");
  t(search_cy_o, "search_cy_o");
  t(ready_i, "ready_i");
  t(frame_done_o, "frame_done_o");
  t(cdc_wptr, "cdc_wptr");
  t(cdc_rptr, "cdc_rptr");
}

}  // namespace uwme::rtl
