#include "app/run.h"

#include <chrono>
#include <unistd.h>

#include <csignal>
#include <cstdio>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/input.h"
#include "app/outputs.h"
#include "app/params.h"
#include "reference_model/bit_widths.h"

namespace uwme::app {

std::atomic<int> g_stop_signal{0};

namespace {

extern "C" void on_stop_signal(int sig) { g_stop_signal.store(sig); }

std::array<double, 9> row_major(const host::Homography& h) {
  const host::Homography n = h / h(2, 2);
  return {n(0, 0), n(0, 1), n(0, 2), n(1, 0), n(1, 1), n(1, 2), n(2, 0), n(2, 1), n(2, 2)};
}

// Running totals for report.json.
struct Totals {
  int frames = 0, frames_budget_met = 0;
  long long corners = 0, pairs = 0, kept = 0;
  double corner_us = 0, match_us = 0, pci_us = 0, frame_us_sum = 0, frame_us_max = 0, host_wall_us = 0;
  long long match_points = 0;
  int converted_colour = 0, scaled_depth = 0, resized = 0;
  std::map<std::string, int> status;
};

nlohmann::json make_report(const Config& cfg, const std::string& model, const Totals& t,
                           const host::HostSoftware* host, double wall_s, bool interrupted,
                           const std::string& error) {
  const auto ti = timing_inputs(cfg);
  const double period_us = 1e6 / cfg.get_double("video.fps");
  nlohmann::json r;
  r["config"] = cfg.to_json();
  const auto latency = timing::corner_latency_cycles(ti.width);
  const auto per_point = timing::pe_cycles_per_point(ti.corr_window, ti.search_window);
  const int frames_matched = std::max(1, t.frames - 1);
  r["stages"] = {
      {"timing_source", model == "reference" ? "thesis equations 6.13/6.14 (reference model)" : "simulation"},
      {"corner",
       {{"latency_cycles", latency},
        {"us", static_cast<double>(latency) / ti.pixel_clock_mhz},
        {"spe_drain_cycles", ti.n_points},
        {"us_per_frame", t.frames ? t.corner_us / t.frames : 0.0}}},
      {"match",
       {{"cycles_per_point", per_point},
        {"ppe_cycles", timing::ppe_latency_cycles(ti.corr_window)},
        {"us_per_point", static_cast<double>(per_point) / ti.match_clock_mhz},
        {"us", t.match_us / frames_matched},
        {"points_per_frame", static_cast<double>(t.match_points) / frames_matched}}},
      {"pci", {{"us", t.frames ? t.pci_us / t.frames : 0.0}}},
      {"frame",
       {{"us_mean", t.frames ? t.frame_us_sum / t.frames : 0.0},
        {"us_max", t.frame_us_max},
        {"budget_us", period_us},
        {"frames_within_budget", t.frames_budget_met}}},
      {"host", {{"wall_us_per_frame", t.frames > 1 ? t.host_wall_us / (t.frames - 1) : 0.0}}}};
  r["sim"] = {{"model", model},
              {"frames", t.frames},
              {"simulated_us", t.frames * period_us},
              {"wall_s", wall_s},
              {"frames_per_wall_second", wall_s > 0 ? t.frames / wall_s : 0.0},
              {"interrupted", interrupted}};
  r["results"] = {{"corners", t.corners}, {"pairs", t.pairs}, {"kept", t.kept}, {"status", t.status}};
  r["input"] = {{"colour_converted_frames", t.converted_colour},
                {"depth_scaled_frames", t.scaled_depth},
                {"resized_frames", t.resized}};
  if (host && !host->controller().mosaic().empty()) {
    const cv::Point off = host->controller().mosaic().offset();
    const cv::Mat& img = host->controller().mosaic().image();
    r["mosaic"] = {{"offset", {off.x, off.y}},
                   {"size", {img.cols, img.rows}},
                   {"pixels_written", host->controller().mosaic().pixels_written()}};
  } else {
    r["mosaic"] = {{"offset", {0, 0}}, {"size", {0, 0}}, {"pixels_written", 0}};
  }
  if (!error.empty()) r["error"] = error;
  return r;
}

}  // namespace

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

int run_command(const Config& cfg, const RunOptions& options) {
  const std::string model = cfg.get_string("sim.model");
  if (model != "reference")
    throw ConfigError(fmt::format("config key 'sim.model': model '{}' is not part of this build yet; use --model "
                                  "reference",
                                  model));
  if (options.vcd) throw ConfigError("--vcd: waveforms come from the RTL model (--model rtl), not the reference model");

  const cv::Size size(cfg.get_i("video.width"), cfg.get_i("video.height"));
  FrameSource source(options.input, size, cfg.get_bool("video.resize"));
  RunOutputs out(options.out);

  const AcceleratorParams acc = accelerator_params(cfg);
  host::HostSoftware host(host_params(cfg), size);
  timing::FrameTimingInputs ti = timing_inputs(cfg);
  const double period_us = 1e6 / cfg.get_double("video.fps");
  const long long max_frames = cfg.get_int("sim.frames");
  const bool predict = cfg.get_bool("host.predict");  // search windows centred on rHc(k−1)·c

  // A progress line only for a person watching (stderr is a terminal).
  const bool progress = !options.quiet && ::isatty(STDERR_FILENO);
  Totals totals;
  const auto t0 = std::chrono::steady_clock::now();
  std::string error;
  int status = 0;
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
    totals.converted_colour += notes.converted_colour;
    totals.scaled_depth += notes.scaled_depth;
    totals.resized += notes.resized;

    FrameRow row;
    row.frame = k;
    if (k == 0) {
      // The first frame only seeds the mosaic and becomes the first reference.
      const AcceleratorFrame af = run_accelerator(*frame, cv::Mat(), nullptr, acc);
      host.first_frame(*frame);
      ti.has_reference = false;
      ti.matched_points = 0;
      ti.pairs_sent = 0;
      row.corners = static_cast<int>(af.corners.size());
      row.status = "initial";
    } else {
      const host::ReferenceImage reference = host.reference();
      const FixedHomography prediction = FixedHomography::from_double(row_major(host.prediction()));
      const AcceleratorFrame af = run_accelerator(*frame, reference.image, predict ? &prediction : nullptr, acc);

      std::vector<host::AcceleratorPair> sent;
      for (std::size_t i = 0; i < af.matches.size(); ++i) {
        const MatchResult& m = af.matches[i];
        if (m.kept) sent.push_back({static_cast<int>(i), m.cx, m.cy, m.rx, m.ry, m.score});
      }
      const host::HostFrameResult hr = host.process(k, *frame, sent);

      row.ref_frame = hr.reference.frame;
      row.ref_source = hr.reference.source;
      row.corners = static_cast<int>(af.corners.size());
      row.pairs = static_cast<int>(sent.size());
      row.kept = hr.kept_count;
      row.rHc = hr.update.rHc;
      row.mHc = hr.update.mHc;
      row.status = hr.update.status;
      for (std::size_t i = 0; i < sent.size(); ++i) {
        PairRow p;
        p.frame = k;
        p.ref_frame = hr.reference.frame;
        p.ref_source = hr.reference.source;
        p.point = sent[i].point;
        p.cx = sent[i].cx;
        p.cy = sent[i].cy;
        p.rx = sent[i].rx;
        p.ry = sent[i].ry;
        p.score_fixed = sent[i].score_fixed;
        p.score = static_cast<double>(sent[i].score_fixed) / static_cast<double>(widths::kScoreOne);
        p.texture_sim = hr.similarity[i];
        p.kept = hr.kept[i];
        out.write_pair(p);
      }
      ti.has_reference = true;
      ti.matched_points = static_cast<int>(af.corners.size());
      ti.pairs_sent = row.pairs;
      totals.host_wall_us += hr.host_wall_us;
      totals.match_points += ti.matched_points;
    }
    const timing::FrameTiming ft = timing::frame_timing(ti);
    row.corner_cycles = ft.corner_cycles;
    row.match_cycles = ft.match_cycles;
    row.pci_us = ft.pci_us;
    row.frame_us = ft.frame_us;
    row.budget_met = ft.frame_us <= period_us;
    out.write_frame(row);
    out.flush();

    ++totals.frames;
    totals.frames_budget_met += row.budget_met;
    totals.corners += row.corners;
    totals.pairs += row.pairs;
    totals.kept += row.kept;
    totals.corner_us += ft.corner_us;
    totals.match_us += ft.match_us;
    totals.pci_us += ft.pci_us;
    totals.frame_us_sum += ft.frame_us;
    totals.frame_us_max = std::max(totals.frame_us_max, ft.frame_us);
    totals.status[row.status]++;
    if (progress)
      std::fprintf(stderr, "\ruwme-sim: frame %d%s", totals.frames,
                   source.size_hint() > 0 ? fmt::format("/{}", source.size_hint()).c_str() : "");
  }
  if (progress && totals.frames > 0) std::fputc('\n', stderr);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (totals.frames > 0) out.write_mosaic(host.controller().mosaic().image());
  out.write_report(make_report(cfg, model, totals, totals.frames > 0 ? &host : nullptr, wall_s, status > 128, error));
  if (!error.empty()) std::fprintf(stderr, "uwme-sim: error: %s\n", error.c_str());
  if (status == 0 && totals.frames == 0) {
    std::fprintf(stderr, "uwme-sim: error: %s: no frames to process\n", options.input.string().c_str());
    return 2;
  }
  return status;
}

}  // namespace uwme::app
