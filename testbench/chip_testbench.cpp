#include "testbench/chip_testbench.h"

#include <algorithm>

#include <fmt/format.h>

namespace uwme::tb {

namespace {

sc_core::sc_time period_of(double hz) { return sc_core::sc_time(1.0 / hz, sc_core::SC_SEC); }

std::unique_ptr<sc_core::sc_signal<bool>> make_clock(const char* name, double hz, bool gated) {
  if (gated) return std::make_unique<rtl::GatedClock>(name, period_of(hz));
  return std::make_unique<sc_core::sc_clock>(name, period_of(hz));
}

}  // namespace

PalSourceParams chip_video_params(const ChipTestbenchConfig& c) {
  PalSourceParams p = c.video;
  p.width = c.accelerator.width;
  p.height = c.accelerator.height;
  p.clock_hz = c.clocks.pixel_hz;
  // One field per PAL frame is processed (25 images/s: the image in field 1), or every
  // field (video.fields = 2: 50 images/s, an image in each field).
  p.fields_per_image = c.accelerator.fields_per_frame == 2 ? 1 : 2;
  p.stop_when_done = false;
  return p;
}

bool take_frame(bool end_requested, HostDriver& host, const std::function<bool(cv::Mat&)>& next, cv::Mat& frame) {
  if (end_requested || host.stream_has_ended() || !next(frame)) {
    host.stream_ended();
    return false;
  }
  host.frame_entered();
  return true;
}

std::string where_is_frame(const BoardProbe& probe, int k) {
  // The per-frame monitors fill in stage by stage (board_controller.h); the first stage
  // without its time stamp is where the frame is.
  const auto& monitors = *probe.monitors;
  const auto it = monitors.find(k);
  auto at = [](const std::string& block, const std::string& what) { return block + " (" + what + ")"; };
  if (it == monitors.end() || it->second.frame < 0) {
    if (probe.frames_sent <= k) return at(probe.video, "its field has not been sent");
    return at(probe.corner_detector, "no corner list for its field");
  }
  const rtl::FrameMonitor& m = it->second;
  if (m.dropped) return at(probe.board, "dropped, status not sent to the host");
  if (m.release_us <= 0) return at(probe.board, "corner list ready, waiting for the host's reference");
  if (m.last_result_us <= 0) {  // matching: the points started so far, past the earlier frames'
    std::uint64_t before = 0;
    for (const auto& [j, mj] : monitors)
      if (j < k && !mj.dropped && mj.has_reference) before += mj.corners;
    const std::uint64_t started = probe.points_started - std::min(before, probe.points_started);
    if (started == 0) return at(probe.address_generator, "corner list streamed, no point started");
    return at(probe.matcher, fmt::format("{} of {} points started, no last result", started, m.corners));
  }
  return at(probe.pci, "results ready, upload not finished");
}

ChipTestbench::ChipTestbench(const sc_core::sc_module_name& name, const ChipTestbenchConfig& config,
                             NextFrame next_frame, FrameDone frame_done)
    : sc_core::sc_module(name),
      pixel_clock(make_clock("pixel_clock", config.clocks.pixel_hz, config.gated_clocks)),
      memory_clock(make_clock("memory_clock", config.clocks.memory_hz, config.gated_clocks)),
      compute_clock(make_clock("compute_clock", config.clocks.compute_hz, config.gated_clocks)),
      pci_clock(make_clock("pci_clock", config.clocks.pci_hz, config.gated_clocks)),
      video("video", chip_video_params(config)),
      accelerator("accelerator", config.accelerator),
      host("host", accelerator.pci.host(), chip_host_params(config, accelerator.board, video.timing().samples_per_line),
           std::move(frame_done),
           [this](int k) { return accelerator.board.monitors().at(k); }),
      config_(config),
      next_frame_(std::move(next_frame)) {
  video.clk_i(*pixel_clock);
  if (!config.posted_video_rows) pixel.set_lazy(false);
  video.pixel_o(pixel);
  video.hsync_o(hsync);
  video.vsync_o(vsync);
  video.field_o(field);
  video.active_o(active);
  video.set_frame_callback([this](cv::Mat& frame) { return take_frame(end_requested_, host, next_frame_, frame); });

  accelerator.pclk_i(*pixel_clock);
  accelerator.mclk_i(*memory_clock);
  accelerator.fclk_i(*compute_clock);
  accelerator.pci_clk_i(*pci_clock);
  accelerator.pixel_i(pixel);
  accelerator.hsync_i(hsync);
  accelerator.vsync_i(vsync);
  accelerator.field_i(field);
  accelerator.active_i(active);
  host_signals_.connect(accelerator, host);
  host.set_stuck_probe([this](int k) {
    return where_is_frame({&accelerator.board.monitors(), video.frames_sent(), accelerator.matcher.points_started(),
                           video.name(), accelerator.corner_detector.name(), accelerator.board.name(),
                           accelerator.address_generator.name(), accelerator.matcher.name(), accelerator.pci.name()},
                          k);
  });
}

}  // namespace uwme::tb
