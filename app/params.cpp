#include "app/params.h"

#include <cmath>
#include <cstdlib>

#include "reference_model/bit_widths.h"

namespace uwme::app {

AcceleratorParams accelerator_params(const Config& cfg) {
  AcceleratorParams p;
  p.match.corr_window = cfg.get_i("match.corr_window");
  p.match.search_window = cfg.get_i("match.search_window");
  p.match.min_score_fixed =
      static_cast<std::int32_t>(std::llround(cfg.get_double("match.min_score") * widths::kScoreOne));
  p.match.array = *parse_array_kind(cfg.get_string("match.array"));
  p.match.arrays = cfg.get_i("match.arrays");
  p.prefilter = cfg.get_bool("match.prefilter");
  p.corner.lambda = cfg.get_i("corner.lambda");
  p.corner.n_points = cfg.get_i("corner.n_points");
  p.corner.p_bits = cfg.get_i("corner.p_bits");
  p.corner.spe_mode = cfg.get_string("corner.spe") == "time_shared" ? SpeMode::TimeShared : SpeMode::Full;
  p.corner.p_format = cfg.get_string("corner.p_format") == "float" ? PFormat::Float : PFormat::Saturate;
  p.corner.margin = required_corner_margin(p.match);
  return p;
}

host::HostParams host_params(const Config& cfg) {
  host::HostParams h;
  h.corr_half = (cfg.get_i("match.corr_window") - 1) / 2;
  h.window_margin_px = cfg.get_double("host.window_margin");
  h.outlier_rejection = cfg.get_bool("host.outlier.enabled");
  h.texture.op = {*host::parse_laws_mask(cfg.get_string("host.outlier.operator")),
                  *host::parse_texture_statistic(cfg.get_string("host.outlier.statistic"))};
  h.texture.combine = *host::parse_combine(cfg.get_string("host.outlier.combine"));
  if (h.texture.combine != host::Combine::None)
    h.texture.op2 = host::TextureOperator{*host::parse_laws_mask(cfg.get_string("host.outlier.operator2")),
                                          *host::parse_texture_statistic(cfg.get_string("host.outlier.statistic2"))};
  h.texture.neighbourhood = cfg.get_i("host.outlier.neighbourhood");
  const std::string& s = cfg.get_string("host.outlier.subsample");
  h.texture.subsample = s == "nine" ? 0 : std::atoi(s.c_str());
  h.texture.energy_window = cfg.get_i("host.outlier.energy_window");
  h.texture.epsilon = cfg.get_double("host.outlier.epsilon");
  h.estimator = *host::parse_estimator(cfg.get_string("host.homography"));
  h.ransac_threshold_px = cfg.get_double("host.ransac_threshold");
  h.refine_px = cfg.get_double("host.refine_px");
  h.refine_sigma = cfg.get_double("host.refine_sigma");
  h.subpixel = cfg.get_bool("host.subpixel");
  h.motion_model = *host::parse_motion_model(cfg.get_string("host.motion_model"));
  h.controller.mode = *host::parse_reference_mode(cfg.get_string("host.reference"));
  h.controller.overlap_threshold = cfg.get_double("host.overlap_threshold");
  h.controller.blend = cfg.get_string("host.mosaic_blend") == "last" ? host::MosaicBlend::UseLast
                                                                       : host::MosaicBlend::UseFirst;
  h.controller.predict = cfg.get_bool("host.predict");
  h.controller.predict_velocity = cfg.get_bool("host.predict_velocity");
  h.controller.min_pairs = cfg.get_i("host.min_pairs");
  h.controller.max_scale_step = cfg.get_double("host.max_scale_step");
  h.controller.reanchor = cfg.get_bool("host.reanchor");
  h.controller.reanchor_gap = cfg.get_i("host.reanchor_gap");
  h.controller.reanchor_interval = cfg.get_i("host.reanchor_interval");
  h.controller.anchor_overlap = cfg.get_double("host.anchor_overlap");
  h.controller.reacquire.search_px = cfg.get_i("host.reacquire_search");
  h.controller.reacquire.min_score = cfg.get_double("host.reacquire_min_score");
  h.controller.reacquire.trust_px = 0.5 * (cfg.get_i("match.search_window") - cfg.get_i("match.corr_window"));
  h.controller.renew_below_kept =
      static_cast<int>(std::ceil(cfg.get_double("host.renew_kept_fraction") * cfg.get_i("corner.n_points")));
  return h;
}

TextureUnitParams texture_unit_params(const Config& cfg) {
  // The host's texture keys as host_params reads them, for the board's unit.
  const host::HostParams h = host_params(cfg);
  TextureUnitParams t;
  t.mask = h.texture.op.mask;
  t.statistic = h.texture.op.statistic;
  t.neighbourhood = h.texture.neighbourhood;
  t.subsample = h.texture.subsample;
  t.energy_window = h.texture.energy_window;
  t.epsilon_q16 = static_cast<std::int32_t>(std::llround(h.texture.epsilon * (1 << kTextureEpsilonFractionBits)));
  t.corr_half = h.corr_half;
  t.window_margin = h.window_margin_px;
  t.window_check = t.window_margin >= 0;
  return t;
}

bool texture_on_board(const Config& cfg) { return cfg.get_string("partition.texture") == "board"; }

timing::FrameTimingInputs timing_inputs(const Config& cfg) {
  timing::FrameTimingInputs t;
  t.width = cfg.get_i("video.width");
  t.height = cfg.get_i("video.height");
  t.pixel_clock_mhz = cfg.get_double("video.pixel_clock_mhz");
  t.corr_window = cfg.get_i("match.corr_window");
  t.search_window = cfg.get_i("match.search_window");
  t.match_clock_mhz = cfg.get_double("match.clock_mhz");
  t.pci_clock_mhz = cfg.get_double("pci.clock_mhz");
  t.pci_bytes_per_clock = cfg.get_double("pci.bytes_per_clock");
  t.pci_burst_bytes = cfg.get_i("pci.burst_bytes");
  t.array = *parse_array_kind(cfg.get_string("match.array"));
  t.arrays = cfg.get_i("match.arrays");
  t.n_points = cfg.get_i("corner.n_points");
  t.texture_on_board = texture_on_board(cfg);
  return t;
}

timing::LoopParams loop_params(const Config& cfg) {
  timing::LoopParams p;
  const double pixel_hz = cfg.get_double("video.pixel_clock_mhz") * 1e6;
  p.pixel = timing::period_ps(pixel_hz);
  p.compute = timing::period_ps(cfg.get_double("match.clock_mhz") * 1e6);
  p.memory = timing::period_ps(cfg.get_double("memory.clock_mhz") * 1e6);
  p.pci = timing::period_ps(cfg.get_double("pci.clock_mhz") * 1e6);
  p.width = cfg.get_i("video.width");
  p.height = cfg.get_i("video.height");
  p.pci_bytes_per_clock = cfg.get_double("pci.bytes_per_clock");
  p.pci_burst_bytes = cfg.get_i("pci.burst_bytes");
  p.n_points = cfg.get_i("corner.n_points");
  p.decision_lag = cfg.get_i("host.decision_lag");
  p.texture_on_board = texture_on_board(cfg);
  // The camera of the SystemC testbench (testbench/pal_source.h): frames of
  // video.lines_per_frame lines, field 1 of ⌈lines / 2⌉ lines then field 2; one image in
  // field 1 of each frame, or (video.fields = 2) one in every field; image row r on field
  // line 23 + r · step, the active pixels ending a front porch before the line's end.
  const int lines = cfg.get_i("video.lines_per_frame");
  const double line_us = 1e6 / (cfg.get_double("video.fps") * lines);
  const timing::CameraLine line = timing::camera_line(pixel_hz, line_us, timing::kFrontPorchUs, p.width);
  const std::int64_t n = line.samples_per_line;
  const int step = std::max(1, cfg.get_i("video.active_lines") / p.height);
  p.camera.frame_samples = n * lines;
  p.camera.field2_samples = n * ((lines + 1) / 2);
  p.camera.fields = cfg.get_i("video.fields");
  p.camera.first_pixel_sample = n * timing::kFirstActiveLine + line.active_start + 1;
  p.camera.last_pixel_sample =
      n * (timing::kFirstActiveLine + std::int64_t{p.height - 1} * step) + line.active_start + p.width;
  return p;
}

double image_period_us(const Config& cfg) {
  return 1e6 / (cfg.get_double("video.fps") * cfg.get_i("video.fields"));
}

ResourceInputs resource_inputs(const Config& cfg) {
  const AcceleratorParams a = accelerator_params(cfg);
  ResourceInputs r;
  r.width = cfg.get_i("video.width");
  r.height = cfg.get_i("video.height");
  r.n_points = a.corner.n_points;
  r.p_bits = a.corner.p_bits;
  r.spe_mode = a.corner.spe_mode;
  r.p_format = a.corner.p_format;
  r.corr_window = a.match.corr_window;
  r.search_window = a.match.search_window;
  r.array = a.match.array;
  r.arrays = a.match.arrays;
  r.dsp_elements_available = static_cast<int>(kEp1s25.dsp);
  r.texture_on_board = texture_on_board(cfg);
  r.texture = texture_unit_params(cfg);
  return r;
}

}  // namespace uwme::app
