#include "testbench/chip_testbench.h"

#include <cstring>

#include <fmt/format.h>

namespace uwme::tb {

namespace {

sc_core::sc_time period_of(double hz) { return sc_core::sc_time(1.0 / hz, sc_core::SC_SEC); }

std::unique_ptr<sc_core::sc_signal<bool>> make_clock(const char* name, double hz, bool gated) {
  if (gated) return std::make_unique<rtl::GatedClock>(name, period_of(hz));
  return std::make_unique<sc_core::sc_clock>(name, period_of(hz));
}

PalSourceParams video_params(const ChipTestbenchConfig& c) {
  PalSourceParams p = c.video;
  p.width = c.accelerator.width;
  p.height = c.accelerator.height;
  p.clock_hz = c.clocks.pixel_hz;
  p.fields_per_image = 2;  // one field per PAL frame is processed (25 images/s)
  p.stop_when_done = false;
  return p;
}

}  // namespace

ChipTestbench::ChipTestbench(const sc_core::sc_module_name& name, const ChipTestbenchConfig& config,
                             NextFrame next_frame, FrameDone frame_done)
    : sc_core::sc_module(name),
      pixel_clock(make_clock("pixel_clock", config.clocks.pixel_hz, config.gated_clocks)),
      memory_clock(make_clock("memory_clock", config.clocks.memory_hz, config.gated_clocks)),
      compute_clock(make_clock("compute_clock", config.clocks.compute_hz, config.gated_clocks)),
      pci_clock(make_clock("pci_clock", config.clocks.pci_hz, config.gated_clocks)),
      video("video", video_params(config)),
      accelerator("accelerator", config.accelerator),
      config_(config),
      next_frame_(std::move(next_frame)),
      frame_done_(std::move(frame_done)) {
  video.clk_i(*pixel_clock);
  video.pixel_o(pixel);
  video.hsync_o(hsync);
  video.vsync_o(vsync);
  video.field_o(field);
  video.active_o(active);
  video.set_frame_callback([this](cv::Mat& frame) {
    if (end_requested_ || stream_ended_ || !next_frame_(frame)) {
      stream_ended_ = true;
      stream_end_event_.notify(sc_core::SC_ZERO_TIME);  // the host may be waiting for nothing more
      return false;
    }
    ++frames_in_;
    return true;
  });

  accelerator.pclk_i(*pixel_clock);
  accelerator.mclk_i(*memory_clock);
  accelerator.fclk_i(*compute_clock);
  accelerator.pci_clk_i(*pci_clock);
  accelerator.pixel_i(pixel);
  accelerator.hsync_i(hsync);
  accelerator.vsync_i(vsync);
  accelerator.field_i(field);
  accelerator.active_i(active);
  accelerator.cmd_toggle_i(cmd_toggle);
  accelerator.cmd_has_ref_i(cmd_has_ref);
  accelerator.done_frames_o(done_frames);
  accelerator.done_dropped_o(done_dropped);
  accelerator.done_pairs_o(done_pairs);

  SC_THREAD(host_thread);
}

void ChipTestbench::send_command(const HostReply& reply) {
  auto& host = accelerator.pci.host();
  if (reply.has_reference) {
    const rtl::BoardController& b = accelerator.board;
    for (int i = 0; i < 9; ++i) {
      const auto v = static_cast<std::uint64_t>(reply.prediction.q[static_cast<std::size_t>(i)]);
      for (int byte = 0; byte < 8; ++byte)
        host[rtl::BoardController::kPredictionAddr + 8 * i + byte] = static_cast<std::uint8_t>(v >> (8 * byte));
    }
    const cv::Mat& ref = reply.reference;
    if (ref.type() != CV_8UC1 || ref.cols != config_.accelerator.width || ref.rows != config_.accelerator.height)
      SC_REPORT_FATAL("uwme/tb/chip", "host reference image of the wrong size or type");
    for (int y = 0; y < ref.rows; ++y)
      std::memcpy(&host[b.reference_addr() + static_cast<std::size_t>(y) * ref.cols], ref.ptr(y),
                  static_cast<std::size_t>(ref.cols));
  }
  cmd_has_ref.write(reply.has_reference);
  cmd_toggle.write(!cmd_toggle.read());
}

ChipFrame ChipTestbench::read_frame(int k) {
  const auto& host = accelerator.pci.host();
  const rtl::BoardController& b = accelerator.board;
  auto word = [&](std::uint32_t addr) {
    return static_cast<std::uint32_t>(host[addr]) | (static_cast<std::uint32_t>(host[addr + 1]) << 8) |
           (static_cast<std::uint32_t>(host[addr + 2]) << 16) | (static_cast<std::uint32_t>(host[addr + 3]) << 24);
  };
  ChipFrame f;
  f.frame = k;
  f.dropped = done_dropped.read();
  f.monitor = accelerator.board.monitors().at(k);
  if (f.dropped) return f;
  const std::uint32_t count = word(b.pairs_addr());
  if (count != done_pairs.read()) SC_REPORT_ERROR("uwme/tb/chip", "pair count in host memory differs from the status register");
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::uint32_t a = b.pairs_addr() + 4 + 12 * i;
    const std::uint32_t w0 = word(a), w1 = word(a + 4), w2 = word(a + 8);
    ReceivedPair p;
    p.cx = static_cast<int>(w0 & 0xFFFFu);
    p.cy = static_cast<int>(w0 >> 16);
    p.rx = static_cast<int>(w1 & 0xFFFFu);
    p.ry = static_cast<int>(w1 >> 16);
    // 22-bit two's-complement score in bits 21..0, point index above.
    const std::uint32_t s = w2 & 0x3FFFFFu;
    p.score = static_cast<std::int32_t>(s ^ 0x200000u) - 0x200000;
    p.point = static_cast<int>(w2 >> 22);
    f.pairs.push_back(p);
  }
  const int w = config_.accelerator.width, h = config_.accelerator.height;
  f.image.create(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y)
    std::memcpy(f.image.ptr(y), &host[b.image_addr() + static_cast<std::size_t>(y) * w], static_cast<std::size_t>(w));
  return f;
}

void ChipTestbench::host_thread() {
  // Frame 0 has no reference: the host says so before the first field.
  send_command(HostReply{});
  const sc_core::sc_time frame_period = period_of(config_.clocks.pixel_hz) *
                                        (2.0 * video.timing().samples_per_line * 312.5);
  const sc_core::sc_time watchdog = frame_period * config_.watchdog_frames;
  for (;;) {
    if (stream_ended_ && frames_out_ >= frames_in_) break;
    const sc_core::sc_time waited_from = sc_core::sc_time_stamp();
    wait(watchdog, done_frames.value_changed_event() | stream_end_event_);
    if (done_frames.read() == static_cast<std::uint32_t>(frames_out_)) {
      if (stream_ended_ && frames_out_ >= frames_in_) break;
      if (sc_core::sc_time_stamp() - waited_from >= watchdog) {
        error_ = fmt::format("simulation stalled: no frame finished in {:.0f} ms of simulated time (frame {} is in the "
                             "board, {} entered)",
                             watchdog.to_seconds() * 1e3, frames_out_, frames_in_);
        break;
      }
      continue;  // the stream ended; frames are still in the board
    }
    while (static_cast<std::uint32_t>(frames_out_) < done_frames.read()) {
      const ChipFrame f = read_frame(frames_out_);
      ++frames_out_;
      const HostReply reply = frame_done_(f);
      const double t0 = sc_core::sc_time_stamp().to_seconds() * 1e6;
      if (reply.host_time > sc_core::SC_ZERO_TIME) wait(reply.host_time);  // the host at work
      host_intervals_.push_back({f.frame, t0, sc_core::sc_time_stamp().to_seconds() * 1e6});
      // No reference for a frame that will not come.
      if (!(stream_ended_ && frames_out_ >= frames_in_)) send_command(reply);
    }
  }
  done_ = true;
  done_event_.notify(sc_core::SC_ZERO_TIME);
  if (config_.stop_when_done) sc_core::sc_stop();
}

}  // namespace uwme::tb
