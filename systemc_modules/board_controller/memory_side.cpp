// Board controller, memory domain: see memory_side.h.
#include "systemc_modules/board_controller/memory_side.h"

#include <algorithm>
#include <cmath>

#include "systemc_modules/common/register_write.h"
#include "systemc_modules/corner_detector/corner_detector.h"

namespace uwme::rtl {

BoardMemorySide::BoardMemorySide(const sc_core::sc_module_name& name, const BoardParams& params, const Shared& shared,
                                 const AddressGenerator& ag, const Matcher& matcher)
    : sc_core::sc_module(name),
      params_(params),
      frame_words_(static_cast<std::uint32_t>(params.width) * static_cast<std::uint32_t>(params.height) / 4),
      shared_(shared),
      ag_(ag),
      matcher_(matcher) {
  if (params_.texture_on_board) texture = std::make_unique<BoardTexturePorts>();
  SC_METHOD(on_memory);
  sensitive << mclk_i.pos();
  dont_initialize();
}

void BoardMemorySide::start_of_simulation() {
  demand_.attach(mclk_i);
  for (const sc_core::sc_event* e :
       {&list_toggle_i.value_changed_event(), &match_toggle_i.value_changed_event(), &ref_toggle_i.value_changed_event(),
        &image_toggle_i.value_changed_event(), &down_bursts_gray_i.value_changed_event(),
        &up_bursts_gray_i.value_changed_event(), &frame_ready_i.value_changed_event(),
        &writing_buffer_i.value_changed_event()})
    wake_ |= *e;
  if (texture) {  // the texture phase sleeps while it waits for the unit
    wake_ |= texture->ready_i.value_changed_event();
    wake_ |= texture->res_valid_i.value_changed_event();
  }
}

void BoardMemorySide::on_memory() {
  ++activations_;
  if (wake_only_) {  // woken by an input change: clocked again from the next edge
    demand_.set(true);
    wake_only_ = false;
    return;
  }
  list_sync_.clock(list_toggle_i.read());
  match_sync_.clock(match_toggle_i.read());
  ref_sync_.clock(ref_toggle_i.read());
  image_sync_.clock(image_toggle_i.read());
  down_wptr_sync_.clock(down_wptr_gray_i.read());
  up_rptr_sync_.clock(up_rptr_gray_i.read());

  watch_grabber();
  if (list_sync_.value() != list_seen_) take_list();
  take_reference();
  sequence();
  // The PCI side asks for the image: read it out of its frame memory into the up FIFO.
  if (image_sync_.value() != image_seen_) {
    image_seen_ = image_sync_.value();
    up_active_ = true;
    up_memory_ = result_memory_;
    up_next_ = up_received_ = up_in_flight_ = 0;
    sel_o[up_memory_].write(kUploader);
  }
  uploader();
  if (can_sleep()) {
    wake_only_ = true;
    demand_.set(false);
    next_trigger(wake_);
  }
}

void BoardMemorySide::watch_grabber() {
  // A new field into memory m finds it free, or the frame will be dropped.
  const bool writing = writing_buffer_i.read();
  if (writing != writing_) {
    writing_ = writing;
    field_ok_[writing ? 1 : 0] = !memories_.held(writing ? 1 : 0);
  }
  if (frame_ready_i.read()) {
    const int m = current_buffer_i.read() ? 1 : 0;
    grabbed_.push_back({m, field_ok_[m]});
    // A complete frame is reserved until its image has gone up: the grabber's next field
    // into this memory finds it busy and is dropped instead of overwriting it.
    if (field_ok_[m]) {
      memories_.hold(m);
      sel_o[m].write(kNoMaster);  // the grabber's writes into it now go to the switch's sink
    }
  }
}

void BoardMemorySide::take_list() {
  // A corner list is complete (pixel domain): pair it with the field the grabber stored.
  list_seen_ = list_sync_.value();
  ListInfo info;
  info.frame = static_cast<int>(list_frame_i.read());
  info.bank = list_bank_i.read() ? 1 : 0;
  info.count = list_count_i.read();
  info.list_lost = list_lost_i.read();
  board::FieldFate fate;
  // grabbed_ holds at most this field's entry: the grabber's frame_ready comes within
  // a microsecond of the field's last pixel, before the list, and a field before the next.
  fate.completed = !grabbed_.empty();
  if (fate.completed) {
    info.memory = grabbed_.front().memory;
    fate.memory_free = grabbed_.front().ok;
    info.stored = fate.memory_free;  // reserved for it until its image is up, or it is dropped
    grabbed_.pop_front();
  }
  info.field_status = list_status_i.read();
  fate.timing_broken = info.field_status != 0;
  fate.list_bank_free = !info.list_lost;
  info.drop = board::drop_reason(fate);
  info.grabbed = info.drop == board::DropReason::none;
  lists_.push_back(info);
}

void BoardMemorySide::take_reference() {
  // The host's command: the reference (if any) is complete once its last word is written.
  if (ref_sync_.value() != ref_seen_) {
    ref_seen_ = ref_sync_.value();
    ref_pending_ = true;
    ref_pending_has_ref_ = ref_has_ref_i.read();
    ref_pending_keep_ = ref_keep_i.read();
  }
  loader();
  if (ref_pending_ && (!ref_pending_has_ref_ || ref_pending_keep_ || ref_words_ == frame_words_)) {
    ready_has_ref_.push_back(ref_pending_has_ref_);
    ref_pending_ = false;
    ref_words_ = 0;
  }
}

void BoardMemorySide::sequence() {
  switch (phase_) {
    case Phase::Idle:
      if (!lists_.empty() && !ready_has_ref_.empty()) start_frame();
      break;
    case Phase::Stream:
      stream_corners();
      break;
    case Phase::Match:
      if (match_sync_.value() != match_seen_) end_match();
      break;
    case Phase::Texture:
      texture_step();
      break;
  }
}

void BoardMemorySide::start_frame() {
  cur_ = lists_.front();
  lists_.pop_front();
  const bool has_ref = ready_has_ref_.front();
  ready_has_ref_.pop_front();
  FrameMonitor& mon = shared_.log.frames[cur_.frame];
  mon.has_reference = has_ref;
  mon.dropped = !cur_.grabbed;
  mon.drop_reason = board::drop_reason_text(
      cur_.drop, cur_.drop == board::DropReason::video_timing ? describe_field_status(cur_.field_status) : "");
  if (cur_.grabbed && has_ref && cur_.count > 0) {
    // The prediction registers, as the host's DMA wrote them, to the address generator.
    board::PredictionWords words{};
    for (std::size_t i = 0; i < words.size(); ++i) words[i] = prediction_i[i].read();
    const FixedHomography h = board::decode_prediction(words);
    for (std::size_t i = 0; i < h.q.size(); ++i) ag_prediction_o[i].write(h.q[i]);
    ag_predict_o.write(true);
    sel_o[static_cast<std::size_t>(cur_.memory)].write(kAgCurrent);
    sel_o[kReferenceMemory].write(kAgReference);
    mon.release_us = now_us();
    stream_index_ = 0;
    phase_ = Phase::Stream;
  } else {
    if (!cur_.list_lost) release_list();
    // A field that was stored but is dropped (its corner list was lost) sends no image
    // up: its frame memory goes back to the grabber here.
    if (cur_.stored && !cur_.grabbed) give_back(cur_.memory);
    finish_frame(0);
  }
}

void BoardMemorySide::stream_corners() {
  if (corner_valid_ && ag_corner_ready_i.read()) ++stream_index_;  // a transfer at this edge
  if (stream_index_ < cur_.count) {
    const std::uint32_t e =
        shared_.list_ram.read(static_cast<std::size_t>(cur_.bank) * static_cast<std::size_t>(params_.max_points) + stream_index_);
    corner_valid_ = true;
    ag_corner_addr_o.write(e & 0x7FFFFFFFu);
    ag_corner_last_o.write(stream_index_ + 1 == cur_.count);
  } else {
    corner_valid_ = false;
    release_list();
    phase_ = Phase::Match;
  }
  ag_corner_valid_o.write(corner_valid_);
}

void BoardMemorySide::end_match() {
  match_seen_ = match_sync_.value();
  record_match(shared_.log.frames[cur_.frame]);
  if (texture) {
    begin_texture(match_pairs_i.read());
    return;
  }
  sel_o[kReferenceMemory].write(kLoader);
  finish_frame(match_pairs_i.read());
}

void BoardMemorySide::begin_texture(std::uint32_t pairs) {
  // Both memories to the texture unit: the address generator is idle (its last fetch came
  // before the last start) and the loader waits while the reference memory is not its own.
  sel_o[static_cast<std::size_t>(cur_.memory)].write(kTextureCurrent);
  sel_o[kReferenceMemory].write(kTextureReference);
  tx_pairs_ = pairs;
  tx_sent_ = tx_taken_ = 0;
  tx_valid_ = tx_finishing_ = false;
  pred_for_ = -1;
  if (tx_pairs_ > 0) {  // the first record's point index to the register file's read port
    texture->pred_point_o.write(static_cast<std::uint32_t>(shared_.pair_ram.read(0).point()));
    pred_for_ = 0;
    pred_age_ = 0;
  }
  tx_res_ready_ = true;
  texture->res_ready_o.write(true);
  phase_ = Phase::Texture;
}

void BoardMemorySide::texture_step() {
  BoardTexturePorts& t = *texture;
  FrameMonitor& mon = shared_.log.frames[cur_.frame];
  if (tx_finishing_) {
    end_texture();
    return;
  }
  if (pred_age_ < 2) ++pred_age_;
  // Transfers at this edge: an input the unit took, a result it gave.
  if (tx_valid_ && t.ready_i.read()) {
    if (tx_sent_++ == 0) mon.texture_start_us = now_us();
    tx_valid_ = false;
  }
  if (tx_res_ready_ && t.res_valid_i.read()) {
    if (!t.res_empty_i.read() && tx_taken_ < shared_.texture_ram.size())
      shared_.texture_ram.write(tx_taken_++, PairTextureWord::encode(t.similarity_i.read(), t.kept_i.read(),
                                                                      t.outside_i.read(), t.zero_variance_i.read()));
    if (t.res_last_i.read()) {
      mon.texture_end_us = now_us();
      tx_finishing_ = true;
      tx_res_ready_ = false;
    }
  }
  // The next input: a record with the centre its point index read (one edge after the
  // index was driven), or for a frame without pairs the empty marker, one transfer.
  const std::uint32_t inputs = std::max<std::uint32_t>(tx_pairs_, 1);
  if (!tx_valid_ && tx_sent_ < inputs) {
    if (tx_pairs_ == 0) {
      t.empty_o.write(true);
      t.last_o.write(true);
      tx_valid_ = true;
    } else if (pred_for_ == static_cast<std::int64_t>(tx_sent_) && pred_age_ >= 1) {
      const PairRecord r = shared_.pair_ram.read(tx_sent_);
      t.cx_o.write(static_cast<std::uint32_t>(r.cx()));
      t.cy_o.write(static_cast<std::uint32_t>(r.cy()));
      t.rx_o.write(static_cast<std::uint32_t>(r.rx()));
      t.ry_o.write(static_cast<std::uint32_t>(r.ry()));
      t.px_o.write(t.pred_px_i.read());
      t.py_o.write(t.pred_py_i.read());
      t.last_o.write(tx_sent_ + 1 == tx_pairs_);
      t.empty_o.write(false);
      tx_valid_ = true;
      if (tx_sent_ + 1 < tx_pairs_) {  // the next record's index, read while this one waits
        t.pred_point_o.write(static_cast<std::uint32_t>(shared_.pair_ram.read(tx_sent_ + 1).point()));
        pred_for_ = tx_sent_ + 1;
        pred_age_ = 0;
      }
    }
  }
  t.valid_o.write(tx_valid_);
  t.res_ready_o.write(tx_res_ready_);
}

void BoardMemorySide::end_texture() {
  // The clock after the last result: the unit counted that transfer at the same edge.
  FrameMonitor& mon = shared_.log.frames[cur_.frame];
  const FrameMonitorLog& log = shared_.log;
  if (log.texture_compute_probe) {
    const std::uint64_t c = log.texture_compute_probe();
    mon.texture_cycles = c - tx_compute_seen_;
    tx_compute_seen_ = c;
  }
  if (log.texture_fetch_probe) {
    const std::uint64_t f = log.texture_fetch_probe();
    mon.texture_fetch_cycles = f - tx_fetch_seen_;
    tx_fetch_seen_ = f;
  }
  tx_finishing_ = false;
  texture->empty_o.write(false);
  // As after matching without the unit: the frame memory waits for the uploader.
  sel_o[static_cast<std::size_t>(cur_.memory)].write(kAgCurrent);
  sel_o[kReferenceMemory].write(kLoader);
  finish_frame(tx_pairs_);
}

bool BoardMemorySide::texture_waiting() const {
  // Nothing can happen before the unit changes in_ready_o or out_valid_o.
  if (tx_finishing_) return false;
  const BoardTexturePorts& t = *texture;
  const std::uint32_t inputs = std::max<std::uint32_t>(tx_pairs_, 1);
  const bool input_waits = tx_valid_ && !t.ready_i.read();
  const bool all_in = !tx_valid_ && tx_sent_ == inputs;
  return (input_waits || all_in) && !t.res_valid_i.read();
}

void BoardMemorySide::record_match(FrameMonitor& mon) {
  const FrameMonitorLog& log = shared_.log;
  mon.first_start_us = log.first_start_us;
  mon.last_result_us = log.last_result_us;
  const double t_fc = log.fclk_period_us;
  if (t_fc > 0) {
    mon.fetch_cycles = static_cast<std::uint64_t>(std::llround((mon.first_start_us - mon.release_us) / t_fc));
    mon.match_cycles = static_cast<std::uint64_t>(std::llround((mon.last_result_us - mon.first_start_us) / t_fc));
    mon.array_cycles = static_cast<std::uint64_t>(std::llround((log.last_start_us - mon.first_start_us) / t_fc));
  }
  // The address generator's counters are cumulative: this frame's share.
  mon.stall_cycles = ag_.stall_cycles() - ag_stall_seen_;
  ag_stall_seen_ = ag_.stall_cycles();
  // Every point's schedule has run by its result (the counts are cumulative).
  if (matcher_.points_started() > points_seen_)
    mon.array_schedule_cycles = static_cast<double>(matcher_.array_steps() - array_steps_seen_) /
                                static_cast<double>(matcher_.points_started() - points_seen_);
  array_steps_seen_ = matcher_.array_steps();
  points_seen_ = matcher_.points_started();
}

bool BoardMemorySide::can_sleep() const {
  // Nothing in flight and every crossing settled.
  const bool settled = list_sync_.settled(list_toggle_i.read()) && match_sync_.settled(match_toggle_i.read()) &&
                       ref_sync_.settled(ref_toggle_i.read()) && image_sync_.settled(image_toggle_i.read()) &&
                       down_wptr_sync_.settled(down_wptr_gray_i.read()) && up_rptr_sync_.settled(up_rptr_gray_i.read());
  const bool loader_idle = !ld_busy_ && !loader_can_issue();
  const bool uploader_idle = !up_active_ || (!up_req_ && up_in_flight_ == 0 && !upload_can_issue());
  const bool sequencer_idle = phase_ == Phase::Match || (phase_ == Phase::Texture && texture_waiting()) ||
                              (phase_ == Phase::Idle && (lists_.empty() || ready_has_ref_.empty()));
  return settled && loader_idle && uploader_idle && sequencer_idle && !ref_pending_ && !frame_ready_i.read();
}

void BoardMemorySide::release_list() {
  ++lists_released_;
  list_released_gray_o.write(to_gray(lists_released_));
}

void BoardMemorySide::give_back(int memory) {
  memories_.release(memory);
  sel_o[static_cast<std::size_t>(memory)].write(memory == 0 ? kGrabber0 : kGrabber1);
}

void BoardMemorySide::finish_frame(std::uint32_t pairs) {
  result_frame_o.write(static_cast<std::uint32_t>(cur_.frame));
  result_memory_ = cur_.memory;
  result_dropped_o.write(!cur_.grabbed);
  result_pairs_o.write(pairs);
  shared_.log.frames[cur_.frame].pairs = pairs;
  results_toggle_o.write(!results_toggle_o.read());
  phase_ = Phase::Idle;
}

void BoardMemorySide::loader() {
  // PCI down FIFO -> reference SDRAM, write bursts of at most burst_words, aligned.
  CdcFifo& fifo = shared_.down_fifo;
  if (ld_busy_ && ld_mem.ack.read()) {  // one word transferred at this edge
    fifo.pop();
    ++ref_words_;
    if (--ld_left_ == 0) ld_busy_ = false;
    else ld_mem.wdata.write(fifo.front());
  }
  if (!ld_busy_ && loader_can_issue()) {
    ld_busy_ = true;
    ld_left_ = loader_burst();
    ld_mem.addr.write(ref_words_);
    ld_mem.burst.write(ld_left_);
    ld_mem.wdata.write(fifo.front());
  }
  write_if_changed(ld_mem.req, ld_busy_);
  write_if_changed(ld_mem.we, true);
  write_if_changed(down_rptr_gray_o, to_gray(fifo.rptr()));
}

std::uint32_t BoardMemorySide::loader_burst() const {
  const std::uint32_t burst = static_cast<std::uint32_t>(params_.burst_words);
  return std::min({burst, frame_words_ - std::min(ref_words_, frame_words_), burst - ref_words_ % burst});
}

bool BoardMemorySide::loader_can_issue() const {
  const std::uint32_t len = loader_burst();
  return len > 0 && shared_.down_fifo.available(from_gray(down_wptr_sync_.value())) >= len;
}

std::uint32_t BoardMemorySide::upload_burst() const {
  const std::uint32_t burst = static_cast<std::uint32_t>(params_.burst_words);
  return std::min({burst, frame_words_ - up_next_, burst - up_next_ % burst});
}

bool BoardMemorySide::upload_can_issue() const {
  if (!up_active_ || up_next_ >= frame_words_) return false;
  return shared_.up_fifo.room(from_gray(up_rptr_sync_.value())) >= upload_burst() + up_in_flight_;
}

void BoardMemorySide::uploader() {
  // Frame SDRAM -> PCI up FIFO: read bursts, as far as the FIFO has room for them.
  if (!up_active_) return;
  CdcFifo& fifo = shared_.up_fifo;
  if (up_mem.rvalid.read()) {
    fifo.push(up_mem.rdata.read());
    ++up_received_;
    --up_in_flight_;
  }
  if (up_req_ && up_mem.ack.read()) {  // the request was taken at this edge
    up_req_ = false;
    const std::uint32_t len = up_mem.burst.read();
    up_next_ += len;
    up_in_flight_ += len;
  }
  if (!up_req_ && upload_can_issue()) {
    up_mem.addr.write(up_next_);
    up_mem.burst.write(upload_burst());
    up_req_ = true;
  }
  write_if_changed(up_mem.req, up_req_);
  write_if_changed(up_mem.we, false);
  write_if_changed(up_wptr_gray_o, to_gray(fifo.wptr()));
  if (up_received_ == frame_words_ && up_in_flight_ == 0) {
    up_active_ = false;
    give_back(up_memory_);
  }
}

}  // namespace uwme::rtl
