// `uwme-sim run --model rtl` as its users run it: the whole board simulated, the same
// pairs as the reference model, the cycle anchors in report.json measured, the
// schedule, and waveforms that GTKWave's tools read.
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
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
