// Board controller, PCI domain: see pci_side.h.
#include "systemc_modules/board_controller/pci_side.h"

#include <cmath>

#include "systemc_modules/common/register_write.h"
#include "systemc_modules/corner_detector/corner_detector.h"

namespace uwme::rtl {

BoardPciSide::BoardPciSide(const sc_core::sc_module_name& name, const BoardParams& params,
                           const board::HostMemoryMap& host_map, const Shared& shared)
    : sc_core::sc_module(name),
      params_(params),
      frame_bytes_(static_cast<std::uint32_t>(params.width) * static_cast<std::uint32_t>(params.height)),
      host_map_(host_map),
      shared_(shared) {
  SC_METHOD(on_pci);
  sensitive << pci_clk_i.pos();
  dont_initialize();
}

void BoardPciSide::start_of_simulation() {
  pci_period_us_ = clock_period(pci_clk_i).to_seconds() * 1e6;  // the monitors' PCI clocks
  demand_.attach(pci_clk_i);
  wake_idle_ |= cmd_toggle_i.value_changed_event();
  wake_idle_ |= results_toggle_i.value_changed_event();
  wake_idle_ |= retract_toggle_i.value_changed_event();
  for (const sc_core::sc_event* e :
       {&down_valid_i.value_changed_event(), &up_ready_i.value_changed_event(), &dma_done_i.value_changed_event(),
        &down_rptr_gray_i.value_changed_event(), &up_wptr_gray_i.value_changed_event(),
        &cmd_toggle_i.value_changed_event(), &results_toggle_i.value_changed_event(),
        &retract_toggle_i.value_changed_event()})
    wake_word_ |= *e;
}

void BoardPciSide::on_pci() {
  ++activations_;
  if (wake_only_) {  // woken by an input change: clocked again from the next edge
    demand_.set(true);
    wake_only_ = false;
    return;
  }
  if (recheck_) {  // the delta after an edge that moved a word: see below
    recheck_ = false;
    sleep_if_idle();
    return;
  }
  word_moved_ = false;
  results_sync_.clock(results_toggle_i.read());
  retract_sync_.clock(retract_toggle_i.read());
  if (retract_sync_.value() != retract_seen_) {  // reported dropped at its interrupt
    retract_seen_ = retract_sync_.value();
    retracted_frame_ = static_cast<int>(retract_frame_i.read());
    retracted_status_ = retract_status_i.read();
  }
  down_rptr_sync_.clock(down_rptr_gray_i.read());
  up_wptr_sync_.clock(up_wptr_gray_i.read());
  if (dma_start_) {  // start_o is a one-clock pulse
    dma_start_o.write(false);
    dma_start_ = false;
  }
  take_command();
  if (results_sync_.value() != results_seen_) take_results();
  move_words();
  if (dma_running_ && !dma_start_ && dma_done_i.read()) end_job();  // a job ends with the DMA's done pulse
  if (job_ == Job::None && !dma_running_ && !jobs_.empty() && !dma_busy_i.read()) start_next_job();
  drive_streams();
  sleep_if_idle();
  if (params_.pci_recheck_after_word && !wake_only_ && word_moved_ && !demand_.clock_observed()) {
    // A word moved at this edge, so the DMA's handshake output (up_ready_i, down_valid_i)
    // may change at this edge too, which this delta cannot see yet: look again in the
    // next delta, where the inputs are those the next edge samples. If the DMA's FIFO has
    // just filled (or emptied), the next edge has nothing to do and is not simulated
    // (unless the PCI clock is traced: it keeps the edges it had).
    recheck_ = true;
    next_trigger(sc_core::SC_ZERO_TIME);
  }
}

void BoardPciSide::take_command() {
  // Host registers: a command for the next frame.
  const bool cmd = cmd_toggle_i.read();
  if (cmd == cmd_seen_) return;
  cmd_seen_ = cmd;
  if (cmd_has_ref_i.read()) {
    keep_ref_ = cmd_keep_ref_i.read();
    jobs_.push_back(Job::DownPrediction);
    if (!keep_ref_) jobs_.push_back(Job::DownImage);
  } else {
    ref_has_ref_o.write(false);
    ref_keep_o.write(false);
    ++ref_frame_;
    ref_toggle_o.write(!ref_toggle_o.read());
  }
}

void BoardPciSide::take_results() {
  // Results of a frame are ready on the memory side.
  results_seen_ = results_sync_.value();
  pci_frame_ = static_cast<int>(result_frame_i.read());
  pci_dropped_ = result_dropped_i.read();
  pci_pairs_ = result_pairs_i.read();
  if (pci_dropped_) {
    done_dropped_o.write(true);
    done_pairs_o.write(0);
    done_frames_o.write(++done_frames_);
  } else {
    jobs_.push_back(Job::UpPairs);
    jobs_.push_back(Job::UpImage);
  }
}

void BoardPciSide::move_words() {
  // Device-side streams of the running job (a word moves where valid and ready were 1).
  if (job_ == Job::DownPrediction && down_ready_ && down_valid_i.read()) {
    if (job_index_ < prediction_o.size()) prediction_o[job_index_].write(down_data_i.read());
    ++job_index_;
    word_moved_ = true;
  }
  if (job_ == Job::DownImage && down_ready_ && down_valid_i.read()) {
    shared_.down_fifo.push(down_data_i.read());
    ++down_pushed_;
    word_moved_ = true;
  }
  if (job_ == Job::UpPairs && up_valid_ && up_ready_i.read()) {
    ++job_index_;
    word_moved_ = true;
  }
  if (job_ == Job::UpImage && up_valid_ && up_ready_i.read()) {
    shared_.up_fifo.pop();
    ++up_popped_;
    word_moved_ = true;
  }
}

void BoardPciSide::record_job(FrameMonitor& mon, double t1) {
  mon.pci_us += t1 - dma_t0_;
  mon.pci_clocks += static_cast<std::uint64_t>(std::llround((t1 - dma_t0_) / pci_period_us_));
}

void BoardPciSide::command_done(FrameMonitor& mon, double t1) {
  // The command's last transfer is over (the image's, or the prediction's when the
  // reference is kept; a kept reference's prediction counts from its own start).
  if (keep_ref_) dma_t0_ = mon.ref_down_start_us;
  record_job(mon, t1);
  mon.ref_down_end_us = t1;
  ref_has_ref_o.write(true);
  ref_keep_o.write(keep_ref_);
  ++ref_frame_;
  ref_toggle_o.write(!ref_toggle_o.read());
}

void BoardPciSide::end_job() {
  dma_running_ = false;
  const double t1 = now_us();
  std::map<int, FrameMonitor>& frames = shared_.log.frames;
  switch (job_) {
    case Job::DownImage:
      command_done(frames[ref_frame_], t1);
      break;
    case Job::UpPairs: {
      FrameMonitor& mon = frames[pci_frame_];
      record_job(mon, t1);
      mon.pairs_up_start_us = dma_t0_;
      mon.pairs_up_end_us = t1;
      break;
    }
    case Job::UpImage: {
      FrameMonitor& mon = frames[pci_frame_];
      record_job(mon, t1);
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
    case Job::DownPrediction:
      if (keep_ref_) command_done(frames[ref_frame_], t1);
      break;
    case Job::None:
      break;
  }
  job_ = Job::None;
}

void BoardPciSide::start_dma(bool up, std::uint32_t host_addr, std::uint32_t bytes) {
  dma_dir_o.write(up);
  dma_host_addr_o.write(host_addr);
  dma_len_o.write(bytes);
  dma_start_o.write(true);
  dma_start_ = true;
  dma_running_ = true;
  dma_t0_ = now_us();
  job_index_ = 0;
}

void BoardPciSide::start_next_job() {
  job_ = jobs_.front();
  jobs_.pop_front();
  std::map<int, FrameMonitor>& frames = shared_.log.frames;
  switch (job_) {
    case Job::DownPrediction:
      start_dma(false, host_map_.prediction, board::kPredictionBytes);
      frames[ref_frame_].ref_down_start_us = now_us();
      frames[ref_frame_].pci_bytes_down += board::kPredictionBytes;
      break;
    case Job::DownImage: {
      const double t0 = frames[ref_frame_].ref_down_start_us;
      start_dma(false, host_map_.reference, frame_bytes_);
      frames[ref_frame_].pci_bytes_down += frame_bytes_;
      // The prediction's own transfer counts in the frame's PCI time, from its start.
      if (t0 >= 0) dma_t0_ = t0;
      break;
    }
    case Job::UpPairs: {
      const std::uint32_t bytes = board::pair_list_bytes(pci_pairs_, params_.texture_on_board);
      start_dma(true, host_map_.pairs, bytes);
      frames[pci_frame_].pci_bytes_up += bytes;
      break;
    }
    case Job::UpImage:
      start_dma(true, host_map_.image, frame_bytes_);
      frames[pci_frame_].pci_bytes_up += frame_bytes_;
      image_toggle_o.write(!image_toggle_o.read());
      break;
    case Job::None:
      break;
  }
}

void BoardPciSide::drive_streams() {
  // Stream outputs for the next edge.
  const std::uint32_t burst = static_cast<std::uint32_t>(params_.burst_words);
  CdcFifo& down = shared_.down_fifo;
  CdcFifo& up = shared_.up_fifo;
  down_ready_ = (job_ == Job::DownPrediction) ||
                (job_ == Job::DownImage && down.room(from_gray(down_rptr_sync_.value())) > 0);
  write_if_changed(down_ready_o, down_ready_);
  write_if_changed(down_wptr_gray_o, to_gray(down.wptr()));
  write_if_changed(down_bursts_gray_o, to_gray(down_pushed_ / burst));
  if (job_ == Job::UpPairs) {
    // The pair list: one header word (the count), then three words per record (four with
    // the texture unit: its word from the texture-word RAM).
    const std::uint32_t per = params_.texture_on_board ? 4 : 3;
    const std::uint32_t words = 1 + per * pci_pairs_;
    up_valid_ = job_index_ < words;
    if (up_valid_) {
      std::uint32_t word = pci_pairs_;
      if (job_index_ > 0) {
        const std::uint32_t record = (job_index_ - 1) / per, k = (job_index_ - 1) % per;
        word = k < 3 ? shared_.pair_ram.read(record).w[k] : shared_.texture_ram.read(record).w;
      }
      write_if_changed(up_data_o, word);
    }
  } else if (job_ == Job::UpImage) {
    up_valid_ = up.available(from_gray(up_wptr_sync_.value())) > 0;
    if (up_valid_) write_if_changed(up_data_o, up.front());
  } else {
    up_valid_ = false;
  }
  write_if_changed(up_valid_o, up_valid_);
  write_if_changed(up_rptr_gray_o, to_gray(up.rptr()));
  write_if_changed(up_bursts_gray_o, to_gray(up_popped_ / burst));
}

void BoardPciSide::sleep_if_idle() {
  const bool settled = results_sync_.settled(results_toggle_i.read()) && retract_sync_.settled(retract_toggle_i.read()) &&
                       down_rptr_sync_.settled(down_rptr_gray_i.read()) && up_wptr_sync_.settled(up_wptr_gray_i.read());
  if (settled && job_ == Job::None && jobs_.empty() && !dma_running_ && !dma_start_) {
    wake_only_ = true;
    demand_.set(false);
    next_trigger(wake_idle_);
    return;
  }
  // During a DMA job, between words: at one byte per PCI clock a data phase has three
  // wait states in which nothing moves. With the stream outputs held, no word can move
  // before the DMA changes down_valid / up_ready (or the memory side the FIFO pointers),
  // so sleep until one of them changes; the next edge samples it as a clocked process would.
  const bool down_waiting = (job_ == Job::DownPrediction || job_ == Job::DownImage) && !down_valid_i.read();
  const bool up_waiting = (job_ == Job::UpPairs || job_ == Job::UpImage) && !up_ready_i.read();
  if (settled && dma_running_ && !dma_start_ && !dma_done_i.read() && (down_waiting || up_waiting)) {
    wake_only_ = true;
    demand_.set(false);
    next_trigger(wake_word_);
  }
}

}  // namespace uwme::rtl
