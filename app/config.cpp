#include "app/config.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "app/params.h"
#include "reference_model/bit_widths.h"
#include "reference_model/texture_unit.h"

namespace uwme::app {

namespace {

constexpr double kUnbounded = 0;  // min == max == 0 with min > max convention below
KeySpec int_key(std::string key, std::string def, std::string unit, double min, double max, std::string desc) {
  return {std::move(key), KeyType::Int, std::move(def), std::move(unit), min, max, {}, std::move(desc)};
}
KeySpec real_key(std::string key, std::string def, std::string unit, double min, double max, std::string desc) {
  return {std::move(key), KeyType::Double, std::move(def), std::move(unit), min, max, {}, std::move(desc)};
}
KeySpec bool_key(std::string key, std::string def, std::string desc) {
  return {std::move(key), KeyType::Bool, std::move(def), "", 1, kUnbounded, {}, std::move(desc)};
}
KeySpec choice_key(std::string key, std::string def, std::vector<std::string> choices, std::string desc) {
  return {std::move(key), KeyType::Choice, std::move(def), "", 1, kUnbounded, std::move(choices), std::move(desc)};
}

std::vector<KeySpec> make_table() {
  return {
      // --- simulation -------------------------------------------------------------
      choice_key("sim.model", "rtl", {"reference", "rtl", "tlm"},
                 "Which view of the accelerator runs: the bit-accurate reference model, the cycle-accurate "
                 "SystemC RTL model, or the TLM-2.0 loosely-timed model. `--model` overrides it."),
      int_key("sim.frames", "0", "frames", 0, 1e9, "Frames to process from the input; 0 = all. `--frames` overrides it."),
      real_key("sim.quantum_us", "10", "µs", 0.001, 1e6,
               "TLM view: the quantum keeper's global quantum (how far a block's local time may run ahead of "
               "the kernel's before it synchronises)."),
      // --- video input (thesis 6.3.2, tables 6.7/6.8) --------------------------------
      int_key("video.width", "420", "px", 16, 4096, "Active pixels per line (table 6.7: 630, 524, 420, 210)."),
      int_key("video.height", "288", "lines", 16, 4096, "Active lines per field (table 6.7: 288 or 144)."),
      real_key("video.pixel_clock_mhz", "8", "MHz", 0.1, 200,
               "Sampling (pixel) clock; 8 MHz gives 512 samples per 64 µs PAL line, 420 active (table 6.7). "
               "Every model rejects a clock too low for the pixel rate: video.width active pixels, the 1.65 µs "
               "front porch and 2 samples of sync must fit the line of 1 / (video.fps · video.lines_per_frame)."),
      real_key("video.fps", "25", "frames/s", 1, 1000,
               "Frame rate (frames of two fields); the image period, 1 / (fps · video.fields), is the accelerator's "
               "time budget."),
      int_key("video.fields", "1", "fields", 1, 2,
              "Fields of each camera frame the accelerator processes (thesis 6.3.2): 1 = field 1 only, one image "
              "per frame (25 images/s, 40 ms period); 2 = every field is an image (50 fields/s, 20 ms period; the "
              "fields alternate 313 and 312 lines in PAL). RTL: the field select passes both fields; every view's "
              "real-time verdicts use the image period."),
      int_key("video.lines_per_frame", "625", "lines", 100, 10000,
              "Camera lines per frame of two fields (PAL: 625); the line period is 1 / (fps · lines), 64 µs for PAL. "
              "The accelerator takes field 1 of every frame, or every field with video.fields = 2."),
      int_key("video.active_lines", "288", "lines", 1, 5000,
              "Lines of a field's active window (PAL: 288); video.height of them are taken, every k-th when height = "
              "active_lines / k (table 6.7's 144). E.g. 640×480: lines_per_frame 1050, active_lines 480, pixel clock "
              "21 MHz."),
      bool_key("video.resize", "false",
               "Resize input frames of another size to video.width × video.height instead of rejecting them."),
      // --- corner detector (thesis 6.2.1) -------------------------------------------
      int_key("corner.n_points", "100", "points", 1, 1024, "N: corners kept by the SPE array per frame."),
      int_key("corner.lambda", "1000", "", 0, 5.0e6, "λt of eq. 6.3: P = (a−λ)(c−λ) − b², kept where P > 0 and a > λ."),
      int_key("corner.p_bits", "34", "bits", 24, 48,
              "Width of the P register (table 6.2/6.12: 34; 48 is the full width of table 6.1); corner.p_format says how P is held in it."),
      choice_key("corner.p_format", "float", {"saturate", "float"},
                 "How the corner.p_bits register holds P of eq. 6.3 (48 bits, table 6.1): saturating (table 6.2), "
                 "or float, a leading-one exponent over the leading mantissa bits that orders as P does "
                 "(docs/rtl_corner_detector.md)."),
      choice_key("corner.spe", "full", {"full", "time_shared"},
                 "SPE array: N sort elements, or N/2 time-shared elements doing two compares per pixel."),
      // --- matcher (thesis 6.2.2-6.2.5) ---------------------------------------------
      int_key("match.corr_window", "15", "px", 3, widths::kMaxSoftwareCorrWindow,
              "n: correlation window n×n, odd (n = 2α+1). The RTL and TLM views take n ≤ 15, the largest whose "
              "radicand fits the 64-bit PPE (table 6.6); the reference model and eval take up to 25 (chapter 4's "
              "25×25, D in 128 bits)."),
      int_key("match.search_window", "29", "px", 5, 63,
              "Search window (2p+1)×(2p+1), odd and larger than the correlation window; [(2p+1)−2α]² candidates."),
      choice_key("match.array", "yang", {"yang", "ab1", "as1"},
                 "PE array (thesis fig. 6.6/6.7, table 5.2): Yang's linear array of (2p+1)−2α PEs (eq. 6.14), or the "
                 "AB1 (n PEs, accumulation after the array) or AS1 ((2p+1)−2α PEs) arrays, n·(2p'+1)·(2p'+n) cycles "
                 "per point with p' = p − α. The pairs are the same; cycles and resources differ."),
      int_key("match.arrays", "1", "arrays", 1, 16,
              "K: PE arrays (each with its PPE and max block) working on different points in parallel; the window "
              "fetches share the one SDRAM port."),
      real_key("match.clock_mhz", "15", "MHz", 0.1, 500, "fc: clock of the PE array and PPE (table 6.13: 15 MHz)."),
      real_key("match.min_score", "0.5", "", -1, 1,
               "Pairs whose best MNCC score is below this are dropped by the accelerator (compared in the PPE's "
               "fixed point, round(min_score·2^20))."),
      bool_key("match.prefilter", "false",
               "Smooth both matching images with the rounded 3×3 Gaussian [1 2 1;2 4 2;1 2 1]/16 (thesis 4.2.2)."),
      // --- PCI (thesis 6.3.4) --------------------------------------------------------
      real_key("pci.clock_mhz", "33", "MHz", 1, 133, "PCI clock."),
      real_key("pci.bytes_per_clock", "1", "bytes", 0.125, 8,
               "Sustained PCI throughput per clock; the thesis' 3.66 ms per 420×288 image is one byte per clock."),
      int_key("pci.burst_bytes", "256", "bytes", 4, 4096,
              "Longest PCI burst (a multiple of 4; what the host bridge grants): 4 clocks of arbitration, address "
              "and turnaround per burst (counted by the RTL's DMA, computed alike by the TLM and reference models)."),
      // --- external SDRAM frame and reference memories (thesis 6.2.6; RTL model) ------
      real_key("memory.clock_mhz", "133.333333", "MHz", 50, 200, "SDRAM clock (PC133: 7.5 ns)."),
      int_key("memory.cas_latency", "3", "clocks", 1, 8, "CL: READ command to data."),
      int_key("memory.t_rcd", "3", "clocks", 1, 16, "ACTIVATE to READ/WRITE."),
      int_key("memory.t_rp", "3", "clocks", 1, 16, "PRECHARGE to ACTIVATE."),
      int_key("memory.t_ras", "6", "clocks", 1, 32, "ACTIVATE to PRECHARGE, minimum."),
      int_key("memory.t_rrd", "2", "clocks", 1, 16, "ACTIVATE to ACTIVATE in different banks."),
      int_key("memory.t_wr", "2", "clocks", 1, 16, "Last write data to PRECHARGE."),
      int_key("memory.t_rfc", "9", "clocks", 1, 64, "AUTO REFRESH to the next command."),
      int_key("memory.t_refi", "1041", "clocks", 100, 100000, "Refresh interval (7.8125 µs at 133 MHz)."),
      bool_key("memory.refresh", "true", "Model the SDRAM's periodic AUTO REFRESH."),
      int_key("memory.burst", "8", "words", 1, 64, "Longest SDRAM burst (words of 4 pixels) of every memory master."),
      // --- RTL testbench: video-timing faults and waveforms --------------------------
      choice_key("testbench.fault", "none", {"none", "missing_hsync", "short_line", "vsync_glitch", "extra_line"},
                 "Video-timing fault the PAL source injects into frame testbench.fault_frame (RTL model)."),
      int_key("testbench.fault_frame", "0", "frame", 0, 1e9, "Frame whose field carries testbench.fault."),
      real_key("testbench.watchdog_frames", "8", "frames", 1, 1e6,
               "RTL and TLM: the host's watchdog. No frame finishing for this many frame periods is a hang: the run "
               "ends with an error naming the block that holds the frame (exit status 2)."),
      int_key("trace.start_frame", "0", "frame", 0, 1e9, "With --vcd: the first frame whose signals are recorded."),
      int_key("trace.frames", "1", "frames", 1, 1e6, "With --vcd: how many frames are recorded."),
      choice_key("trace.window", "frame", {"frame", "periods"},
                 "With --vcd: where the recording ends. `frame`: when the board has reported the last recorded "
                 "frame to the host (its pairs and image are up), so the window holds each frame's corners, "
                 "matching and PCI uploads; `periods`: after trace.frames image periods. Both start at "
                 "trace.start_frame's vsync."),
      choice_key("trace.format", "vcd", {"vcd", "fst"},
                 "With --vcd: `fst` converts the VCD after the run with GTKWave's vcd2fst (Debian package gtkwave) "
                 "into FILE.fst next to it, removes the VCD and points the .gtkw at the FST."),
      {"trace.scopes", KeyType::String, "*", "", 1, kUnbounded, {},
       "With --vcd: comma-separated globs of the hierarchical block names to trace, e.g. "
       "`tb.accelerator.matcher*,tb.accelerator.board`; `*` = every block."},
      // --- partitioning: which tasks of the loop run on the board (docs/partitioning.md)
      choice_key("partition.texture", "host", {"host", "board"},
                 "Texture outlier rejection (thesis 4.4) on the host (floating point, host_model/texture.h) or on "
                 "the board's texture unit (fixed point, reference_model/texture_unit.h; the thesis' 7.3 future "
                 "work): then the pairs go up with their similarity and flags, and the host only uses them."),
      // --- host: which pairs can be right at all ---------------------------------------
      real_key("host.window_margin", "2", "px", -1, 100,
               "Pairs whose predicted position (eq. 4.3) lies less than this inside the part of the reference where "
               "a correlation window fits are dropped before texture rejection (their search window was clamped "
               "into the image, or the point is not in the reference); −1 keeps every pair."),
      // --- host: texture outlier rejection (thesis 4.4, docs/design.md#texture-rejection)
      bool_key("host.outlier.enabled", "false", "Reject pairs by texture similarity before estimating the homography."),
      choice_key("host.outlier.operator", "L5S5", {"L3L3", "E3E3", "L5S5", "E5S5", "E5L5"},
                 "Laws mask of eq. 4.24 (L3L3 and E3E3 are the 1×5 vectors as printed)."),
      choice_key("host.outlier.statistic", "abs_mean", {"abs_mean", "std_dev", "pos_mean", "neg_mean"},
                 "Statistic of the filtered image over the energy window."),
      int_key("host.outlier.neighbourhood", "25", "px", 3, 101, "m: the m×m neighbourhood that is characterised (odd)."),
      {"host.outlier.subsample", KeyType::String, "2", "px", 1, kUnbounded, {},
       "s: sample every s pixels of the neighbourhood (an integer ≥ 1), or `nine` for the 3×3 \"nine points\" mode "
       "of table 4.2."},
      int_key("host.outlier.energy_window", "7", "px", 1, 51, "Window (odd) over which the statistic is taken."),
      real_key("host.outlier.epsilon", "0.1", "", 0, 0.5,
               "ε: assumed outlier fraction; threshold = midpoint of the mean similarity and the ε quantile."),
      choice_key("host.outlier.combine", "none", {"none", "sum", "min"},
                 "Combine the similarity of a second operator (table 4.3) by sum or minimum."),
      choice_key("host.outlier.operator2", "E3E3", {"L3L3", "E3E3", "L5S5", "E5S5", "E5L5"},
                 "Second operator's Laws mask (used when host.outlier.combine is sum or min)."),
      choice_key("host.outlier.statistic2", "abs_mean", {"abs_mean", "std_dev", "pos_mean", "neg_mean"},
                 "Second operator's statistic."),
      // --- host: motion and mosaic (thesis 4.2.2) -----------------------------------
      choice_key("host.homography", "ransac", {"dlt", "ransac", "lmeds"},
                 "Estimator of rHc: the normalised 8-unknown DLT of eq. 4.5 on the kept pairs, or OpenCV's RANSAC / "
                 "LMedS for comparison."),
      choice_key("host.motion_model", "affine", {"homography", "affine"},
                 "What rHc may be: a full homography (eq. 4.4, the thesis), or an affine map (h31 = h32 = 0), whose "
                 "chained poses do not accumulate the perspective error of the links over long runs "
                 "(docs/quality.md)."),
      real_key("host.ransac_threshold", "2", "px", 0.1, 100, "Reprojection threshold for host.homography=ransac."),
      real_key("host.refine_px", "2", "px", 0, 100,
               "Geometric check after the first estimate: keep the pairs whose residual is within max(this, "
               "host.refine_sigma robust σ), fit the DLT to them, repeat until the set is stable; 0 = off (the "
               "thesis' single DLT; with ransac / lmeds their own inliers are kept)."),
      real_key("host.refine_sigma", "0", "σ", 0, 10,
               "Widening of the refinement's gate by the robust spread of the residuals (σ = 1.4826 · median); 0 = "
               "the gate is host.refine_px alone (use with a robust start, host.homography=ransac)."),
      bool_key("host.subpixel", "true",
               "Fit the homography to each kept pair's sub-pixel reference position (a parabola through the "
               "normalised correlation at the accelerator's integer match and its four neighbours) instead of the "
               "integer one; pairs.csv keeps the accelerator's positions."),
      int_key("host.min_pairs", "4", "pairs", 4, 10000,
              "Fewer kept pairs than this: the frame keeps the previous motion (status few_pairs)."),
      real_key("host.max_scale_step", "1.1", "×", 0, 100,
               "An estimate whose scale at the image centre changes by more than this factor from the previous "
               "frame's pose (an altitude change no vehicle makes in one frame) is not used (status few_pairs); "
               "0 = any (the thesis)."),
      bool_key("host.predict", "true",
               "Centre each search window on the prediction rHc(k−1)·c (eq. 4.3) instead of on the point itself."),
      bool_key("host.predict_velocity", "true",
               "With host.predict: centre the search windows where the last frame-to-frame motion, repeated, puts the "
               "point (constant velocity) instead of where the previous frame was (eq. 4.3)."),
      choice_key("host.reference", "mosaic", {"mosaic", "keyframe", "previous"},
                 "Next reference image: cut from the mosaic when the overlap falls below the threshold (the thesis' "
                 "controller), the raw image of the frame last added (same rule), or always the previous frame."),
      choice_key("host.mosaic_blend", "last", {"first", "last"},
                 "Where frames overlap, the mosaic (mosaic.png, and the references cut from it) shows the first "
                 "frame that covered a pixel (the thesis' \"use first\", eq. 4.1) or the last: the seabed at the "
                 "latest scale, light and turbidity the camera saw it with."),
      bool_key("host.keep_reference", "true",
               "When the next reference is the image the board already has (the mosaic controller keeps I_r, thesis "
               "4.2.2), send only the prediction down and let the board keep its reference; false: the whole image "
               "goes down every frame."),
      int_key("host.decision_lag", "0", "frames", 0, 1,
              "0: the host decides frame k+1's reference and prediction from frame k, so the board waits for the "
              "host's work on k; 1: from frame k−1 (frames 1 and 2 both from frame 0), sent as soon as frame k's "
              "results are in host RAM, so the host works on frame k while the board matches k+1 "
              "(docs/timing.md, \"The host one frame behind\")."),
      real_key("host.cpu_speedup", "60", "×", 1, 1e6,
               "Host CPU model: how much faster the host is than the thesis' AMD K7 1300 MHz of table 6.9 (0.34 s "
               "outlier rejection, 0.06 s motion estimation, 0.21 s mosaic per 420×288 frame). In the RTL and TLM "
               "models the host's reply goes down that modelled time after the frame's image is up."),
      bool_key("host.reanchor", "true",
               "Keep the raw images of reference frames as anchors (one per anchor_overlap of the area covered) and "
               "re-acquire against them: at a reference renewal where an anchor host.reanchor_gap frames old covers "
               "the view (the loop closes), and after a frame with too few pairs (recovery); mosaic and keyframe "
               "references only (docs/host_model.md)."),
      int_key("host.reanchor_gap", "100", "frames", 1, 1000000,
              "An anchor this many frames old or older closes a loop (younger ones are the chain itself)."),
      int_key("host.reanchor_interval", "25", "frames", 1, 1000000,
              "After a loop closure the next one is tried this many frames later at the earliest (the chain "
              "between closures is anchored already)."),
      real_key("host.anchor_overlap", "0.5", "", 0.05, 1,
               "An anchor counts as covering a view when this fraction of the image overlaps it; a new anchor is "
               "kept only where no earlier one covers the view."),
      int_key("host.reacquire_search", "32", "px", 2, 128,
              "Re-acquisition: translations of ±this many pixels are tried around the believed pose."),
      real_key("host.reacquire_min_score", "0.6", "", 0, 1,
               "Re-acquisition: the normalised correlation's peak must reach this (and be unique) to be believed."),
      real_key("host.overlap_threshold", "0.9", "", 0, 1,
               "A new reference is taken when the current image's overlap with the reference falls below this "
               "fraction of the image."),
      real_key("host.renew_kept_fraction", "0.5", "", 0, 1,
               "Mosaic / keyframe references: also a new reference when a frame keeps fewer pairs than this "
               "fraction of corner.n_points (the reference no longer matches well); 0 = overlap rule only."),
      // --- uwme-sim eval, the thesis' chapter-4 experiments (docs/experiments.md) -----
      {"eval.windows", KeyType::String, "config", "", 1, kUnbounded, {},
       "uwme-sim eval: the window settings to run. `config`: match.corr_window and match.search_window alone; or "
       "comma-separated n/q pairs, e.g. `15/29,25/61` (the hardware's design point beside chapter 4's 25×25 in "
       "61×61, thesis 4.4.2): every experiment per setting into its own folder (n15_q29/, n25_q61/) and "
       "windows.csv beside them."},
      // --- quality of a run against an independent truth (docs/quality.md) ------------
      real_key("quality.tolerance_px", "2", "px", 0.1, 100,
               "A pair is right when it lies within this distance of the true position (gt.csv beside the input "
               "frames) or of the SIFT + RANSAC estimate."),
      bool_key("quality.sift", "false",
               "Rate every kept pair against a SIFT + RANSAC homography of its frame and reference (for footage "
               "without ground truth; slow)."),
  };
}

std::string type_name(KeyType t) {
  switch (t) {
    case KeyType::Int: return "integer";
    case KeyType::Double: return "number";
    case KeyType::Bool: return "boolean";
    case KeyType::Choice: return "choice";
    case KeyType::String: return "string";
  }
  return "?";
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

std::string format_number(double v) {
  if (std::floor(v) == v && std::abs(v) < 1e15) return fmt::format("{}", static_cast<long long>(v));
  return fmt::format("{}", v);
}

bool bounded(const KeySpec& s) { return s.min <= s.max; }

[[noreturn]] void fail(const std::string& origin, const std::string& key, const std::string& why) {
  if (origin.empty()) throw ConfigError(fmt::format("config key '{}': {}", key, why));
  throw ConfigError(fmt::format("{}: config key '{}': {}", origin, key, why));
}

Value parse_value(const KeySpec& spec, const std::string& text, const std::string& origin) {
  switch (spec.type) {
    case KeyType::Int: {
      errno = 0;
      char* end = nullptr;
      const long long v = std::strtoll(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || errno == ERANGE)
        fail(origin, spec.key, fmt::format("expects an integer, got '{}'", text));
      if (bounded(spec) && (v < spec.min || v > spec.max))
        fail(origin, spec.key,
             fmt::format("{} is out of range [{}, {}]", v, format_number(spec.min), format_number(spec.max)));
      return static_cast<std::int64_t>(v);
    }
    case KeyType::Double: {
      errno = 0;
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        fail(origin, spec.key, fmt::format("expects a number, got '{}'", text));
      if (bounded(spec) && (v < spec.min || v > spec.max))
        fail(origin, spec.key,
             fmt::format("{} is out of range [{}, {}]", text, format_number(spec.min), format_number(spec.max)));
      return v;
    }
    case KeyType::Bool:
      if (text == "true" || text == "on" || text == "yes" || text == "1") return true;
      if (text == "false" || text == "off" || text == "no" || text == "0") return false;
      fail(origin, spec.key, fmt::format("expects true or false, got '{}'", text));
    case KeyType::Choice:
      for (const auto& c : spec.choices)
        if (c == text) return text;
      fail(origin, spec.key, fmt::format("'{}' is not one of {}", text, join(spec.choices, "|")));
    case KeyType::String:
      return text;
  }
  fail(origin, spec.key, "unsupported type");
}

void flatten(const YAML::Node& node, const std::string& prefix, std::vector<std::pair<std::string, YAML::Node>>& out,
             const std::string& origin) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      // A key that is a list or a map (`? [a, b] : 1`) names no configuration key.
      if (!kv.first.IsScalar())
        fail(fmt::format("{}:{}", origin, kv.first.Mark().line + 1), prefix.empty() ? "(top level)" : prefix,
             "has a key that is not a name (a list or a map)");
      const std::string k = kv.first.as<std::string>();
      flatten(kv.second, prefix.empty() ? k : prefix + "." + k, out, origin);
    }
  } else if (node.IsScalar()) {
    out.emplace_back(prefix, node);
  } else if (node.IsNull()) {
    fail(fmt::format("{}:{}", origin, node.Mark().line + 1), prefix, "has no value");
  } else {
    fail(fmt::format("{}:{}", origin, node.Mark().line + 1), prefix, "expects a single value, not a list");
  }
}

}  // namespace

const std::vector<KeySpec>& config_keys() {
  static const std::vector<KeySpec> table = make_table();
  return table;
}

const KeySpec* find_key(const std::string& key) {
  for (const auto& s : config_keys())
    if (s.key == key) return &s;
  return nullptr;
}

Config::Config() {
  for (const auto& s : config_keys()) {
    values_[s.key] = parse_value(s, s.default_value, "built-in default");
    origins_[s.key] = "default";
  }
}

void Config::set(const std::string& key, const std::string& value, const std::string& origin) {
  const KeySpec* spec = find_key(key);
  if (!spec) {
    if (origin.empty()) throw ConfigError(fmt::format("unknown config key '{}'", key));
    throw ConfigError(fmt::format("{}: unknown config key '{}'", origin, key));
  }
  values_[key] = parse_value(*spec, value, origin);
  origins_[key] = origin.empty() ? "--set" : origin;
}

void Config::set_assignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(fmt::format("--set '{}': expects key=value", assignment));
  set(assignment.substr(0, eq), assignment.substr(eq + 1), "--set");
}

void Config::load_yaml_text(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // yaml-cpp marks an unclosed list or map at the end of the text, one past the last
    // line of a file ending in a newline: name the last line instead.
    const int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n')) +
                      (!text.empty() && text.back() != '\n' ? 1 : 0);
    throw ConfigError(fmt::format("{}:{}: malformed YAML: {}", origin, std::max(1, std::min(e.mark.line + 1, lines)),
                                  e.msg));
  }
  if (root.IsNull()) return;  // empty file: nothing to override
  if (!root.IsMap()) throw ConfigError(fmt::format("{}: expects a map of configuration keys", origin));
  std::vector<std::pair<std::string, YAML::Node>> leaves;
  flatten(root, "", leaves, origin);
  for (const auto& [key, node] : leaves) set(key, node.Scalar(), fmt::format("{}:{}", origin, node.Mark().line + 1));
}

void Config::load_yaml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("{}: cannot read the config file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  load_yaml_text(ss.str(), path);
}

const Value& Config::value(const std::string& key, KeyType expected) const {
  const KeySpec* spec = find_key(key);
  if (!spec) throw std::logic_error("config: no key " + key);
  const bool compatible = spec->type == expected ||
                          (expected == KeyType::String && spec->type == KeyType::Choice);
  if (!compatible) throw std::logic_error("config: key " + key + " read as " + type_name(expected));
  return values_.at(key);
}

std::int64_t Config::get_int(const std::string& key) const { return std::get<std::int64_t>(value(key, KeyType::Int)); }
double Config::get_double(const std::string& key) const { return std::get<double>(value(key, KeyType::Double)); }
bool Config::get_bool(const std::string& key) const { return std::get<bool>(value(key, KeyType::Bool)); }
const std::string& Config::get_string(const std::string& key) const {
  return std::get<std::string>(value(key, KeyType::String));
}
const std::string& Config::origin(const std::string& key) const { return origins_.at(key); }

std::string Config::where(const std::string& key) const {
  const std::string& o = origin(key);
  return o == "default" ? std::string() : o;
}

void Config::validate() const {
  const int n = get_i("match.corr_window"), q = get_i("match.search_window");
  if (n % 2 == 0) fail(where("match.corr_window"), "match.corr_window", fmt::format("must be odd, got {}", n));
  if (q % 2 == 0) fail(where("match.search_window"), "match.search_window", fmt::format("must be odd, got {}", q));
  if (q <= n)
    fail(where("match.search_window"), "match.search_window",
         fmt::format("must be larger than match.corr_window ({}), got {}", n, q));
  const int w = get_i("video.width"), h = get_i("video.height");
  if (w < q + 6 || h < q + 6)
    fail(where("video.width"), w < q + 6 ? "video.width" : "video.height",
         fmt::format("a {}×{} image is too small for a {}×{} search window", w, h, q, q));
  const int m = get_i("host.outlier.neighbourhood"), e = get_i("host.outlier.energy_window");
  if (m % 2 == 0)
    fail(where("host.outlier.neighbourhood"), "host.outlier.neighbourhood", fmt::format("must be odd, got {}", m));
  if (e % 2 == 0)
    fail(where("host.outlier.energy_window"), "host.outlier.energy_window", fmt::format("must be odd, got {}", e));
  const std::string& s = get_string("host.outlier.subsample");
  if (s != "nine") {
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || v < 1 || v > m - 1)
      fail(where("host.outlier.subsample"), "host.outlier.subsample",
           fmt::format("expects an integer in [1, {}] or 'nine', got '{}'", m - 1, s));
  }
  eval_windows(*this);  // its format and ranges, named by key
  validate_partition();
}

void Config::validate_partition() const {
  // The board's texture unit computes one operator in a 64-bit datapath (docs/texture_unit.md).
  if (get_string("partition.texture") != "board") return;
  if (!get_bool("host.outlier.enabled"))
    fail(where("partition.texture"), "partition.texture",
         "board moves texture rejection to the board, but host.outlier.enabled is false: there is nothing to move");
  if (get_string("host.outlier.combine") != "none")
    fail(where("host.outlier.combine"), "host.outlier.combine",
         fmt::format("the board's texture unit has one operator: '{}' needs partition.texture=host",
                     get_string("host.outlier.combine")));
  const TextureUnitGeometry g = texture_unit_geometry(texture_unit_params(*this));
  if (!g.fits_64_bits)
    fail(where("host.outlier.neighbourhood"), "host.outlier.neighbourhood",
         fmt::format("with partition.texture=board the texture unit's variance needs {} bits (m = {}, w = {}, {} "
                     "samples), above its 64-bit datapath",
                     g.variance_bits, get_i("host.outlier.neighbourhood"), get_i("host.outlier.energy_window"),
                     g.samples));
}

nlohmann::json Config::to_json() const {
  nlohmann::json root = nlohmann::json::object();
  for (const auto& spec : config_keys()) {
    nlohmann::json* node = &root;
    std::string key = spec.key;
    std::size_t dot;
    while ((dot = key.find('.')) != std::string::npos) {
      node = &(*node)[key.substr(0, dot)];
      key = key.substr(dot + 1);
    }
    std::visit([&](const auto& v) { (*node)[key] = v; }, values_.at(spec.key));
  }
  return root;
}

std::string Config::to_yaml() const {
  YAML::Emitter out;
  std::function<void(const nlohmann::json&)> emit = [&](const nlohmann::json& j) {
    if (j.is_object()) {
      out << YAML::BeginMap;
      for (auto it = j.begin(); it != j.end(); ++it) {
        out << YAML::Key << it.key() << YAML::Value;
        emit(it.value());
      }
      out << YAML::EndMap;
    } else if (j.is_boolean()) {
      out << (j.get<bool>() ? "true" : "false");
    } else if (j.is_string()) {
      out << j.get<std::string>();
    } else {
      out << j.dump();
    }
  };
  emit(to_json());
  return std::string(out.c_str()) + "\n";
}

std::vector<std::pair<int, int>> eval_windows(const Config& cfg) {
  const std::string& text = cfg.get_string("eval.windows");
  std::vector<std::pair<int, int>> out;
  if (text == "config") return out;
  const auto bad = [&](const std::string& why) {
    fail(cfg.where("eval.windows"), "eval.windows", fmt::format("{} (got '{}')", why, text));
  };
  const int w = cfg.get_i("video.width"), h = cfg.get_i("video.height");
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    int n = 0, q = 0;
    char slash = 0, extra = 0;
    if (std::sscanf(item.c_str(), " %d %c %d %c", &n, &slash, &q, &extra) != 3 || slash != '/')
      bad("expects 'config' or comma-separated n/q pairs such as 15/29,25/61");
    if (n < 3 || n > widths::kMaxSoftwareCorrWindow || n % 2 == 0)
      bad(fmt::format("correlation window {} is not odd in 3…{}", n, widths::kMaxSoftwareCorrWindow));
    const KeySpec* qs = find_key("match.search_window");
    if (q % 2 == 0 || q <= n || q > qs->max)
      bad(fmt::format("search window {} is not odd, larger than {} and at most {}", q, n, format_number(qs->max)));
    if (w < q + 6 || h < q + 6) bad(fmt::format("a {}×{} image is too small for a {}×{} search window", w, h, q, q));
    out.emplace_back(n, q);
  }
  if (out.empty() || text.back() == ',') bad("expects 'config' or comma-separated n/q pairs such as 15/29,25/61");
  return out;
}

void check_view_limits(const Config& cfg, const std::string& model) {
  // The SystemC views are the hardware: its PPE holds D = var_c·var_r in 64 bits
  // (table 6.6), so n ≤ 15; only the reference model's PPE is 128 bits wide.
  if (model != "rtl" && model != "tlm") return;
  const int n = cfg.get_i("match.corr_window");
  if (n > widths::kMaxHardwareCorrWindow)
    fail(cfg.where("match.corr_window"), "match.corr_window",
         fmt::format("{} is beyond the {} model's 64-bit PPE, which takes n ≤ {} (table 6.6); --model reference "
                     "and eval take up to {}",
                     n, model, widths::kMaxHardwareCorrWindow, widths::kMaxSoftwareCorrWindow));
}

std::string config_markdown() {
  std::string md =
      "# Configuration keys\n\n"
      "Generated by `uwme-sim config --markdown` from the single key table in `app/config.cpp`; a test checks that "
      "this file matches it. Set keys in a YAML file (`--config FILE.yaml`, nested maps: `match: {corr_window: 7}`) "
      "or on the command line (`--set match.corr_window=7`); later settings win. An unknown key, a value of the "
      "wrong type or out of range is an error naming the key (exit status 2). The resolved configuration is written "
      "to `report.json` under `config`.\n\n"
      "| key | type | default | unit | range | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& s : config_keys()) {
    std::string range;
    if (s.type == KeyType::Choice) range = join(s.choices, " \\| ");
    else if (s.type == KeyType::Bool) range = "true \\| false";
    else if (bounded(s)) range = fmt::format("{} … {}", format_number(s.min), format_number(s.max));
    md += fmt::format("| `{}` | {} | `{}` | {} | {} | {} |\n", s.key, type_name(s.type), s.default_value, s.unit,
                      range, s.description);
  }
  md += "\nCross-key rules: `match.corr_window` and `match.search_window` are odd and the search window is larger "
        "than the correlation window; `match.corr_window` is at most 15 with `--model rtl` and `--model tlm` "
        "(the hardware's 64-bit PPE); `video.width` and `video.height` are each at least `match.search_window` + 6 "
        "(35 pixels for the default 29; the matcher itself needs only the search window inside the image, into "
        "which it clamps every search centre); "
        "`host.outlier.neighbourhood` and `host.outlier.energy_window` are odd; `host.outlier.subsample` is at most "
        "m − 1.\n";
  return md;
}

}  // namespace uwme::app
