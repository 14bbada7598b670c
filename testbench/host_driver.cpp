#include "testbench/host_driver.h"

#include <cstring>

#include <fmt/format.h>

namespace uwme::tb {

HostDriver::HostDriver(const sc_core::sc_module_name& name, std::vector<std::uint8_t>& ram,
                       const HostDriverParams& params, FrameDone frame_done, MonitorProbe monitor)
    : sc_core::sc_module(name),
      ram_(ram),
      params_(params),
      frame_done_(std::move(frame_done)),
      monitor_(std::move(monitor)) {
  SC_THREAD(run);
}

void HostDriver::stream_ended() {
  stream_ended_ = true;
  stream_end_event_.notify(sc_core::SC_ZERO_TIME);  // the host may be waiting for nothing more
}

void HostDriver::send_command(const HostReply& reply) {
  const board::HostMemoryMap& m = params_.map;
  if (reply.has_reference) {
    const board::PredictionBytes prediction = board::encode_prediction(reply.prediction);
    std::memcpy(&ram_[m.prediction], prediction.data(), prediction.size());
    const cv::Mat& ref = reply.reference;
    if (!reply.keep_reference && (ref.type() != CV_8UC1 || ref.cols != params_.width || ref.rows != params_.height))
      SC_REPORT_FATAL("uwme/tb/host", "host reference image of the wrong size or type");
    for (int y = 0; !reply.keep_reference && y < ref.rows; ++y)
      std::memcpy(&ram_[m.reference + static_cast<std::size_t>(y) * ref.cols], ref.ptr(y),
                  static_cast<std::size_t>(ref.cols));
  }
  cmd_has_ref_o.write(reply.has_reference);
  cmd_keep_ref_o.write(reply.has_reference && reply.keep_reference);
  cmd_toggle_o.write(!cmd_toggle_o.read());
}

ChipFrame HostDriver::read_frame(int k) {
  const board::HostMemoryMap& m = params_.map;
  auto word = [&](std::uint32_t addr) { return board::load_word(&ram_[addr]); };
  ChipFrame f;
  f.frame = k;
  f.dropped = done_dropped_i.read();
  if (monitor_) f.monitor = monitor_(k);
  if (f.dropped) return f;
  const std::uint32_t count = word(m.pairs);
  if (count != done_pairs_i.read())
    SC_REPORT_ERROR("uwme/tb/host", "pair count in host memory differs from the status register");
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::uint32_t a = m.pair_record(i);
    rtl::PairRecord rec;
    rec.w = {word(a), word(a + 4), word(a + 8)};
    ReceivedPair p{rec.point(), rec.cx(), rec.cy(), rec.rx(), rec.ry(), rec.score(), std::nullopt};
    if (m.texture) p.texture = rtl::PairTextureWord{word(a + board::kPairRecordBytes)};
    f.pairs.push_back(p);
  }
  f.image.create(params_.height, params_.width, CV_8UC1);
  for (int y = 0; y < params_.height; ++y)
    std::memcpy(f.image.ptr(y), &ram_[m.image + static_cast<std::size_t>(y) * params_.width],
                static_cast<std::size_t>(params_.width));
  return f;
}

void HostDriver::run() {
  // Frame 0 has no reference: the host says so before the first field.
  send_command(HostReply{});
  const sc_core::sc_time watchdog = params_.watchdog;
  for (;;) {
    if (stream_ended_ && frames_out_ >= frames_in_) break;
    const sc_core::sc_time waited_from = sc_core::sc_time_stamp();
    wait(watchdog, done_frames_i.value_changed_event() | stream_end_event_);
    if (done_frames_i.read() == static_cast<std::uint32_t>(frames_out_)) {
      if (stream_ended_ && frames_out_ >= frames_in_) break;
      if (sc_core::sc_time_stamp() - waited_from >= watchdog) {
        const std::string where = stuck_probe_ ? stuck_probe_(frames_out_) : std::string("the board");
        error_ = fmt::format("simulation stalled: frame {} stuck in {}: no frame finished in {:.0f} ms of simulated "
                             "time ({} of {} entered frames done)",
                             frames_out_, where, watchdog.to_seconds() * 1e3, frames_out_, frames_in_);
        break;
      }
      continue;  // the stream ended; frames are still in the board
    }
    while (static_cast<std::uint32_t>(frames_out_) < done_frames_i.read()) {
      const ChipFrame f = read_frame(frames_out_);
      ++frames_out_;
      const HostReply reply = frame_done_(f);
      // No reference for a frame that will not come.
      auto next_frame_comes = [&] { return !(stream_ended_ && frames_out_ >= frames_in_); };
      if (reply.command_first && next_frame_comes()) send_command(reply);
      const double t0 = sc_core::sc_time_stamp().to_seconds() * 1e6;
      if (reply.host_time > sc_core::SC_ZERO_TIME) wait(reply.host_time);  // the host at work
      intervals_.push_back({f.frame, t0, sc_core::sc_time_stamp().to_seconds() * 1e6});
      if (!reply.command_first && next_frame_comes()) send_command(reply);
    }
  }
  done_ = true;
  done_event_.notify(sc_core::SC_ZERO_TIME);
  if (params_.stop_when_done) sc_core::sc_stop();
}

}  // namespace uwme::tb
