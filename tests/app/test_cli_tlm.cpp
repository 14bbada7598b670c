// `uwme-sim run --model tlm` against `--model rtl` through the real executable: the
// loosely-timed view must give the RTL's pairs.csv byte for byte and its frames.csv
// column for column — corner_cycles, match_cycles and pci_us are closed forms of the
// RTL's behaviour (exact), frame_us within 1 % (it holds the modelled first window fetch)
// — on generated sequences, on every window configuration of table 6.13, on the small
// video format of table 6.7, with a host too slow for the board (dropped frames), and
// with the AB1 / AS1 arrays and several lanes (match.array, match.arrays). With the
// float P format (corner.p_format) the reference, RTL and TLM views give one pairs.csv.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/cli_runner.h"

namespace fs = std::filesystem;
using uwme::test::run_uwme_sim;

namespace {

const fs::path kDefault = fs::path(UWME_SOURCE_DIR) / "stimuli/default";
// The views' elapsed times differ by the RTL's first window fetch from SDRAM against the
// TLM's closed form (a few fc clocks per frame, docs/timing.md) and by where each
// frame's PCI jobs meet the PCI clock's edges: far below this.
constexpr double kTimingToleranceUs = 50.0;

// The TLM run equals the RTL run (see the top of the file).
void compare(const fs::path& tlm, const fs::path& rtl) {
  EXPECT_EQ(uwme::test::read_text(tlm / "pairs.csv"), uwme::test::read_text(rtl / "pairs.csv"));
  EXPECT_GT(uwme::test::read_lines(rtl / "pairs.csv").size(), 1u);
  // Every column but the elapsed times equal; those within the first fetch's spread.
  uwme::test::expect_frames_equal_but_timing(tlm / "frames.csv", rtl / "frames.csv", kTimingToleranceUs);
  const auto tc = uwme::test::read_csv_cells(tlm / "frames.csv"), rc = uwme::test::read_csv_cells(rtl / "frames.csv");
  ASSERT_EQ(tc.size(), rc.size());
  const int us = uwme::test::csv_column(tc[0], "frame_us");
  ASSERT_GE(us, 0);
  for (std::size_t k = 1; k < tc.size(); ++k) {
    const double a = std::stod(tc[k][static_cast<std::size_t>(us)]), b = std::stod(rc[k][static_cast<std::size_t>(us)]);
    EXPECT_LE(std::fabs(a - b), 0.01 * b) << "frame " << k - 1 << ": TLM " << a << " µs, RTL " << b << " µs";
  }
  const auto report = nlohmann::json::parse(uwme::test::read_text(tlm / "report.json"));
  EXPECT_EQ(report["sim"]["model"], "tlm");
  EXPECT_TRUE(fs::exists(tlm / "schedule.csv"));
}

// Runs both views on the same input and options and compares their outputs; returns the
// TLM run's folder.
fs::path expect_tlm_equals_rtl(const std::string& name, const fs::path& input, const std::string& options) {
  SCOPED_TRACE(name + ": " + options);
  const fs::path tlm = uwme::test::fresh_dir("uwme_cli_tlm", name + "_tlm");
  const fs::path rtl = uwme::test::fresh_dir("uwme_cli_tlm", name + "_rtl");
  const std::string common = " --quiet --input '" + input.string() + "' " + options;
  const auto t = run_uwme_sim("run --model tlm --out '" + tlm.string() + "'" + common);
  EXPECT_EQ(t.status, 0) << t.err;
  EXPECT_TRUE(t.err.empty()) << t.err;
  const auto r = run_uwme_sim("run --model rtl --out '" + rtl.string() + "'" + common);
  EXPECT_EQ(r.status, 0) << r.err;
  compare(tlm, rtl);
  return tlm;
}

TEST(CliTlm, EqualsTheRtlOnTheShippedSequence) {
  expect_tlm_equals_rtl("default", kDefault, "--frames 8");
}

TEST(CliTlm, EqualsTheRtlOnEveryWindowConfigurationOfTable613) {
  const int rows[][2] = {{7, 13}, {9, 17}, {11, 21}, {13, 25}, {15, 29}};
  for (const auto& r : rows)
    expect_tlm_equals_rtl("t613_" + std::to_string(r[0]), kDefault,
                          "--frames 3 --set match.corr_window=" + std::to_string(r[0]) +
                              " --set match.search_window=" + std::to_string(r[1]));
}

TEST(CliTlm, EqualsTheRtlOnOtherScenesAndTheSmallVideoFormat) {
  const fs::path seq = uwme::test::fresh_dir("uwme_cli_tlm", "turbid_seq");
  const auto g = run_uwme_sim("stimuli --out '" + seq.string() + "' --scene turbid --seed 3 --frames 5");
  ASSERT_EQ(g.status, 0) << g.err;
  expect_tlm_equals_rtl("turbid", seq, "--config '" + (fs::path(UWME_SOURCE_DIR) / "configs/thesis.yaml").string() + "'");
  // A 32-bit PCI with shorter bursts (the closed form's other parameters).
  expect_tlm_equals_rtl("pci32", kDefault, "--frames 3 --set pci.bytes_per_clock=4 --set pci.burst_bytes=128");
  // Table 6.7's 210x144 at 4 MHz (every other line of the active window).
  expect_tlm_equals_rtl("small", kDefault,
                        "--frames 3 --set video.width=210 --set video.height=144 --set video.pixel_clock_mhz=4 "
                        "--set video.resize=true");
}

TEST(CliTlm, DropsTheSameFramesAsTheRtlWhenTheHostIsTooSlow) {
  // A host 10x slower than the default model takes 61 ms per frame: the board falls
  // behind, frame memories and corner-list banks are still in use, fields are dropped
  // and later ones processed again — the same frames in both views.
  const fs::path tlm = expect_tlm_equals_rtl("slow_host", kDefault, "--frames 20 --set host.cpu_speedup=10");
  int dropped = 0, ok_after_drop = 0;
  const auto rows = uwme::test::read_csv_cells(tlm / "frames.csv");
  ASSERT_FALSE(rows.empty());
  const int status_column = uwme::test::csv_column(rows[0], "status");
  ASSERT_GE(status_column, 0);
  const auto status = static_cast<std::size_t>(status_column);
  for (const auto& row : rows) {
    if (row[status].rfind("dropped (", 0) == 0) ++dropped;  // with the reason: "(frame memory still in use …)"
    else if (row[status] == "ok" && dropped > 0) ++ok_after_drop;
  }
  EXPECT_GE(dropped, 3);
  EXPECT_GE(ok_after_drop, 2) << "the board catches up after dropping";
}

TEST(CliTlm, WhatOnlyThePinViewHasIsAConfigError) {
  const fs::path out = uwme::test::fresh_dir("uwme_cli_tlm", "errors");
  const std::string base = "run --model tlm --quiet --frames 1 --input '" + kDefault.string() + "' --out '" +
                           out.string() + "'";
  const auto vcd = run_uwme_sim(base + " --vcd '" + (out / "w.vcd").string() + "'");
  EXPECT_EQ(vcd.status, 2);
  EXPECT_NE(vcd.err.find("--vcd"), std::string::npos) << vcd.err;
  const auto fault = run_uwme_sim(base + " --set testbench.fault=short_line");
  EXPECT_EQ(fault.status, 2);
  EXPECT_NE(fault.err.find("testbench.fault"), std::string::npos) << fault.err;
}

}  // namespace

// The AB1 and AS1 arrays and several lanes (match.arrays) give the pairs of Yang's one
// array in every view; the RTL's measured cycles per point are table 5.2's (or eq.
// 6.14's), and all three views report the same match_cycles.
std::int64_t column_sum(const fs::path& frames_csv, const std::string& name) {
  const auto cells = uwme::test::read_csv_cells(frames_csv);
  std::size_t c = 0;
  while (c < cells[0].size() && cells[0][c] != name) ++c;
  std::int64_t sum = 0;
  for (std::size_t r = 1; r < cells.size(); ++r) sum += std::stoll(cells[r].at(c));
  return sum;
}

TEST(CliTlm, ArraysAndLanesGiveYangsPairsInEveryViewWithTheirOwnCycles) {
  struct Case {
    const char* array;
    int lanes, n, side;
    const char* extra;
  };
  const Case cases[] = {{"ab1", 1, 15, 29, ""},
                        {"as1", 1, 7, 13, ""},
                        {"yang", 4, 15, 29, ""},
                        {"ab1", 3, 7, 13, ""},
                        {"as1", 8, 7, 13, " --set match.clock_mhz=30"}};
  for (const Case& c : cases) {
    const std::string windows =
        "--frames 3 --set match.corr_window=" + std::to_string(c.n) + " --set match.search_window=" + std::to_string(c.side);
    const std::string name = std::string(c.array) + "_k" + std::to_string(c.lanes) + "_" + std::to_string(c.n);
    SCOPED_TRACE(name);
    // Yang's single array, reference model: the pairs every other run must give.
    const fs::path yang = uwme::test::fresh_dir("uwme_cli_arrays", name + "_yang");
    const auto y = run_uwme_sim("run --quiet --model reference --input '" + kDefault.string() + "' --out '" +
                                yang.string() + "' " + windows + c.extra);
    ASSERT_EQ(y.status, 0) << y.err;
    const std::string options = windows + c.extra + " --set match.array=" + c.array +
                                " --set match.arrays=" + std::to_string(c.lanes);
    const fs::path tlm = expect_tlm_equals_rtl(name, kDefault, options);
    const fs::path rtl = tlm.parent_path() / (name + "_rtl");
    const fs::path ref = uwme::test::fresh_dir("uwme_cli_arrays", name + "_ref");
    const auto r = run_uwme_sim("run --quiet --model reference --input '" + kDefault.string() + "' --out '" +
                                ref.string() + "' " + options);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(uwme::test::read_text(rtl / "pairs.csv"), uwme::test::read_text(yang / "pairs.csv"));
    EXPECT_EQ(uwme::test::read_text(ref / "pairs.csv"), uwme::test::read_text(yang / "pairs.csv"));
    uwme::test::expect_frames_equal_but_timing(ref / "frames.csv", rtl / "frames.csv", kTimingToleranceUs);
    // Cycles per point of one array, counted in the RTL simulation, against the thesis'
    // formulas written out here: eq. 6.14 (Yang, p = 2α) and table 5.2 with p' = p − α.
    const auto report = nlohmann::json::parse(uwme::test::read_text(rtl / "report.json"));
    const std::int64_t a = (c.n - 1) / 2, p = (c.side - 1) / 2, pp = p - a;
    const std::int64_t expect = std::string(c.array) == "yang" ? (2 * a + 1) * (p + 1) * (2 * p + 1 - 2 * a) + 2 * a
                                                               : c.n * (2 * pp + 1) * (2 * pp + c.n);
    EXPECT_EQ(report["stages"]["match"]["cycles_per_point"].get<double>(), static_cast<double>(expect));
    EXPECT_EQ(report["stages"]["match"]["arrays"].get<int>(), c.lanes);
    // Lanes divide the matching time (down to what the window loads allow).
    const std::int64_t lanes_cycles = column_sum(rtl / "frames.csv", "match_cycles");
    const std::int64_t one_array = column_sum(yang / "frames.csv", "match_cycles") * expect /
                                   ((2 * a + 1) * (p + 1) * (2 * p + 1 - 2 * a) + 2 * a);
    if (c.lanes > 1) {
      EXPECT_LT(lanes_cycles, one_array * 2 / (c.lanes + 1));
    } else {
      EXPECT_NEAR(static_cast<double>(lanes_cycles), static_cast<double>(one_array), 0.01 * one_array);
    }
  }
}

// A camera other than PAL (video.lines_per_frame, video.active_lines): 640×480 with 200
// points on two lanes and a 16-bit PCI (2 bytes per clock) keeps up with the 40 ms period
// (docs/rtl_matcher.md, "Lanes") with a host fast enough for the larger image (the CPU
// model scales with it: 24.3 ms at the default 60×, 7.3 ms at 200×), in both SystemC
// views alike; a frame taller than the camera's active window
// is a config error naming the key, in both.
TEST(CliTlm, A640x480CameraAndAFrameTallerThanTheActiveWindow) {
  const std::string camera =
      "--frames 3 --set video.width=640 --set video.height=480 --set video.resize=true "
      "--set video.pixel_clock_mhz=21 --set video.lines_per_frame=1050 --set video.active_lines=480 "
      "--set corner.n_points=200 --set match.arrays=2 --set pci.bytes_per_clock=2 --set host.cpu_speedup=200";
  const fs::path tlm = expect_tlm_equals_rtl("vga", kDefault, camera);
  const auto cells = uwme::test::read_csv_cells(tlm / "frames.csv");
  const int budget_met = uwme::test::csv_column(cells[0], "budget_met");
  ASSERT_GE(budget_met, 0);
  for (std::size_t k = 1; k < cells.size(); ++k)
    EXPECT_EQ(cells[k][static_cast<std::size_t>(budget_met)], "1") << "frame " << k - 1;
  const auto report = nlohmann::json::parse(uwme::test::read_text(tlm / "report.json"));
  EXPECT_FALSE(report["resources"]["model"]["device"]["fits"].get<bool>()) << "more than the EP1S25 holds";
  for (const char* model : {"tlm", "rtl"}) {
    const fs::path out = uwme::test::fresh_dir("uwme_cli_tlm", std::string("tall_") + model);
    const auto r = run_uwme_sim(std::string("run --quiet --frames 1 --model ") + model + " --input '" +
                                kDefault.string() + "' --out '" + out.string() +
                                "' --set video.width=640 --set video.height=480 --set video.resize=true");
    EXPECT_EQ(r.status, 2) << model;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("'video.height'"), std::string::npos) << r.err;
  }
}

// corner.p_format = float: the P register's leading-one normalisation is defined once
// (reference_model/corner_detector.h) and built into the RTL's P stage; the three views
// give the same pairs on the whole shipped sequence, other pairs than the saturating P.
TEST(CliTlm, FloatPFormatGivesOnePairsCsvInEveryView) {
  std::string pairs[3];
  const char* models[3] = {"reference", "rtl", "tlm"};
  for (int i = 0; i < 3; ++i) {
    const fs::path out = uwme::test::fresh_dir("uwme_cli_tlm", std::string("pfloat_") + models[i]);
    const auto r = run_uwme_sim(std::string("run --quiet --model ") + models[i] + " --input '" + kDefault.string() +
                                "' --out '" + out.string() + "' --set corner.p_format=float");
    ASSERT_EQ(r.status, 0) << models[i] << ": " << r.err;
    pairs[i] = uwme::test::read_text(out / "pairs.csv");
    const auto report = nlohmann::json::parse(uwme::test::read_text(out / "report.json"));
    EXPECT_EQ(report["config"]["corner"]["p_format"], "float") << models[i];
  }
  EXPECT_GT(std::count(pairs[0].begin(), pairs[0].end(), '\n'), 1000);
  EXPECT_EQ(pairs[1], pairs[0]) << "rtl vs reference";
  EXPECT_EQ(pairs[2], pairs[0]) << "tlm vs reference";
  const fs::path sat = uwme::test::fresh_dir("uwme_cli_tlm", "pfloat_saturate");
  const auto r = run_uwme_sim("run --quiet --model reference --input '" + kDefault.string() + "' --out '" +
                              sat.string() + "' --set corner.p_format=saturate");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(uwme::test::read_text(sat / "pairs.csv"), pairs[0]) << "the format changes the corners";
}
