#include "systemc_modules/accelerator/accelerator_lt.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "reference_model/timing.h"

namespace uwme::tlmv {

namespace {
sc_core::sc_time period_of(double hz) { return sc_core::sc_time(1.0 / hz, sc_core::SC_SEC); }

rtl::PciParams pci_params(const AcceleratorLtConfig& c) {
  rtl::PciParams p = c.board.pci;
  // Room for the host RAM layout (board_protocol.h).
  p.host_bytes =
      std::max<std::size_t>(p.host_bytes, board::HostMemoryMap(c.board.width, c.board.height, c.board.max_points).total);
  return p;
}
}  // namespace

void check_tlm_config(const AcceleratorLtConfig& config) { rtl::check_rtl_config(config.board); }

AcceleratorLt::AcceleratorLt(const sc_core::sc_module_name& name, const AcceleratorLtConfig& config)
    : sc_core::sc_module(name),
      frame_memory0("frame_memory0", config.board.sdram,
                    static_cast<std::size_t>(config.board.width) * static_cast<std::size_t>(config.board.height)),
      frame_memory1("frame_memory1", config.board.sdram,
                    static_cast<std::size_t>(config.board.width) * static_cast<std::size_t>(config.board.height)),
      reference_memory("reference_memory", config.board.sdram,
                       static_cast<std::size_t>(config.board.width) * static_cast<std::size_t>(config.board.height)),
      pci("pci", pci_params(config)),
      corner_detector(config.board.algorithm),
      matcher(config.board.algorithm),
      config_(config),
      frame_bytes_(static_cast<std::uint32_t>(config.board.width * config.board.height)),
      host_map_(config.board.width, config.board.height, config.board.max_points),
      t_pix_(period_of(config.pixel_hz)),
      t_fc_(period_of(config.compute_hz)) {
  check_tlm_config(config);
  video.register_b_transport(this, &AcceleratorLt::video_line);
  mem_socket0.bind(frame_memory0.socket);
  mem_socket1.bind(frame_memory1.socket);
  mem_socket2.bind(reference_memory.socket);
  pci_socket.bind(pci.socket);
  tlm_utils::tlm_quantumkeeper::set_global_quantum(config.quantum);
  corner_latency_ = static_cast<std::uint64_t>(timing::corner_latency_cycles(config.board.width));

  SC_METHOD(on_command);
  sensitive << cmd_toggle_i;
  dont_initialize();
  SC_THREAD(match_thread);
  SC_THREAD(pci_thread);
}

void AcceleratorLt::end_of_elaboration() {
  // The blocks that read whole frames (corner detector, matcher, uploader) use DMI.
  tlm_utils::simple_initiator_socket<AcceleratorLt>* sockets[] = {&mem_socket0, &mem_socket1, &mem_socket2};
  for (int m = 0; m < 3; ++m) {
    tlm::tlm_generic_payload trans;
    trans.set_address(0);
    trans.set_command(tlm::TLM_READ_COMMAND);
    tlm::tlm_dmi dmi;
    if (!(*sockets[m])->get_direct_mem_ptr(trans, dmi) || !dmi.is_read_write_allowed())
      throw std::logic_error("AcceleratorLt: a frame memory refused DMI");
    dmi_[m] = dmi.get_dmi_ptr();
  }
}

cv::Mat AcceleratorLt::memory_view(int m) {
  return cv::Mat(config_.board.height, config_.board.width, CV_8UC1, dmi_[m]);
}

void AcceleratorLt::transport(tlm_utils::simple_initiator_socket<AcceleratorLt>& socket, tlm::tlm_command cmd,
                              std::uint64_t addr, std::uint8_t* data, std::size_t len, sc_core::sc_time& delay) {
  tlm::tlm_generic_payload trans;
  trans.set_command(cmd);
  trans.set_address(addr);
  trans.set_data_ptr(data);
  trans.set_data_length(static_cast<unsigned int>(len));
  trans.set_streaming_width(static_cast<unsigned int>(len));
  trans.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  socket->b_transport(trans, delay);
  if (trans.is_response_error())
    SC_REPORT_ERROR("uwme/tlm/board", (std::string(socket.basename()) + ": " + trans.get_response_string()).c_str());
}

// ---- Frame grabber and corner detector (in the camera's thread, at its local time) ----

void AcceleratorLt::video_line(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  const auto* line = trans.get_extension<VideoLineExtension>();
  if (line == nullptr || trans.get_data_length() != static_cast<unsigned int>(config_.board.width) ||
      !trans.is_write()) {
    trans.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  const int k = line->image, m = k % 2;
  if (line->row == 0) {
    capturing_ = k;
    // Frame memory k mod 2 still holds frame k − 2 (its image not yet up): drop the field.
    capture_dropped_ = memory_holder_[m] >= 0;
    if (!capture_dropped_) memory_holder_[m] = k;
    rtl::FrameMonitor& mon = monitors_[k];
    mon.frame = k;
    mon.capture_start_us = us(line->vsync);
  }
  if (k != capturing_) {  // a line without its field's first line
    trans.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  if (!capture_dropped_) {
    sc_core::sc_time write_delay = sc_core::SC_ZERO_TIME;  // hidden behind the grabber's FIFO
    transport(m == 0 ? mem_socket0 : mem_socket1, tlm::TLM_WRITE_COMMAND,
              static_cast<std::uint64_t>(line->row) * config_.board.width, trans.get_data_ptr(),
              trans.get_data_length(), write_delay);
  } else {
    // Not stored, but the corner detector sees the stream all the same (as in the RTL).
    if (dropped_field_.empty()) dropped_field_.create(config_.board.height, config_.board.width, CV_8UC1);
    std::memcpy(dropped_field_.ptr(line->row), trans.get_data_ptr(), trans.get_data_length());
  }
  if (line->last_row) {
    const sc_core::sc_time last_pixel = sc_core::sc_time_stamp() + delay;
    rtl::FrameMonitor& mon = monitors_[k];
    mon.capture_end_us = us(last_pixel);
    Pending p;
    p.frame = k;
    p.memory = m;
    p.dropped = capture_dropped_;
    p.stored = !capture_dropped_;
    // The list goes into a free bank of the corner-list RAM as the read-out starts.
    const sc_core::sc_time readout = last_pixel + t_pix_ * static_cast<double>(timing::kCornerDrainCycles);
    if (lists_in_use(readout) < 2) {
      p.list = static_cast<int>(list_release_.size());
      list_release_.push_back(sc_core::sc_max_time());
    }
    CornerListLt list = corner_detector.detect(p.dropped ? dropped_field_ : memory_view(m));
    mon.corners = static_cast<std::uint32_t>(list.corners.size());
    mon.corner_cycles = list.end_of_field_cycles;
    mon.corner_latency = list.latency_cycles;
    p.corners_ready = last_pixel + t_pix_ * static_cast<double>(list.end_of_field_cycles);
    mon.corner_end_us = us(p.corners_ready);
    if (p.dropped || p.list < 0) {
      mon.dropped = true;
      mon.drop_reason = board::drop_reason_text(p.dropped ? board::DropReason::frame_memory_busy
                                                          : board::DropReason::corner_list_full);
      p.dropped = true;
    } else {
      p.corners = std::move(list.corners);
    }
    captured_.push_back(std::move(p));
    captured_event_.notify(delay);
    capturing_ = -1;
  }
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

int AcceleratorLt::lists_in_use(const sc_core::sc_time& at) const {
  int n = 0;
  for (auto it = list_release_.rbegin(); it != list_release_.rend() && n < 3; ++it)
    if (*it > at) ++n;  // (only the newest lists can still hold a bank)
  return n;
}

// ---- Host command register -------------------------------------------------------------

void AcceleratorLt::on_command() {
  const bool cmd = cmd_toggle_i.read();
  if (cmd == cmd_seen_) return;
  cmd_seen_ = cmd;
  const int i = commands_++;  // command i carries the reference of frame i
  if (cmd_has_ref_i.read()) {
    refs_[i] = Ref::Pending;
    jobs_.push_back({Job::DownPrediction, i});
    jobs_.push_back({Job::DownImage, i});
    job_event_.notify(sc_core::SC_ZERO_TIME);
  } else {
    refs_[i] = Ref::None;
    ref_event_.notify(sc_core::SC_ZERO_TIME);
  }
}

// ---- Address generator + matcher -------------------------------------------------------

void AcceleratorLt::match_thread() {
  tlm_utils::tlm_quantumkeeper qk;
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
      if (p.stored) memory_holder_[p.memory] = -1;
      jobs_.push_back({Job::DoneDropped, p.frame});
      job_event_.notify(sc_core::SC_ZERO_TIME);
      continue;
    }
    mon.release_us = us(sc_core::sc_time_stamp());
    std::vector<std::uint8_t> records(board::kPairCountBytes, 0);
    if (matching) {
      const MatchFrameLt r = matcher.match(memory_view(p.memory), memory_view(2), p.corners, predictions_[p.frame]);
      // The matcher's local time runs ahead of the kernel's by whole points and is
      // synchronised at the quantum (temporal decoupling).
      qk.reset();
      qk.inc(t_fc_ * static_cast<double>(r.fetch_cycles));
      mon.first_start_us = us(qk.get_current_time());
      // The list is streamed into the address generator, one corner per memory clock,
      // as matching starts: then its bank is free.
      list_release_[static_cast<std::size_t>(p.list)] =
          sc_core::sc_time_stamp() + frame_memory0.clock_period() * static_cast<double>(r.results.size());
      // Point by point (the starts' mean spacing: T_PE with one lane), then the last
      // point's array, PPE and hand-over.
      const std::size_t points = r.results.size();
      ++points_started_;
      for (std::size_t i = 1; i < points; ++i) {
        qk.inc(t_fc_ * static_cast<double>(r.array_cycles) / static_cast<double>(points - 1));
        ++points_started_;
        if (qk.need_sync()) {
          qk.sync();
          ++syncs_;
        }
      }
      qk.inc(t_fc_ * static_cast<double>(r.match_cycles - r.array_cycles));
      qk.sync();
      ++syncs_;
      mon.last_result_us = us(sc_core::sc_time_stamp());
      mon.fetch_cycles = r.fetch_cycles;
      mon.stall_cycles = r.fetch_cycles - MatcherLt::kFetchOverheadCycles;  // the matcher waits for the first windows
      mon.match_cycles = r.match_cycles;
      mon.array_cycles = r.array_cycles;
      mon.array_schedule_cycles = static_cast<double>(r.cycles_per_point);
      // The pair RAM's records (pair_record.h) after the count, as the DMA lays them out.
      std::uint32_t count = 0;
      for (std::size_t i = 0; i < r.results.size(); ++i) {
        const MatchResult& res = r.results[i];
        if (!res.kept) continue;
        ++count;
        const rtl::PairRecord rec =
            rtl::PairRecord::encode(res.cx, res.cy, res.rx, res.ry, res.score, static_cast<std::uint32_t>(i));
        for (std::uint32_t w : rec.w) {
          records.resize(records.size() + 4);
          board::store_word(&records[records.size() - 4], w);
        }
      }
      board::store_word(records.data(), count);
      mon.pairs = count;
    }
    pair_records_[p.frame] = std::move(records);
    jobs_.push_back({Job::UpPairs, p.frame});
    jobs_.push_back({Job::UpImage, p.frame});
    job_event_.notify(sc_core::SC_ZERO_TIME);
  }
}

// ---- PCI DMA jobs ----------------------------------------------------------------------

void AcceleratorLt::pci_thread() {
  const sc_core::sc_time t_pci = pci.clock_period();
  for (;;) {
    while (jobs_.empty()) wait(job_event_);
    const PciJob j = jobs_.front();
    jobs_.pop_front();
    // A job starts on a PCI clock edge, as the RTL's board sequencer does.
    const double edges = std::ceil(sc_core::sc_time_stamp() / t_pci - 1e-9);
    const sc_core::sc_time edge = t_pci * edges;
    if (edge > sc_core::sc_time_stamp()) wait(edge - sc_core::sc_time_stamp());
    run_job(j);
  }
}

void AcceleratorLt::run_job(const PciJob& j) {
  rtl::FrameMonitor& mon = monitors_[j.frame];
  const double start = us(sc_core::sc_time_stamp());
  sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
  std::vector<std::uint8_t> buffer;
  switch (j.job) {
    case Job::DownPrediction: {
      buffer.resize(board::kPredictionBytes);
      transport(pci_socket, tlm::TLM_READ_COMMAND, host_map_.prediction, buffer.data(), buffer.size(), delay);
      predictions_[j.frame] = board::decode_prediction(buffer.data());
      mon.ref_down_start_us = start;
      break;
    }
    case Job::DownImage:
      buffer.resize(frame_bytes_);
      transport(pci_socket, tlm::TLM_READ_COMMAND, host_map_.reference, buffer.data(), buffer.size(), delay);
      break;
    case Job::UpPairs: {
      std::vector<std::uint8_t>& rec = pair_records_[j.frame];
      transport(pci_socket, tlm::TLM_WRITE_COMMAND, host_map_.pairs, rec.data(), rec.size(), delay);
      mon.pairs_up_start_us = start;
      break;
    }
    case Job::UpImage: {
      const int m = j.frame % 2;
      transport(pci_socket, tlm::TLM_WRITE_COMMAND, host_map_.image, dmi_[m], frame_bytes_, delay);
      // The uploader's first word reaches the DMA's FIFO a few clocks into the job.
      delay += pci.clock_period() *
               static_cast<double>(timing::image_up_wait_clocks(static_cast<double>(config_.board.pci.bytes_per_clock)));
      mon.image_up_start_us = start;
      break;
    }
    case Job::DoneDropped:
      break;
  }
  if (j.job != Job::DoneDropped) {
    wait(delay);  // the DMA at work
    const auto clocks = static_cast<std::uint64_t>(std::llround(delay / pci.clock_period()));
    mon.pci_clocks += clocks;
    mon.pci_us += us(delay);
  }
  switch (j.job) {
    case Job::DownPrediction:
      break;
    case Job::DownImage:
      // Into the reference SDRAM (the loader's writes are hidden behind the PCI).
      std::memcpy(dmi_[2], buffer.data(), frame_bytes_);
      refs_[j.frame] = Ref::Ready;
      mon.ref_down_end_us = us(sc_core::sc_time_stamp());
      ref_event_.notify(sc_core::SC_ZERO_TIME);
      break;
    case Job::UpPairs:
      mon.pairs_up_end_us = us(sc_core::sc_time_stamp());
      break;
    case Job::UpImage:
      mon.image_up_end_us = us(sc_core::sc_time_stamp());
      memory_holder_[j.frame % 2] = -1;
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
  // The status registers change at most once per PCI clock (the host reads each frame's).
  if (j.job == Job::UpImage || j.job == Job::DoneDropped) wait(pci.clock_period());
}

}  // namespace uwme::tlmv
