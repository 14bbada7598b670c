#include "systemc_modules/corner_detector/corner_detector.h"

#include <algorithm>
#include <stdexcept>

namespace uwme::rtl {

namespace {

// Table 6.1 for 8-bit pixels: |Ix|, |Iy| ≤ 3·255 (11 bits signed), products < 2^20,
// 3×3 sums < 2^24, the full P < 2^48; the int32 / int64 registers below hold them.
constexpr std::int64_t kMaxGradient = 3 * ((1 << widths::kPixelBits) - 1);
constexpr std::int64_t kMaxProduct = kMaxGradient * kMaxGradient;
constexpr std::int64_t kMaxSum = 9 * kMaxProduct;
static_assert(widths::bits_for(kMaxProduct) <= widths::prewitt_product_bits(), "PRODUCTS register width");
static_assert(widths::bits_for(kMaxSum) <= widths::window_sum_bits(), "SUMS register width");
static_assert(widths::window_sum_bits() < 31, "SUMS fit int32");
static_assert(widths::cornerness_full_bits() < 63, "full P fits int64");

const char* const kMsgType = "/uwme/rtl/corner_detector";

}  // namespace

CornerDetector::CornerDetector(const sc_core::sc_module_name& name, const CornerDetectorParams& params)
    : sc_core::sc_module(name), params_(params) {
  w_ = params_.width;
  h_ = params_.height;
  if (w_ < 8 || h_ < 8 || w_ > 65535 || h_ > 65000 ||
      static_cast<std::uint64_t>(w_) * static_cast<std::uint64_t>(h_) >= (std::uint64_t{1} << 32))
    throw std::invalid_argument("uwme::rtl::CornerDetector: image size out of range");
  if (params_.corner.n_points <= 0) throw std::invalid_argument("uwme::rtl::CornerDetector: n_points must be positive");
  if (params_.corner.p_bits < 1 || params_.corner.p_bits > 63)
    throw std::invalid_argument("uwme::rtl::CornerDetector: p_bits out of range");
  margin_ = effective_corner_margin(params_.corner);
  p_limit_ = (std::uint64_t{1} << params_.corner.p_bits) - 1;
  p_float_ = params_.corner.p_format == PFormat::Float;
  p_fields_ = p_float_fields(params_.corner.p_bits);
  if (p_float_ && p_fields_.mantissa_bits < 1)
    throw std::invalid_argument("uwme::rtl::CornerDetector: p_bits too small for the float P format");
  time_shared_ = params_.corner.spe_mode == SpeMode::TimeShared;
  const int n = params_.corner.n_points;
  const int elements = time_shared_ ? (n + 1) / 2 : n;
  hi_.assign(static_cast<std::size_t>(elements), SpeEntry{});
  lo_.assign(time_shared_ ? static_cast<std::size_t>(elements) : 0u, SpeEntry{});
  link_.assign(static_cast<std::size_t>(elements), SpeEntry{});
  valid_links_.reserve(static_cast<std::size_t>(elements));
  next_links_.reserve(static_cast<std::size_t>(elements));
  wg1_.configure(w_);
  wg2_.configure(w_);
  wg3_.configure(w_);

  SC_METHOD(on_clock);
  sensitive << clk_i.pos();
  dont_initialize();
}

void CornerDetector::trace(sc_core::sc_trace_file* tf) const {
  if (tf == nullptr) return;
  const std::string n(name());
  sc_core::sc_trace(tf, clk_i, n + ".clk_i");
  sc_core::sc_trace(tf, pixel_i, n + ".pixel_i");
  sc_core::sc_trace(tf, active_i, n + ".active_i");
  sc_core::sc_trace(tf, hsync_i, n + ".hsync_i");
  sc_core::sc_trace(tf, vsync_i, n + ".vsync_i");
  sc_core::sc_trace(tf, corner_valid_o, n + ".corner_valid_o");
  sc_core::sc_trace(tf, corner_addr_o, n + ".corner_addr_o");
  sc_core::sc_trace(tf, corner_p_o, n + ".corner_p_o");
  sc_core::sc_trace(tf, corner_last_o, n + ".corner_last_o");
  sc_core::sc_trace(tf, field_done_o, n + ".field_done_o");
  sc_core::sc_trace(tf, corner_count_o, n + ".corner_count_o");
  // A few internal registers.
  sc_core::sc_trace(tf, state_code_, n + ".state", 2);
  sc_core::sc_trace(tf, enable_count_, n + ".enable_count");
  sc_core::sc_trace(tf, p_r_.p, n + ".p_r", params_.corner.p_bits);
  sc_core::sc_trace(tf, compare_r_.candidate, n + ".compare_r.candidate");
  sc_core::sc_trace(tf, compare_r_.p, n + ".compare_r.p", params_.corner.p_bits);
  sc_core::sc_trace(tf, compare_r_.addr, n + ".compare_r.addr");
}

void CornerDetector::set_outputs(bool valid, std::uint32_t addr, std::uint64_t p, bool last, bool done,
                                 std::uint32_t count) {
  if (!outputs_initialised_ || valid || valid != out_valid_) {
    corner_valid_o.write(valid);
    corner_addr_o.write(addr);
    corner_p_o.write(p);
  }
  if (!outputs_initialised_ || last != out_last_) corner_last_o.write(last);
  if (!outputs_initialised_ || done != out_done_) field_done_o.write(done);
  if (!outputs_initialised_ || done) corner_count_o.write(count);
  out_valid_ = valid;
  out_last_ = last;
  out_done_ = done;
  outputs_initialised_ = true;
}

void CornerDetector::start_field() {
  ++field_;
  in_x_ = 0;
  in_y_ = 0;
  pixels_ = 0;
  line_check_.start_field();
  for (auto& e : hi_) e = SpeEntry{};
  for (auto& e : lo_) e = SpeEntry{};
  for (auto& e : link_) e = SpeEntry{};
  valid_links_.clear();
  readout_index_ = -1;
  emitted_ = 0;
  cur_lat_first_ = 0;
  cur_lat_min_ = ~std::uint32_t{0};
  cur_lat_max_ = 0;
  compare_r_.candidate = false;
  state_ = State::Active;
}

void CornerDetector::break_field(FieldFault fault, std::uint32_t row) {
  // The first fault names the field; the rest of it is ignored until the next vsync.
  if (broken_ == 0) broken_ = field_status(fault, row);
  state_ = State::WaitField;
}

void CornerDetector::on_clock() {
  ++activations_;
  if (wake_only_) {  // an input changed at edge t (registered source): edge t + 1 samples it
    wake_only_ = false;
    if (row_asleep_) catch_up_row();
    clk_demand_.set(true);
    return;  // static sensitivity: the next rising edge
  }
  const bool vsync = vsync_i.read();
  const bool hsync = hsync_i.read();
  const bool active = active_i.read();
  clock_edge(vsync, hsync, active, nullptr);
  if (params_.sleep_when_idle) sleep_if_idle(vsync, hsync, active);
}

// Woken at time t in a posted row (see sleep_if_idle): the edges slept through, from
// row_next_edge_ up to the last edge at or before t, sampled the inputs of the sleep
// (active, no syncs: a change written at edge t is sampled from edge t + 1 on) and the
// row's pixels; they are clocked now, in order, exactly as on_clock would have. None of
// them can reach an output (a fault only marks the field, the drain emits nothing).
void CornerDetector::catch_up_row() {
  row_asleep_ = false;
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  for (sc_core::sc_time te = row_next_edge_; te <= now; te += period_) {
    clock_edge(false, false, true, &te);
    if (out_valid_ || out_last_ || out_done_ || state_ == State::Readout)
      SC_REPORT_FATAL(kMsgType, "internal error: an output changed in a row slept through");
  }
}

void CornerDetector::clock_edge(bool vsync, bool hsync, bool active, const sc_core::sc_time* caught_up_edge) {
  bool emitting = check_field_timing(vsync, hsync, active);
  switch (state_) {
    case State::WaitField:
      break;
    case State::Active:
      if (active) clock_pixel(caught_up_edge != nullptr ? video_line_->seen_at_edge(*caught_up_edge) : pixel_i.read());
      break;
    case State::Drain:
      clock_drain();
      break;
    case State::Readout:
      if (clock_readout()) emitting = true;
      break;
  }
  if (!emitting && (out_valid_ || out_last_ || out_done_ || !outputs_initialised_))
    set_outputs(false, 0, 0, false, false, emitted_);
  state_code_ = static_cast<std::uint8_t>(state_);
}

bool CornerDetector::check_field_timing(bool vsync, bool hsync, bool active) {
  bool emitting = false;
  // A real vsync comes with its line's hsync (pal_source.h); a lone one is a glitch.
  if (LineTimingCheck::starts_field(vsync, hsync)) {
    if (state_ == State::Drain || state_ == State::Readout)
      SC_REPORT_ERROR(kMsgType, "vsync before the previous field's corners were emitted; field dropped");
    else if (state_ == State::Active && pixels_ != 0)
      break_field(FieldFault::short_field, in_y_);
    if (broken_ != 0) {  // the abandoned field's one field_done_o, with its status word
      set_outputs(false, 0, 0, false, true, broken_);
      emitting = true;
      broken_ = 0;
      ++fields_broken_;
    }
    list_out_ = false;
    start_field();
  } else if (state_ == State::Active && pixels_ != 0) {
    const FieldFault fault = line_check_.clock(vsync, hsync, active, in_x_, in_y_ == 0);
    if (fault != FieldFault::none) break_field(fault, in_y_);
  } else if ((state_ == State::Drain || state_ == State::Readout) && active) {
    break_field(FieldFault::extra_line, static_cast<std::uint32_t>(h_));
  } else if (state_ == State::WaitField && list_out_ && active) {  // too late to hold the list back
    set_outputs(false, 0, 0, false, true, field_status(FieldFault::extra_line, static_cast<std::uint32_t>(h_)) | kFieldLate);
    emitting = true;
    list_out_ = false;
    ++fields_broken_;
  }
  return emitting;
}

void CornerDetector::clock_pixel(std::uint8_t pixel) {
  Pix in;
  in.v = pixel;
  in.t.x = in_x_;
  in.t.y = in_y_;
  in.t.field = field_;
  in.t.valid = true;
  step_pipeline(in);
  if (++in_x_ == w_) {
    in_x_ = 0;
    ++in_y_;
    line_check_.row_done();
  }
  if (++pixels_ == static_cast<std::uint32_t>(w_) * static_cast<std::uint32_t>(h_)) {
    state_ = State::Drain;
    last_pixel_enable_ = enable_count_;
  }
}

void CornerDetector::clock_drain() {
  // Dummy elements (outside the image) push the last windows through.
  Pix in;
  in.t.x = in_x_;
  in.t.y = in_y_;
  in.t.field = field_;
  step_pipeline(in);
  if (++in_x_ == w_) {
    in_x_ = 0;
    ++in_y_;
  }
  if (compare_r_.t.field == field_ && compare_r_.t.x == w_ - 4 && compare_r_.t.y == h_ - 4) {
    drain_cycles_ = enable_count_ - last_pixel_enable_;
    state_ = State::Readout;
    readout_index_ = -1;
    readout_clocks_ = 0;
  }
}

bool CornerDetector::clock_readout() {
  ++readout_clocks_;
  if (readout_index_ < 0) {
    // Element 0 takes the last COMPARE value; from now on the array settles behind
    // its last input while the read-out follows one element per clock.
    spe_step(compare_entry());
    readout_index_ = 0;
    return false;
  }
  SpeEntry e;
  bool last = false;
  const bool has = read_entry(readout_index_, e, last);
  spe_step(SpeEntry{});
  if (has) {
    ++emitted_;
    ++readout_index_;
    set_outputs(true, e.addr, e.p, last, last, emitted_);
  } else {
    last = true;  // empty list (only possible at entry 0)
    set_outputs(false, 0, 0, false, true, emitted_);
  }
  if (last) {
    for (auto& x : hi_) x = SpeEntry{};
    for (auto& x : lo_) x = SpeEntry{};
    ++fields_done_;
    readout_cycles_ = readout_clocks_;
    latency_first_ = cur_lat_first_;
    latency_min_ = cur_lat_min_;
    latency_max_ = cur_lat_max_;
    state_ = State::WaitField;
    list_out_ = true;
  }
  return true;
}

void CornerDetector::sleep_if_idle(bool vsync, bool hsync, bool active) {
  // The next edge is a no-op if the inputs keep the values just sampled: nothing to
  // clear at the outputs, no vsync (it would (re)start a field) and no clock enable.
  // Drain and Readout step on every clock.
  if (out_valid_ || out_last_ || out_done_ || vsync) return;
  if (state_ == State::Active && active && !hsync && outputs_initialised_ && video_line_ != nullptr) {
    // In a row the line's source has posted (video_sample_signal.h): only pixel_i
    // changes until active_i, hsync_i or vsync_i does, and the pixels of the edges in
    // between can be read back from the line. Sleep until one of those inputs changes and
    // clock the edges then (catch_up_row). Its demand on the clock is released meanwhile
    // (unless the clock is traced): the edges slept through are numbered by time, whether
    // the clock made them or not.
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    if (video_line_->posted_edges_after(now, period_) > 0) {
      row_asleep_ = true;
      row_next_edge_ = now + period_;
      wake_only_ = true;
      clk_demand_.set(clk_demand_.clock_observed());  // a traced clock keeps its edges
      next_trigger(wake_line_);
      return;
    }
  }
  if (state_ != State::WaitField && !(state_ == State::Active && !active)) return;
  // In a field every hsync matters to the line checks.
  const bool hsync_matters = state_ == State::Active;
  if (hsync_matters && hsync) return;
  wake_only_ = true;
  clk_demand_.set(false);
  if (state_ == State::WaitField && !list_out_)  // active_i is ignored until a field starts
    next_trigger(vsync_i.value_changed_event());
  else if (state_ == State::WaitField)  // after the list, active video is an extra line
    next_trigger(wake_field_);
  else if (!hsync_matters)
    next_trigger(wake_field_);
  else
    next_trigger(wake_line_);
}

void CornerDetector::start_of_simulation() {
  clk_demand_.attach(clk_i);
  period_ = clock_period(clk_i);
  // A pixel line with posted rows lets the detector sleep through them (sleep_if_idle).
  if (params_.sleep_when_idle && period_ != sc_core::SC_ZERO_TIME)
    video_line_ = dynamic_cast<const VideoSampleSignal*>(pixel_i.get_interface());
  for (sc_core::sc_event_or_list* list : {&wake_field_, &wake_line_}) {
    *list |= vsync_i.value_changed_event();
    *list |= active_i.value_changed_event();
  }
  wake_line_ |= hsync_i.value_changed_event();
}

void CornerDetector::step_pipeline(const Pix& in) {
  // One clock enable of the pipeline (corner_detector.h). Each register loads what the
  // one before it held at this edge, so the stages update from the last (the SPE array)
  // to the first (IN).
  const std::uint32_t e = enable_count_++;
  spe_step(compare_entry());  // SPE array: element 0 compares the old COMPARE register with its own
  compare_stage(e);
  wg3_.push(p_r_);
  cornerness_stage();
  sums_stage();
  wg2_.push(products_r_);
  products_stage();
  prewitt_stage();
  wg1_.push(in_r_);
  // IN: the pixel register at the block boundary.
  in_r_ = in;
  in_r_.t.birth = e;
}

CornerDetector::SpeEntry CornerDetector::compare_entry() const {
  SpeEntry s;
  s.full = compare_r_.candidate;
  s.p = compare_r_.p;
  s.addr = compare_r_.addr;
  return s;
}

// COMPARE (NMS) from the WG3 window: P ≥ each neighbour and P > 0, on the values the
// P line FIFOs hold (p_bits: saturated or packed).
void CornerDetector::compare_stage(std::uint32_t e) {
  const int w = w_, h = h_;
  const auto& win = wg3_.win;
  const Tag& c = win[1][1].t;
  // c.field == field_: an abandoned (broken) field leaves its elements in the pipeline
  // (no drain); they must not become candidates of the next one.
  const bool valid = c.x >= 3 && c.x <= w - 4 && c.y >= 3 && c.y <= h - 4 && c.field == win[2][2].t.field &&
                     c.field == field_;
  compare_r_.t = c;
  compare_r_.t.valid = valid;
  compare_r_.t.birth = win[0][0].t.birth;
  compare_r_.candidate = false;
  if (!valid) return;
  const std::uint64_t p = win[1][1].p;
  const bool is_max = p > 0 && p >= win[0][0].p && p >= win[0][1].p && p >= win[0][2].p && p >= win[1][0].p &&
                      p >= win[1][2].p && p >= win[2][0].p && p >= win[2][1].p && p >= win[2][2].p;
  const bool inside = c.x >= margin_ && c.x <= w - 1 - margin_ && c.y >= margin_ && c.y <= h - 1 - margin_;
  compare_r_.candidate = is_max && inside;
  compare_r_.p = p;
  compare_r_.addr = static_cast<std::uint32_t>(c.y) * static_cast<std::uint32_t>(w) + c.x;
  const std::uint32_t lat = e - compare_r_.t.birth;
  if (c.x == 3 && c.y == 3) cur_lat_first_ = lat;
  cur_lat_min_ = std::min(cur_lat_min_, lat);
  cur_lat_max_ = std::max(cur_lat_max_, lat);
  if (probes_.nms) probes_.nms(c.x, c.y, p, is_max, lat);
}

// The P register's input in PFormat::Float from the full-width difference v (< 2^F):
// a leading-one detector (priority encoder from bit F−1 down) gives the shift e, an
// E-stage log-shifter (stage k shifts by 2^k, largest first) the M-bit mantissa; packed
// exponent-major, (e << M) | mantissa, so that every compare after it orders as P.
std::uint64_t CornerDetector::normalise_p(std::uint64_t v) const {
  const int m = p_fields_.mantissa_bits;
  // Leading-one detector: the highest one among bits F−1 .. M (a count of leading zeros
  // of those bits, the priority encoder's function), −1 when there is none.
  const int f = widths::cornerness_full_bits();
  const std::uint64_t top = f >= 64 ? v : v & ((std::uint64_t{1} << f) - 1u);
  const int lead = (top >> m) != 0 ? 63 - __builtin_clzll(top) : -1;
  const int e = lead < 0 ? 0 : lead + 1 - m;  // no one at or above bit M: held exactly
  std::uint64_t x = v;
  for (int k = p_fields_.exponent_bits - 1; k >= 0; --k)  // log-shifter
    if ((e >> k) & 1) x >>= (1u << k);
  return (static_cast<std::uint64_t>(e) << m) | x;
}

// P from SUMS (eq. 6.3/6.4), into p_bits: saturated, or normalised (p_format). The
// normaliser sits in the P stage's cycle after the difference, so the latency (eq. 6.13)
// is the same for both formats.
void CornerDetector::cornerness_stage() {
  std::uint64_t p = 0;
  if (sums_r_.t.valid) {
    const std::int64_t lambda = params_.corner.lambda;
    const std::int64_t a = sums_r_.a, b = sums_r_.b, c = sums_r_.c;
    if (a > lambda) {
      const std::int64_t v = (a - lambda) * (c - lambda) - b * b;  // ≤ 48 bits (table 6.1)
      const auto full = static_cast<std::uint64_t>(v);
      if (v > 0) p = p_float_ ? normalise_p(full) : std::min(full, p_limit_);
    }
    if (probes_.cornerness) probes_.cornerness(sums_r_.t.x, sums_r_.t.y, sums_r_.a, sums_r_.b, sums_r_.c, p);
  }
  p_r_.p = p;
  p_r_.t = sums_r_.t;
}

// SUMS from the WG2 window (eq. 6.2).
void CornerDetector::sums_stage() {
  const int w = w_, h = h_;
  const auto& win = wg2_.win;
  const Tag& c = win[1][1].t;
  const bool valid = c.x >= 2 && c.x <= w - 3 && c.y >= 2 && c.y <= h - 3 && c.field == win[2][2].t.field;
  std::int32_t a = 0, b = 0, cc = 0;
  if (valid) {
    for (const auto& row : win)
      for (const auto& v : row) {
        a += v.xx;
        b += v.xy;
        cc += v.yy;
      }
  }
  sums_r_.a = a;
  sums_r_.b = b;
  sums_r_.c = cc;
  sums_r_.t = c;
  sums_r_.t.valid = valid;
  sums_r_.t.birth = win[0][0].t.birth;
}

// PRODUCTS from PREWITT.
void CornerDetector::products_stage() {
  products_r_.xx = prewitt_r_.ix * prewitt_r_.ix;
  products_r_.xy = prewitt_r_.ix * prewitt_r_.iy;
  products_r_.yy = prewitt_r_.iy * prewitt_r_.iy;
  products_r_.t = prewitt_r_.t;
}

// PREWITT from the WG1 window (eq. 6.1).
void CornerDetector::prewitt_stage() {
  const int w = w_, h = h_;
  const auto& win = wg1_.win;
  const Tag& c = win[1][1].t;
  const bool valid = c.x >= 1 && c.x <= w - 2 && c.y >= 1 && c.y <= h - 2 && c.field == win[2][2].t.field;
  std::int32_t ix = 0, iy = 0;
  if (valid) {
    ix = (win[0][2].v + win[1][2].v + win[2][2].v) - (win[0][0].v + win[1][0].v + win[2][0].v);
    iy = (win[2][0].v + win[2][1].v + win[2][2].v) - (win[0][0].v + win[0][1].v + win[0][2].v);
    if (probes_.prewitt) probes_.prewitt(c.x, c.y, ix, iy);
  }
  prewitt_r_.ix = ix;
  prewitt_r_.iy = iy;
  prewitt_r_.t = c;
  prewitt_r_.t.valid = valid;
  prewitt_r_.t.birth = win[0][0].t.birth;
}

CornerDetector::SpeEntry CornerDetector::spe_element(std::size_t k, const SpeEntry& x) {
  // One SPE (fig. 6.4) on one clock: keep the better of stored and incoming, pass the
  // other on. "Better" = larger P, on equal P the earlier address (see SpeArray).
  auto better = [](const SpeEntry& a, const SpeEntry& b) { return a.p > b.p || (a.p == b.p && a.addr < b.addr); };
  SpeEntry out;
  SpeEntry& hi = hi_[k];
  if (!time_shared_) {
    if (!hi.full) {
      hi = x;
    } else if (better(x, hi)) {
      out = hi;
      hi = x;
    } else {
      out = x;
    }
    return out;
  }
  // Time-shared element: two registers (hi ≥ lo), two compares per clock.
  SpeEntry& lo = lo_[k];
  if (!hi.full) {
    hi = x;
  } else if (better(x, hi)) {
    if (lo.full) out = lo;
    lo = hi;
    hi = x;
  } else if (!lo.full) {
    lo = x;
  } else if (better(x, lo)) {
    out = lo;
    lo = x;
  } else {
    out = x;
  }
  return out;
}

void CornerDetector::spe_step(SpeEntry in) {
  // Every element steps on every clock, but an element whose input link holds no value
  // keeps its state; so only the elements behind a valid link (and element 0) are
  // evaluated. Valid links are visited from the last one up, so that element k + 1
  // reads link k before element k rewrites it (register semantics).
  const std::size_t n = hi_.size();
  next_links_.clear();
  for (const std::size_t k : valid_links_) {  // descending
    const SpeEntry x = link_[k];
    link_[k] = SpeEntry{};
    const SpeEntry out = spe_element(k + 1, x);
    if (out.full && k + 2 < n) {  // leaving the last element: dropped
      link_[k + 1] = out;
      next_links_.push_back(k + 1);
    }
  }
  if (in.full) {
    const SpeEntry out = spe_element(0, in);
    if (out.full && n > 1) {
      link_[0] = out;
      next_links_.push_back(0);
    }
  }
  valid_links_.swap(next_links_);
}

bool CornerDetector::read_entry(int r, SpeEntry& e, bool& last) const {
  const int n_points = params_.corner.n_points;
  const int elements = static_cast<int>(hi_.size());
  if (r >= n_points) return false;
  if (!time_shared_) {
    if (r >= elements || !hi_[static_cast<std::size_t>(r)].full) return false;
    e = hi_[static_cast<std::size_t>(r)];
    // Element r + 1 takes its last input (link r) on this very clock.
    last = r + 1 >= n_points ||
           !(hi_[static_cast<std::size_t>(r) + 1].full || link_[static_cast<std::size_t>(r)].full);
    return true;
  }
  const int el = r / 2;
  if (el >= elements) return false;
  const std::size_t k = static_cast<std::size_t>(el);
  const SpeEntry& s = (r % 2 == 0) ? hi_[k] : lo_[k];
  if (!s.full) return false;
  e = s;
  if (r + 1 >= n_points)
    last = true;
  else if (r % 2 == 0)
    last = !lo_[k].full;
  else
    last = el + 1 >= elements || !(hi_[k + 1].full || link_[k].full);
  return true;
}

}  // namespace uwme::rtl
