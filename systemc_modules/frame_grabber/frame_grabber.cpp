// Frame grabber + double-buffered frame memories: see frame_grabber.h.
#include "systemc_modules/frame_grabber/frame_grabber.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace uwme::rtl {

FrameGrabber::FrameGrabber(const sc_core::sc_module_name& name, const FrameGrabberParams& params)
    : sc_core::sc_module(name), params_(params) {
  const int d = params_.fifo_depth;
  if (params_.width < 1 || params_.height < 1 ||
      static_cast<std::uint64_t>(params_.width) * static_cast<std::uint64_t>(params_.height) >= (1ull << 32))
    throw std::invalid_argument("FrameGrabber: width/height out of range");
  if (d < 2 || (d & (d - 1)) != 0 || d > (1 << 20))
    throw std::invalid_argument("FrameGrabber: fifo_depth must be a power of 2 in 2..2^20");
  if (params_.sync_stages < 1 || params_.burst_words < 1)
    throw std::invalid_argument("FrameGrabber: sync_stages and burst_words must be >= 1");
  field_pixels_ = static_cast<std::uint32_t>(params_.width) * static_cast<std::uint32_t>(params_.height);
  field_words_ = (field_pixels_ + 3u) / 4u;
  ptr_mask_ = 2u * static_cast<std::uint32_t>(d) - 1u;
  ram_.resize(static_cast<std::size_t>(d));
  rsync_.assign(static_cast<std::size_t>(params_.sync_stages), 0u);
  wsync_.assign(static_cast<std::size_t>(params_.sync_stages), 0u);
  previous_buffer_o.initialize(true);

  SC_METHOD(on_pclk);
  sensitive << pclk_i.pos();
  dont_initialize();
  SC_METHOD(on_mclk);
  sensitive << mclk_i.pos();
  dont_initialize();
}

void FrameGrabber::start_of_simulation() {
  pclk_demand_.attach(pclk_i);
  period_ = clock_period(pclk_i);
  // A pixel line with posted rows lets the pixel side sleep through them (sleep_in_row).
  if (period_ != sc_core::SC_ZERO_TIME) video_line_ = dynamic_cast<const VideoSampleSignal*>(pixel_i.get_interface());
  mclk_demand_.attach(mclk_i);
  wake_blanking_ |= active_i.value_changed_event();
  wake_blanking_ |= vsync_i.value_changed_event();
  wake_blanking_ |= hsync_i.value_changed_event();
}

std::uint32_t FrameGrabber::from_gray(std::uint32_t g) const {
  std::uint32_t b = g;
  for (unsigned s = 1; s < 32; s <<= 1) b ^= b >> s;
  return b;
}

void FrameGrabber::trace(sc_core::sc_trace_file* tf) const {
  if (tf == nullptr) return;
  sc_core::sc_trace(tf, pclk_i, pclk_i.name());
  sc_core::sc_trace(tf, pixel_i, pixel_i.name());
  sc_core::sc_trace(tf, hsync_i, hsync_i.name());
  sc_core::sc_trace(tf, vsync_i, vsync_i.name());
  sc_core::sc_trace(tf, field_i, field_i.name());
  sc_core::sc_trace(tf, active_i, active_i.name());
  sc_core::sc_trace(tf, mclk_i, mclk_i.name());
  for (int m = 0; m < kMemories; ++m) {
    sc_core::sc_trace(tf, mem.req[m], mem.req[m].name());
    sc_core::sc_trace(tf, mem.we[m], mem.we[m].name());
    sc_core::sc_trace(tf, mem.addr[m], mem.addr[m].name());
    sc_core::sc_trace(tf, mem.wdata[m], mem.wdata[m].name());
    sc_core::sc_trace(tf, mem.burst[m], mem.burst[m].name());
    sc_core::sc_trace(tf, mem.ack[m], mem.ack[m].name());
  }
  sc_core::sc_trace(tf, wptr_gray_, wptr_gray_.name());
  sc_core::sc_trace(tf, rptr_gray_, rptr_gray_.name());
  sc_core::sc_trace(tf, frame_ready_o, frame_ready_o.name());
  sc_core::sc_trace(tf, current_buffer_o, current_buffer_o.name());
  sc_core::sc_trace(tf, previous_buffer_o, previous_buffer_o.name());
  sc_core::sc_trace(tf, current_valid_o, current_valid_o.name());
  sc_core::sc_trace(tf, previous_valid_o, previous_valid_o.name());
  sc_core::sc_trace(tf, writing_buffer_o, writing_buffer_o.name());
  sc_core::sc_trace(tf, ready_field_o, ready_field_o.name());
}

// ---- Pixel clock domain --------------------------------------------------------------

void FrameGrabber::push(const Entry& e, std::uint32_t writer_rptr, bool live) {
  const std::uint32_t depth = static_cast<std::uint32_t>(params_.fifo_depth);
  const std::uint32_t seen = fill(wptr_, from_gray(rsync_.back()));  // occupancy as this side sees it
  if (seen >= depth) {
    if (!live) SC_REPORT_FATAL("uwme/rtl/frame_grabber", "internal error: a push that overflows in a row slept through");
    ++overflows_;
    std::ostringstream msg;
    msg << "FIFO overflow (depth " << depth << "): word " << words_pushed_ + overflows_ - 1 << " dropped";
    SC_REPORT_ERROR("uwme/rtl/frame_grabber", msg.str().c_str());
    return;
  }
  ram_[wptr_ & (depth - 1u)] = e;
  wptr_ = (wptr_ + 1u) & ptr_mask_;
  if (live) wptr_gray_.write(to_gray(wptr_));  // caught-up pushes: written when the row's sleep ends
  ++words_pushed_;
  max_fill_seen_ = std::max(max_fill_seen_, seen + 1u);
  // True occupancy (the writer's pointer at this edge, in a row slept through as of its
  // writes before the edge; a measurement, not hardware).
  max_fill_ = std::max(max_fill_, fill(wptr_, writer_rptr));
}

// The writer's read pointer as a pixel edge at time te samples it: the last value the
// writer wrote before te (a write at te itself is seen from the next edge on). The
// writes older than te are folded into the base: later edges come later.
std::uint32_t FrameGrabber::rptr_gray_at(const sc_core::sc_time& te) {
  const sc_dt::uint64 t = te.value();
  std::size_t n = 0;
  while (n < rptr_writes_.size() && rptr_writes_[n].first < t) rptr_seen_base_ = rptr_writes_[n++].second;
  rptr_writes_.erase(rptr_writes_.begin(), rptr_writes_.begin() + static_cast<std::ptrdiff_t>(n));
  return rptr_seen_base_;
}

void FrameGrabber::on_pclk() {
  ++pixel_activations_;
  if (p_row_asleep_) {  // in a posted row: its edges up to now, then clocked again from the next
    catch_up_row(sc_core::sc_time_stamp(), true);
    p_row_asleep_ = false;
    if (to_gray(wptr_) != wptr_gray_.read()) wptr_gray_.write(to_gray(wptr_));
    pclk_demand_.set(true);
    return;
  }
  if (p_wake_only_) {  // woken by an input change after an edge: work from the next edge
    p_wake_only_ = false;
    pclk_demand_.set(true);
    std::fill(rsync_.begin(), rsync_.end(), rptr_gray_.read());
    rptr_seen_base_ = rptr_gray_.read();  // what the next edges sample, until the writer writes again
    rptr_writes_.clear();
    return;
  }
  const bool vs = vsync_i.read();
  const bool act = active_i.read();
  const bool hs = hsync_i.read();
  pixel_edge(vs, act, hs, nullptr);
  if (!vs && !act) {  // blanking: nothing to do until an input changes
    p_wake_only_ = true;
    pclk_demand_.set(false);
    next_trigger(wake_blanking_);
    return;
  }
  if (act && !vs && !hs) sleep_in_row();
}

// One pixel clock edge with the inputs sampled there. live: the process runs at the edge
// (pixel_i, rptr_gray and the writer's wake-up are the signals); else the edge at
// *caught_up_edge of a posted row slept through: the pixel from the line, the read
// pointer from the writer's recorded writes, and the write pointer's crossing register
// brought up to date when the sleep ends (wptr_gray_seen() for the writer meanwhile).
void FrameGrabber::pixel_edge(bool vs, bool act, bool hs, const sc_core::sc_time* caught_up_edge) {
  const bool live = caught_up_edge == nullptr;
  const std::uint32_t rptr_gray = rptr_gray_at(live ? sc_core::sc_time_stamp() : *caught_up_edge);
  if (LineTimingCheck::starts_field(vs, hs)) {  // a real vsync comes with its line's hsync (pal_source.h)
    if (in_field_ && pix_count_ != field_pixels_) ++short_fields_;
    in_field_ = true;
    first_pending_ = true;
    parity_ = field_i.read();
    pix_count_ = 0;
    line_x_ = 0;
    line_check_.start_field();
    field_broken_ = false;
    pack_ = 0;
    lanes_ = 0;
    ++fields_started_;
  } else if (in_field_ && !field_broken_ && pix_count_ != 0 && pix_count_ < field_pixels_) {
    // Timing checks in the field's video (the corner detector's, before the last pixel);
    // the first fault breaks the field.
    const bool first_row = pix_count_ < static_cast<std::uint32_t>(params_.width);
    if (line_check_.clock(vs, hs, act, line_x_, first_row) != FieldFault::none) {
      field_broken_ = true;
      ++broken_fields_;
    }
  }
  if (act && in_field_) {
    if (pix_count_ >= field_pixels_) {
      ++dropped_pixels_;
      if (!field_broken_) {  // an extra line: broken, but the field has been signalled ready
        field_broken_ = true;
        ++broken_fields_;
      }
    } else {
      const std::uint8_t pixel = live ? pixel_i.read() : video_line_->seen_at_edge(*caught_up_edge);
      pack_ |= static_cast<std::uint32_t>(pixel) << (8 * lanes_);
      ++lanes_;
      ++pix_count_;
      if (++line_x_ == static_cast<std::uint32_t>(params_.width)) {
        line_x_ = 0;
        line_check_.row_done();
      }
      if (lanes_ == 4 || pix_count_ == field_pixels_) {
        const bool first = first_pending_;
        push(Entry{pack_, first, parity_, field_broken_}, live ? rptr_ : from_gray(rptr_gray), live);
        first_pending_ = false;
        // Wake the sleeping writer only when it may have something to do: a new field,
        // a whole aligned burst of this field, or the field's last word.
        if (wakes_writer(first, pix_count_)) {
          if (!live) SC_REPORT_FATAL("uwme/rtl/frame_grabber", "internal error: a writer wake-up in a row slept through");
          writer_wake_gray_.write(to_gray(++writer_wakes_));
        }
        pack_ = 0;
        lanes_ = 0;
      }
    }
  }
  // Synchroniser of the read pointer (the logic above used the outputs before the edge).
  for (std::size_t i = rsync_.size() - 1; i > 0; --i) rsync_[i] = rsync_[i - 1];
  rsync_[0] = live ? rptr_gray_.read() : rptr_gray;
}

bool FrameGrabber::wakes_writer(bool first, std::uint32_t pixels) const {
  const std::uint32_t index = (pixels + 3u) / 4u - 1u;  // word index in the field
  const std::uint32_t burst = static_cast<std::uint32_t>(params_.burst_words);
  return first || (params_.base_word + index + 1u) % burst == 0 || pixels == field_pixels_;
}

// After a live edge in a row the line's source has posted (video_sample_signal.h), with
// active_i high and no sync: until active_i or a sync changes, only pixel_i does, and the
// row's pixels can be read back from the line. The edges up to the next push that wakes
// the writer (or the push that could overflow the FIFO, as this side sees its fill now:
// its synchronised read pointer only moves on) need no process run: sleep until half a
// clock before that edge, or until an input changes, and clock them then (catch_up_row),
// or earlier when the writer needs the write pointer (wptr_gray_seen).
void FrameGrabber::sleep_in_row() {
  if (video_line_ == nullptr || !in_field_ || pix_count_ >= field_pixels_) return;
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  const std::uint64_t rows_left = video_line_->posted_edges_after(now, period_);  // pixels still in the row
  if (rows_left == 0) return;
  // The pushes ahead: pixel j (edge now + j periods) pushes when its lanes fill, or as the
  // field's last pixel.
  const std::uint32_t depth = static_cast<std::uint32_t>(params_.fifo_depth);
  const std::uint32_t safe = depth - fill(wptr_, from_gray(rsync_.back()));
  const std::uint64_t last = field_pixels_ - pix_count_;  // edges to the field's last pixel
  std::uint64_t horizon = 0;  // 0: no push in the row needs a live edge
  std::uint32_t pushes = 0;
  for (std::uint64_t j = static_cast<std::uint64_t>(4 - lanes_); j <= rows_left; j += 4) {
    const std::uint64_t at = std::min(j, last);
    ++pushes;
    if (pushes > safe || wakes_writer(pushes == 1 && first_pending_, pix_count_ + static_cast<std::uint32_t>(at))) {
      horizon = at;
      break;
    }
    if (at == last) break;  // no push after the field's last pixel
  }
  if (horizon == 1) return;  // the next edge is live anyway
  p_row_asleep_ = true;
  p_next_edge_ = now + period_;
  pclk_demand_.set(pclk_demand_.clock_observed());  // the edges slept through are numbered by time
  if (horizon == 0) {
    next_trigger(wake_blanking_);
  } else {
    const sc_core::sc_time wake = period_ * static_cast<double>(horizon) - period_ / 2.0;
    next_trigger(wake, wake_blanking_);
  }
}

// Clocks the edges of the row slept through from p_next_edge_ up to `until` (included
// or not), with the inputs of the sleep: active, no syncs (a change written at edge t is
// sampled from edge t + 1 on).
void FrameGrabber::catch_up_row(const sc_core::sc_time& until, bool inclusive) {
  for (; p_next_edge_ < until || (inclusive && p_next_edge_ == until); p_next_edge_ += period_)
    pixel_edge(false, true, false, &p_next_edge_);
}

// The write pointer's crossing register as the writer samples it now: in a row the
// pixel side sleeps through, the pushes of the edges before now.
std::uint32_t FrameGrabber::wptr_gray_seen() {
  if (!p_row_asleep_) return wptr_gray_.read();
  catch_up_row(sc_core::sc_time_stamp(), false);
  return to_gray(wptr_);
}

// ---- Memory clock domain -------------------------------------------------------------

void FrameGrabber::on_mclk() {
  ++memory_activations_;
  if (m_wake_only_) {  // woken by a write-pointer change: the synchroniser samples it next edge
    m_wake_only_ = false;
    mclk_demand_.set(true);
    return;
  }
  const std::uint32_t depth_mask = static_cast<std::uint32_t>(params_.fifo_depth) - 1u;
  if (pulse_) {
    frame_ready_o.write(false);
    pulse_ = false;
  }
  if (busy_) write_word(depth_mask);
  if (!busy_) start_burst(depth_mask);
  for (int m = 0; m < kMemories; ++m) {
    const bool req = busy_ && m == mem_;
    if (req != req_[m]) mem.req[m].write(req_[m] = req);
  }
  // Synchroniser of the write pointer. Settled: every stage, including the output the
  // logic above has just used, already holds the current pointer.
  const std::uint32_t w = wptr_gray_seen();
  const bool settled = std::all_of(wsync_.begin(), wsync_.end(), [w](std::uint32_t s) { return s == w; });
  for (std::size_t i = wsync_.size() - 1; i > 0; --i) wsync_[i] = wsync_[i - 1];
  wsync_[0] = w;

  if (!busy_ && !pulse_ && settled) {  // nothing changes before the write pointer does
    m_wake_only_ = true;
    mclk_demand_.set(false);
    next_trigger(writer_wake_gray_.value_changed_event());
  }
}

// One edge of a burst: the SDRAM acknowledged word rptr_ (the FIFO's head), or stalls.
void FrameGrabber::write_word(std::uint32_t depth_mask) {
  if (mem.ack[mem_].read()) {  // transfer of word rptr_ at this edge
    wait_run_ = 0;
    last_broken_ = ram_[rptr_ & depth_mask].broken;
    rptr_ = (rptr_ + 1u) & ptr_mask_;
    rptr_gray_.write(to_gray(rptr_));
    rptr_writes_.emplace_back(sc_core::sc_time_stamp().value(), to_gray(rptr_));  // for a caught-up pixel edge
    head_opened_ = false;
    ++write_words_[mem_];
    ++index_;
    --left_;
    if (index_ == field_words_ && !last_broken_) {  // every word of the field acknowledged
      pulse_ = true;
      frame_ready_o.write(true);
      current_buffer_o.write(mem_ != 0);
      previous_buffer_o.write(mem_ == 0);
      current_valid_o.write(true);
      previous_valid_o.write(prev_complete_);
      ready_field_o.write(field_parity_);
      ++frames_ready_;
    }
    if (left_ == 0) busy_ = false;
    else mem.wdata[mem_].write(ram_[rptr_ & depth_mask].data);
  } else {
    ++stall_cycles_;
    max_ack_wait_ = std::max(max_ack_wait_, ++wait_run_);
  }
}

// Idle: a burst starts as soon as the words it needs have crossed into this domain.
void FrameGrabber::start_burst(std::uint32_t depth_mask) {
  const std::uint32_t avail = fill(from_gray(wsync_.back()), rptr_);  // words this side sees
  if (avail > 0) {
    const Entry& head = ram_[rptr_ & depth_mask];
    if (head.first && !head_opened_) {  // a new field: the other memory
      const bool complete = index_ == field_words_ && !last_broken_;
      if (any_field_ && !complete) ++incomplete_fields_;
      prev_complete_ = any_field_ && complete;
      last_broken_ = false;
      mem_ ^= 1;
      any_field_ = true;
      index_ = 0;
      field_parity_ = head.parity;
      head_opened_ = true;
      writing_buffer_o.write(mem_ != 0);
    }
    const std::uint32_t burst = static_cast<std::uint32_t>(params_.burst_words);
    const std::uint32_t addr = params_.base_word + index_;
    std::uint32_t len = std::min({burst, field_words_ - index_, burst - addr % burst});
    bool ready = len > 0 && avail >= len;
    // A field cut short: the next field's first word ends this one's last burst.
    for (std::uint32_t k = 1; k < std::min(len, avail); ++k) {
      if (ram_[(rptr_ + k) & depth_mask].first) {
        len = k;
        ready = true;
        break;
      }
    }
    if (any_field_ && ready) {
      busy_ = true;
      left_ = len;
      ++bursts_;
      mem.we[mem_].write(true);
      mem.addr[mem_].write(addr);
      mem.burst[mem_].write(len);
      mem.wdata[mem_].write(head.data);
    }
  }
}

}  // namespace uwme::rtl
