// `uwme-sim run --model rtl` as its users run it: the whole board simulated, the same
// pairs as the reference model, the cycle anchors in report.json measured, the
// schedule, and waveforms that GTKWave's tools read, opening on the window with the
// frame's events marked (checked against the VCD's own changes).
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/cli_runner.h"

namespace fs = std::filesystem;
using uwme::test::run_uwme_sim;

namespace {

fs::path temp_dir(const std::string& name) { return uwme::test::fresh_dir("uwme_cli_rtl", name); }
std::string read_file(const fs::path& p) { return uwme::test::read_text(p); }
std::vector<std::string> lines(const fs::path& p) { return uwme::test::read_lines(p); }
std::vector<std::vector<std::string>> cells_of(const fs::path& p) { return uwme::test::read_csv_cells(p); }

// frames.csv without frame_us, latency_us and slack_us, which in the RTL also hold the
// matcher's first window fetch from SDRAM as measured; corner_cycles, match_cycles, pci_us and budget_met, measured by the
// RTL and computed from the design's closed forms by the reference model
// (reference_model/timing.h), are compared as they are.
std::vector<std::string> host_columns(const fs::path& p) {
  return uwme::test::csv_without_columns(p, uwme::test::timed_frame_columns());
}

const fs::path kDefault = fs::path(UWME_SOURCE_DIR) / "stimuli/default";

TEST(CliRtl, PairsEqualTheReferenceModelAndAnchorsAreMeasured) {
  const fs::path rtl = temp_dir("rtl"), ref = temp_dir("ref");
  const std::string common = " --quiet --frames 3 --input '" + kDefault.string() + "'";
  const auto r = run_uwme_sim("run --model rtl --out '" + rtl.string() + "'" + common);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // no kernel banner or info lines
  const auto q = run_uwme_sim("run --model reference --out '" + ref.string() + "'" + common);
  ASSERT_EQ(q.status, 0) << q.err;

  EXPECT_EQ(read_file(rtl / "pairs.csv"), read_file(ref / "pairs.csv"));
  EXPECT_EQ(lines(rtl / "pairs.csv").size(), lines(ref / "pairs.csv").size());
  EXPECT_GT(lines(rtl / "pairs.csv").size(), 100u);
  EXPECT_EQ(host_columns(rtl / "frames.csv"), host_columns(ref / "frames.csv"));
  ASSERT_EQ(host_columns(rtl / "frames.csv").size(), 4u);
  // The RTL's frame time holds the matcher's first window fetch from SDRAM as measured
  // (≈ 300 fc clocks = 20 µs, depending on the SDRAMs' rows and refresh), the reference
  // model's its closed form (the first point's window words and 8 clocks).
  const auto rc = cells_of(rtl / "frames.csv"), qc = cells_of(ref / "frames.csv");
  ASSERT_EQ(rc.size(), qc.size());
  ASSERT_FALSE(rc.empty());
  const int us = uwme::test::csv_column(rc[0], "frame_us");
  ASSERT_GE(us, 0);
  ASSERT_EQ(rc[0], qc[0]);
  for (std::size_t k = 1; k < rc.size(); ++k) {
    ASSERT_EQ(rc[k].size(), rc[0].size());
    ASSERT_EQ(qc[k].size(), qc[0].size());
    const double frame_r = std::stod(rc[k][static_cast<std::size_t>(us)]),
                 frame_q = std::stod(qc[k][static_cast<std::size_t>(us)]);
    EXPECT_LE(std::fabs(frame_r - frame_q), 0.001 * frame_q) << "frame " << k - 1;
  }

  const auto report = nlohmann::json::parse(read_file(rtl / "report.json"));
  EXPECT_EQ(report["sim"]["model"], "rtl");
  EXPECT_EQ(report["sim"]["frames"], 3);
  EXPECT_EQ(report["stages"]["timing_source"], "simulation (RTL model)");
  EXPECT_EQ(report["stages"]["corner"]["latency_cycles"], 2534);      // eq. 6.13, W = 420
  EXPECT_EQ(report["stages"]["match"]["cycles_per_point"], 3389.0);   // eq. 6.14, 15x15 in 29x29
  EXPECT_GT(report["sim"]["frames_per_wall_second"].get<double>(), 0.0);
  for (const char* mem : {"frame_memory0", "frame_memory1", "reference_memory"})
    EXPECT_GT(report["memory"][mem]["words_read"].get<long long>(), 0) << mem;
  EXPECT_TRUE(fs::exists(rtl / "schedule.csv"));
  EXPECT_TRUE(fs::exists(rtl / "schedule.png"));
}

TEST(CliRtl, HostCpuModelDelaysTheReplyAndASlowHostMakesTheBoardDropFrames) {
  // The thesis' host (configs/thesis.yaml, texture rejection on):
  // host.cpu_speedup scales thesis table 6.9 (0.34 + 0.06 + 0.21 s per 420x288 frame on
  // a K7-1300): the host lane of schedule.csv lasts exactly that, from the moment the
  // frame's image is up. At 20x (30.5 ms) the reference for the next frame comes too
  // late, each frame waits longer than the one before, and from frame 6 on the board
  // drops frames; at 60x (10.2 ms, the default) it does not.
  for (const double speedup : {60.0, 20.0}) {
    const fs::path out = temp_dir("host_cpu_" + std::to_string(static_cast<int>(speedup)));
    const auto r = run_uwme_sim("run --model rtl --quiet --frames 10 --input '" + kDefault.string() + "' --out '" +
                                out.string() + "' " + uwme::test::thesis_config() +
                                " --set host.cpu_speedup=" + std::to_string(speedup));
    ASSERT_EQ(r.status, 0) << r.err;
    std::map<int, bool> dropped_frame;
    for (const std::string& line : lines(out / "frames.csv"))
      if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0])))
        dropped_frame[std::stoi(line)] = line.find(",dropped") != std::string::npos;
    std::map<int, double> image_up_end;
    int host_rows = 0;
    for (const std::string& line : lines(out / "schedule.csv")) {
      std::stringstream ss(line);
      std::string frame, stage, t0, t1;
      std::getline(ss, frame, ',');
      std::getline(ss, stage, ',');
      std::getline(ss, t0, ',');
      std::getline(ss, t1, ',');
      if (stage == "image_up") image_up_end[std::stoi(frame)] = std::stod(t1);
      if (stage != "host") continue;
      ++host_rows;
      const int k = std::stoi(frame);
      // Frame 0: the mosaic only; a dropped frame: nothing to do.
      const double expected = dropped_frame[k] ? 0.0 : (k == 0 ? 210e3 : 610e3) / speedup;
      EXPECT_NEAR(std::stod(t1) - std::stod(t0), expected, 1e-3) << "frame " << k;
      if (dropped_frame[k]) continue;
      ASSERT_TRUE(image_up_end.count(k)) << k;
      EXPECT_GE(std::stod(t0), image_up_end[k]);
      EXPECT_LT(std::stod(t0) - image_up_end[k], 5.0) << "the host starts when the image is up";
    }
    EXPECT_GE(host_rows, 4);
    int dropped = 0;
    for (const auto& [k, d] : dropped_frame) dropped += d;
    if (speedup == 60.0) EXPECT_EQ(dropped, 0);
    else EXPECT_GT(dropped, 0);
  }
}

TEST(CliRtl, VcdWindowAndScopesWithGtkwaveSaveFile) {
  const fs::path out = temp_dir("vcd");
  const auto r = run_uwme_sim("run --model rtl --quiet --frames 2 --input '" + kDefault.string() + "' --out '" +
                              out.string() + "' --vcd '" + (out / "waves.vcd").string() +
                              "' --set trace.start_frame=1 --set 'trace.scopes=tb.accelerator.matcher*'");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(out / "waves.vcd"));
  ASSERT_TRUE(fs::exists(out / "waves.gtkw"));
  const std::string gtkw = read_file(out / "waves.gtkw");
  EXPECT_NE(gtkw.find("[dumpfile] \"waves.vcd\""), std::string::npos) << gtkw.substr(0, 200);
  EXPECT_NE(gtkw.find("tb.accelerator.matcher"), std::string::npos);
  EXPECT_EQ(gtkw.find("tb.accelerator.corner_detector"), std::string::npos);  // outside trace.scopes
  // The window starts at frame 1 (40 ms = 4e10 ps).
  const std::string vcd_head = read_file(out / "waves.vcd").substr(0, 1 << 16);
  EXPECT_NE(vcd_head.find("#40000000000"), std::string::npos);
  EXPECT_NE(vcd_head.find("$scope module matcher $end"), std::string::npos);
  const std::string cmd = "vcd2fst '" + (out / "waves.vcd").string() + "' '" + (out / "waves.fst").string() +
                          "' > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "vcd2fst (Debian package gtkwave; scripts/install_deps.sh) failed";
  EXPECT_GT(fs::file_size(out / "waves.fst"), 0u);
}

// --- The .gtkw of a run against the VCD's own changes (an independent reader of both).

// Every value change of the VCD's variables whose names are in `wanted` (full GTKWave
// names, "SystemC.tb..."), with the time stamps.
struct VcdTrace {
  std::uint64_t first = 0, last = 0;                                          // time stamps
  std::map<std::string, std::vector<std::pair<std::uint64_t, std::uint64_t>>> changes;  // name -> (t, value)
  std::vector<std::string> vars;  // every variable's full name, in declaration order
};
VcdTrace read_vcd_changes(const fs::path& path, const std::set<std::string>& wanted) {
  VcdTrace v;
  std::ifstream in(path);
  std::vector<std::string> scope;
  std::map<std::string, std::string> name_of;  // id -> wanted name
  std::uint64_t t = 0;
  bool first = true;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    if (line[0] == '$') {
      std::istringstream w(line);
      std::string kw, a, b, c, d;
      w >> kw;
      if (kw == "$scope") {
        w >> a >> b;
        scope.push_back(b);
      } else if (kw == "$upscope") {
        scope.pop_back();
      } else if (kw == "$var") {
        w >> a >> b >> c >> d;  // wire, width, id, name
        std::string name;
        for (const std::string& s : scope) name += s + ".";
        name += d;
        v.vars.push_back(name);
        if (wanted.count(name)) name_of[c] = name;
      }
      continue;
    }
    if (line[0] == '#') {
      t = std::stoull(line.substr(1));
      if (first) v.first = t;
      first = false;
      v.last = t;
      continue;
    }
    std::string id, value;
    if (line[0] == 'b') {
      const std::size_t sp = line.find(' ');
      value = line.substr(1, sp - 1);
      id = line.substr(sp + 1);
    } else {
      value = line.substr(0, 1);
      id = line.substr(1);
    }
    const auto it = name_of.find(id);
    if (it == name_of.end()) continue;
    std::uint64_t x = 0;
    for (char ch : value) x = (x << 1) | (ch == '1' ? 1u : 0u);
    v.changes[it->second].emplace_back(t, x);
  }
  return v;
}

// The times at which `name` becomes `value` (the first entry is the window's start value).
std::vector<std::uint64_t> edges(const VcdTrace& v, const std::string& name, std::uint64_t value) {
  std::vector<std::uint64_t> out;
  if (!v.changes.count(name)) return out;
  for (const auto& [t, x] : v.changes.at(name))
    if (x == value) out.push_back(t);
  return out;
}
std::uint64_t value_at(const VcdTrace& v, const std::string& name, std::uint64_t t) {
  std::uint64_t x = 0;
  for (const auto& [when, value] : v.changes.at(name))
    if (when <= t) x = value;
  return x;
}

struct Gtkw {
  std::map<std::string, std::string> header;           // "[timestart]" -> "4000..."
  double zoom = 0;
  std::vector<long long> named;                        // A..Z, -1 unset
  std::vector<std::pair<std::string, std::uint64_t>> markers;  // (name, time), A first
  bool has(const std::string& name) const {
    return std::any_of(markers.begin(), markers.end(), [&](const auto& m) { return m.first == name; });
  }
  std::uint64_t at(const std::string& name) const {
    for (const auto& [n, t] : markers)
      if (n == name) return t;
    return 0;
  }
  std::vector<std::string> groups;                     // in order
};
Gtkw read_gtkw(const fs::path& path) {
  Gtkw g;
  std::map<char, std::string> names;
  std::vector<std::string> lines;
  std::istringstream in(read_file(path));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (line.rfind("[markername] ", 0) == 0) {
      names[line[13]] = line.substr(14);
    } else if (line[0] == '[' && line.find(']') != std::string::npos) {
      g.header[line.substr(0, line.find(']') + 1)] = line.substr(line.find(']') + 2);
    } else if (line[0] == '*') {
      std::istringstream w(line.substr(1));
      w >> g.zoom;
      long long primary = 0, t = 0;
      w >> primary;
      while (w >> t) g.named.push_back(t);
    } else if (line == "@800200" && i + 1 < lines.size()) {
      g.groups.push_back(lines[i + 1].substr(1));
    }
  }
  for (const auto& [letter, name] : names) {
    const std::size_t k = static_cast<std::size_t>(letter - 'A');
    if (k < g.named.size() && g.named[k] >= 0) g.markers.emplace_back(name, static_cast<std::uint64_t>(g.named[k]));
  }
  return g;
}

TEST(CliRtl, GtkwaveSaveFileOpensOnTheWindowWithTheFramesEventsMarked) {
  const fs::path out = temp_dir("gtkw");
  const std::string scopes = "tb.accelerator.pci,tb.accelerator.matcher,tb.accelerator.corner_detector,"
                             "tb.accelerator.field_select";  // not in data-path order on purpose
  const auto r = run_uwme_sim("run --model rtl --quiet --frames 3 --input '" + kDefault.string() + "' --out '" +
                              out.string() + "' --vcd '" + (out / "waves.vcd").string() +
                              "' --set trace.start_frame=1 --set 'trace.scopes=" + scopes + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string sys = "SystemC.tb.accelerator.";
  const std::string vsync = sys + "field_select.vsync_o", list_done = sys + "corner_detector.field_done_o",
                    start = sys + "matcher.start_i", result = sys + "matcher.result_valid_o",
                    busy = sys + "pci.busy_o", dir = sys + "pci.dir_i", len = sys + "pci.len_i";
  const VcdTrace v = read_vcd_changes(out / "waves.vcd", {vsync, list_done, start, result, busy, dir, len});
  const Gtkw g = read_gtkw(out / "waves.gtkw");

  // The window: frame 1's vsync (40 ms) until frame 1 is reported to the host, which is
  // after its image is up (the last DMA of the frame ends inside the window).
  EXPECT_EQ(v.first, 40'000'000'000u);
  const nlohmann::json trace = nlohmann::json::parse(read_file(out / "report.json"))["trace"];
  EXPECT_EQ(trace["window"], "frame");
  EXPECT_EQ(trace["format"], "vcd");
  EXPECT_NEAR(trace["end_us"].get<double>() * 1e6, static_cast<double>(v.last), 1.0);
  const std::vector<std::uint64_t> busy_up = edges(v, busy, 1), busy_down = edges(v, busy, 0);
  ASSERT_GE(busy_up.size(), 2u) << "frame 1's pairs and image up";
  EXPECT_LT(busy_down.back(), v.last);

  // Zoom and start: the view starts at the window and, on the wave pane the save file's
  // layout leaves ([size] less the two panes, less at most 100 pixels of borders),
  // shows the whole window and not much more. GTKWave shows 2^-zoom units per 200 px.
  EXPECT_EQ(g.header.at("[timestart]"), std::to_string(v.first));
  std::istringstream size(g.header.at("[size]"));
  int width = 0, height = 0;
  size >> width >> height;
  const int pane = width - std::stoi(g.header.at("[sst_width]")) - std::stoi(g.header.at("[signals_width]"));
  const double window = static_cast<double>(v.last - v.first);
  const double span_at = std::pow(2.0, -g.zoom) / 200.0;  // units per pixel
  EXPECT_LE(span_at * (pane - 100), window * 1.001) << "zoomed out too far";
  EXPECT_GE(span_at * pane, window) << "the window does not fit";
  EXPECT_LE(span_at * pane, window * 1.2);

  // The markers, against the VCD's own changes of the signals they stand for.
  ASSERT_FALSE(g.markers.empty());
  for (const auto& [name, t] : g.markers) {
    EXPECT_GE(t, v.first) << name;
    EXPECT_LT(t, v.last) << name;
  }
  // Frame 1's vsync comes with the window's first time stamp (its $dumpvars value is 1),
  // frame 2's is an edge inside it.
  ASSERT_TRUE(g.has("vsync 1")) << r.err;
  EXPECT_EQ(g.at("vsync 1"), v.first);
  EXPECT_EQ(value_at(v, vsync, v.first), 1u);
  const std::vector<std::uint64_t> vsync_edges = edges(v, vsync, 1);
  ASSERT_EQ(vsync_edges.size(), 2u);
  ASSERT_TRUE(g.has("vsync 2"));
  EXPECT_EQ(g.at("vsync 2"), vsync_edges[1]);
  // The end of frame 1's corner read-out, its first point's start and first result.
  const std::vector<std::uint64_t> done_edges = edges(v, list_done, 1);
  ASSERT_FALSE(done_edges.empty());
  ASSERT_TRUE(g.has("corners 1"));
  EXPECT_EQ(g.at("corners 1"), done_edges.front());
  std::uint64_t first_start = 0, first_result = 0;
  for (std::uint64_t t : edges(v, start, 1))
    if (t > done_edges.front() && first_start == 0) first_start = t;
  for (std::uint64_t t : edges(v, result, 1))
    if (t > first_start && first_result == 0) first_result = t;
  ASSERT_GT(first_start, 0u);
  ASSERT_GT(first_result, first_start);
  ASSERT_TRUE(g.has("match 1"));
  EXPECT_EQ(g.at("match 1"), first_start);
  ASSERT_TRUE(g.has("result 1"));
  EXPECT_EQ(g.at("result 1"), first_result);
  // Every DMA job: its start (named by direction and length, both read from the VCD at
  // that time) and its end.
  std::vector<std::uint64_t> dma_starts, dma_ends;
  for (const auto& [name, t] : g.markers) {
    if (name.rfind("pci ", 0) != 0) continue;
    if (name.size() > 4 && name.substr(name.size() - 4) == " end") {
      dma_ends.push_back(t);
      continue;
    }
    dma_starts.push_back(t);
    const bool up = value_at(v, dir, t) == 1;
    EXPECT_EQ(name, std::string("pci ") + (up ? "up " : "down ") + std::to_string(value_at(v, len, t)) + " B");
  }
  std::sort(dma_starts.begin(), dma_starts.end());
  std::sort(dma_ends.begin(), dma_ends.end());
  std::vector<std::uint64_t> vcd_starts(busy_up.begin(), busy_up.end()), vcd_ends;
  if (!vcd_starts.empty() && vcd_starts.front() == v.first) vcd_starts.erase(vcd_starts.begin());  // idle at start
  for (std::uint64_t t : busy_down)
    if (t > v.first) vcd_ends.push_back(t);
  EXPECT_EQ(dma_starts, vcd_starts);
  EXPECT_EQ(dma_ends, vcd_ends);

  // Groups along the data path, whatever the order of trace.scopes.
  EXPECT_EQ(g.groups, (std::vector<std::string>{"tb.accelerator.field_select", "tb.accelerator.corner_detector",
                                                "tb.accelerator.matcher", "tb.accelerator.pci"}));
}

TEST(CliRtl, FstOnRequestWithTheSaveFilePointingAtIt) {
  const fs::path out = temp_dir("fst");
  const std::string base = "run --model rtl --quiet --frames 1 --input '" + kDefault.string() + "' --out '" +
                           out.string() + "' --vcd '" + (out / "waves.vcd").string() +
                           "' --set trace.scopes=tb.accelerator.corner_detector --set trace.format=fst";
  const auto r = run_uwme_sim(base);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "waves.fst"));
  EXPECT_FALSE(fs::exists(out / "waves.vcd"));
  const std::string gtkw = read_file(out / "waves.gtkw");
  EXPECT_NE(gtkw.find("[dumpfile] \"waves.fst\""), std::string::npos) << gtkw.substr(0, 200);
  const nlohmann::json trace = nlohmann::json::parse(read_file(out / "report.json"))["trace"];
  EXPECT_EQ(trace["format"], "fst");
  EXPECT_EQ(trace["fst"], (out / "waves.fst").string());
  // GTKWave's own reader turns it back into a VCD with the detector's signals.
  const std::string cmd = "fst2vcd '" + (out / "waves.fst").string() + "' > '" + (out / "back.vcd").string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "fst2vcd (Debian package gtkwave) failed";
  const VcdTrace back = read_vcd_changes(out / "back.vcd", {});
  EXPECT_NE(std::find(back.vars.begin(), back.vars.end(), "SystemC.tb.accelerator.corner_detector.field_done_o"),
            back.vars.end());

  // Without vcd2fst on PATH: one line naming the key, exit status 2, before the run
  // (the old outputs stay).
  const fs::path err = out / "missing.err";
  const std::string missing = "env PATH=/nonexistent '" + std::string(UWME_SIM_EXE) + "' " + base + " 2>'" +
                              err.string() + "' </dev/null";
  const int raw = std::system(missing.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 2);
  const std::string message = read_file(err);
  EXPECT_NE(message.find("trace.format"), std::string::npos) << message;
  EXPECT_NE(message.find("vcd2fst"), std::string::npos) << message;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  EXPECT_TRUE(fs::exists(out / "waves.fst"));
}

TEST(CliRtl, WhatTheRtlCannotDoIsAConfigError) {
  const fs::path out = temp_dir("errors");
  struct Case {
    std::string set, key;
  } cases[] = {{"match.prefilter=true", "match.prefilter"},
               {"pci.bytes_per_clock=3", "pci.bytes_per_clock"},
               {"video.fps=30", "video.fps"}};
  for (const auto& c : cases) {
    const auto r = run_uwme_sim("run --model rtl --quiet --frames 1 --input '" + kDefault.string() + "' --out '" +
                                out.string() + "' --set " + c.set);
    EXPECT_EQ(r.status, 2) << c.set;
    EXPECT_NE(r.err.find(c.key), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const auto v = run_uwme_sim("run --model rtl --quiet --frames 1 --input '" + kDefault.string() + "' --out '" +
                              out.string() + "' --vcd '" + (out / "w.vcd").string() + "' --set trace.scopes=nothing");
  EXPECT_EQ(v.status, 2);
  EXPECT_NE(v.err.find("trace.scopes"), std::string::npos) << v.err;
}

}  // namespace
