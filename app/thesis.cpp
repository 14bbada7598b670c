// `uwme-sim thesis` (app/thesis.h): the thesis' chapters 5 and 6 regenerated from the
// model, beside the printed values, with the reasons for every difference.
#include "app/thesis.h"

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/config.h"
#include "app/input.h"
#include "app/params.h"
#include "app/sweep.h"
#include "host_model/cpu_model.h"
#include "reference_model/bit_widths.h"
#include "reference_model/corner_detector.h"
#include "reference_model/resources.h"
#include "reference_model/timing.h"
#include "reference_model/timing_closure.h"
#include "stimuli/generator.h"

namespace uwme::app {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// The thesis' printed values, typed in from thesis chapters 5 and 6: the independent
// reference. Key, value, decimals as printed, where it is printed. Nothing here is a
// model output. (Table 5.2 and the equations print formulas, not numbers: those are
// typed in as the thesis' formulas, ThesisFormula below.)
struct Printed {
  const char* key;
  double value;
  int decimals;
  const char* where;
};
constexpr Printed kThesisPrinted[] = {
    // Table 6.1 (§6.2.1): bits at signal width 8.
    {"6.1/prewitt", 20, 0, "table 6.1"},
    {"6.1/sum", 24, 0, "table 6.1"},
    {"6.1/p", 48, 0, "table 6.1"},
    // Table 6.2 (§6.2.1): max. value of C and its bits, six images.
    {"6.2/v1", 11414000000.0, 0, "table 6.2"}, {"6.2/b1", 34, 0, "table 6.2"},
    {"6.2/v2", 272192706, 0, "table 6.2"},     {"6.2/b2", 29, 0, "table 6.2"},
    {"6.2/v3", 641717010, 0, "table 6.2"},     {"6.2/b3", 30, 0, "table 6.2"},
    {"6.2/v4", 15100401, 0, "table 6.2"},      {"6.2/b4", 24, 0, "table 6.2"},
    {"6.2/v5", 926914406, 0, "table 6.2"},     {"6.2/b5", 30, 0, "table 6.2"},
    {"6.2/v6", 314415171, 0, "table 6.2"},     {"6.2/b6", 29, 0, "table 6.2"},
    // Table 6.5 (p. 104): sum1, sum5 | sum2, sum3, sum4 bits.
    {"6.5/acc/7", 14, 0, "table 6.5"},  {"6.5/macc/7", 22, 0, "table 6.5"},
    {"6.5/acc/9", 15, 0, "table 6.5"},  {"6.5/macc/9", 23, 0, "table 6.5"},
    {"6.5/acc/11", 15, 0, "table 6.5"}, {"6.5/macc/11", 23, 0, "table 6.5"},
    {"6.5/acc/13", 16, 0, "table 6.5"}, {"6.5/macc/13", 24, 0, "table 6.5"},
    {"6.5/acc/15", 16, 0, "table 6.5"}, {"6.5/macc/15", 24, 0, "table 6.5"},
    // Table 6.6 (p. 106): b_M1, b_M2, b_M3, b_SQRT, b_DIV.
    {"6.6/m1/7", 28, 0, "table 6.6"},  {"6.6/m2/7", 28, 0, "table 6.6"},  {"6.6/m3/7", 56, 0, "table 6.6"},
    {"6.6/sqrt/7", 28, 0, "table 6.6"}, {"6.6/div/7", 48, 0, "table 6.6"},
    {"6.6/m1/9", 29, 0, "table 6.6"},  {"6.6/m2/9", 29, 0, "table 6.6"},  {"6.6/m3/9", 58, 0, "table 6.6"},
    {"6.6/sqrt/9", 29, 0, "table 6.6"}, {"6.6/div/9", 49, 0, "table 6.6"},
    {"6.6/m1/11", 30, 0, "table 6.6"}, {"6.6/m2/11", 30, 0, "table 6.6"}, {"6.6/m3/11", 60, 0, "table 6.6"},
    {"6.6/sqrt/11", 30, 0, "table 6.6"}, {"6.6/div/11", 50, 0, "table 6.6"},
    {"6.6/m1/13", 31, 0, "table 6.6"}, {"6.6/m2/13", 31, 0, "table 6.6"}, {"6.6/m3/13", 62, 0, "table 6.6"},
    {"6.6/sqrt/13", 31, 0, "table 6.6"}, {"6.6/div/13", 51, 0, "table 6.6"},
    {"6.6/m1/15", 32, 0, "table 6.6"}, {"6.6/m2/15", 32, 0, "table 6.6"}, {"6.6/m3/15", 64, 0, "table 6.6"},
    {"6.6/sqrt/15", 32, 0, "table 6.6"}, {"6.6/div/15", 52, 0, "table 6.6"},
    // Table 6.7 (§6.3.2): active pixels per line at each sampling clock; the text: "512
    // samples per line" at 8 MHz; fig. 6.12: 52.48 µs of active video in a 64 µs line.
    {"6.7/w/12", 630, 0, "table 6.7"}, {"6.7/w/10", 524, 0, "table 6.7"},
    {"6.7/w/8", 420, 0, "table 6.7"},  {"6.7/w/4", 210, 0, "table 6.7"},
    {"6.7/line/8", 512, 0, "§6.3.2 text"},
    {"fig6.12/active_us", 52.48, 2, "fig. 6.12"}, {"fig6.12/line_us", 64, 0, "fig. 6.12"},
    // Table 6.9 (§6.3.3): seconds per frame on an AMD K7 at 1300 MHz.
    {"6.9/corner", 0.170, 3, "table 6.9"},  {"6.9/matching", 0.370, 3, "table 6.9"},
    {"6.9/outlier", 0.340, 3, "table 6.9"}, {"6.9/motion", 0.060, 3, "table 6.9"},
    {"6.9/mosaic", 0.210, 3, "table 6.9"},
    // Table 6.10 (§6.3.3): T_Pλ and the total with the SPE array, µs.
    {"6.10/t/629", 383.62, 2, "table 6.10"}, {"6.10/total/629", 396.12, 2, "table 6.10"},
    {"6.10/t/524", 308.60, 2, "table 6.10"}, {"6.10/total/524", 321.10, 2, "table 6.10"},
    {"6.10/t/420", 316.75, 2, "table 6.10"}, {"6.10/total/420", 329.75, 2, "table 6.10"},
    {"6.10/t/210", 317.00, 2, "table 6.10"}, {"6.10/total/210", 330.25, 2, "table 6.10"},
    // Table 6.11 (§6.3.3): cornerness computation; total available on the EP1S25F672.
    {"6.11/le", 1658, 0, "table 6.11"}, {"6.11/dsp", 22, 0, "table 6.11"}, {"6.11/mem", 9352, 0, "table 6.11"},
    {"6.11/avail/le", 25660, 0, "table 6.11"}, {"6.11/avail/dsp", 80, 0, "table 6.11"},
    {"6.11/avail/mem", 1944576, 0, "table 6.11"},
    // Table 6.12 (§6.3.3): SPE array LEs for 100 corners at P bits.
    {"6.12/48", 9700, 0, "table 6.12"}, {"6.12/45", 9100, 0, "table 6.12"},
    {"6.12/34", 6900, 0, "table 6.12"}, {"6.12/30", 6100, 0, "table 6.12"},
    // Table 6.13 (§6.3.3): T_PE, T_PPE, total, µs, "fc = 15 MHz".
    {"6.13/pe/7", 23.24, 2, "table 6.13"},   {"6.13/ppe/7", 2.05, 2, "table 6.13"},  {"6.13/total/7", 27.29, 2, "table 6.13"},
    {"6.13/pe/9", 48.64, 2, "table 6.13"},   {"6.13/ppe/9", 2.11, 2, "table 6.13"},  {"6.13/total/9", 50.75, 2, "table 6.13"},
    {"6.13/pe/11", 88.50, 2, "table 6.13"},  {"6.13/ppe/11", 2.18, 2, "table 6.13"}, {"6.13/total/11", 90.97, 2, "table 6.13"},
    {"6.13/pe/13", 145.79, 2, "table 6.13"}, {"6.13/ppe/13", 2.24, 2, "table 6.13"}, {"6.13/total/13", 148.03, 2, "table 6.13"},
    {"6.13/pe/15", 223.67, 2, "table 6.13"}, {"6.13/ppe/15", 2.31, 2, "table 6.13"}, {"6.13/total/15", 225.95, 2, "table 6.13"},
    {"6.13/fc_mhz", 15, 0, "table 6.13 caption"},
    // Table 6.14 (§6.3.3): PE LE, PE DSP, PPE LE, PPE DSP.
    {"6.14/pe_le/7", 1032, 0, "table 6.14"},  {"6.14/pe_dsp/7", 21, 0, "table 6.14"},
    {"6.14/ppe_le/7", 1735, 0, "table 6.14"}, {"6.14/ppe_dsp/7", 14, 0, "table 6.14"},
    {"6.14/pe_le/9", 1243, 0, "table 6.14"},  {"6.14/pe_dsp/9", 27, 0, "table 6.14"},
    {"6.14/ppe_le/9", 1896, 0, "table 6.14"}, {"6.14/ppe_dsp/9", 14, 0, "table 6.14"},
    {"6.14/pe_le/11", 1461, 0, "table 6.14"},  {"6.14/pe_dsp/11", 33, 0, "table 6.14"},
    {"6.14/ppe_le/11", 1947, 0, "table 6.14"}, {"6.14/ppe_dsp/11", 14, 0, "table 6.14"},
    {"6.14/pe_le/13", 1815, 0, "table 6.14"},  {"6.14/pe_dsp/13", 36, 0, "table 6.14"},
    {"6.14/ppe_le/13", 2068, 0, "table 6.14"}, {"6.14/ppe_dsp/13", 14, 0, "table 6.14"},
    {"6.14/pe_le/15", 2454, 0, "table 6.14"},  {"6.14/pe_dsp/15", 42, 0, "table 6.14"},
    {"6.14/ppe_le/15", 2125, 0, "table 6.14"}, {"6.14/ppe_dsp/15", 14, 0, "table 6.14"},
    // Table 6.15 (§6.3.4): per stage LE, DSP, memory bits, time; total; available.
    {"6.15/cd/le", 1658, 0, "table 6.15"}, {"6.15/cd/dsp", 22, 0, "table 6.15"},
    {"6.15/cd/mem", 9352, 0, "table 6.15"}, {"6.15/cd/us", 316.75, 2, "table 6.15"},
    {"6.15/spe/le", 6900, 0, "table 6.15"}, {"6.15/spe/dsp", 0, 0, "table 6.15"},
    {"6.15/spe/mem", 0, 0, "table 6.15"}, {"6.15/spe/us", 12.50, 2, "table 6.15"},
    {"6.15/pe/le", 2454, 0, "table 6.15"}, {"6.15/pe/dsp", 42, 0, "table 6.15"},
    {"6.15/pe/mem", 0, 0, "table 6.15"}, {"6.15/pe/us", 223.67, 2, "table 6.15"},
    {"6.15/ppe/le", 2125, 0, "table 6.15"}, {"6.15/ppe/dsp", 14, 0, "table 6.15"},
    {"6.15/ppe/mem", 0, 0, "table 6.15"}, {"6.15/ppe/us", 2.31, 2, "table 6.15"},
    {"6.15/total/le", 13138, 0, "table 6.15"}, {"6.15/total/dsp", 78, 0, "table 6.15"},
    {"6.15/total/mem", 9352, 0, "table 6.15"}, {"6.15/total/ms", 25.96, 2, "table 6.15"},
    {"6.15/pct/le", 51.2, 1, "table 6.15"}, {"6.15/pct/dsp", 87.5, 1, "table 6.15"},
    {"6.15/pct/mem", 0.48, 2, "table 6.15"}, {"6.15/pct/time", 64.9, 1, "table 6.15"},
    {"6.15/avail/ms", 40.00, 2, "table 6.15"},
    // Eq. 6.8 (§6.2.2): "for Np = 100, α = 7, p = 14, at 25 frames per second, Op ≈ 2036 GOPS".
    {"6.8/gops", 2036, 0, "eq. 6.8 text"}, {"6.8/np", 100, 0, "eq. 6.8 text"},
    {"6.8/alpha", 7, 0, "eq. 6.8 text"}, {"6.8/p", 14, 0, "eq. 6.8 text"}, {"6.8/fr", 25, 0, "eq. 6.8 text"},
    // §6.3.3: maximum clocks on the EP1S25F672.
    {"6.3.3/cd_mhz", 87.07, 2, "§6.3.3"}, {"6.3.3/match_mhz", 19.47, 2, "§6.3.3"},
    // §6.3.4: an image (120960 data-pixels) needs about 3.66 ms at 33 MHz; the
    // computation clocked at 30 MHz; "only a third part" of the 40 ms for matching.
    {"6.3.4/image_bytes", 120960, 0, "§6.3.4"}, {"6.3.4/image_ms", 3.66, 2, "§6.3.4"},
    {"6.3.4/pci_mhz", 33, 0, "§6.3.4"}, {"6.3.4/fc_mhz", 30, 0, "§6.3.4"},
    {"6.3.4/third_ms", 40.0 / 3.0, 2, "§6.3.4 (\"a third part\" of 40 ms)"}, {"6.3.4/rest_ms", 14, 0, "§6.3.4"},
};

const Printed& printed(const std::string& key) {
  for (const auto& p : kThesisPrinted)
    if (key == p.key) return p;
  throw std::logic_error("thesis: no printed value " + key);
}

// The thesis' formulas as printed (typed in, not the project's timing.h / bit_widths.h):
// table 5.2 in FSBMA notation (block n × n, displacement p', search area 2p' + n),
// eq. 6.13 and eq. 6.14.
struct ThesisFormula {
  static long long ab1_cycles(long long n, long long pp) { return n * (2 * pp + 1) * (2 * pp + n); }
  static long long ab1_reduced_cycles(long long n, long long pp) { return n * (2 * pp + 1) * (2 * pp + 1); }
  static long long as_reduced_cycles(long long n, long long pp) { return n * n * (2 * pp + 1); }
  static long long yang_cycles(long long n, long long pp) { return n * (2 * pp + 1) * (2 * pp + 1); }
  static long long eq613(long long w) { return 3 * (2 * w + 3) + 5; }
  static long long eq614(long long a, long long p) { return (2 * a + 1) * (p + 1) * (2 * p + 1 - 2 * a) + 2 * a; }
};

// Table 6.13's times are the cycles times a 66 ns period (15.15 MHz), not 1 / 15 MHz =
// 66.67 ns: with it eq. 6.14 gives every printed T_PE from 9×9 to 15×15 and (b_SQRT + 3)
// cycles every T_PPE. A reading of the thesis' arithmetic, used only to show that.
constexpr double kTable613PeriodNs = 66.0;

// ---------------------------------------------------------------------------------------
// A row of the page: what, the thesis' value, the model's, why they differ.
struct Row {
  std::string quantity, unit;
  std::optional<double> thesis;
  int thesis_decimals = 0;
  std::string thesis_where;
  std::optional<double> model;
  int model_decimals = 0;
  std::string source;  // the model function or run that gives it
  std::string explanation;
};

struct Table {
  std::string file;   // table_6_13 ...
  std::string title;  // "Table 6.13: ..."
  std::string intro;  // how the model column is obtained
  std::vector<Row> rows;
};

double round_to(double v, int decimals) {
  const double s = std::pow(10.0, decimals);
  return std::round(v * s) / s;
}
double trunc_to(double v, int decimals) {
  const double s = std::pow(10.0, decimals);
  return std::trunc(v * s + (v >= 0 ? 1e-9 : -1e-9)) / s;
}
// Agrees within printing precision: the model's value, rounded or truncated to the
// printed decimals, is the printed value.
bool agrees(const Row& r) {
  if (!r.thesis || !r.model) return true;
  const double tol = 1e-9 * std::max(1.0, std::abs(*r.thesis));
  return std::abs(round_to(*r.model, r.thesis_decimals) - *r.thesis) <= tol ||
         std::abs(trunc_to(*r.model, r.thesis_decimals) - *r.thesis) <= tol;
}
std::string number(double v, int decimals) { return fmt::format("{:.{}f}", v, decimals); }
std::string ratio_text(const Row& r) {
  if (!r.thesis || !r.model) return "";
  if (*r.thesis == 0) return *r.model == 0 ? "1" : "";
  return fmt::format("{:.4f}", *r.model / *r.thesis);
}

// Row builders.
Row compare(const std::string& quantity, const std::string& unit, const std::string& key, double model,
            int model_decimals, const std::string& source, const std::string& explanation = "") {
  const Printed& p = printed(key);
  return {quantity, unit, p.value, p.decimals, p.where, model, model_decimals, source, explanation};
}
Row formula_row(const std::string& quantity, const std::string& unit, double thesis, const std::string& where,
                double model, const std::string& source, const std::string& explanation = "") {
  return {quantity, unit, thesis, 0, where, model, 0, source, explanation};
}
Row model_only(const std::string& quantity, const std::string& unit, double model, int decimals,
               const std::string& source, const std::string& explanation) {
  return {quantity, unit, std::nullopt, 0, "", model, decimals, source, explanation};
}
Row not_modelled(const std::string& quantity, const std::string& unit, const std::string& key,
                 const std::string& why) {
  const Printed& p = printed(key);
  return {quantity, unit, p.value, p.decimals, p.where, std::nullopt, 0, "not modelled", why};
}

// ---------------------------------------------------------------------------------------
// The measured runs: `uwme-sim run` of the chosen view, each its own process.
struct RunSpec {
  std::string name;
  int width = 420, height = 288;
  std::vector<std::string> sets;  // on top of the command's configuration
};

struct RunResult {
  nlohmann::json report;
  std::map<std::string, std::string> frame1;                 // frames.csv, frame 1
  std::map<std::string, double> frame1_stage_us;             // schedule.csv, frame 1: stage -> duration
  double stage(const std::string& name) const {
    const auto it = frame1_stage_us.find(name);
    return it == frame1_stage_us.end() ? 0.0 : it->second;
  }
  double frame_value(const std::string& column) const {
    const auto it = frame1.find(column);
    if (it == frame1.end()) throw std::runtime_error("frames.csv has no column " + column);
    return std::stod(it->second);
  }
  double cycles_per_point() const { return report.at("stages").at("match").at("cycles_per_point").get<double>(); }
  double corner_latency() const { return report.at("stages").at("corner").at("latency_cycles").get<double>(); }
  // T_PPE measured from frame 1: its match cycles are points · T_PE + T_PPE + the
  // hand-over to the pair RAM (timing.h, kPairHandOverCycles; one array), the same
  // reading for every view.
  double ppe_cycles() const {
    return frame_value("match_cycles") - frame_value("corners") * cycles_per_point() -
           static_cast<double>(timing::kPairHandOverCycles);
  }
};

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read", p.string()));
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) rows.push_back(split_csv_line(line));
  return rows;
}

RunResult read_run(const fs::path& dir) {
  RunResult r;
  std::ifstream rep(dir / "report.json");
  if (!rep) throw std::runtime_error(fmt::format("{}: no report.json (see {})", dir.string(), (dir / "log.txt").string()));
  r.report = nlohmann::json::parse(rep);
  const auto frames = read_csv(dir / "frames.csv");
  for (std::size_t i = 1; i < frames.size(); ++i) {
    if (frames[i].empty() || frames[i][0] != "1") continue;
    for (std::size_t c = 0; c < frames[0].size() && c < frames[i].size(); ++c) r.frame1[frames[0][c]] = frames[i][c];
  }
  if (r.frame1.empty()) throw std::runtime_error(fmt::format("{}: frames.csv has no frame 1", dir.string()));
  const auto sched = read_csv(dir / "schedule.csv");
  for (std::size_t i = 1; i < sched.size(); ++i)
    if (sched[i].size() >= 4 && sched[i][0] == "1")
      r.frame1_stage_us[sched[i][1]] += std::stod(sched[i][3]) - std::stod(sched[i][2]);
  return r;
}

// Generated frames of `width` × `height` (the stimuli generator's default scene).
fs::path stimuli_for(const fs::path& runs, int width, int height, int frames) {
  const fs::path dir = runs / fmt::format("stimuli_{}x{}", width, height);
  if (fs::exists(dir / "gt.csv")) return dir;  // written for an earlier run of this call
  stimuli::SequenceParams p = stimuli::scene_defaults("mixed");
  p.frames = frames;
  p.width = width;
  p.height = height;
  p.seed = 1;
  stimuli::write_sequence(stimuli::generate_sequence(p), p, dir);
  return dir;
}

std::map<std::string, RunResult> run_all(const ThesisOptions& o, const std::string& config_file,
                                         const std::vector<RunSpec>& specs) {
  const fs::path runs = o.out / "runs";
  fs::remove_all(runs);  // this command's own folder: runs and frames of an earlier call go
  fs::create_directories(runs);
  std::vector<std::pair<const RunSpec*, std::vector<std::string>>> queue;
  for (const auto& s : specs) {
    const fs::path input = stimuli_for(runs, s.width, s.height, o.frames);
    std::vector<std::string> args{"run", "--model", o.model, "--config", config_file, "--input", input.string(),
                                  "--out", (runs / s.name).string(), "--frames", std::to_string(o.frames), "--quiet"};
    for (const auto& set : o.sets) args.insert(args.end(), {"--set", set});
    for (const auto& set : s.sets) args.insert(args.end(), {"--set", set});
    queue.emplace_back(&s, args);
  }
  std::map<pid_t, const RunSpec*> running;
  std::vector<std::string> failed;
  std::size_t next = 0;
  while (next < queue.size() || !running.empty()) {
    while (next < queue.size() && static_cast<int>(running.size()) < std::max(1, o.jobs)) {
      const auto& [spec, args] = queue[next++];
      running[spawn_self(args, runs / (spec->name + ".log"))] = spec;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      failed.push_back(fmt::format("{} (see {})", it->second->name, (runs / (it->second->name + ".log")).string()));
    running.erase(it);
  }
  if (!failed.empty()) {
    std::string list;
    for (const auto& f : failed) list += (list.empty() ? "" : ", ") + f;
    throw std::runtime_error("thesis: run failed: " + list);
  }
  std::map<std::string, RunResult> results;
  for (const auto& s : specs) results[s.name] = read_run(runs / s.name);
  return results;
}

// The window pairs of table 6.13 (p = 2α) and table 6.4's example (3×3 in 7×7).
constexpr int kWindows[] = {7, 9, 11, 13, 15};
std::string yang_run(int n) { return fmt::format("yang_{}x{}", n, 2 * n - 1); }

std::vector<RunSpec> run_specs() {
  std::vector<RunSpec> v;
  for (int n : kWindows)
    v.push_back({yang_run(n), 420, 288,
                 {fmt::format("match.corr_window={}", n), fmt::format("match.search_window={}", 2 * n - 1),
                  "match.array=yang"}});
  v.push_back({"yang_3x7", 420, 288, {"match.corr_window=3", "match.search_window=7", "match.array=yang"}});
  v.push_back({"ab1_15x29", 420, 288, {"match.corr_window=15", "match.search_window=29", "match.array=ab1"}});
  v.push_back({"as1_15x29", 420, 288, {"match.corr_window=15", "match.search_window=29", "match.array=as1"}});
  // Table 6.10's image sizes and sampling clocks (the 420×288 row is yang_15x29).
  v.push_back({"cd_629x288", 629, 288, {"video.width=629", "video.height=288", "video.pixel_clock_mhz=12"}});
  v.push_back({"cd_524x288", 524, 288, {"video.width=524", "video.height=288", "video.pixel_clock_mhz=10"}});
  v.push_back({"cd_210x144", 210, 144, {"video.width=210", "video.height=144", "video.pixel_clock_mhz=4"}});
  return v;
}

// ---------------------------------------------------------------------------------------
// The tables. `cfg` is the command's configuration (thesis.yaml + --set), `runs` the
// measured runs, `view` the view's name for the intro lines.
struct Context {
  Config cfg;
  std::map<std::string, RunResult> runs;
  std::string view;  // "RTL simulation" ...
  fs::path first_frames;  // generated 420×288 frames (table 6.2)
  double fc_mhz() const { return cfg.get_double("match.clock_mhz"); }
  double pixel_mhz() const { return cfg.get_double("video.pixel_clock_mhz"); }
  std::string run_source(const std::string& run) const { return fmt::format("{}: runs/{}", view, run); }
};

ResourceEstimate resources_at(const Config& base, int n, int q, ArrayKind array = ArrayKind::Yang, int p_bits = -1) {
  ResourceInputs in = resource_inputs(base);
  in.corr_window = n;
  in.search_window = q;
  in.array = array;
  if (p_bits > 0) in.p_bits = p_bits;
  return estimate_resources(in);
}

Table table_5_2(const Context& c) {
  Table t{"table_5_2", "Table 5.2: linear arrays, performance and resources",
          "At the design point 15×15 in 29×29 (FSBMA notation of table 5.2: n = 15, p' = 7, search area 2p' + n = "
          "29). Thesis: table 5.2's formulas evaluated. Model: cycles per point measured (`stages.match."
          "cycles_per_point`) in runs of each array (`match.array`), PEs from `timing::array_pes`.",
          {}};
  const int n = 15, pp = 7, q = 29;
  const std::string src = "timing::array_pes";
  t.rows.push_back(formula_row("AB1: time cycles per point", "cycles", ThesisFormula::ab1_cycles(n, pp),
                               "table 5.2 n·(2p'+1)·(2p'+n)", c.runs.at("ab1_15x29").cycles_per_point(),
                               c.run_source("ab1_15x29")));
  t.rows.push_back(formula_row("AB1: PEs", "PEs", n, "table 5.2 n", timing::array_pes(ArrayKind::AB1, n, q), src));
  t.rows.push_back({"AB1 reduced: time cycles per point", "cycles", double(ThesisFormula::ab1_reduced_cycles(n, pp)),
                    0, "table 5.2 n·(2p'+1)²", std::nullopt, 0, "not modelled",
                    "not built: every PE fed from its own memory (n + 1 accesses per cycle); the project builds the "
                    "arrays that share one correlation and one or two search streams (docs/rtl_matcher.md)"});
  t.rows.push_back(formula_row("AS1: time cycles per point", "cycles", ThesisFormula::ab1_cycles(n, pp),
                               "table 5.2 n·(2p'+1)·(2p'+n)", c.runs.at("as1_15x29").cycles_per_point(),
                               c.run_source("as1_15x29")));
  t.rows.push_back(formula_row("AS1: PEs", "PEs", 2 * pp + 1, "table 5.2 2p'+1", timing::array_pes(ArrayKind::AS1, n, q), src));
  t.rows.push_back({"AS reduced: time cycles per point", "cycles", double(ThesisFormula::as_reduced_cycles(n, pp)), 0,
                    "table 5.2 n²·(2p'+1)", std::nullopt, 0, "not modelled",
                    "not built: (2p'+1) + 1 memory accesses per cycle, one search stream per PE (as AB1 reduced)"});
  const double yang = c.runs.at(yang_run(15)).cycles_per_point();
  t.rows.push_back(formula_row(
      "Yang: time cycles per point", "cycles", ThesisFormula::yang_cycles(n, pp), "table 5.2 n·(2p'+1)²", yang,
      c.run_source(yang_run(15)),
      fmt::format("table 5.2 leaves out the array's drain: eq. 6.14 adds 2α = {} cycles to n·(2p'+1)² "
                  "(appendix A's data flow), and the array as built follows eq. 6.14 ({:.0f} = {} + {})",
                  n - 1, yang, ThesisFormula::yang_cycles(n, pp), n - 1)));
  t.rows.push_back(formula_row("Yang: PEs", "PEs", 2 * pp + 1, "table 5.2 2p'+1 (FSBMA p')",
                               timing::array_pes(ArrayKind::Yang, n, q), src));
  t.rows.push_back({"memory accesses per cycle (AB1 2, AS1 2, Yang 3)", "accesses", 3, 0, "table 5.2", std::nullopt, 0,
                    "not modelled",
                    "the arrays read on-chip window buffers, loaded through one 4-byte SDRAM port before each "
                    "point (docs/design.md, matcher): the external accesses per cycle are not a quantity of the "
                    "model; the streams per array (one correlation, one or two search) are in docs/rtl_matcher.md"});
  return t;
}

Table table_6_1() {
  Table t{"table_6_1", "Table 6.1: corner detector bit widths (signal width 8)",
          "Model: `widths::prewitt_product_bits`, `window_sum_bits`, `cornerness_full_bits` "
          "(reference_model/bit_widths.h), which the reference model asserts its values against.",
          {}};
  const std::string src = "reference_model/bit_widths.h";
  t.rows.push_back(compare("Prewitt products Ix², Ix·Iy, Iy²", "bits", "6.1/prewitt", widths::prewitt_product_bits(), 0, src));
  t.rows.push_back(compare("Sum a, b, c", "bits", "6.1/sum", widths::window_sum_bits(), 0, src));
  t.rows.push_back(compare("Pλt", "bits", "6.1/p", widths::cornerness_full_bits(), 0, src));
  return t;
}

// The largest full-width P of eq. 6.3/6.4 (reference model, `compute_cornerness_maps` at
// the 48 bits of table 6.1: no saturation) of each frame of `input`, read as a run reads
// it (FrameSource: the frame decoder, colour and 16-bit frames to 8-bit grey), each at
// its own size; and how many of its pixels' P the configured register (corner.p_bits)
// could not hold.
struct FrameP {
  std::string name;
  int width = 0, height = 0;
  std::uint64_t max_p = 0;
  std::uint64_t saturated = 0;  // pixels with P ≥ 2^p_bits
};
std::vector<FrameP> frame_cornerness(const Config& cfg, const fs::path& input, int frames = -1) {
  CornerParams p;
  p.lambda = cfg.get_i("corner.lambda");
  p.p_bits = widths::cornerness_full_bits();  // 48: no saturation
  const int reg_bits = static_cast<int>(cfg.get_i("corner.p_bits"));
  const std::uint64_t limit = reg_bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << reg_bits);
  FrameSource source(input, cv::Size(0, 0), false);
  if (frames > 0) source.read_at_most(frames);
  std::vector<FrameP> out;
  while (auto grey = source.next()) {
    FrameP f{source.current_name(), grey->cols, grey->rows};
    for (auto v : compute_cornerness_maps(*grey, p).p) {
      f.max_p = std::max(f.max_p, v);
      if (v >= limit) ++f.saturated;
    }
    out.push_back(f);
    if (frames > 0 && static_cast<int>(out.size()) == frames) break;
  }
  return out;
}
std::uint64_t max_cornerness(const Context& c, int frames) {
  std::uint64_t best = 0;
  for (const auto& f : frame_cornerness(c.cfg, c.first_frames, frames)) best = std::max(best, f.max_p);
  return best;
}

std::string bits_note(int bits) {
  if (bits <= widths::kCornernessBits)
    return "other images than the thesis' (its worst case, the synthetic image, needs 34 bits); the generated "
           "frames fit the 34-bit register";
  return fmt::format("other images than the thesis': the generated seabed's strongest corners need {} bits, more than "
                     "the thesis' worst case (the synthetic image, 34). The 34-bit register of table 6.12 "
                     "(corner.p_bits) saturates at 2^34 − 1 above it, so those corners tie (ranked in raster "
                     "order); corner.p_format = float keeps them ordered in the same 34 bits (docs/design.md)",
                     bits);
}

Table table_6_2(const Context& c, int frames) {
  Table t{"table_6_2", "Table 6.2: bits of the largest cornerness value",
          "Model: the bits `widths::bits_for` gives the printed maximum values; the thesis' six images are not "
          "available, so the last row is the largest P (eq. 6.3/6.4 at the full 48 bits) the reference model finds "
          "on the generated 420×288 frames (`compute_cornerness_maps`).",
          {}};
  for (int i = 1; i <= 6; ++i) {
    const double v = printed(fmt::format("6.2/v{}", i)).value;
    t.rows.push_back(compare(fmt::format("image {}: max. value {:.0f}", i, v), "bits", fmt::format("6.2/b{}", i),
                             widths::bits_for(static_cast<std::uint64_t>(v)), 0, "widths::bits_for"));
  }
  const std::uint64_t pmax = max_cornerness(c, frames);
  t.rows.push_back(compare(fmt::format("largest P on {} generated frames ({})", frames, pmax), "bits", "6.2/b1",
                           widths::bits_for(pmax), 0, "reference model: compute_cornerness_maps",
                           bits_note(widths::bits_for(pmax))));
  return t;
}

// Table 6.2 for the user's footage: what table 6.2 measured on the thesis' six images,
// measured on theirs, so that they can size the P register for their camera.
Table table_6_2_input(const Context& c, const fs::path& input, const std::vector<FrameP>& frames) {
  const int reg = static_cast<int>(c.cfg.get_i("corner.p_bits"));
  Table t{"table_6_2_input",
          fmt::format("Table 6.2 for {}: bits of the largest cornerness value of each image", input.string()),
          fmt::format("Model: the largest P (eq. 6.3/6.4, λ = {}, at the full {} bits of table 6.1: no saturation) the "
                      "reference model finds in each image of `{}` (`compute_cornerness_maps`, every image at its own "
                      "size, read as `uwme-sim run` reads it: colour and 16-bit frames to 8-bit grey), and the bits it "
                      "needs (`widths::bits_for`). The thesis prints no value for these images; each row says how many "
                      "pixels' P the configured {}-bit register (corner.p_bits) cannot hold.",
                      c.cfg.get_i("corner.lambda"), widths::cornerness_full_bits(), input.string(), reg),
          {}};
  std::uint64_t best = 0, saturated = 0;
  for (const auto& f : frames) {
    best = std::max(best, f.max_p);
    saturated += f.saturated;
    t.rows.push_back(model_only(fmt::format("{} ({}×{}): max. P {}", f.name, f.width, f.height, f.max_p), "bits",
                                widths::bits_for(f.max_p), 0, "reference model: compute_cornerness_maps",
                                fmt::format("{} {} above the {}-bit register", f.saturated,
                                            f.saturated == 1 ? "pixel" : "pixels", reg)));
  }
  const int need = widths::bits_for(best);
  t.rows.push_back(model_only(
      fmt::format("largest over the {} images: max. P {}", frames.size(), best), "bits", need, 0, "the rows above",
      need <= reg ? fmt::format("fits the {}-bit register (corner.p_bits): no P of this footage saturates", reg)
                  : fmt::format("{} bits hold every P of this footage; the {}-bit register saturates {} pixels' P at "
                                "2^{} − 1, which then tie (corner.p_bits = {} or corner.p_format = float keeps them "
                                "ordered)",
                                need, reg, saturated, reg, need)));
  return t;
}

Table table_6_4(const Context& c) {
  Table t{"table_6_4", "Table 6.4: data flow of the Yang array, 3×3 correlation in a 7×7 search window",
          "Table 6.4 is the array's data flow (which PE takes which pixel when); its cells are not legible in our "
          "copy of the thesis, so the page compares what the data flow adds up to: the cycles per point, eq. 6.14 "
          "evaluated for α = 1, p = 3, against the cycles the array takes in the run.",
          {}};
  const double measured = c.runs.at("yang_3x7").cycles_per_point();
  t.rows.push_back(formula_row(
      "3×3 in 7×7: cycles per point", "cycles", ThesisFormula::eq614(1, 3), "eq. 6.14 at α = 1, p = 3", measured,
      c.run_source("yang_3x7"),
      fmt::format("p = 3 ≠ 2α = 2: an r-row of the array lasts L = max(p + 1, n) = 4 slots, K·n·L − (L − n) + K − 1 "
                  "= {:.0f}; eq. 6.14's + 2α is the array's drain only when p = 2α, as in every row of table 6.13 "
                  "(docs/rtl_matcher.md, \"The Yang array schedule\")",
                  measured)));
  t.rows.push_back(formula_row("3×3 in 7×7: PEs", "PEs", 7 - 2, "fig. 6.7: (2p+1) − 2α",
                               timing::array_pes(ArrayKind::Yang, 3, 7), "timing::array_pes"));
  return t;
}

Table table_6_5() {
  Table t{"table_6_5", "Table 6.5: PE accumulator bits (eq. 6.9)",
          "Model: `widths::acc_bits`, `widths::macc_bits` (eq. 6.9: ⌈log₂(255·n²)⌉, ⌈log₂(255²·n²)⌉).", {}};
  for (int n : kWindows) {
    t.rows.push_back(compare(fmt::format("{0}×{0}: sum1, sum5", n), "bits", fmt::format("6.5/acc/{}", n),
                             widths::acc_bits(n), 0, "widths::acc_bits"));
    t.rows.push_back(compare(fmt::format("{0}×{0}: sum2, sum3, sum4", n), "bits", fmt::format("6.5/macc/{}", n),
                             widths::macc_bits(n), 0, "widths::macc_bits"));
  }
  return t;
}

Table table_6_6() {
  Table t{"table_6_6", "Table 6.6: PPE operator bits (eq. 6.10)",
          "Model: `widths::m1_bits` … `div_bits` (reference_model/bit_widths.h).", {}};
  for (int n : kWindows) {
    const std::string w = fmt::format("{0}×{0}", n);
    t.rows.push_back(compare(w + ": b_M1", "bits", fmt::format("6.6/m1/{}", n), widths::m1_bits(n), 0, "widths::m1_bits"));
    t.rows.push_back(compare(w + ": b_M2", "bits", fmt::format("6.6/m2/{}", n), widths::m2_bits(n), 0, "widths::m2_bits"));
    t.rows.push_back(compare(w + ": b_M3", "bits", fmt::format("6.6/m3/{}", n), widths::m3_bits(n), 0, "widths::m3_bits"));
    t.rows.push_back(compare(w + ": b_SQRT", "bits", fmt::format("6.6/sqrt/{}", n), widths::sqrt_bits(n), 0,
                             "widths::sqrt_bits (b_M3 / 2)"));
    t.rows.push_back(compare(w + ": b_DIV", "bits", fmt::format("6.6/div/{}", n), widths::div_bits(n), 0, "widths::div_bits"));
  }
  t.rows.push_back(formula_row(
      "15×15: b_SQRT by eq. 6.10 as printed (b_M1 / 2)", "bits", printed("6.6/m1/15").value / 2, "eq. 6.10",
      widths::sqrt_bits(15), "widths::sqrt_bits",
      "eq. 6.10 prints b_SQRT = b_M1/2, table 6.6 lists b_M1 = b_M3/2: the root of the b_M3-bit radicand has "
      "b_M3/2 bits, which is what was synthesised (the PPE's 64-bit root, §6.2.5); the project follows the table"));
  return t;
}

Table table_6_7() {
  Table t{"table_6_7", "Table 6.7: active pixels per PAL line at each sampling clock",
          "Model: the samples the camera model takes in fig. 6.12's 52.48 µs of active video "
          "(`timing::samples_at`, the PAL source's rounding to the nearest sample), and in the 64 µs line "
          "(`timing::camera_line`).",
          {}};
  const double active_us = printed("fig6.12/active_us").value, line_us = printed("fig6.12/line_us").value;
  for (int mhz : {12, 10, 8, 4}) {
    const int samples = timing::samples_at(active_us, mhz * 1e6);
    std::string why;
    if (mhz == 10)
      why = fmt::format("52.48 µs × 10 MHz = {:.1f} samples: the table rounds down, the camera model to the nearest; "
                        "the runs of table 6.10 take the printed 524 (`video.width`), which the line fits",
                        active_us * 10);
    if (mhz == 12)
      why = fmt::format("52.48 µs × 12 MHz = {:.2f}: table 6.7 rounds to 630, table 6.10 truncates to 629 (its run "
                        "uses 629)",
                        active_us * 12);
    t.rows.push_back(compare(fmt::format("{} MHz: active pixels per line", mhz), "px", fmt::format("6.7/w/{}", mhz),
                             samples, 0, "timing::samples_at(52.48 µs)", why));
  }
  t.rows.push_back(compare("8 MHz: samples per 64 µs line", "samples", "6.7/line/8",
                           timing::camera_line(8e6, line_us, timing::kFrontPorchUs, 420).samples_per_line, 0,
                           "timing::camera_line"));
  return t;
}

Table table_6_9(const Context& c) {
  Table t{"table_6_9", "Table 6.9: the mosaicking stages on an AMD K7 at 1300 MHz",
          "Model: the host CPU model (`host::HostCpuModel`, speed-up 1 = the K7, one 420×288 frame); the runs "
          "scale it by `host.cpu_speedup`.",
          {}};
  host::HostCpuModel k7;
  k7.speedup = 1;
  const auto time = k7.frame_time({420, 288});
  const std::string calibrated = "calibrated: the host CPU model is these rows (host_model/cpu_model.h), equal by construction";
  t.rows.push_back(not_modelled("corner detector", "s", "6.9/corner",
                                fmt::format("the software corner detector's time on a K7 is not modelled: the "
                                            "accelerator does it ({:.2f} ms after the field in the run, table 6.10)",
                                            (c.runs.at(yang_run(15)).corner_latency() + c.runs.at(yang_run(15)).frame_value("corner_cycles")) /
                                                c.pixel_mhz() / 1e3)));
  t.rows.push_back(not_modelled("matching algorithm", "s", "6.9/matching",
                                fmt::format("the software matching's time is not modelled: the accelerator does it "
                                            "({:.2f} ms for 100 points in the run, table 6.15)",
                                            c.runs.at(yang_run(15)).frame_value("match_cycles") / c.fc_mhz() / 1e3)));
  t.rows.push_back(compare("outlier rejection", "s", "6.9/outlier", time.outlier_us / 1e6, 3, "host::HostCpuModel", calibrated));
  t.rows.push_back(compare("motion estimation", "s", "6.9/motion", time.estimate_us / 1e6, 3, "host::HostCpuModel", calibrated));
  t.rows.push_back(compare("mosaic construction", "s", "6.9/mosaic", time.mosaic_us / 1e6, 3, "host::HostCpuModel", calibrated));
  return t;
}

struct CdRow {
  int width;
  int mhz;
  const char* run;
};
constexpr CdRow kCdRows[] = {{629, 12, "cd_629x288"}, {524, 10, "cd_524x288"}, {420, 8, "yang_15x29"}, {210, 4, "cd_210x144"}};

std::string table_6_10_latency_why(int width, int mhz, double printed_us) {
  const double cycles = printed_us * mhz;
  const long long eq = timing::corner_latency_cycles(width);
  if (width == 524)
    return fmt::format("breaks eq. 6.13: 3·(2·524 + 3) + 5 = {} clocks = {:.1f} µs at 10 MHz; the printed {:.2f} µs "
                       "is {:.0f} clocks, eq. 6.13 with W = 512 (the samples of a whole line at 8 MHz), not 524. The "
                       "detector as built follows the equation",
                       eq, eq / 10.0, printed_us, cycles);
  if (width == 210)
    return fmt::format("breaks eq. 6.13: 3·(2·210 + 3) + 5 = {} clocks = {:.1f} µs at 4 MHz; the printed {:.2f} µs is "
                       "{:.0f} clocks, eq. 6.13 with W = 209. The detector as built follows the equation",
                       eq, eq / 4.0, printed_us, cycles);
  if (width == 629)
    return fmt::format("breaks eq. 6.13: 3·(2·629 + 3) + 5 = {} clocks = {:.2f} µs at 12 MHz; the printed {:.2f} µs "
                       "is {:.1f} clocks, no whole width at any of table 6.7's clocks. The detector as built follows "
                       "the equation",
                       eq, eq / 12.0, printed_us, cycles);
  return "";
}

Table table_6_10(const Context& c) {
  Table t{"table_6_10", "Table 6.10: cornerness latency T_Pλ and the total with the SPE array",
          fmt::format("Model: runs of each image size and sampling clock (`video.width`, `video.height`, "
                      "`video.pixel_clock_mhz`), {} view: T_Pλ = `stages.corner.latency_cycles` (the detector "
                      "tags every pixel with its arrival clock and compares at the non-max-suppressed P); the "
                      "total adds frame 1's `corner_cycles` (the end of the field: drain, SPE read-out, hand-over).",
                      c.view),
          {}};
  for (const auto& r : kCdRows) {
    const RunResult& run = c.runs.at(r.run);
    const double mhz = run.report.at("config").at("video").at("pixel_clock_mhz").get<double>();
    const double t_us = run.corner_latency() / mhz;
    const double total_us = t_us + run.frame_value("corner_cycles") / mhz;
    const std::string size = fmt::format("{}×{} at {} MHz", r.width, r.width == 210 ? 144 : 288, r.mhz);
    const double p_t = printed(fmt::format("6.10/t/{}", r.width)).value;
    const double p_total = printed(fmt::format("6.10/total/{}", r.width)).value;
    t.rows.push_back(compare(size + ": T_Pλ", "µs", fmt::format("6.10/t/{}", r.width), t_us, 2, c.run_source(r.run),
                             table_6_10_latency_why(r.width, r.mhz, p_t)));
    const double n = static_cast<double>(c.cfg.get_i("corner.n_points"));
    const double added = p_total - p_t, n_at_8 = 100.0 / 8, n_here = 100.0 / r.mhz;
    std::string thesis_part;
    if (std::abs(added - n_at_8) < 0.005 && r.mhz != 8)
      thesis_part = fmt::format("the thesis adds {:.2f} µs to its T_Pλ: N = 100 clocks at 8 MHz, not at {} MHz "
                                "({:.2f} µs)", added, r.mhz, n_here);
    else if (r.mhz == 8)
      thesis_part = fmt::format("misprint: the thesis adds {:.2f} µs to its T_Pλ, {:.2f} more than its N = 100 "
                                "clocks at 8 MHz (12.50 µs, table 6.15's SPE row)", added, added - n_at_8);
    else
      thesis_part = fmt::format("the thesis adds {:.2f} µs to its T_Pλ, neither N = 100 clocks at {} MHz ({:.2f} "
                                "µs) nor at 8 MHz (12.50 µs)", added, r.mhz, n_here);
    t.rows.push_back(compare(
        size + ": total", "µs", fmt::format("6.10/total/{}", r.width), total_us, 2, c.run_source(r.run),
        thesis_part + fmt::format("; ours adds the measured end of field, {:.0f} clocks = {:.2f} µs: {} of pipeline "
                                  "drain (the last NMS centre is 8 registers behind the last pixel), N = {:.0f} of "
                                  "read-out, {} of hand-over",
                                  run.frame_value("corner_cycles"), run.frame_value("corner_cycles") / mhz,
                                  timing::kCornerDrainCycles, n, timing::kSpeHandOverCycles)));
  }
  return t;
}

Table eq_6_13(const Context& c) {
  Table t{"eq_6_13", "Eq. 6.13: corner latency in pixel clocks, 3·(2W + 3) + 5",
          fmt::format("Thesis: eq. 6.13 evaluated at the width. Model: `stages.corner.latency_cycles` measured in "
                      "the runs of table 6.10 ({}).", c.view),
          {}};
  for (const auto& r : kCdRows)
    t.rows.push_back(formula_row(fmt::format("W = {}", r.width), "clocks", ThesisFormula::eq613(r.width),
                                 "eq. 6.13", c.runs.at(r.run).corner_latency(), c.run_source(r.run)));
  return t;
}

Table eq_6_14(const Context& c) {
  Table t{"eq_6_14", "Eq. 6.14: array cycles per point, (2α+1)(p+1)(2p+1−2α) + 2α",
          fmt::format("Thesis: eq. 6.14 evaluated. Model: `stages.match.cycles_per_point` measured in a run of each "
                      "window pair ({}).", c.view),
          {}};
  for (int n : kWindows)
    t.rows.push_back(formula_row(fmt::format("{}×{} in {}×{}", n, n, 2 * n - 1, 2 * n - 1), "cycles",
                                 ThesisFormula::eq614((n - 1) / 2, n - 1), "eq. 6.14",
                                 c.runs.at(yang_run(n)).cycles_per_point(), c.run_source(yang_run(n))));
  const Table t64 = table_6_4(c);
  t.rows.push_back(t64.rows.front());
  t.rows.back().quantity = "3×3 in 7×7 (table 6.4)";
  return t;
}

std::string t613_fc_why(const Context& c) {
  return fmt::format("at fc = {:g} MHz, a {:.2f} ns period; the thesis' times are the same cycles × 66 ns (15.15 "
                     "MHz), the next row",
                     c.fc_mhz(), 1e3 / c.fc_mhz());
}

void table_6_13_rows(const Context& c, int n, Table& t) {
  const RunResult& run = c.runs.at(yang_run(n));
  const double pe = run.cycles_per_point(), ppe = run.ppe_cycles();
  const double fc = c.fc_mhz(), p66 = kTable613PeriodNs * 1e-3;
  const std::string w = fmt::format("{0}×{0} / {1}×{1}", n, 2 * n - 1);
  const std::string src = c.run_source(yang_run(n));
  const double printed_pe = printed(fmt::format("6.13/pe/{}", n)).value;
  const double printed_ppe = printed(fmt::format("6.13/ppe/{}", n)).value;
  std::string pe66_why, total66_why;
  if (n == 7)
    pe66_why = fmt::format("misprint: {:.0f} cycles (eq. 6.14, measured) × 66 ns = {:.2f} µs; the printed {:.2f} µs "
                           "is {:.1f} periods of 66 ns, no whole count (and {:.1f} at 15 MHz)",
                           pe, pe * p66, printed_pe, printed_pe / p66, printed_pe * 15);
  if (n == 11)
    pe66_why = fmt::format("{:.0f} × 66 ns = {:.3f} µs, printed truncated to two decimals (the other rows are "
                           "rounded)", pe, pe * p66);
  const double printed_total = printed(fmt::format("6.13/total/{}", n)).value;
  if (n == 7 || n == 11 || n == 15)
    total66_why = fmt::format("misprint: the row's own T_PE + T_PPE is {:.2f} + {:.2f} = {:.2f} µs, not {:.2f}; ours "
                              "is the sum of the two rows above",
                              printed_pe, printed_ppe, printed_pe + printed_ppe, printed_total);
  t.rows.push_back(compare(w + ": T_PE at fc", "µs", fmt::format("6.13/pe/{}", n), pe / fc, 2, src,
                           n == 7 ? "misprint (see the 66 ns row); " + t613_fc_why(c) : t613_fc_why(c)));
  t.rows.push_back(compare(w + ": T_PE at 66 ns", "µs", fmt::format("6.13/pe/{}", n), pe * p66, 2, src, pe66_why));
  t.rows.push_back(compare(
      w + ": T_PPE at fc", "µs", fmt::format("6.13/ppe/{}", n), ppe / fc, 2, src,
      fmt::format("{:.0f} cycles = b_SQRT + 3 (the root's {} stages, the multiplier, divider and max registers); ",
                  ppe, widths::sqrt_bits(n)) +
          t613_fc_why(c)));
  t.rows.push_back(compare(w + ": T_PPE at 66 ns", "µs", fmt::format("6.13/ppe/{}", n), ppe * p66, 2, src));
  t.rows.push_back(compare(w + ": total at fc", "µs", fmt::format("6.13/total/{}", n), (pe + ppe) / fc, 2, src,
                           total66_why.empty() ? t613_fc_why(c) : total66_why + "; " + t613_fc_why(c)));
  t.rows.push_back(compare(w + ": total at 66 ns", "µs", fmt::format("6.13/total/{}", n), (pe + ppe) * p66, 2, src,
                           total66_why));
}

Table table_6_13(const Context& c) {
  Table t{"table_6_13", "Table 6.13: delay of the matching per point, T_PE and T_PPE",
          fmt::format("Model: a run of each window pair ({}); T_PE = `stages.match.cycles_per_point` (the spacing "
                      "of the matcher's starts), T_PPE = frame 1's `match_cycles` − points · T_PE − {} (the result's "
                      "hand-over to the pair RAM, which the thesis does not count). Each time twice: at the "
                      "configured fc (`match.clock_mhz` = {:g} MHz, the caption's 15 MHz) and at a 66 ns period, "
                      "the one the printed digits come from.",
                      c.view, timing::kPairHandOverCycles, c.fc_mhz()),
          {}};
  for (int n : kWindows) table_6_13_rows(c, n, t);
  return t;
}

Table table_6_11(const Context& c) {
  const auto e = estimate_resources(resource_inputs(c.cfg));
  Table t{"table_6_11", "Table 6.11: resources of the cornerness computation",
          "Model: `estimate_resources` (reference_model/resources.h) at the configuration's design point; the "
          "device's capacity `kEp1s25`.",
          {}};
  const std::string cal = "calibrated: the corner detector's LE factor and memory scale are fitted on this row "
                          "(docs/resources.md): equal by construction, not a prediction";
  t.rows.push_back(compare("cornerness computation: LE", "LE", "6.11/le", double(e.corner_detector.le), 0,
                           "estimate_resources", cal));
  t.rows.push_back(compare("cornerness computation: DSP elements", "DSP", "6.11/dsp", double(e.corner_detector.dsp), 0,
                           "estimate_resources"));
  t.rows.push_back(compare("cornerness computation: memory bits", "bits", "6.11/mem", double(e.corner_detector.memory_bits),
                           0, "estimate_resources", cal));
  t.rows.push_back(compare("total available: LE", "LE", "6.11/avail/le", double(kEp1s25.le), 0, "kEp1s25"));
  t.rows.push_back(compare("total available: DSP elements", "DSP", "6.11/avail/dsp", double(kEp1s25.dsp), 0, "kEp1s25"));
  t.rows.push_back(compare("total available: memory bits", "bits", "6.11/avail/mem", double(kEp1s25.memory_bits), 0, "kEp1s25"));
  return t;
}

Table table_6_12(const Context& c) {
  Table t{"table_6_12", "Table 6.12: SPE array LEs for 100 corners at each P width",
          "Model: `estimate_resources(...).spe_array.le` with `corner.p_bits` = P (N·(2P + 1)).", {}};
  for (int bits : {48, 45, 34, 30}) {
    ResourceInputs in = resource_inputs(c.cfg);
    in.p_bits = bits;
    in.n_points = 100;
    t.rows.push_back(compare(fmt::format("P = {} bits", bits), "LE", fmt::format("6.12/{}", bits),
                             double(estimate_resources(in).spe_array.le), 0, "estimate_resources",
                             bits == 48 ? "the model's N·(2P + 1) was fitted on this table (exact on every row)" : ""));
  }
  return t;
}

Table table_6_14(const Context& c) {
  Table t{"table_6_14", "Table 6.14: resources of the PE array and the PPE",
          "Model: `estimate_resources` at each correlation window in a 2n − 1 search window (Yang array, one "
          "array). Its PE coefficients (230 LE + 2.2 LE per partial-product bit) are fitted on the five PE LE rows "
          "(docs/resources.md), so those rows are a fit's residuals.",
          {}};
  for (int n : kWindows) {
    const auto e = resources_at(c.cfg, n, 2 * n - 1);
    const std::string w = fmt::format("{0}×{0}", n);
    const std::string fit = "a fit's residual: 230 LE and 2.2 LE per partial-product bit fitted on the five rows, "
                            "1 LE per structural bit fixed (docs/resources.md)";
    const Row pe_le = compare(w + ": PE LE", "LE", fmt::format("6.14/pe_le/{}", n), double(e.pe_array.le), 0,
                              "estimate_resources", fit);
    t.rows.push_back(pe_le);
    std::string dsp_why;
    if (n == 13)
      dsp_why = "13 PEs of three 8×8 multipliers need 39 elements, and the 80 available take them; the thesis' "
                "fitter put one PE's multipliers into LEs without being forced (the 15×15 row needs it: 45 > 42)";
    t.rows.push_back(compare(w + ": PE DSP elements", "DSP", fmt::format("6.14/pe_dsp/{}", n), double(e.pe_array.dsp),
                             0, "estimate_resources", dsp_why));
    t.rows.push_back(compare(w + ": PPE LE", "LE", fmt::format("6.14/ppe_le/{}", n), double(e.ppe.le), 0,
                             "estimate_resources",
                             "a fit's residual: the PPE's 265 LE and 0.655 LE per structural bit are fitted on the "
                             "five rows, its bits grow with table 6.6's widths (docs/resources.md)"));
    t.rows.push_back(compare(w + ": PPE DSP elements", "DSP", fmt::format("6.14/ppe_dsp/{}", n), double(e.ppe.dsp), 0,
                             "estimate_resources"));
  }
  return t;
}

void table_6_15_resources(const Context& c, Table& t) {
  const auto e = resources_at(c.cfg, 15, 29);  // the table's windows, as its time rows' run
  const std::string src = "estimate_resources";
  const std::pair<const char*, const BlockResources*> blocks[] = {
      {"cd", &e.corner_detector}, {"spe", &e.spe_array}, {"pe", &e.pe_array}, {"ppe", &e.ppe}};
  const char* names[] = {"corner detection", "array of SPE", "array of PE", "PPE"};
  for (int i = 0; i < 4; ++i) {
    const auto& [key, b] = blocks[i];
    t.rows.push_back(compare(fmt::format("{}: LE", names[i]), "LE", fmt::format("6.15/{}/le", key), double(b->le), 0,
                             src, i >= 2 ? "table 6.14's 15×15 row (a fit's residual)" : ""));
    t.rows.push_back(compare(fmt::format("{}: DSP elements", names[i]), "DSP", fmt::format("6.15/{}/dsp", key),
                             double(b->dsp), 0, src));
    t.rows.push_back(compare(fmt::format("{}: memory bits", names[i]), "bits", fmt::format("6.15/{}/mem", key),
                             double(b->memory_bits), 0, src,
                             i == 2 ? fmt::format("the thesis' datapath: the array reads the frame memories; our RTL "
                                                  "stores {} bits of window buffers (`rtl_memory_bits`)",
                                                  e.rtl_memory_bits.window_buffers)
                                    : ""));
  }
  const double sum_le = double(e.corner_detector.le + e.spe_array.le + e.pe_array.le + e.ppe.le);
  t.rows.push_back(compare("total: LE", "LE", "6.15/total/le", double(e.total.le), 0, src,
                           fmt::format("the thesis' rows add up to 13137, one less than its total; ours are the sum of "
                                       "the model's rows ({:.0f})", sum_le)));
  t.rows.push_back(compare("total: DSP elements", "DSP", "6.15/total/dsp", double(e.total.dsp), 0, src));
  t.rows.push_back(compare("total: memory bits", "bits", "6.15/total/mem", double(e.total.memory_bits), 0, src));
  t.rows.push_back(compare("total: LE share of the device", "%", "6.15/pct/le", 100.0 * e.total.le / kEp1s25.le, 1, src));
  t.rows.push_back(compare("total: DSP share of the device", "%", "6.15/pct/dsp", 100.0 * e.total.dsp / kEp1s25.dsp, 1,
                           src, "misprint: 78 of 80 elements is 97.5 % (87.5 % would be 70)"));
  t.rows.push_back(compare("total: memory share of the device", "%", "6.15/pct/mem",
                           100.0 * e.total.memory_bits / kEp1s25.memory_bits, 2, src));
}

void table_6_15_times(const Context& c, Table& t) {
  const RunResult& run = c.runs.at(yang_run(15));
  const std::string src = c.run_source(yang_run(15));
  const double px = c.pixel_mhz(), fc = c.fc_mhz();
  t.rows.push_back(compare("corner detection: time", "µs", "6.15/cd/us", run.corner_latency() / px, 2, src));
  t.rows.push_back(compare(
      "array of SPE: time", "µs", "6.15/spe/us", run.frame_value("corner_cycles") / px, 2, src,
      fmt::format("ours is the whole end of the field, {:.0f} pixel clocks: {} of pipeline drain, N = 100 of read-out "
                  "(the thesis' 12.50 µs), {} of settle and hand-over",
                  run.frame_value("corner_cycles"), timing::kCornerDrainCycles, timing::kSpeHandOverCycles)));
  t.rows.push_back(compare("array of PE: time per point", "µs", "6.15/pe/us", run.cycles_per_point() / fc, 2, src,
                           fmt::format("{:.0f} cycles at fc = {:g} MHz; the thesis' 223.67 µs is the same cycles × "
                                       "66 ns (table 6.13)",
                                       run.cycles_per_point(), fc)));
  t.rows.push_back(compare("PPE: time", "µs", "6.15/ppe/us", run.ppe_cycles() / fc, 2, src,
                           fmt::format("{:.0f} cycles at {:g} MHz; × 66 ns they are the printed 2.31 µs (table 6.13). "
                                       "The PPE is pipelined: once per frame, not per point",
                                       run.ppe_cycles(), fc)));
  const double frame_ms = run.frame_value("frame_us") / 1e3, pci_ms = run.frame_value("pci_us") / 1e3;
  const double rows_ms = (316.75 + 12.50 + 100 * (223.67 + 2.31)) / 1e3;  // the thesis' own rows, summed
  t.rows.push_back(compare(
      "total 100 points: time (frame 1's busy time)", "ms", "6.15/total/ms", frame_ms, 2, src,
      fmt::format("the table's rows add up to {:.2f} ms and hold no PCI; ours (`frame_us`: corner, window fetch, "
                  "matching, PCI) includes the three PCI transfers, {:.2f} ms, which the thesis places in the rest of "
                  "the frame; without them {:.2f} ms (docs/timing.md)",
                  rows_ms, pci_ms, frame_ms - pci_ms)));
  t.rows.push_back(compare("total: time share of the 40 ms", "%", "6.15/pct/time",
                           100.0 * run.frame_value("frame_us") / timing::kFramePeriodUs, 1, src,
                           "follows the total time above"));
  t.rows.push_back(compare("total available: time", "ms", "6.15/avail/ms", image_period_us(c.cfg) / 1e3, 2,
                           "image_period_us (video.fps, video.fields)"));
}

Table table_6_15(const Context& c) {
  Table t{"table_6_15", "Table 6.15: resources and timing of the design (420×288, N = 100, 15×15 in 29×29, fc = 15 MHz)",
          fmt::format("Model: resources from `estimate_resources` (the thesis' datapath); times from the 15×15 run "
                      "({}), frame 1 (the first frame with a reference).",
                      c.view),
          {}};
  table_6_15_resources(c, t);
  table_6_15_times(c, t);
  return t;
}

Table eq_6_8(const Context& c) {
  const int n = c.cfg.get_i("match.corr_window"), q = c.cfg.get_i("match.search_window");
  const int np = c.cfg.get_i("corner.n_points");
  const double fr = 1e6 / image_period_us(c.cfg);
  const auto ops = timing::matching_ops(n, q, np, fr);
  Table t{"eq_6_8", "Eq. 6.8: operations per second the matching needs",
          fmt::format("Model: `timing::matching_ops` at the configuration (n = {}, 2p + 1 = {}, Np = {}, fr = {:g}/s; "
                      "the thesis: α = 7, p = 14, Np = 100, 25 frames/s), each factor of "
                      "Op = [(3·2 + 2)·(2α+1)² + 12] · [(2p+1) − 2α]² · Np · fr.",
                      n, q, np, fr),
          {}};
  t.rows.push_back(compare("α", "", "6.8/alpha", (n - 1) / 2, 0, "match.corr_window"));
  t.rows.push_back(compare("p", "", "6.8/p", (q - 1) / 2, 0, "match.search_window"));
  t.rows.push_back(model_only("operations per candidate, (3·2 + 2)·(2α+1)² + 12", "ops", double(ops.per_candidate), 0,
                              "timing::matching_ops", "not printed"));
  t.rows.push_back(model_only("candidates per point, [(2p+1) − 2α]²", "", double(ops.candidates), 0,
                              "timing::matching_ops", "not printed"));
  t.rows.push_back(compare("points Np", "", "6.8/np", double(ops.points), 0, "corner.n_points"));
  t.rows.push_back(compare("frame rate fr", "1/s", "6.8/fr", ops.frame_rate, 0, "video.fps · video.fields"));
  const double gops = ops.per_second() / 1e9;
  t.rows.push_back(compare(
      "Op", "GOPS", "6.8/gops", gops, 4, "timing::matching_ops: the product",
      fmt::format("the printed ≈ 2036 GOPS does not follow from the equation: its factors give {:.0f} · {:.0f} · {} · "
                  "{:g} = {:.4g} operations per second, {:.3f} GOPS, about 1/{:.0f} of the printed figure — close to "
                  "twice the product in mega-operations (2 × {:.0f} = {:.0f} MOPS), which points at a unit slip (M for "
                  "G) with a factor 2 the equation does not hold; the project follows the equation",
                  double(ops.per_candidate), double(ops.candidates), ops.points, ops.frame_rate, ops.per_second(),
                  gops, 2036.0 / gops, ops.per_second() / 1e6, 2 * ops.per_second() / 1e6)));
  return t;
}

Table section_6_3_3(const Context& c) {
  const ClockLimits l = clock_limits(resource_inputs(c.cfg));
  Table t{"clocks_6_3_3", "§6.3.3: maximum clocks on the EP1S25F672",
          "Model: `clock_limits` (reference_model/timing_closure.h): each block's longest single-cycle path in "
          "carry-chain cells, one delay constant per block fitted on the thesis' figure at its design point.",
          {}};
  const std::string cal = "calibrated on this figure at the thesis' design point (docs/resources.md, \"Timing "
                          "closure\"): equal by construction; other windows and P widths are the model's predictions";
  t.rows.push_back(compare(fmt::format("corner detector ({})", l.corner_detector.critical_path), "MHz", "6.3.3/cd_mhz",
                           l.corner_detector.max_mhz, 2, "clock_limits", cal));
  t.rows.push_back(compare(fmt::format("PE array and PPE ({})", l.matcher.critical_path), "MHz", "6.3.3/match_mhz",
                           l.matcher.max_mhz, 2, "clock_limits", cal));
  t.rows.push_back(compare("table 6.13's fc (at most the maximum: met)", "MHz", "6.13/fc_mhz", c.fc_mhz(), 0,
                           "match.clock_mhz",
                           c.fc_mhz() <= l.matcher.max_mhz ? "" : fmt::format("configured above the {:.2f} MHz maximum", l.matcher.max_mhz)));
  t.rows.push_back(compare("§6.3.4's computation clock against the maximum", "MHz", "6.3.4/fc_mhz", l.matcher.max_mhz, 2,
                           "clock_limits",
                           fmt::format("§6.3.4 clocks the computation at 30 MHz, beyond its own §6.3.3 maximum of "
                                       "19.47 MHz: the model reports `timing_closure.matcher.met = false` at 30 MHz "
                                       "(the ratio is the maximum over 30 MHz)")));
  return t;
}

Table section_6_3_4(const Context& c) {
  const RunResult& run = c.runs.at(yang_run(15));
  const std::string src = c.run_source(yang_run(15));
  const double bytes = double(c.cfg.get_i("video.width")) * c.cfg.get_i("video.height");
  const double pci_mhz = c.cfg.get_double("pci.clock_mhz");
  Table t{"pci_6_3_4", "§6.3.4: PCI transfers and the time left in the frame",
          fmt::format("Model: the DMA transfers of frame 1 in the 15×15 run ({}, `schedule.csv`): one byte per PCI "
                      "clock as the thesis estimates (`pci.bytes_per_clock` = 1) at `pci.clock_mhz` = {:g} MHz.",
                      c.view, pci_mhz),
          {}};
  t.rows.push_back(compare("image bytes (data pixels)", "bytes", "6.3.4/image_bytes", bytes, 0, "video.width · video.height"));
  const std::string why = fmt::format(
      "the thesis' 3.66 ms is the data alone ({:.0f} bytes / 33 MHz = {:.3f} ms); the DMA adds 4 clocks of arbitration, "
      "address and turnaround per 256-byte burst and one to start the block (pci_dma.h)",
      bytes, bytes / 33e3);
  t.rows.push_back(compare("current image up", "ms", "6.3.4/image_ms", run.stage("image_up") / 1e3, 2, src, why));
  t.rows.push_back(compare("reference image (and the 72-byte prediction) down", "ms", "6.3.4/image_ms",
                           run.stage("reference_down") / 1e3, 2, src, why));
  const double match_ms_30 = run.frame_value("match_cycles") / 30e3;
  t.rows.push_back(compare("matching 100 points at 30 MHz (\"a third part\" of 40 ms)", "ms", "6.3.4/third_ms",
                           match_ms_30, 2, src + " (its cycles at 30 MHz)",
                           fmt::format("{:.0f} cycles at 30 MHz; \"a third\" is the thesis' rounding (the ratio is "
                                       "against 40/3 ms). 30 MHz is above the matcher's maximum (§6.3.3)",
                                       run.frame_value("match_cycles"))));
  t.rows.push_back(not_modelled(
      "time left for the PCI transfers (\"about 14 ms\")", "ms", "6.3.4/rest_ms",
      fmt::format("the thesis does not say what it subtracts from 40 ms; in the run the three transfers take {:.2f} "
                  "ms and the whole busy time {:.2f} ms of the {:.0f} ms (docs/timing.md, \"Deadlines\")",
                  run.frame_value("pci_us") / 1e3, run.frame_value("frame_us") / 1e3, image_period_us(c.cfg) / 1e3)));
  return t;
}

// ---------------------------------------------------------------------------------------
// Output.
std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}
std::string thesis_text(const Row& r) { return r.thesis ? number(*r.thesis, r.thesis_decimals) : ""; }
std::string model_text(const Row& r) {
  if (!r.model) return "";
  // As many decimals as the thesis prints, and more where the model's value needs them.
  return number(*r.model, std::max(r.model_decimals, r.thesis ? r.thesis_decimals : 0));
}

void write_csv(const fs::path& dir, const Table& t) {
  std::ofstream out(dir / (t.file + ".csv"));
  out << "quantity,unit,thesis,thesis_where,model,ratio,agrees,source,explanation\n";
  for (const auto& r : t.rows)
    out << csv_cell(r.quantity) << ',' << csv_cell(r.unit) << ',' << thesis_text(r) << ',' << csv_cell(r.thesis_where)
        << ',' << model_text(r) << ',' << ratio_text(r) << ',' << (agrees(r) ? 1 : 0) << ',' << csv_cell(r.source)
        << ',' << csv_cell(r.explanation) << '\n';
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", (dir / (t.file + ".csv")).string()));
}

std::string md_cell(std::string s) {
  for (std::size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
  return s;
}

std::string markdown(const std::vector<Table>& tables, const Context& c, const ThesisOptions& o) {
  std::string md = "# The thesis' chapters 5 and 6, regenerated from the model\n\n";
  md += "Generated by `uwme-sim thesis --out out/thesis` (`app/thesis.cpp`; this page is `out/thesis/thesis.md`, one "
        "CSV per table beside it). Every **model** value is computed: bit widths, resources and clock limits by the "
        "reference model's functions, cycles and times measured in `uwme-sim run`s of the " +
        c.view + fmt::format(" on {} generated frames of each size (`--model {}`, `runs/NAME`), with ", o.frames, o.model) +
        "`configs/thesis.yaml` (the thesis as published) and the run's own `--set`. Every **thesis** value is typed "
        "in from the thesis (`kThesisPrinted`), or, where the thesis prints a formula, the formula evaluated. "
        "*ratio* is model / thesis; a row marked ✗ differs beyond the printed digits (rounded or truncated) and says "
        "why. Regenerate this page with `build/uwme-sim thesis --out out/thesis && cp out/thesis/thesis.md "
        "docs/thesis.md` (a test checks that they are equal). `--input FOOTAGE` adds table 6.2 for your own "
        "footage (folder, video or image): every image's largest P and the bits it needs, to size the P register "
        "for your camera.\n\n";
  md += "The notable differences: table 6.13's times are the cycles × 66 ns, not × 66.67 ns (15 MHz) — eq. 6.14 "
        "reproduces every T_PE from 9×9 to 15×15 and every T_PPE at 66 ns; only the 7×7 row and the 11×11 and 15×15 "
        "totals are misprints; eq. 6.8's 2036 GOPS is not what its formula gives; table 6.10's rows other than 420×288 break "
        "eq. 6.13, which the design follows; table 6.15's DSP percentage is a misprint and its total holds no PCI.\n\n";
  md += "| table | rows | of them differing (✗) | not modelled |\n|---|---|---|---|\n";
  for (const auto& t : tables) {
    int differ = 0, missing = 0;
    for (const auto& r : t.rows) {
      if (!agrees(r)) ++differ;
      if (!r.model) ++missing;
    }
    md += fmt::format("| [{}](#{}) | {} | {} | {} |\n", t.title.substr(0, t.title.find(':')), t.file, t.rows.size(),
                      differ, missing);
  }
  for (const auto& t : tables) {
    md += fmt::format("\n<a id=\"{}\"></a>\n\n## {}\n\n{} (`{}.csv`)\n\n", t.file, t.title, t.intro, t.file);
    md += "| quantity | unit | thesis | model | ratio | | model source | why they differ |\n"
          "|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : t.rows) {
      const std::string mark = !r.model ? "—" : (agrees(r) ? "=" : "✗");
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", md_cell(r.quantity), r.unit,
                        r.thesis ? thesis_text(r) + " (" + r.thesis_where + ")" : "not printed",
                        r.model ? model_text(r) : "not modelled", ratio_text(r), mark, md_cell(r.source),
                        md_cell(r.explanation));
    }
  }
  md += "\n## Not on this page\n\n"
        "- Table 5.1 (the survey's linear and quadratic arrays): formulas of designs the project does not build; "
        "the three it builds are table 5.2's AB1, AS1 and Yang rows above.\n"
        "- Table 6.3 (notation) holds no values; table 6.8 (the video signal's parameters) is "
        "`configs/thesis.yaml`'s `video` keys, which every run above uses.\n"
        "- The text's approximate SPE figures of §6.3.3 (\"approximately 18000 LEs\" for 200 corners, \"9000\" for "
        "100) name no P width; table 6.12's rows are the synthesised ones.\n"
        "- Figures 6.13–6.15 (task distribution and scheduling) are pictures: the simulated schedule is "
        "[schedule.md](schedule.md) and [timing.md](timing.md).\n";
  return md;
}

void check_writable(const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  const fs::path probe = out / ".thesis_probe";
  std::ofstream f(probe);
  if (ec || !f) throw ConfigError(fmt::format("--out {}: cannot write there", out.string()));
  f.close();
  fs::remove(probe, ec);
}

}  // namespace

int thesis_command(const ThesisOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.frames < 2) throw ConfigError(fmt::format("--frames {}: must be 2 or more (frame 0 has no reference)", o.frames));
  if (o.jobs < 1) throw ConfigError(fmt::format("--jobs {}: must be 1 or more", o.jobs));
  if (o.model != "rtl" && o.model != "tlm" && o.model != "reference")
    throw ConfigError(fmt::format("--model '{}': one of reference, rtl, tlm", o.model));
  const std::string config_file = o.config_file.empty() ? std::string(UWME_THESIS_CONFIG) : o.config_file;
  Context c;
  c.cfg.load_yaml_file(config_file);
  for (const auto& s : o.sets) c.cfg.set_assignment(s);
  c.cfg.validate();
  check_writable(o.out);
  c.view = o.model == "rtl" ? "RTL simulation" : o.model == "tlm" ? "TLM simulation" : "reference model";
  // The user's footage first: a bad --input fails before the runs.
  const std::vector<FrameP> footage = o.input.empty() ? std::vector<FrameP>{} : frame_cornerness(c.cfg, o.input);
  c.runs = run_all(o, config_file, run_specs());
  c.first_frames = o.out / "runs" / "stimuli_420x288";
  std::vector<Table> tables = {
      table_5_2(c),   table_6_1(),    table_6_2(c, o.frames), table_6_4(c), table_6_5(),
      table_6_6(),    table_6_7(),   table_6_9(c),           table_6_10(c), eq_6_13(c),
      table_6_11(c),  table_6_12(c),  table_6_13(c),          eq_6_14(c),   table_6_14(c),
      table_6_15(c),  eq_6_8(c),      section_6_3_3(c),       section_6_3_4(c)};
  if (!o.input.empty()) tables.insert(tables.begin() + 3, table_6_2_input(c, o.input, footage));
  // A difference without its reason is the page's bug at the thesis' configuration; with
  // other settings (--config, --set) the reason is those settings.
  std::string changes = o.config_file.empty() ? "" : "--config " + o.config_file;
  for (const auto& set : o.sets) changes += (changes.empty() ? "--set " : ", --set ") + set;
  std::string unexplained;
  for (auto& t : tables) {
    for (auto& r : t.rows) {
      if (agrees(r) || !r.explanation.empty()) continue;
      if (changes.empty())
        unexplained += fmt::format(" {} '{}';", t.file, r.quantity);
      else
        r.explanation = "the configuration differs from the thesis' (" + changes + ")";
    }
    write_csv(o.out, t);
  }
  std::ofstream md(o.out / "thesis.md");
  md << markdown(tables, c, o);
  if (!md) throw std::runtime_error(fmt::format("{}: cannot write", (o.out / "thesis.md").string()));
  if (!unexplained.empty()) throw std::logic_error("thesis: differences without an explanation:" + unexplained);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: thesis.md and %zu tables from %zu %s runs in %.0f s\n", o.out.string().c_str(), tables.size(),
              run_specs().size(), o.model.c_str(), s);
  return 0;
}

}  // namespace uwme::app
