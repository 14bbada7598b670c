#include "systemc_modules/matcher/matcher.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>

#include "reference_model/bit_widths.h"
#include "systemc_modules/common/register_write.h"

namespace uwme::rtl {

namespace {
constexpr const char* kMsg = "uwme/rtl/matcher";
}

Matcher::Matcher(const sc_core::sc_module_name& name, const MatcherParams& params)
    : sc_core::sc_module(name),
      params_(params),
      n_(params.match.corr_window),
      p_((params.match.search_window - 1) / 2),
      a_((params.match.corr_window - 1) / 2),
      k_(params.match.search_window - (params.match.corr_window - 1)),
      side_(params.match.search_window),
      fifo_capacity_(params.fifo_depth + std::max(params.match.arrays, 1) - 1) {
  if (params_.fifo_depth < 1) SC_REPORT_FATAL(kMsg, "fifo_depth must be ≥ 1");
  if (params_.match.arrays < 1) SC_REPORT_FATAL(kMsg, "match.arrays must be ≥ 1");
  static_assert(widths::kPixelBits == 8, "8-bit pixels");
  for (int l = 0; l < params_.match.arrays; ++l) lanes_.push_back(std::make_unique<Lane>(params_));
  SC_METHOD(on_clock);
  sensitive << clk_i.pos();
  dont_initialize();
}

void Matcher::start_of_simulation() {
  clk_demand_.attach(clk_i);
  period_ = clock_period(clk_i);
  bulk_ = params_.bulk_steps && !params_.probes && period_ != sc_core::SC_ZERO_TIME;
  for (sc_core::sc_event_or_list* list : {&wake_inputs_, &wake_inputs_or_consumer_}) {
    *list |= start_i.value_changed_event();
    *list |= buf_we_i.value_changed_event();
    *list |= rst_i.value_changed_event();
  }
  wake_inputs_or_consumer_ |= result_ready_i.value_changed_event();
}

Matcher::Lane::Lane(const MatcherParams& p)
    : k(p.match.search_window - (p.match.corr_window - 1)),
      array(make_pe_array(p.match.array, p.match.corr_window, p.match.search_window)),
      ppe(p.match.corr_window, p.sqrt_stages) {
  for (int b = 0; b < 2; ++b) {
    corr[b].assign(static_cast<std::size_t>(p.match.corr_window * p.match.corr_window), 0);
    search[b].assign(static_cast<std::size_t>(p.match.search_window * p.match.search_window), 0);
  }
}

void Matcher::Lane::reset() {
  array->reset();
  ppe.reset();
  best_found = false;
  best_score = 0;
}

void Matcher::backdoor_load(const std::uint8_t* corr, const std::uint8_t* search) {
  Lane& lane = *lanes_[static_cast<std::size_t>(load_lane_)];
  std::memcpy(lane.corr[lane.load_bank].data(), corr, lane.corr[lane.load_bank].size());
  std::memcpy(lane.search[lane.load_bank].data(), search, lane.search[lane.load_bank].size());
}

void Matcher::reset_state() {
  for (auto& lane : lanes_) lane->reset();
  load_lane_ = 0;
  fifo_.clear();
  in_flight_ = 0;
  ready_ = true;
  done_pulse_ = false;
}

std::uint64_t Matcher::pending_steps() const {
  if (clocked_ || bulk_left_ == 0) return 0;
  return static_cast<std::uint64_t>(std::min(elapsed_edges(), bulk_left_));
}

std::int64_t Matcher::elapsed_edges() const {
  // Posedges lie on last_edge_ + k·period (sc_clock and GatedClock alike); an edge at the
  // current time has passed (wakes come in a later delta than the edge, or off the grid).
  return static_cast<std::int64_t>((sc_core::sc_time_stamp() - last_edge_).value() / period_.value());
}

bool Matcher::compute_ready() const {
  // ready_o rises two clocks before the array's last step, so that a driver that sees it
  // and pulses start_i at once starts the next point in the clock of that last step: the
  // array then runs points back to back, one per T_PE clocks.
  return lanes_[static_cast<std::size_t>(load_lane_)]->array->remaining() <= 2 &&
         static_cast<int>(fifo_.size()) + in_flight_ < fifo_capacity_;
}

bool Matcher::arrays_busy() const {
  for (const auto& lane : lanes_)
    if (lane->array->busy()) return true;
  return false;
}

bool Matcher::Lane::advance(MatcherResult& result, int p, int a, std::int32_t min_score) {
  // Max block (from the PPE output register of the last edge). Strictly greater
  // replaces, flagged candidates never win: ties go to the first in scan order.
  bool done = false;
  const PpeOutput& po = ppe.out();
  if (po.valid) {
    if (po.tag.first) best_found = false;
    if (!po.zero_variance && (!best_found || po.score > best_score)) {
      best_found = true;
      best_score = po.score;
      best_u = po.tag.u;
      best_v = po.tag.v;
    }
    if (po.tag.last) {
      result.cx = po.tag.ctx.cx;
      result.cy = po.tag.ctx.cy;
      result.found = best_found;
      result.score = best_found ? best_score : 0;
      result.rx = static_cast<std::uint16_t>(po.tag.ctx.sx - p + a + (best_found ? best_u : 0));
      result.ry = static_cast<std::uint16_t>(po.tag.ctx.sy - p + a + (best_found ? best_v : 0));
      result.kept = best_found && best_score >= min_score;
      done = true;
    }
  }
  // PPE (from the array output register of the last edge).
  {
    const ArrayResult& ar = array->out();
    PpeTag tag;
    tag.u = ar.u;
    tag.v = ar.v;
    tag.first = ar.u == 0 && ar.v == 0;
    tag.last = ar.u == k - 1 && ar.v == k - 1;
    tag.ctx = ar.ctx;
    ppe.step(ar.valid, ar.sums, tag);
  }
  // PE array.
  array->step();
  return done;
}

bool Matcher::advance() {
  // Lanes finish in point order (same schedule, started in order at different edges),
  // so at most one result enters the FIFO per edge.
  bool done = false;
  for (auto& lane : lanes_) {
    if (lane->array->busy()) ++array_steps_;
    MatcherResult r;
    if (!lane->advance(r, p_, a_, params_.match.min_score_fixed)) continue;
    if (done) SC_REPORT_ERROR(kMsg, "internal: two lanes finished at the same edge");
    if (static_cast<int>(fifo_.size()) >= fifo_capacity_) SC_REPORT_ERROR(kMsg, "result FIFO overflow");
    fifo_.push_back(r);
    --in_flight_;
    done = true;
  }
  return done;
}

std::int64_t Matcher::Lane::steps_to_output_change() const {
  // A result entering the FIFO one step after the point's last candidate reaches the PPE
  // output register; the array's last step (array_busy may fall).
  const std::int64_t r = array->remaining();
  const std::int64_t ppe_in_to_out = ppe.latency_cycles();  // array output register -> PPE output
  std::int64_t s = std::numeric_limits<std::int64_t>::max();
  const ArrayResult& ar = array->out();
  if (const int d = ppe.steps_to_last_out(); d >= 0)
    s = d + 1;
  else if (ar.valid && ar.u == k - 1 && ar.v == k - 1)
    s = ppe_in_to_out + 1;
  else if (r > 0)
    s = r + ppe_in_to_out + 1;
  if (r > 0) s = std::min(s, r);
  return s;
}

std::int64_t Matcher::steps_to_output_change() const {
  // Edges after this one until the first at which a port or array_busy changes if the
  // inputs stay quiet: a result entering the FIFO (done_o, result_*, busy_o), an array's
  // last step (any lane), ready_o rising two steps before the next lane's last step (if
  // the FIFO has room: only a pop or a start changes the room).
  std::int64_t s = std::numeric_limits<std::int64_t>::max();
  for (const auto& lane : lanes_) s = std::min(s, lane->steps_to_output_change());
  const std::int64_t r = lanes_[static_cast<std::size_t>(load_lane_)]->array->remaining();
  if (r > 2 && static_cast<int>(fifo_.size()) + in_flight_ < fifo_capacity_) s = std::min(s, r - 2);
  return s;
}

void Matcher::catch_up() {
  if (bulk_left_ == 0) return;  // idle sleep: nothing moves on the skipped edges
  const std::int64_t edges = elapsed_edges();
  if (edges > bulk_left_) SC_REPORT_ERROR(kMsg, "internal: woken after the edge a bulk sleep was planned to end at");
  const bool ready = ready_, busy = arrays_busy();
  for (std::int64_t e = 0; e < std::min(edges, bulk_left_); ++e) {
    ++active_cycles_;
    ++busy_cycles_;  // in_flight_ > 0 throughout a bulk sleep
    const bool done = advance();
    ready_ = compute_ready();
    // The plan guarantees these; checked because a wrong plan would move an output.
    if (done || ready_ != ready || arrays_busy() != busy)
      SC_REPORT_ERROR(kMsg, "internal: a bulk step changed an output");
  }
  last_edge_ += period_ * static_cast<double>(edges);
  bulk_left_ = 0;
}

void Matcher::on_clock() {
  ++activations_;
  if (!clocked_) {  // woken from sleep: step the edges slept through, resume at the next edge
    catch_up();
    clocked_ = true;
    clk_demand_.set(true);
    next_trigger(clk_i.posedge_event());
    return;
  }
  last_edge_ = sc_core::sc_time_stamp();
  ++active_cycles_;
  if (in_flight_ > 0) ++busy_cycles_;
  if (rst_i.read()) {
    reset_state();
    write_outputs(false);
    return;
  }
  // FIFO pop: the consumer took the head it saw at this edge.
  if (!fifo_.empty() && result_ready_i.read()) fifo_.pop_front();

  const bool done = advance();

  // Window-buffer write port (load bank): bytes addr … addr + count − 1, byte k of the
  // data word to address addr + k (bank (addr + k) mod 4: each bank at most once).
  if (buf_we_i.read()) {
    const unsigned addr = buf_addr_i.read(), count = buf_count_i.read();
    const std::uint32_t data = buf_data_i.read();
    Lane& lane = *lanes_[static_cast<std::size_t>(load_lane_)];
    std::vector<std::uint8_t>& buf = buf_sel_i.read() ? lane.search[lane.load_bank] : lane.corr[lane.load_bank];
    if (count < 1 || count > 4)
      SC_REPORT_ERROR(kMsg, "buf_count_i outside 1..4");
    else if (addr + count > buf.size())
      SC_REPORT_ERROR(kMsg, "buf_addr_i + buf_count_i outside the window buffer");
    else
      for (unsigned k = 0; k < count; ++k) buf[addr + k] = static_cast<std::uint8_t>(data >> (8 * k));
  }
  // Start of a point: the bank just loaded goes to the array.
  if (start_i.read()) {
    Lane& lane = *lanes_[static_cast<std::size_t>(load_lane_)];
    if (!ready_ || lane.array->busy()) {
      SC_REPORT_ERROR(kMsg, "start_i while ready_o is low (point dropped)");
    } else {
      PointContext ctx;
      ctx.cx = point_cx_i.read();
      ctx.cy = point_cy_i.read();
      ctx.sx = search_cx_i.read();
      ctx.sy = search_cy_i.read();
      lane.array->start(lane.corr[lane.load_bank].data(), lane.search[lane.load_bank].data(), ctx);
      lane.load_bank ^= 1;
      load_lane_ = (load_lane_ + 1) % static_cast<int>(lanes_.size());
      ++points_started_;
      ++in_flight_;
    }
  }
  ready_ = compute_ready();
  write_outputs(done);

  // Sleep while no input asks for this clock: until an input changes, or with a point in
  // flight (bulk steps) at the latest until half a clock before the next output change.
  if (done || start_i.read() || buf_we_i.read() || (!fifo_.empty() && result_ready_i.read())) return;
  std::int64_t steps = 0;  // 0: no timed wake
  if (in_flight_ > 0) {
    if (!bulk_) return;
    steps = steps_to_output_change();
    if (steps < 3) return;  // a sleep of one edge or less saves nothing
  }
  clocked_ = false;
  clk_demand_.set(false);
  bulk_left_ = steps > 0 ? steps - 1 : 0;
  // With bulk steps result_ready_i is listened to only when it can pop (the FIFO fills
  // only at an edge the process is clocked on): a consumer toggling it would wake the process.
  const sc_core::sc_event_or_list& wake = (bulk_ && fifo_.empty()) ? wake_inputs_ : wake_inputs_or_consumer_;
  if (steps == 0)
    next_trigger(wake);
  else
    next_trigger(period_ * static_cast<double>(steps - 1) + period_ / 2.0, wake);
}

void Matcher::write_outputs(bool done) {
  write_if_changed(ready_o, ready_);
  write_if_changed(busy_o, in_flight_ > 0);
  write_if_changed(done_o, done);
  write_if_changed(array_busy, arrays_busy());
  write_if_changed(result_valid_o, !fifo_.empty());
  if (!fifo_.empty()) {
    const MatcherResult& h = fifo_.front();
    write_if_changed(result_cx_o, h.cx);
    write_if_changed(result_cy_o, h.cy);
    write_if_changed(result_rx_o, h.rx);
    write_if_changed(result_ry_o, h.ry);
    write_if_changed(result_score_o, h.score);
    write_if_changed(result_found_o, h.found);
    write_if_changed(result_kept_o, h.kept);
  }
  if (params_.probes) {
    const Lane& lane0 = *lanes_.front();
    const ArrayResult& ar = lane0.array->out();
    array_valid.write(ar.valid);
    if (ar.valid) {
      array_u.write(ar.u);
      array_v.write(ar.v);
      array_sum1.write(ar.sums.sum1);
      array_sum2.write(ar.sums.sum2);
      array_sum3.write(ar.sums.sum3);
      array_sum4.write(ar.sums.sum4);
      array_sum5.write(ar.sums.sum5);
    }
    const PpeOutput& po = lane0.ppe.out();
    ppe_valid.write(po.valid);
    if (po.valid) {
      ppe_u.write(po.tag.u);
      ppe_v.write(po.tag.v);
      ppe_score.write(po.score);
      ppe_zero.write(po.zero_variance);
    }
  }
  trace_fifo_count_ = static_cast<std::int32_t>(fifo_.size());
  trace_in_flight_ = in_flight_;
}

void Matcher::trace(sc_core::sc_trace_file* tf) const {
  const std::string n = name();
  auto t = [&](const auto& obj, const char* leaf) { sc_core::sc_trace(tf, obj, n + "." + leaf); };
  t(clk_i, "clk_i");
  t(rst_i, "rst_i");
  t(buf_we_i, "buf_we_i");
  t(buf_sel_i, "buf_sel_i");
  t(buf_addr_i, "buf_addr_i");
  t(buf_data_i, "buf_data_i");
  t(buf_count_i, "buf_count_i");
  t(start_i, "start_i");
  t(point_cx_i, "point_cx_i");
  t(point_cy_i, "point_cy_i");
  t(search_cx_i, "search_cx_i");
  t(search_cy_i, "search_cy_i");
  t(ready_o, "ready_o");
  t(busy_o, "busy_o");
  t(done_o, "done_o");
  t(result_valid_o, "result_valid_o");
  t(result_ready_i, "result_ready_i");
  t(result_cx_o, "result_cx_o");
  t(result_cy_o, "result_cy_o");
  t(result_rx_o, "result_rx_o");
  t(result_ry_o, "result_ry_o");
  t(result_score_o, "result_score_o");
  t(result_found_o, "result_found_o");
  t(result_kept_o, "result_kept_o");
  t(array_busy, "array_busy");
  t(lanes_.front()->best_score, "max.best_score");  // lane 0
  t(lanes_.front()->best_found, "max.best_found");
  t(trace_fifo_count_, "fifo.count");
  t(trace_in_flight_, "in_flight");
  if (params_.probes) {
    t(array_valid, "array.out_valid");
    t(array_u, "array.out_u");
    t(array_v, "array.out_v");
    t(array_sum1, "array.out_sum1");
    t(array_sum2, "array.out_sum2");
    t(array_sum3, "array.out_sum3");
    t(array_sum4, "array.out_sum4");
    t(array_sum5, "array.out_sum5");
    t(ppe_valid, "ppe.out_valid");
    t(ppe_u, "ppe.out_u");
    t(ppe_v, "ppe.out_v");
    t(ppe_score, "ppe.out_score");
    t(ppe_zero, "ppe.out_zero");
  }
}

}  // namespace uwme::rtl
