#include "app/run.h"

#include <chrono>
#include <cmath>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <map>

#include <fmt/format.h>

#include "app/input.h"
#include "app/params.h"
#include "app/schedule.h"
#include "app/session.h"
#include "reference_model/drop_reason.h"
#include "reference_model/loop_schedule.h"
#include "reference_model/texture_unit.h"

namespace uwme::app {

std::atomic<int> g_stop_signal{0};

namespace {

extern "C" void on_stop_signal(int sig) { g_stop_signal.store(sig); }

std::map<std::string, ModelRunner>& model_registry() {
  static std::map<std::string, ModelRunner> models;
  return models;
}

// The reference model's frame: the accelerator's results from the bit-exact model, its
// timing from the closed forms and the loop's schedule (loop_schedule.h).
struct ReferenceFrame {
  AcceleratorOutput acc;
  FrameTimingRow timing;
};

// The board's texture unit on a matched frame (partition.texture = board): its decision
// for the host and its stage, the closed form of the unit's clocks with its patch fetches
// double-buffered behind the compute (texture_stage_clocks: the first fetch shows).
struct BoardTexture {
  std::int64_t compute_cycles = 0, stage_cycles = 0;
};
BoardTexture board_texture(const cv::Mat& frame, const NextReference& ref, const RunSession& session,
                           AcceleratorOutput& acc) {
  const TextureUnitParams& tp = session.texture_unit();
  std::vector<TextureUnitInput> in;
  for (const host::AcceleratorPair& p : acc.pairs)
    in.push_back({p.cx, p.cy, p.rx, p.ry, ref.prediction.project(p.cx, p.cy)});
  const TextureUnitFrame tf = run_texture_unit(frame, ref.image, in, tp);
  const TextureStageClocks clocks =
      texture_stage_clocks(texture_unit_geometry(tp), in, tf, frame.cols, frame.rows);
  host::BoardTextureDecision d;
  for (const TexturePairResult& r : tf.pairs) add_board_texture_pair(d, r.similarity, r.kept, r.outside);
  acc.texture = std::move(d);
  return {clocks.compute, clocks.total()};
}

ReferenceFrame reference_frame(int k, const cv::Mat& frame, const NextReference& ref, RunSession& session,
                               timing::FrameTimingInputs& ti, timing::LoopSchedule& loop) {
  ReferenceFrame out;
  AcceleratorOutput& acc = out.acc;
  const timing::LoopFrame& admitted = loop.admit(k);
  const bool matching = ref.has_reference && !admitted.dropped;
  const AcceleratorFrame af = run_accelerator(frame, matching ? ref.image : cv::Mat(),
                                              matching ? &ref.prediction : nullptr, session.accelerator());
  acc.corners = static_cast<int>(af.corners.size());
  for (std::size_t i = 0; i < af.matches.size(); ++i) {
    const MatchResult& m = af.matches[i];
    if (m.kept) acc.pairs.push_back({static_cast<int>(i), m.cx, m.cy, m.rx, m.ry, m.score});
  }
  ti.has_reference = matching;
  ti.matched_points = matching ? acc.corners : 0;
  ti.load_words.clear();
  for (const MatchResult& m : af.matches)
    ti.load_words.push_back(timing::point_load_words(m.cx, m.sx, ti.corr_window, ti.search_window));
  ti.pairs_sent = static_cast<int>(acc.pairs.size());
  const timing::FrameTiming ft = timing::frame_timing(ti);
  // As the boards: a frame whose list has no corner is not matched, and not decided.
  const BoardTexture texture = matching && ti.texture_on_board && acc.corners > 0
                                   ? board_texture(frame, ref, session, acc)
                                   : BoardTexture{};
  std::int64_t fetch = 0;
  if (admitted.dropped) {
    FieldFate fate;
    fate.memory_free = admitted.memory_free;
    fate.list_bank_free = admitted.list_bank_free;
    acc.dropped = true;
    acc.drop_reason = drop_reason_text(drop_reason(fate));
    acc.pairs.clear();
    loop.dropped(k);
  } else {
    std::int64_t array = 0;
    if (ft.match_cycles > 0) {
      fetch = timing::first_fetch_cycles(ti.load_words.front());
      const std::int64_t per_point = timing::array_cycles_per_point(ti.array, ti.corr_window, ti.search_window);
      array = ti.arrays > 1 ? timing::lane_schedule(ti.load_words, per_point, ti.arrays, ti.corr_window).array_cycles
                            : (acc.corners - 1) * per_point;
    }
    loop.processed(k, fetch, array, ft.match_cycles, ft.match_cycles > 0 ? acc.corners : 0, ti.pairs_sent,
                   texture.stage_cycles);
  }
  const timing::LoopFrame& lf = loop.frame(k);
  FrameTimingRow& t = out.timing;
  t.corner_cycles = ft.corner_cycles;
  t.match_cycles = admitted.dropped ? 0 : ft.match_cycles;
  t.corner_us = ft.corner_us;
  t.match_us = static_cast<double>(fetch + t.match_cycles) / ti.match_clock_mhz;
  t.pci_us = static_cast<double>(lf.pci_clocks) / ti.pci_clock_mhz;
  t.texture_cycles = admitted.dropped ? 0 : texture.compute_cycles;
  t.texture_us = lf.texture_end < 0 ? 0.0 : timing::us_of(lf.texture_end - lf.last_result);
  t.frame_us = t.corner_us + t.match_us + t.texture_us + t.pci_us;
  t.capture_end_us = timing::us_of(lf.capture_end);
  t.corner_end_us = timing::us_of(lf.corner_end);
  t.ref_ready_us = lf.ref_down_end < 0 ? -1.0 : timing::us_of(lf.ref_down_end);
  t.at_host_us = timing::us_of(lf.at_host);
  t.pci_bytes_down = lf.pci_bytes_down;
  t.pci_bytes_up = lf.pci_bytes_up;
  return out;
}

// The reference model: the bit-exact datapath, and the loop's schedule from the design's
// closed forms, so that it drops and misses the frames the SystemC views do.
int run_reference(const Config& cfg, const RunOptions& options, FrameSource& source, RunSession& session,
                  std::string& error) {
  const long long max_frames = cfg.get_int("sim.frames");
  timing::FrameTimingInputs ti = timing_inputs(cfg);
  timing::LoopSchedule loop(loop_params(cfg));
  const ProgressLine progress(options.quiet || options.verbose, options.frames_to_run);
  session.begin();
  int frames = 0, status = 0;
  for (int k = 0; max_frames == 0 || k < max_frames; ++k) {
    if (const int sig = g_stop_signal.load()) {
      status = 128 + sig;
      break;
    }
    std::optional<cv::Mat> frame;
    FrameNotes notes;
    try {
      frame = source.next(&notes);
    } catch (const InputError& e) {
      error = e.what();
      status = 2;
      break;
    }
    if (!frame) break;
    const ReferenceFrame rf = reference_frame(k, *frame, session.next_reference(), session, ti, loop);
    session.record_frame(k, *frame, rf.acc, rf.timing, notes);
    const NextReference next = session.next_reference();
    loop.host_done(k, session.last_host_cpu_us(), next.has_reference, next.keep_reference, false);
    progress.update(k, session.frames());
    frames = k + 1;
  }
  // The frames done so far, also after a bad frame or an interrupt.
  write_schedule_files(options.out, loop_schedule_entries(loop, frames), session.period_us(), session.frames());
  return status;
}

// A pixel clock too low for the pixel rate: the active line must fit the camera's line
// (1 / (video.fps · video.lines_per_frame), 64 µs for PAL) with its front porch and sync,
// the rule of the RTL/TLM testbench's camera (timing::camera_line), applied to the
// reference model too, whose corner-detector timing runs at the same clock.
void check_pixel_clock(const Config& cfg) {
  const double mhz = cfg.get_double("video.pixel_clock_mhz");
  const double line_us = 1e6 / (cfg.get_double("video.fps") * static_cast<double>(cfg.get_int("video.lines_per_frame")));
  const int width = cfg.get_i("video.width");
  const timing::CameraLine line = timing::camera_line(mhz * 1e6, line_us, timing::kFrontPorchUs, width);
  if (!line.fits())
    throw ConfigError(fmt::format("config key 'video.pixel_clock_mhz': {} MHz is too low for the pixel rate: a line "
                                  "of {:.3g} µs has {} samples, fewer than video.width = {} active pixels, a front "
                                  "porch of {} and {} samples of sync",
                                  mhz, line_us, line.samples_per_line, width, line.front_porch,
                                  timing::kMinSyncSamples));
}

// What only some models can do is an error in every model that cannot, before anything
// is written (each model's own limits are its ModelRunner::check).
void check_model_can(const Config& cfg, const RunOptions& options, const std::string& model) {
  check_view_limits(cfg, model);  // match.corr_window ≤ 15 in the hardware views
  if (options.vcd && model != "rtl")
    throw ConfigError(fmt::format("--vcd: the {} model has no signals to trace (waveforms come from --model rtl)", model));
  const std::string fault = cfg.get_string("testbench.fault");
  if (fault != "none" && model != "rtl")
    throw ConfigError(fmt::format("config key 'testbench.fault': {} is a pin-level video-timing fault, which only "
                                  "--model rtl injects (the {} model has no camera pins)",
                                  fault, model));
}

std::string seconds(double s) { return s < 10 ? fmt::format("{:.2f} s", s) : fmt::format("{:.0f} s", s); }

}  // namespace

ProgressLine::ProgressLine(bool quiet, long long total)
    : enabled_(!quiet && ::isatty(STDERR_FILENO)), total_(total), start_(std::chrono::steady_clock::now()) {}
ProgressLine::~ProgressLine() {
  if (enabled_ && shown_) std::fputc('\n', stderr);
}
void ProgressLine::update(int frame, int done) const {
  if (!enabled_) return;
  shown_ = true;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fps = s > 0 ? done / s : 0.0;
  // The frame as frames.csv numbers it, and how many of the frames this run will do.
  std::string line = fmt::format("\ruwme-sim: frame {}, {}", frame, done);
  if (total_ > 0) line += fmt::format(" of {}", total_);
  line += fmt::format(" done, {:.1f} frames/s", fps);
  if (total_ > 0 && fps > 0) line += fmt::format(", ETA {:.0f} s", std::max(0.0, (total_ - done) / fps));
  std::fprintf(stderr, "%s   ", line.c_str());
}

void register_model(const std::string& name, ModelRunner runner) { model_registry()[name] = std::move(runner); }

nlohmann::json reference_stages(const Config& cfg) {
  const auto ti = timing_inputs(cfg);
  const auto latency = timing::corner_latency_cycles(ti.width);
  const auto per_point = timing::array_cycles_per_point(ti.array, ti.corr_window, ti.search_window);
  return {{"timing_source", "closed forms: thesis equations 6.13/6.14 and the RTL's drain, hand-over, PCI bursts (reference model)"},
          {"corner",
           {{"latency_cycles", latency},
            {"us", static_cast<double>(latency) / ti.pixel_clock_mhz},
            {"spe_drain_cycles", ti.n_points}}},
          {"match",
           {{"cycles_per_point", per_point},
            {"arrays", ti.arrays},
            {"ppe_cycles", timing::ppe_latency_cycles(ti.corr_window)},
            {"us_per_point", static_cast<double>(per_point) / ti.match_clock_mhz}}}};
}

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

int run_command(const Config& cfg, const RunOptions& given) {
  const std::string model = cfg.get_string("sim.model");
  const bool reference = model == "reference";
  const auto registered = model_registry().find(model);
  if (!reference && registered == model_registry().end())
    throw ConfigError(fmt::format("config key 'sim.model': model '{}' is not part of this build; use --model "
                                  "reference",
                                  model));
  // Every check before anything is written: options some models cannot honour, then the
  // model's own limits, the input, the ground truth.
  check_model_can(cfg, given, model);
  if (!reference) registered->second.check(cfg, given);
  if (reference) check_pixel_clock(cfg);
  std::error_code ec;
  if (std::filesystem::is_directory(given.input, ec) && std::filesystem::equivalent(given.input, given.out, ec))
    throw ConfigError(fmt::format("--out {}: is the input folder (the outputs would be read as frames next time)",
                                  given.out.string()));

  const cv::Size size(cfg.get_i("video.width"), cfg.get_i("video.height"));
  FrameSource source(given.input, size, cfg.get_bool("video.resize"));
  RunOptions options = given;
  const long long max_frames = cfg.get_int("sim.frames");
  source.read_at_most(max_frames);
  const long long available = source.size_hint();
  options.frames_to_run = available > 0 ? (max_frames > 0 ? std::min(max_frames, available) : available)
                                        : (max_frames > 0 ? max_frames : -1);
  const bool counted = !source.is_video();  // a video's count is what its container says
  RunSession session(cfg, options.out, size, options.input, counted ? options.frames_to_run : -1);
  session.describe_inputs(source, options.config_file);
  if (options.viz) session.enable_viz();
  if (options.verbose) session.enable_verbose();
  if (!options.quiet && counted && max_frames > available)
    std::fprintf(stderr, "uwme-sim: note: sim.frames = %lld, but %s has %lld frames: running %lld\n", max_frames,
                 options.input.string().c_str(), available, available);

  const auto t0 = std::chrono::steady_clock::now();
  std::string error;
  nlohmann::json stages, extra;
  const int status = reference ? run_reference(cfg, options, source, session, error)
                               : registered->second.run(cfg, options, source, session, error, stages, extra);
  if (reference) stages = reference_stages(cfg);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  session.finish(model, wall_s, status > 128, error, stages, extra);
  const bool no_frames = status == 0 && session.frames() == 0;
  if (!options.quiet && !no_frames) {
    // One line whatever stderr is (a terminal, a log, a pipe): what was done, where it is.
    std::string what = fmt::format("{} frame{}, {} dropped", session.frames(), session.frames() == 1 ? "" : "s",
                                   session.dropped());
    if (status > 128) what += ", interrupted";
    else if (status != 0) what += ", stopped by an error";
    else if (max_frames > session.frames()) what += fmt::format(" (the input ended before sim.frames = {})", max_frames);
    std::fprintf(stderr, "uwme-sim: %s model: %s in %s; outputs in %s\n", model.c_str(), what.c_str(),
                 seconds(wall_s).c_str(), options.out.string().c_str());
  }
  if (!error.empty()) std::fprintf(stderr, "uwme-sim: error: %s\n", error.c_str());
  if (no_frames) {
    std::fprintf(stderr, "uwme-sim: error: %s: no frames to process\n", options.input.string().c_str());
    return 2;
  }
  return status;
}

}  // namespace uwme::app
