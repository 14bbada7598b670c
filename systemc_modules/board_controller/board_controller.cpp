// Board controller: see board_controller.h for the per-frame sequence and host memory map.
#include "systemc_modules/board_controller/board_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace uwme::rtl {

BoardController::BoardController(const sc_core::sc_module_name& name, const BoardParams& params, AddressGenerator& ag,
                                 const Matcher& matcher)
    : sc_core::sc_module(name), params_(params), ag_(ag), matcher_(matcher), down_fifo_(params.fifo_depth), up_fifo_(params.fifo_depth) {
  if (params_.width < 8 || params_.height < 8 || params_.max_points < 1 || params_.max_points > 1024)
    throw std::invalid_argument("BoardController: image of at least 8x8, 1..1024 points (10-bit point index)");
  frame_bytes_ = static_cast<std::uint32_t>(params_.width) * static_cast<std::uint32_t>(params_.height);
  if (frame_bytes_ % 4 != 0) throw std::invalid_argument("BoardController: W*H must be a multiple of 4 (whole words)");
  frame_words_ = frame_bytes_ / 4;
  host_map_ = board::HostMemoryMap(params_.width, params_.height, params_.max_points);
  for (auto& bank : list_ram_) bank.assign(static_cast<std::size_t>(params_.max_points), 0u);
  pair_ram_.resize(static_cast<std::size_t>(params_.max_points));

  SC_METHOD(on_pixel);
  sensitive << pclk_i.pos();
  dont_initialize();
  SC_METHOD(on_memory);
  sensitive << mclk_i.pos();
  dont_initialize();
  SC_METHOD(on_fc);
  sensitive << fclk_i.pos();
  dont_initialize();
  SC_METHOD(on_pci);
  sensitive << pci_clk_i.pos();
  dont_initialize();
}

void BoardController::start_of_simulation() {
  // The monitors convert measured times to clock cycles (looked up once, not per edge).
  pclk_period_us_ = clock_period(pclk_i).to_seconds() * 1e6;
  fclk_period_us_ = clock_period(fclk_i).to_seconds() * 1e6;
  pci_period_us_ = clock_period(pci_clk_i).to_seconds() * 1e6;
  // Awake at the start: each process runs its first edge and then sleeps until needed.
  pixel_demand_.attach(pclk_i);
  memory_demand_.attach(mclk_i);
  fc_demand_.attach(fclk_i);
  pci_demand_.attach(pci_clk_i);
  // The wake-up lists, built once (see wake_* in the header).
  for (const sc_core::sc_event* e : {&vsync_i.value_changed_event(), &corner_valid_i.value_changed_event(),
                                     &field_done_i.value_changed_event(), &active_i.value_changed_event(),
                                     &list_released_gray.value_changed_event()})
    wake_pixel_ |= *e;
  for (const sc_core::sc_event* e :
       {&list_toggle.value_changed_event(), &match_toggle.value_changed_event(), &ref_toggle.value_changed_event(),
        &image_toggle.value_changed_event(), &down_bursts_gray.value_changed_event(),
        &up_bursts_gray.value_changed_event(), &frame_ready_i.value_changed_event(),
        &writing_buffer_i.value_changed_event()})
    wake_memory_ |= *e;
  for (const sc_core::sc_event* e : {&ag_start_i.value_changed_event(), &ag_frame_done_i.value_changed_event(),
                                     &result_valid_i.value_changed_event()})
    wake_fc_ |= *e;
  wake_pci_idle_ |= cmd_toggle_i.value_changed_event();
  wake_pci_idle_ |= results_toggle.value_changed_event();
  wake_pci_idle_ |= retract_toggle.value_changed_event();
  for (const sc_core::sc_event* e :
       {&down_valid_i.value_changed_event(), &up_ready_i.value_changed_event(), &dma_done_i.value_changed_event(),
        &down_rptr_gray.value_changed_event(), &up_wptr_gray.value_changed_event(),
        &cmd_toggle_i.value_changed_event(), &results_toggle.value_changed_event(),
        &retract_toggle.value_changed_event()})
    wake_pci_word_ |= *e;
}

// ---- Pixel domain: corner-list RAM ------------------------------------------------------

void BoardController::on_pixel() {
  if (pixel_wake_only_) {  // woken by an input change: clocked again from the next edge
    pixel_demand_.set(true);
    pixel_wake_only_ = false;
    return;
  }
  const bool vs = vsync_i.read(), valid = corner_valid_i.read();
  // A late status word is for the field whose list has gone: no list of its own.
  const bool late = field_done_i.read() && field_late(corner_count_i.read());
  const bool done = field_done_i.read() && !late;
  if (late) {
    retract_reg_frame_ = fields_ - 1;
    retract_reg_status_ = corner_count_i.read();
    retract_toggle.write(!retract_toggle.read());
  }
  const bool active = active_i.read();
  const double t_pix = pclk_period_us_;
  if (vs) vsync_us_ = now_us();
  // Woken by active video falling: the previous edge took the last pixel of the line.
  if (active_seen_ && !active) last_pixel_us_ = now_us() - t_pix;
  active_seen_ = active;
  released_sync_.clock(list_released_gray.read());
  // A bank is free when the memory side has released the list it held: a list that
  // would overwrite one still waiting to be matched is lost (the frame is dropped).
  const std::uint32_t in_use = lists_written_ - from_gray(released_sync_.value());
  if ((valid || done) && !list_open_) {
    list_open_ = true;
    list_lost_ = in_use >= 2;
  }
  if (valid && !list_lost_) {
    if (list_fill_ < list_ram_[list_bank_].size())
      list_ram_[list_bank_][list_fill_++] = corner_addr_i.read() | (corner_last_i.read() ? 0x80000000u : 0u);
    else
      SC_REPORT_ERROR("uwme/rtl/board", "corner list longer than the corner-list RAM (board max_points)");
  }
  if (done) {
    // A broken field (the detector's timing checks) comes as a status word, no list.
    const std::uint32_t count = corner_count_i.read();
    list_reg_status_ = field_broken(count) ? count : 0;
    list_reg_lost_ = list_lost_ || list_reg_status_ != 0;
    list_open_ = false;
    list_reg_bank_ = list_bank_;
    list_reg_count_ = list_reg_status_ != 0 ? 0 : count;
    list_reg_frame_ = fields_++;
    FrameMonitor& mon = monitors_[list_reg_frame_];
    mon.frame = list_reg_frame_;
    mon.corners = list_reg_count_;
    mon.corner_latency = latency_probe_ ? latency_probe_() : 0;
    if (mon.corner_latency != 0) corner_latency_ = mon.corner_latency;
    mon.corner_end_us = now_us();
    mon.capture_start_us = vsync_us_;
    mon.capture_end_us = last_pixel_us_;
    // Pixel clocks from the edge that took the field's last pixel to the one that saw field_done.
    if (t_pix > 0) mon.corner_cycles = static_cast<std::uint64_t>(std::llround((mon.corner_end_us - last_pixel_us_) / t_pix));
    list_toggle.write(!list_toggle.read());
    if (!list_reg_lost_) {  // (a broken field's partial list is discarded: no bank used)
      ++lists_written_;
      list_bank_ ^= 1;
    }
    list_fill_ = 0;
  }
  // Pulses and level changes wake the process (and the next edge samples them); only a
  // run of corner entries, one per clock, keeps it clocked.
  if (!valid && released_sync_.settled(list_released_gray.read())) {
    pixel_wake_only_ = true;
    pixel_demand_.set(false);
    next_trigger(wake_pixel_);
  }
}

// ---- Memory domain: frame sequencing, loader, uploader ----------------------------------

void BoardController::on_memory() {
  ++mem_activations_;
  if (m_wake_only_) {  // woken by an input change: clocked again from the next edge
    memory_demand_.set(true);
    m_wake_only_ = false;
    return;
  }
  list_sync_.clock(list_toggle.read());
  match_sync_.clock(match_toggle.read());
  ref_sync_.clock(ref_toggle.read());
  image_sync_.clock(image_toggle.read());
  down_wptr_sync_.clock(down_wptr_gray.read());
  up_rptr_sync_.clock(up_rptr_gray.read());

  // Frame grabber: a new field into memory m finds it free, or the frame will be dropped.
  const bool writing = writing_buffer_i.read();
  if (writing != writing_) {
    writing_ = writing;
    field_ok_[writing ? 1 : 0] = !memory_busy_[writing ? 1 : 0];
  }
  if (frame_ready_i.read()) {
    const int m = current_buffer_i.read() ? 1 : 0;
    grabbed_.push_back({m, field_ok_[m]});
    // A complete frame is reserved until its image has gone up: the grabber's next field
    // into this memory finds it busy and is dropped instead of overwriting it.
    if (field_ok_[m]) {
      memory_busy_[m] = true;
      sel_o[m].write(kNoMaster);  // the grabber's writes into it now go to the switch's sink
    }
  }

  // A corner list is complete (pixel domain): pair it with the field the grabber stored.
  if (list_sync_.value() != list_seen_) {
    list_seen_ = list_sync_.value();
    ListInfo info;
    info.frame = list_reg_frame_;
    info.bank = list_reg_bank_;
    info.count = list_reg_count_;
    info.list_lost = list_reg_lost_;
    // grabbed_ holds at most this field's entry: the grabber's frame_ready comes within
    // a microsecond of the field's last pixel, before the list, and a field before the next.
    if (!grabbed_.empty()) {
      info.memory = grabbed_.front().memory;
      info.grabbed = grabbed_.front().ok;
      info.stored = info.grabbed;
      info.drop = info.grabbed ? board::DropReason::none : board::DropReason::frame_memory_busy;
      grabbed_.pop_front();
    } else {
      info.grabbed = false;
      info.drop = board::DropReason::field_incomplete;
    }
    if (list_reg_status_ != 0) {  // the detector found the field broken: the first reason
      info.grabbed = false;  // (a stored field's memory goes back to the grabber unmatched)
      info.drop = board::DropReason::video_timing;
      info.field_status = list_reg_status_;
    } else if (info.list_lost && info.grabbed) {  // (a frame memory still in use is the first reason)
      info.grabbed = false;
      info.drop = board::DropReason::corner_list_full;
    }
    lists_.push_back(info);
  }

  // The host's command: the reference (if any) is complete once its last word is written.
  if (ref_sync_.value() != ref_seen_) {
    ref_seen_ = ref_sync_.value();
    ref_pending_ = true;
    ref_pending_has_ref_ = pending_has_ref_;
  }
  memory_loader();
  if (ref_pending_ && (!ref_pending_has_ref_ || ref_words_ == frame_words_)) {
    ready_has_ref_.push_back(ref_pending_has_ref_);
    ref_pending_ = false;
    ref_words_ = 0;
  }

  switch (phase_) {
    case MemPhase::Idle:
      if (!lists_.empty() && !ready_has_ref_.empty()) {
        cur_ = lists_.front();
        lists_.pop_front();
        const bool has_ref = ready_has_ref_.front();
        ready_has_ref_.pop_front();
        FrameMonitor& mon = monitors_[cur_.frame];
        mon.has_reference = has_ref;
        mon.dropped = !cur_.grabbed;
        mon.drop_reason = board::drop_reason_text(
            cur_.drop, cur_.drop == board::DropReason::video_timing ? describe_field_status(cur_.field_status) : "");
        if (cur_.grabbed && has_ref && cur_.count > 0) {
          const FixedHomography h = board::decode_prediction(prediction_words_);
          ag_.load_prediction(&h);
          sel_o[cur_.memory].write(kAgCurrent);
          sel_o[kReferenceMemory].write(kAgReference);
          mon.release_us = now_us();
          stream_index_ = 0;
          phase_ = MemPhase::Stream;
        } else {
          if (!cur_.list_lost) release_list();
          // A field that was stored but is dropped (its corner list was lost) sends no
          // image up: its frame memory goes back to the grabber here.
          if (cur_.stored && !cur_.grabbed) {
            memory_busy_[cur_.memory] = false;
            sel_o[cur_.memory].write(cur_.memory == 0 ? kGrabber0 : kGrabber1);
          }
          finish_frame(0);
        }
      }
      break;
    case MemPhase::Stream:
      if (corner_valid_ && ag_corner_ready_i.read()) ++stream_index_;  // a transfer at this edge
      if (stream_index_ < cur_.count) {
        const std::uint32_t e = list_ram_[cur_.bank][stream_index_];
        corner_valid_ = true;
        ag_corner_addr_o.write(e & 0x7FFFFFFFu);
        ag_corner_last_o.write(stream_index_ + 1 == cur_.count);
      } else {
        corner_valid_ = false;
        release_list();
        phase_ = MemPhase::Match;
      }
      ag_corner_valid_o.write(corner_valid_);
      break;
    case MemPhase::Match:
      if (match_sync_.value() != match_seen_) {
        match_seen_ = match_sync_.value();
        FrameMonitor& mon = monitors_[cur_.frame];
        mon.first_start_us = fc_first_start_us_;
        mon.last_result_us = fc_last_result_us_;
        const double t_fc = fclk_period_us_;
        if (t_fc > 0) {
          mon.fetch_cycles = static_cast<std::uint64_t>(std::llround((mon.first_start_us - mon.release_us) / t_fc));
          mon.match_cycles = static_cast<std::uint64_t>(std::llround((mon.last_result_us - mon.first_start_us) / t_fc));
          mon.array_cycles = static_cast<std::uint64_t>(std::llround((fc_last_start_us_ - mon.first_start_us) / t_fc));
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
        sel_o[kReferenceMemory].write(kLoader);
        finish_frame(fc_pairs_reg_);
      }
      break;
  }

  // Image upload finished: the memory goes back to the frame grabber.
  if (image_sync_.value() != image_seen_) {
    image_seen_ = image_sync_.value();
    up_active_ = true;
    up_memory_ = res_memory_;
    up_next_ = up_received_ = up_in_flight_ = 0;
    sel_o[up_memory_].write(kUploader);
  }
  memory_uploader();

  // Sleep when nothing is in flight and every crossing has settled.
  const bool settled = list_sync_.settled(list_toggle.read()) && match_sync_.settled(match_toggle.read()) &&
                       ref_sync_.settled(ref_toggle.read()) && image_sync_.settled(image_toggle.read()) &&
                       down_wptr_sync_.settled(down_wptr_gray.read()) && up_rptr_sync_.settled(up_rptr_gray.read());
  const bool loader_idle = !ld_busy_ && !loader_can_issue();
  const bool uploader_idle = !up_active_ || (!up_req_ && up_in_flight_ == 0 && !upload_can_issue());
  const bool sequencer_idle = phase_ == MemPhase::Match || (phase_ == MemPhase::Idle && (lists_.empty() || ready_has_ref_.empty()));
  if (settled && loader_idle && uploader_idle && sequencer_idle && !ref_pending_ && !frame_ready_i.read()) {
    m_wake_only_ = true;
    memory_demand_.set(false);
    next_trigger(wake_memory_);
  }
}

void BoardController::release_list() {
  ++lists_released_;
  list_released_gray.write(to_gray(lists_released_));
}

void BoardController::finish_frame(std::uint32_t pairs) {
  res_frame_ = cur_.frame;
  res_memory_ = cur_.memory;
  res_dropped_ = !cur_.grabbed;
  res_pairs_ = pairs;
  monitors_[cur_.frame].pairs = pairs;
  results_toggle.write(!results_toggle.read());
  phase_ = MemPhase::Idle;
}

void BoardController::memory_loader() {
  // PCI down FIFO -> reference SDRAM, write bursts of at most burst_words, aligned.
  if (ld_busy_ && ld_mem.ack.read()) {  // one word transferred at this edge
    down_fifo_.pop();
    ++ref_words_;
    if (--ld_left_ == 0) ld_busy_ = false;
    else ld_mem.wdata.write(down_fifo_.front());
  }
  if (!ld_busy_) {
    const std::uint32_t len = loader_burst();
    if (loader_can_issue()) {
      ld_busy_ = true;
      ld_left_ = len;
      ld_mem.addr.write(ref_words_);
      ld_mem.burst.write(len);
      ld_mem.wdata.write(down_fifo_.front());
    }
  }
  ld_mem.req.write(ld_busy_);
  ld_mem.we.write(true);
  down_rptr_gray.write(to_gray(down_fifo_.rptr()));
}

std::uint32_t BoardController::loader_burst() const {
  const std::uint32_t burst = static_cast<std::uint32_t>(params_.burst_words);
  return std::min({burst, frame_words_ - std::min(ref_words_, frame_words_), burst - ref_words_ % burst});
}

bool BoardController::loader_can_issue() const {
  const std::uint32_t len = loader_burst();
  return len > 0 && down_fifo_.available(from_gray(down_wptr_sync_.value())) >= len;
}

bool BoardController::upload_can_issue() const {
  if (!up_active_ || up_next_ >= frame_words_) return false;
  const std::uint32_t burst = static_cast<std::uint32_t>(params_.burst_words);
  const std::uint32_t len = std::min({burst, frame_words_ - up_next_, burst - up_next_ % burst});
  return up_fifo_.room(from_gray(up_rptr_sync_.value())) >= len + up_in_flight_;
}

void BoardController::memory_uploader() {
  // Frame SDRAM -> PCI up FIFO: read bursts, as far as the FIFO has room for them.
  if (!up_active_) return;
  if (up_mem.rvalid.read()) {
    up_fifo_.push(up_mem.rdata.read());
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
    const std::uint32_t burst = static_cast<std::uint32_t>(params_.burst_words);
    up_mem.addr.write(up_next_);
    up_mem.burst.write(std::min({burst, frame_words_ - up_next_, burst - up_next_ % burst}));
    up_req_ = true;
  }
  up_mem.req.write(up_req_);
  up_mem.we.write(false);
  up_wptr_gray.write(to_gray(up_fifo_.wptr()));
  if (up_received_ == frame_words_ && up_in_flight_ == 0) {
    up_active_ = false;
    memory_busy_[up_memory_] = false;
    sel_o[up_memory_].write(up_memory_ == 0 ? kGrabber0 : kGrabber1);
  }
}

// ---- fc domain: pair RAM ----------------------------------------------------------------

void BoardController::on_fc() {
  if (fc_wake_only_) {  // woken by an input change: clocked again from the next edge
    fc_demand_.set(true);
    fc_wake_only_ = false;
    return;
  }
  const bool start = ag_start_i.read(), last = ag_frame_done_i.read(), valid = result_valid_i.read();
  if (start) {
    if (fc_starts_ == 0) fc_first_start_us_ = now_us();
    fc_last_start_us_ = now_us();
    ++fc_starts_;
  }
  if (last) fc_last_seen_ = true;
  if (valid) {  // result_ready_o is always 1: a result moves at every edge it is valid
    const std::uint32_t point = fc_results_++;
    if (result_kept_i.read()) {
      if (fc_pairs_ < pair_ram_.size()) {
        pair_ram_[fc_pairs_++] = PairRecord::encode(result_cx_i.read(), result_cy_i.read(), result_rx_i.read(),
                                                    result_ry_i.read(), result_score_i.read(), point);
      }
    }
    fc_last_result_us_ = now_us();
  }
  if (fc_last_seen_ && fc_results_ == fc_starts_) {
    fc_pairs_reg_ = fc_pairs_;
    match_toggle.write(!match_toggle.read());
    fc_starts_ = fc_results_ = fc_pairs_ = 0;
    fc_last_seen_ = false;
  }
  result_ready_o.write(true);
  if (!start && !last && !valid) {
    fc_wake_only_ = true;
    fc_demand_.set(false);
    next_trigger(wake_fc_);
  }
}

// ---- PCI domain: DMA sequencing, host registers -----------------------------------------

void BoardController::start_dma(bool up, std::uint32_t host_addr, std::uint32_t bytes) {
  dma_dir_o.write(up);
  dma_host_addr_o.write(host_addr);
  dma_len_o.write(bytes);
  dma_start_o.write(true);
  dma_start_ = true;
  dma_running_ = true;
  dma_t0_ = now_us();
  job_index_ = 0;
}

void BoardController::on_pci() {
  ++pci_activations_;
  if (p_wake_only_) {  // woken by an input change: clocked again from the next edge
    pci_demand_.set(true);
    p_wake_only_ = false;
    return;
  }
  results_sync_.clock(results_toggle.read());
  retract_sync_.clock(retract_toggle.read());
  if (retract_sync_.value() != retract_seen_) {  // reported dropped at its interrupt
    retract_seen_ = retract_sync_.value();
    retracted_frame_ = retract_reg_frame_;
    retracted_status_ = retract_reg_status_;
  }
  down_rptr_sync_.clock(down_rptr_gray.read());
  up_wptr_sync_.clock(up_wptr_gray.read());
  if (dma_start_) {  // start_o is a one-clock pulse
    dma_start_o.write(false);
    dma_start_ = false;
  }

  // Host registers: a command for the next frame.
  const bool cmd = cmd_toggle_i.read();
  if (cmd != cmd_seen_) {
    cmd_seen_ = cmd;
    if (cmd_has_ref_i.read()) {
      jobs_.push_back(PciJob::DownPrediction);
      jobs_.push_back(PciJob::DownImage);
    } else {
      pending_has_ref_ = false;
      ++pci_ref_frame_;
      ref_toggle.write(!ref_toggle.read());
    }
  }
  // Results of a frame are ready on the memory side.
  if (results_sync_.value() != results_seen_) {
    results_seen_ = results_sync_.value();
    pci_frame_ = res_frame_;
    pci_dropped_ = res_dropped_;
    pci_pairs_ = res_pairs_;
    if (pci_dropped_) {
      done_dropped_o.write(true);
      done_pairs_o.write(0);
      done_frames_o.write(++done_frames_);
    } else {
      jobs_.push_back(PciJob::UpPairs);
      jobs_.push_back(PciJob::UpImage);
    }
  }

  // Device-side streams of the running job (a word moves where valid and ready were 1).
  if (job_ == PciJob::DownPrediction && down_ready_ && down_valid_i.read()) {
    if (job_index_ < prediction_words_.size()) prediction_words_[job_index_] = down_data_i.read();
    ++job_index_;
  }
  if (job_ == PciJob::DownImage && down_ready_ && down_valid_i.read()) {
    down_fifo_.push(down_data_i.read());
    ++down_pushed_;
  }
  if (job_ == PciJob::UpPairs && up_valid_ && up_ready_i.read()) ++job_index_;
  if (job_ == PciJob::UpImage && up_valid_ && up_ready_i.read()) {
    up_fifo_.pop();
    ++up_popped_;
  }

  // A job ends with the DMA's done pulse.
  if (dma_running_ && !dma_start_ && dma_done_i.read()) {
    dma_running_ = false;
    const double t1 = now_us();
    switch (job_) {
      case PciJob::DownPrediction:
        break;
      case PciJob::DownImage: {
        FrameMonitor& mon = monitors_[pci_ref_frame_];
        mon.pci_us += t1 - dma_t0_;
        mon.pci_clocks += static_cast<std::uint64_t>(std::llround((t1 - dma_t0_) / pci_period_us_));
        mon.ref_down_end_us = t1;
        pending_has_ref_ = true;
        ++pci_ref_frame_;
        ref_toggle.write(!ref_toggle.read());
        break;
      }
      case PciJob::UpPairs: {
        FrameMonitor& mon = monitors_[pci_frame_];
        mon.pci_us += t1 - dma_t0_;
        mon.pci_clocks += static_cast<std::uint64_t>(std::llround((t1 - dma_t0_) / pci_period_us_));
        mon.pairs_up_start_us = dma_t0_;
        mon.pairs_up_end_us = t1;
        break;
      }
      case PciJob::UpImage: {
        FrameMonitor& mon = monitors_[pci_frame_];
        mon.pci_us += t1 - dma_t0_;
        mon.pci_clocks += static_cast<std::uint64_t>(std::llround((t1 - dma_t0_) / pci_period_us_));
        mon.image_up_start_us = dma_t0_;
        mon.image_up_end_us = t1;
        // A frame found broken after its list went (an extra line) was processed all the
        // same (its memory and list are freed as usual) but is reported dropped.
        const bool late_drop = pci_frame_ == retracted_frame_;
        if (late_drop) {
          mon.dropped = true;
          mon.drop_reason = board::drop_reason_text(board::DropReason::video_timing, describe_field_status(retracted_status_));
          mon.pairs = 0;
        }
        done_dropped_o.write(late_drop);
        done_pairs_o.write(late_drop ? 0 : pci_pairs_);
        done_frames_o.write(++done_frames_);
        break;
      }
      case PciJob::None:
        break;
    }
    job_ = PciJob::None;
  }
  if (job_ == PciJob::None && !dma_running_ && !jobs_.empty() && !dma_busy_i.read()) {
    job_ = jobs_.front();
    jobs_.pop_front();
    switch (job_) {
      case PciJob::DownPrediction:
        start_dma(false, host_map_.prediction, board::kPredictionBytes);
        monitors_[pci_ref_frame_].ref_down_start_us = now_us();
        break;
      case PciJob::DownImage: {
        const double t0 = monitors_[pci_ref_frame_].ref_down_start_us;
        start_dma(false, host_map_.reference, frame_bytes_);
        // The prediction's own transfer counts in the frame's PCI time, from its start.
        if (t0 >= 0) dma_t0_ = t0;
        break;
      }
      case PciJob::UpPairs:
        start_dma(true, host_map_.pairs, board::pair_list_bytes(pci_pairs_));
        break;
      case PciJob::UpImage:
        start_dma(true, host_map_.image, frame_bytes_);
        image_toggle.write(!image_toggle.read());
        break;
      case PciJob::None:
        break;
    }
  }

  // Stream outputs for the next edge.
  down_ready_ = (job_ == PciJob::DownPrediction) ||
                (job_ == PciJob::DownImage && down_fifo_.room(from_gray(down_rptr_sync_.value())) > 0);
  down_ready_o.write(down_ready_);
  down_wptr_gray.write(to_gray(down_fifo_.wptr()));
  down_bursts_gray.write(to_gray(down_pushed_ / static_cast<std::uint32_t>(params_.burst_words)));
  if (job_ == PciJob::UpPairs) {
    const std::uint32_t words = 1 + 3 * pci_pairs_;
    up_valid_ = job_index_ < words;
    if (up_valid_)
      up_data_o.write(job_index_ == 0 ? pci_pairs_ : pair_ram_[(job_index_ - 1) / 3].w[(job_index_ - 1) % 3]);
  } else if (job_ == PciJob::UpImage) {
    up_valid_ = up_fifo_.available(from_gray(up_wptr_sync_.value())) > 0;
    if (up_valid_) up_data_o.write(up_fifo_.front());
  } else {
    up_valid_ = false;
  }
  up_valid_o.write(up_valid_);
  up_rptr_gray.write(to_gray(up_fifo_.rptr()));
  up_bursts_gray.write(to_gray(up_popped_ / static_cast<std::uint32_t>(params_.burst_words)));

  const bool settled = results_sync_.settled(results_toggle.read()) && retract_sync_.settled(retract_toggle.read()) &&
                       down_rptr_sync_.settled(down_rptr_gray.read()) &&
                       up_wptr_sync_.settled(up_wptr_gray.read());
  if (settled && job_ == PciJob::None && jobs_.empty() && !dma_running_ && !dma_start_) {
    p_wake_only_ = true;
    pci_demand_.set(false);
    next_trigger(wake_pci_idle_);
    return;
  }
  // During a DMA job, between words: at one byte per PCI clock a data phase has three
  // wait states in which nothing moves. With the stream outputs held, no word can move
  // before the DMA changes down_valid / up_ready (or the memory side the FIFO pointers),
  // so sleep until one of them changes; the next edge samples it as a clocked process would.
  const bool down_waiting = (job_ == PciJob::DownPrediction || job_ == PciJob::DownImage) && !down_valid_i.read();
  const bool up_waiting = (job_ == PciJob::UpPairs || job_ == PciJob::UpImage) && !up_ready_i.read();
  if (settled && dma_running_ && !dma_start_ && !dma_done_i.read() && (down_waiting || up_waiting)) {
    p_wake_only_ = true;
    pci_demand_.set(false);
    next_trigger(wake_pci_word_);
  }
}

}  // namespace uwme::rtl
