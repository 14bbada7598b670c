#include "systemc_modules/board_controller/board_controller_lt.h"

#include <cmath>
#include <cstring>

#include "reference_model/timing.h"
#include "systemc_modules/address_generator/address_generator_lt.h"

namespace uwme::tlmv {

BoardControllerLt::BoardControllerLt(const sc_core::sc_module_name& name, const BoardControllerLtParams& params)
    : sc_core::sc_module(name),
      params_(params),
      host_map_(params.width, params.height, params.max_points, params.texture_on_board),
      t_pix_(period_of(params.pixel_hz)),
      t_mem_(period_of(params.memory_hz)),
      t_pci_(period_of(params.pci_hz)) {
  field_status.register_b_transport(this, &BoardControllerLt::on_field);
  corner_list.register_b_transport(this, &BoardControllerLt::on_corner_list);
  SC_METHOD(on_command);
  sensitive << cmd_toggle_i;
  dont_initialize();
  SC_THREAD(match_thread);
  SC_THREAD(pci_thread);
}

void BoardControllerLt::end_of_elaboration() {
  frame_memory_[0] = dmi_pointer(up_mem0);
  frame_memory_[1] = dmi_pointer(up_mem1);
  reference_memory_ = dmi_pointer(ld_mem);
}

// ---- Capture: the grabber's fields and the corner detector's lists (in the camera's
// thread, at its local time) ----------------------------------------------------------

void BoardControllerLt::on_field(tlm::tlm_generic_payload& trans, sc_core::sc_time& /*delay*/) {
  const FieldLt* f = message<FieldLt>(trans);
  if (f == nullptr) return;
  field_ = *f;
  rtl::FrameMonitor& mon = monitors_[f->image];
  if (!f->complete) {
    mon.frame = f->image;
    mon.capture_start_us = us(f->vsync);
  } else {
    mon.capture_end_us = us(f->last_pixel);
  }
}

int BoardControllerLt::lists_in_use(const sc_core::sc_time& at) const {
  int n = 0;
  for (auto it = list_release_.rbegin(); it != list_release_.rend() && n <= kListBanks; ++it)
    if (*it > at) ++n;  // (only the newest lists can still hold a bank)
  return n;
}

void BoardControllerLt::on_corner_list(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  CornerListLt* list = message<CornerListLt>(trans);
  if (list == nullptr) return;
  if (!field_.complete || field_.image != list->image) {  // a list without its field
    trans.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  Pending p;
  p.frame = list->image;
  p.memory = field_.memory;
  p.stored = field_.stored;
  p.dropped = !field_.stored;
  // The list goes into a free bank of the corner-list RAM as the read-out starts.
  const sc_core::sc_time readout = list->last_pixel + t_pix_ * static_cast<double>(timing::kCornerDrainCycles);
  if (lists_in_use(readout) < kListBanks) {
    p.list = static_cast<int>(list_release_.size());
    list_release_.push_back(sc_core::sc_max_time());
  }
  rtl::FrameMonitor& mon = monitors_[p.frame];
  mon.corners = static_cast<std::uint32_t>(list->corners.size());
  mon.corner_cycles = list->end_of_field_cycles;
  mon.corner_latency = list->latency_cycles;
  p.corners_ready = list->last_pixel + t_pix_ * static_cast<double>(list->end_of_field_cycles);
  mon.corner_end_us = us(p.corners_ready);
  board::FieldFate fate;
  fate.memory_free = p.stored;
  fate.list_bank_free = p.list >= 0;
  const board::DropReason drop = board::drop_reason(fate);
  if (drop != board::DropReason::none) {
    mon.dropped = true;
    mon.drop_reason = board::drop_reason_text(drop);
    p.dropped = true;
  } else {
    p.corners = std::move(list->corners);
  }
  captured_.push_back(std::move(p));
  captured_event_.notify(delay);
}

// ---- Host command register -------------------------------------------------------------

void BoardControllerLt::on_command() {
  const bool cmd = cmd_toggle_i.read();
  if (cmd == cmd_seen_) return;
  cmd_seen_ = cmd;
  const int i = commands_++;  // command i carries the reference of frame i
  if (cmd_has_ref_i.read()) {
    refs_[i] = Ref::Pending;
    if (cmd_keep_ref_i.read()) {
      queue(Job::DownPredictionKept, i);  // the reference memory keeps its image
    } else {
      queue(Job::DownPrediction, i);
      queue(Job::DownImage, i);
    }
  } else {
    refs_[i] = Ref::None;
    ref_event_.notify(sc_core::SC_ZERO_TIME);
  }
}

void BoardControllerLt::queue(Job job, int frame, int memory) {
  jobs_.push_back({job, frame, memory});
  job_event_.notify(sc_core::SC_ZERO_TIME);
}

void BoardControllerLt::release_memory(int memory) {
  sc_core::sc_time zero = sc_core::SC_ZERO_TIME;
  transport(grabber_control, tlm::TLM_WRITE_COMMAND, static_cast<std::uint64_t>(memory), nullptr, 0, zero);
}

// ---- Sequencer -------------------------------------------------------------------------

void BoardControllerLt::match_thread() {
  for (;;) {
    while (captured_.empty()) wait(captured_event_);
    Pending p = std::move(captured_.front());
    captured_.pop_front();
    if (sc_core::sc_time_stamp() < p.corners_ready) wait(p.corners_ready - sc_core::sc_time_stamp());
    // The host's command for this frame is taken in either case (as in the RTL, a dropped
    // frame's reference still comes down and is counted in its PCI time).
    while (refs_.count(p.frame) == 0 || refs_[p.frame] == Ref::Pending) wait(ref_event_);
    rtl::FrameMonitor& mon = monitors_[p.frame];
    mon.has_reference = refs_[p.frame] == Ref::Ready;
    const bool matching = !p.dropped && mon.has_reference && !p.corners.empty();
    // A list that is not streamed to the address generator frees its bank now.
    if (!matching && p.list >= 0) list_release_[static_cast<std::size_t>(p.list)] = sc_core::sc_time_stamp();
    if (p.dropped) {
      // A stored field that is dropped (its list was lost) sends no image up: its
      // frame memory goes back to the grabber.
      if (p.stored) release_memory(p.memory);
      queue(Job::DoneDropped, p.frame);
      continue;
    }
    mon.release_us = us(sc_core::sc_time_stamp());
    if (matching) match_frame(p, mon);
    else pair_records_[p.frame] = std::vector<std::uint8_t>(board::kPairCountBytes, 0);
    queue(Job::UpPairs, p.frame, p.memory);
    queue(Job::UpImage, p.frame, p.memory);
  }
}

void BoardControllerLt::match_frame(Pending& p, rtl::FrameMonitor& mon) {
  // The frame's memory through the switch and its prediction registers, then the list.
  sc_core::sc_time zero = sc_core::SC_ZERO_TIME;
  std::uint8_t select[sizeof(std::uint32_t)];  // one word (board_protocol.h's byte order)
  board::store_word(select, static_cast<std::uint32_t>(p.memory));
  transport(ag_control, tlm::TLM_WRITE_COMMAND, AddressGeneratorLt::kSelectAddr, select, sizeof select, zero);
  transport(ag_control, tlm::TLM_WRITE_COMMAND, AddressGeneratorLt::kPredictionAddr, predictions_[p.frame].data(),
            board::kPredictionBytes, zero);
  // The list is streamed into the address generator, one corner per memory clock, as
  // matching starts: then its bank is free.
  list_release_[static_cast<std::size_t>(p.list)] =
      sc_core::sc_time_stamp() + t_mem_ * static_cast<double>(p.corners.size());
  MatchFrameLt f;
  f.corners = &p.corners;
  send(match, f, zero);  // returns at the last result
  mon.first_start_us = us(f.first_start);
  mon.last_result_us = us(sc_core::sc_time_stamp());
  mon.fetch_cycles = f.fetch_cycles;
  mon.stall_cycles = f.stall_cycles;
  mon.match_cycles = f.match_cycles;
  mon.array_cycles = f.array_cycles;
  mon.array_schedule_cycles = static_cast<double>(f.cycles_per_point);
  const std::vector<rtl::PairTextureWord> words =
      params_.texture_on_board ? decide_texture(p, f.results, mon) : std::vector<rtl::PairTextureWord>{};
  encode_pairs(p.frame, f.results, words, mon);
}

std::vector<rtl::PairTextureWord> BoardControllerLt::decide_texture(const Pending& p,
                                                                    const std::vector<MatchResult>& results,
                                                                    rtl::FrameMonitor& mon) {
  // The kept pairs in record order, each with the search window's centre before clamping
  // (the address generator's projection of the point with the frame's prediction).
  const FixedHomography prediction = board::decode_prediction(predictions_[p.frame].data());
  std::vector<TextureUnitInput> in;
  for (const MatchResult& r : results)
    if (r.kept) in.push_back({r.cx, r.cy, r.rx, r.ry, prediction.project(r.cx, r.cy)});
  TextureFrameLt t;
  t.pairs = &in;
  t.memory = p.memory;
  sc_core::sc_time zero = sc_core::SC_ZERO_TIME;
  mon.texture_start_us = us(sc_core::sc_time_stamp());
  send(texture, t, zero);  // returns at the last decision
  mon.texture_end_us = us(sc_core::sc_time_stamp());
  mon.texture_cycles = t.compute_cycles;
  mon.texture_fetch_cycles = t.first_fetch_cycles;  // the fetch the compute waits for
  std::vector<rtl::PairTextureWord> words;
  for (const TexturePairResult& r : t.result.pairs)
    words.push_back(rtl::PairTextureWord::encode(r.similarity, r.kept, r.outside, r.zero_variance));
  return words;
}

void BoardControllerLt::encode_pairs(int frame, const std::vector<MatchResult>& results,
                                     const std::vector<rtl::PairTextureWord>& texture, rtl::FrameMonitor& mon) {
  // The pair RAM's records (pair_record.h) after the count, as the DMA lays them out.
  std::vector<std::uint8_t> records(board::kPairCountBytes, 0);
  std::uint32_t count = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const MatchResult& res = results[i];
    if (!res.kept) continue;
    ++count;
    const rtl::PairRecord rec =
        rtl::PairRecord::encode(res.cx, res.cy, res.rx, res.ry, res.score, static_cast<std::uint32_t>(i));
    for (std::uint32_t w : rec.w) {
      records.resize(records.size() + 4);
      board::store_word(&records[records.size() - 4], w);
    }
    if (params_.texture_on_board) {  // the texture unit's word (pair_record.h)
      records.resize(records.size() + 4);
      board::store_word(&records[records.size() - 4], texture.at(count - 1).w);
    }
  }
  board::store_word(records.data(), count);
  mon.pairs = count;
  pair_records_[frame] = std::move(records);
}

// ---- PCI DMA jobs ----------------------------------------------------------------------

void BoardControllerLt::pci_thread() {
  for (;;) {
    while (jobs_.empty()) wait(job_event_);
    const PciJob j = jobs_.front();
    jobs_.pop_front();
    // A job starts on a PCI clock edge, as the RTL's board sequencer does.
    const double edges = std::ceil(sc_core::sc_time_stamp() / t_pci_ - 1e-9);
    const sc_core::sc_time edge = t_pci_ * edges;
    if (edge > sc_core::sc_time_stamp()) wait(edge - sc_core::sc_time_stamp());
    run_job(j);
  }
}

void BoardControllerLt::run_job(const PciJob& j) {
  if (j.job != Job::DoneDropped) {
    rtl::FrameMonitor& mon = monitors_[j.frame];
    const sc_core::sc_time delay = transfer(j);
    wait(delay);  // the DMA at work
    mon.pci_clocks += static_cast<std::uint64_t>(std::llround(delay / t_pci_));
    mon.pci_us += us(delay);
  }
  finish_job(j);
  // The status registers change at most once per PCI clock (the host reads each frame's).
  if (j.job == Job::UpImage || j.job == Job::DoneDropped) wait(t_pci_);
}

sc_core::sc_time BoardControllerLt::transfer(const PciJob& j) {
  rtl::FrameMonitor& mon = monitors_[j.frame];
  const double start = us(sc_core::sc_time_stamp());
  const std::uint32_t frame_bytes = host_map_.frame_bytes;
  sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
  switch (j.job) {
    case Job::DownPrediction:
    case Job::DownPredictionKept:
      transport(dma, tlm::TLM_READ_COMMAND, host_map_.prediction, predictions_[j.frame].data(),
                board::kPredictionBytes, delay);
      mon.ref_down_start_us = start;
      mon.pci_bytes_down += board::kPredictionBytes;
      break;
    case Job::DownImage:
      down_image_.resize(frame_bytes);
      transport(dma, tlm::TLM_READ_COMMAND, host_map_.reference, down_image_.data(), frame_bytes, delay);
      mon.pci_bytes_down += frame_bytes;
      break;
    case Job::UpPairs: {
      std::vector<std::uint8_t>& rec = pair_records_[j.frame];
      transport(dma, tlm::TLM_WRITE_COMMAND, host_map_.pairs, rec.data(), rec.size(), delay);
      mon.pci_bytes_up += rec.size();
      mon.pairs_up_start_us = start;
      break;
    }
    case Job::UpImage:
      transport(dma, tlm::TLM_WRITE_COMMAND, host_map_.image, frame_memory_[j.memory], frame_bytes, delay);
      mon.pci_bytes_up += frame_bytes;
      // The uploader's first word reaches the DMA's FIFO a few clocks into the job.
      delay += t_pci_ * static_cast<double>(timing::image_up_wait_clocks(static_cast<double>(params_.pci_bytes_per_clock)));
      mon.image_up_start_us = start;
      break;
    case Job::DoneDropped:
      break;
  }
  return delay;
}

void BoardControllerLt::finish_job(const PciJob& j) {
  rtl::FrameMonitor& mon = monitors_[j.frame];
  switch (j.job) {
    case Job::DownPrediction:
      break;
    case Job::DownImage:
    case Job::DownPredictionKept:
      // Into the reference SDRAM (the loader's writes are hidden behind the PCI).
      if (j.job == Job::DownImage) std::memcpy(reference_memory_, down_image_.data(), host_map_.frame_bytes);
      refs_[j.frame] = Ref::Ready;
      mon.ref_down_end_us = us(sc_core::sc_time_stamp());
      ref_event_.notify(sc_core::SC_ZERO_TIME);
      break;
    case Job::UpPairs:
      mon.pairs_up_end_us = us(sc_core::sc_time_stamp());
      break;
    case Job::UpImage:
      mon.image_up_end_us = us(sc_core::sc_time_stamp());
      release_memory(j.memory);
      pair_records_.erase(j.frame);
      done_dropped_o.write(false);
      done_pairs_o.write(mon.pairs);
      done_frames_o.write(++done_frames_);
      break;
    case Job::DoneDropped:
      done_dropped_o.write(true);
      done_pairs_o.write(0);
      done_frames_o.write(++done_frames_);
      break;
  }
}

}  // namespace uwme::tlmv
