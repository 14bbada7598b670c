// uwme-sim: the virtual prototype's one program (docs/outputs.md).
//
//   uwme-sim run --input PATH --out DIR [--config FILE.yaml] [--set key=value]...
//                [--model reference|rtl|tlm] [--frames N] [--vcd FILE]
//   uwme-sim stimuli --out DIR [--frames N] [--seed S] [--scene NAME]...
//   uwme-sim config [--config FILE.yaml] [--set key=value]... [--markdown]
//   uwme-sim schedule --input DIR/schedule.csv --out FILE.png [--from-frame K] [--frames N]
//   uwme-sim schedule --input DIR/frames.csv --realtime --out FILE.png [--from-frame K] [--frames N]
//   uwme-sim eval --input SEQ [--input SEQ]... --out DIR [--config FILE.yaml] [--set key=value]... [--frames N]
//   uwme-sim thesis --out DIR [--config FILE.yaml] [--set key=value]... [--model M] [--frames N] [--jobs J]
//                   [--input FOOTAGE]
//
// Exit status: 0 success, 2 bad input or configuration (one line on stderr naming the
// file, key or frame), 1 an internal error, 128 + signal when interrupted.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "app/config.h"
#include "app/eval.h"
#include "app/input.h"
#include "app/png_io.h"
#include "app/realtime_plot.h"
#include "app/run.h"
#include "app/schedule.h"
#include "app/sweep.h"
#include "app/thesis.h"
#include "stimuli/generator.h"

#ifdef UWME_WITH_SYSTEMC
#include "app/run_rtl.h"
#include "app/run_tlm.h"
// libsystemc's own main() would call sc_main; uwme-sim has its own main and elaborates
// the RTL model on demand (app/run_rtl.cpp), so this one is never called.
extern "C" int sc_main(int, char**) { return 1; }
#endif

namespace {

using uwme::app::Config;
using uwme::app::ConfigError;
using uwme::app::InputError;

int error_exit(const std::string& message, int status = 2) {
  std::fprintf(stderr, "uwme-sim: error: %s\n", message.c_str());
  return status;
}

Config resolve_config(const std::string& config_file, const std::vector<std::string>& sets) {
  Config cfg;
  if (!config_file.empty()) cfg.load_yaml_file(config_file);
  for (const auto& s : sets) cfg.set_assignment(s);
  return cfg;
}

int stimuli_command(const std::filesystem::path& out, int frames, std::uint64_t seed, std::vector<std::string> scenes,
                    int width, int height, const std::vector<std::string>& sets) {
  namespace st = uwme::stimuli;
  if (scenes.empty()) scenes.push_back("mixed");
  for (const auto& scene : scenes) {
    st::SequenceParams p;
    try {
      p = st::scene_defaults(scene);
    } catch (const std::invalid_argument&) {
      std::string names;
      for (const auto& n : st::scene_names()) names += (names.empty() ? "" : "|") + n;
      throw ConfigError(fmt::format("--scene '{}': unknown scene (one of {})", scene, names));
    }
    if (frames > 0) p.frames = frames;
    p.seed = seed;
    if (width > 0) p.width = width;
    if (height > 0) p.height = height;
    for (const auto& s : sets) {
      const auto eq = s.find('=');
      if (eq == std::string::npos) throw ConfigError(fmt::format("--set '{}': expects key=value", s));
      try {
        st::set_param(p, s.substr(0, eq), s.substr(eq + 1));
      } catch (const std::invalid_argument& e) {
        throw ConfigError(fmt::format("--set '{}': {}", s, e.what()));
      }
    }
    try {
      st::validate(p);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(e.what());
    }
    const std::filesystem::path dir = scenes.size() == 1 ? out : out / scene;
    st::Sequence seq;
    try {  // the trajectory's extent is known only once it is planned (e.g. too many frames)
      seq = st::generate_sequence(p);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(e.what());
    }
    st::write_sequence(seq, p, dir);
    std::printf("%s: %d frames of scene '%s' (%d×%d, seed %llu) with gt.csv\n", dir.string().c_str(), p.frames,
                scene.c_str(), p.width, p.height, static_cast<unsigned long long>(p.seed));
  }
  return 0;
}

// `uwme-sim schedule`'s window of frames, for either picture: an option not given is
// kNotGiven.
constexpr int kNotGiven = std::numeric_limits<int>::min();
// Checked here rather than by CLI11, whose range messages print DBL_MAX in full.
void check_window_options(int from_frame, int frames, double period_us) {
  if (from_frame != kNotGiven && from_frame < 0)
    throw ConfigError(fmt::format("--from-frame {}: must be 0 or more", from_frame));
  if (frames != kNotGiven && frames < 1) throw ConfigError(fmt::format("--frames {}: must be 1 or more", frames));
  if (!(period_us > 0)) throw ConfigError(fmt::format("--period-us {}: must be positive", period_us));
}
// The first and last frame drawn (`frames` 0: up to the file's last); a selection past
// the file's frames is a mistake, not an empty picture.
std::pair<int, int> checked_window(const std::optional<int>& first_frame, int frames, int min_frame, int max_frame,
                                   const std::filesystem::path& input) {
  const int first = first_frame.value_or(min_frame);
  const int last = frames > 0 ? first + frames - 1 : max_frame;
  if (first > max_frame || last < min_frame) {
    std::string selection = first_frame ? fmt::format("--from-frame {}", first) : "";
    if (frames > 0) selection += fmt::format("{}--frames {}", selection.empty() ? "" : " ", frames);
    throw ConfigError(fmt::format("{}: {} has frames {}-{}", selection, input.string(), min_frame, max_frame));
  }
  return {first, last};
}

// Draws schedule.csv (docs/schedule.md). `input` may be the run's output folder.
int schedule_command(std::filesystem::path input, const std::filesystem::path& out, int from_frame, int frames,
                     double period_us) {
  namespace fs = std::filesystem;
  check_window_options(from_frame, frames, period_us);
  if (fs::is_directory(input)) input /= "schedule.csv";
  const auto entries = uwme::app::read_schedule_csv(input);
  if (entries.empty()) throw InputError(fmt::format("{}: no entries", input.string()));
  int min_frame = entries.front().frame, max_frame = min_frame;
  for (const auto& e : entries) {
    min_frame = std::min(min_frame, e.frame);
    max_frame = std::max(max_frame, e.frame);
  }
  uwme::app::ScheduleStyle style;
  style.period_us = period_us;
  if (from_frame != kNotGiven) style.first_frame = from_frame;
  if (frames != kNotGiven) style.frames = frames;
  const auto [first, last] = checked_window(style.first_frame, style.frames, min_frame, max_frame, input);
  cv::Mat picture;
  try {
    picture = uwme::app::draw_schedule(entries, style);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  if (out.has_parent_path()) {
    std::error_code ec;  // imwrite reports a folder that cannot be made
    fs::create_directories(out.parent_path(), ec);
  }
  if (out.extension() != ".png")
    throw std::runtime_error(fmt::format("{}: cannot write the picture (PNG only: a name ending in .png)", out.string()));
  if (!uwme::app::write_png(out.string(), picture)) throw std::runtime_error(fmt::format("{}: cannot write the picture", out.string()));
  std::printf("%s: %d×%d, frames %d-%d of %s\n", out.string().c_str(), picture.cols, picture.rows,
              std::max(first, min_frame), std::min(last, max_frame), input.string().c_str());
  return 0;
}

// Draws frames.csv's latency and slack per frame (docs/schedule.md, "The long run").
// `input` may be the run's output folder.
int realtime_command(std::filesystem::path input, const std::filesystem::path& out, int from_frame, int frames,
                     double period_us) {
  namespace fs = std::filesystem;
  check_window_options(from_frame, frames, period_us);
  if (fs::is_directory(input)) input /= "frames.csv";
  const auto points = uwme::app::read_realtime_csv(input);
  if (points.empty()) throw InputError(fmt::format("{}: no frames", input.string()));
  const auto [min_it, max_it] = std::minmax_element(
      points.begin(), points.end(), [](const auto& a, const auto& b) { return a.frame < b.frame; });
  const int min_frame = min_it->frame, max_frame = max_it->frame;
  uwme::app::RealtimeStyle style;
  style.period_us = period_us;
  if (from_frame != kNotGiven) style.first_frame = from_frame;
  if (frames != kNotGiven) style.frames = frames;
  const auto [first, last] = checked_window(style.first_frame, style.frames, min_frame, max_frame, input);
  try {
    uwme::app::write_realtime_png(out, points, style);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  std::printf("%s: %d×%d, latency and slack of frames %d-%d of %s\n", out.string().c_str(), style.width,
              style.height, std::max(first, min_frame), std::min(last, max_frame), input.string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef UWME_WITH_SYSTEMC
  ::setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "DISABLE", 0);  // stdout/stderr are the program's, not the kernel's
  uwme::app::register_rtl_model();
  uwme::app::register_tlm_model();
#endif
  CLI::App app{"uwme-sim: virtual prototype of an FPGA motion-estimation accelerator for underwater video"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every subcommand");

  // run
  auto* run = app.add_subcommand("run", "Run a model of the accelerator and the host on an image sequence");
  std::string input, out, config_file, model, vcd;
  std::vector<std::string> sets;
  long long frames = 0;
  bool quiet = false, verbose = false, viz = false;
  run->add_option("--input", input, "Folder of images (natural order: f_2 before f_10) or a video file")->required();
  run->add_option("--out", out, "Output folder")->required();
  run->add_option("--config", config_file, "YAML configuration (defaults: configs/default.yaml)");
  run->add_option("--set", sets, "Override one key: key=value (repeatable)")->take_all();
  run->add_option("--model", model, "reference | rtl | tlm (overrides sim.model)");
  run->add_option("--frames", frames, "Process at most N frames (overrides sim.frames)");
  run->add_option("--vcd", vcd, "Write a VCD waveform (RTL model)");
  run->add_flag("--quiet", quiet, "No progress line, notes or closing summary on stderr (errors still)");
  run->add_flag("--verbose", verbose, "One line per frame on stderr (corners, pairs, kept, status, frame time)");
  run->add_flag("--viz", viz, "Per-frame pictures in OUT/viz: match vectors (kept green, rejected red) and the "
                              "stage timeline against the frame period");

  // stimuli
  auto* stim = app.add_subcommand("stimuli", "Write synthetic underwater sequences with exact ground truth");
  std::string stim_out;
  int stim_frames = 0, stim_width = 0, stim_height = 0;
  std::uint64_t stim_seed = 1;
  std::vector<std::string> scenes, stim_sets;
  stim->add_option("--out", stim_out, "Output folder (one sub-folder per scene when several are given)")->required();
  stim->add_option("--frames", stim_frames, "Frames per sequence (default: the scene's)");
  stim->add_option("--seed", stim_seed, "Random seed");
  stim->add_option("--scene", scenes, "Scene name (repeatable): " + [] {
    std::string s;
    for (const auto& n : uwme::stimuli::scene_names()) s += (s.empty() ? "" : ", ") + n;
    return s;
  }());
  stim->add_option("--width", stim_width, "Frame width (default 420)");
  stim->add_option("--height", stim_height, "Frame height (default 288)");
  stim->add_option("--set", stim_sets, "Override one generator parameter: name=value (see sequence.yaml)");

  // sweep
  auto* sweep = app.add_subcommand("sweep", "Run many configurations of a sweep file, each as its own process");
  uwme::app::SweepOptions sweep_options;
  std::string sweep_config, sweep_out;
  sweep->add_option("--config", sweep_config, "Sweep file (YAML: input, frames, model, base, set, sweep)")->required();
  sweep->add_option("--out", sweep_out, "Output folder: points/NNNN per point, sweep.csv, plots")->required();
  sweep->add_option("--jobs", sweep_options.jobs, "Points run at the same time")->capture_default_str();
  sweep->add_option("--emit", sweep_options.emit, "slurm: write OUT/sweep.slurm (a job array) instead of running");
  sweep->add_flag("--merge", sweep_options.merge, "Only build sweep.csv and the plots from the finished points");
  sweep->add_option("--point", sweep_options.point, "Run only point K (what a Slurm array task does)");

  // config
  auto* conf = app.add_subcommand("config", "Print the resolved configuration, or the key reference");
  bool markdown = false;
  conf->add_option("--config", config_file, "YAML configuration");
  conf->add_option("--set", sets, "Override one key: key=value (repeatable)")->take_all();
  conf->add_flag("--markdown", markdown, "Print docs/config.md (the table of every key)");

  // schedule
  auto* sched = app.add_subcommand("schedule", "Draw a run's schedule.csv as a Gantt chart (thesis fig. 6.15), or "
                                               "with --realtime frames.csv's latency and slack per frame");
  std::string sched_input, sched_out;
  // INT_MIN: not given; given values are range-checked in schedule_command.
  int sched_from = std::numeric_limits<int>::min(), sched_frames = std::numeric_limits<int>::min();
  double sched_period_us = 40000;
  bool sched_realtime = false;
  sched->add_option("--input", sched_input, "schedule.csv (frames.csv with --realtime), or the run's output folder")
      ->required();
  sched->add_option("--out", sched_out, "Picture to write (PNG)")->required();
  sched->add_option("--from-frame", sched_from, "First frame drawn (default: the first in the file)");
  sched->add_option("--frames", sched_frames, "Number of frames drawn (default: to the last in the file)");
  sched->add_option("--period-us", sched_period_us, "Frame period in µs (1e6 / (video.fps · video.fields))")->capture_default_str();
  sched->add_flag("--realtime", sched_realtime, "Draw frames.csv's latency and slack per frame instead (the long run)");

  // eval
  auto* eval = app.add_subcommand("eval", "Reproduce the thesis' chapter-4 experiments (figs. 4.7, 4.8, 4.14, "
                                          "table 4.3, texture vs RANSAC/LMedS) on sequences with gt.csv");
  std::vector<std::string> eval_inputs, eval_sets;
  std::string eval_out, eval_config;
  long long eval_frames = 0;
  eval->add_option("--input", eval_inputs, "Folder of frames with gt.csv (repeatable)")->required();
  eval->add_option("--out", eval_out, "Output folder: criteria.csv, detectors.csv, texture.csv, texture_pairs.csv, "
                                      "robust.csv, pairs.csv, eval.json, plots")->required();
  eval->add_option("--config", eval_config, "YAML configuration (windows, λ, N, texture operator, ε, ...)");
  eval->add_option("--set", eval_sets, "Override one key: key=value (repeatable)")->take_all();
  eval->add_option("--frames", eval_frames, "Use at most N frames of each sequence (overrides sim.frames)");

  // thesis (docs/thesis.md)
  auto* thesis = app.add_subcommand("thesis", "Regenerate thesis chapters 5-6's tables and equations from the model, "
                                              "beside the printed values (OUT/thesis.md, one CSV per table)");
  uwme::app::ThesisOptions thesis_options;
#ifndef UWME_WITH_SYSTEMC
  thesis_options.model = "reference";
#endif
  std::string thesis_out;
  thesis->add_option("--out", thesis_out, "Output folder: thesis.md, table_*.csv, eq_*.csv, runs/")->required();
  thesis->add_option("--config", thesis_options.config_file, "YAML configuration (default: configs/thesis.yaml)");
  thesis->add_option("--set", thesis_options.sets, "Override one key in every run: key=value (repeatable)")->take_all();
  thesis->add_option("--model", thesis_options.model, "View whose runs measure cycles and times")->capture_default_str();
  thesis->add_option("--frames", thesis_options.frames, "Frames per run")->capture_default_str();
  thesis->add_option("--jobs", thesis_options.jobs, "Runs at the same time")->capture_default_str();
  thesis->add_option("--input", thesis_options.input,
                     "Table 6.2 for this footage too: the largest P of every image and the bits it needs "
                     "(folder, video or image)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return error_exit(e.what());
  }

  try {
    if (*run) {
      Config cfg = resolve_config(config_file, sets);
      if (!model.empty()) cfg.set("sim.model", model, "--model");
      // Given, --frames is sim.frames with its range (0 = all), negative values included.
      if (run->count("--frames") > 0) cfg.set("sim.frames", std::to_string(frames), "--frames");
      cfg.validate();
      uwme::app::RunOptions options;
      options.input = input;
      options.out = out;
      options.config_file = config_file;
      if (!vcd.empty()) options.vcd = vcd;
      options.quiet = quiet;
      options.verbose = verbose;
      options.viz = viz;
      uwme::app::install_stop_handlers();
      return uwme::app::run_command(cfg, options);
    }
    if (*sweep) {
      sweep_options.config = sweep_config;
      sweep_options.out = sweep_out;
      uwme::app::install_stop_handlers();
      return uwme::app::sweep_command(sweep_options);
    }
    if (*eval) {
      Config cfg = resolve_config(eval_config, eval_sets);
      if (eval->count("--frames") > 0) cfg.set("sim.frames", std::to_string(eval_frames), "--frames");
      cfg.validate();
      uwme::app::EvalOptions options;
      for (const auto& i : eval_inputs) options.inputs.emplace_back(i);
      options.out = eval_out;
      uwme::app::install_stop_handlers();
      return uwme::app::eval_command(cfg, options);
    }
    if (*thesis) {
      thesis_options.out = thesis_out;
      return uwme::app::thesis_command(thesis_options);
    }
    if (*sched && sched_realtime)
      return realtime_command(sched_input, sched_out, sched_from, sched_frames, sched_period_us);
    if (*sched) return schedule_command(sched_input, sched_out, sched_from, sched_frames, sched_period_us);
    if (*stim) return stimuli_command(stim_out, stim_frames, stim_seed, scenes, stim_width, stim_height, stim_sets);
    if (*conf) {
      if (markdown) {
        std::fputs(uwme::app::config_markdown().c_str(), stdout);
        return 0;
      }
      Config cfg = resolve_config(config_file, sets);
      cfg.validate();
      std::fputs(cfg.to_yaml().c_str(), stdout);
      return 0;
    }
  } catch (const ConfigError& e) {
    return error_exit(e.what());
  } catch (const InputError& e) {
    return error_exit(e.what());
  } catch (const std::runtime_error& e) {
    // Output files that cannot be created, unreadable stimuli parameters, ...
    return error_exit(e.what());
  } catch (const std::exception& e) {
    return error_exit(fmt::format("internal error: {}", e.what()), 1);
  }
  return 0;
}
