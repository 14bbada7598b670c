// `uwme-sim run --model tlm` against `--model rtl` through the real executable: the
// loosely-timed view must give the RTL's pairs.csv byte for byte and its frames.csv
// column for column — corner_cycles, match_cycles and pci_us are closed forms of the
// RTL's behaviour (exact), frame_us within 1 % (it holds the modelled first window fetch)
// — on generated sequences, on every window configuration of table 6.13, on the small
// video format of table 6.7, and with a host too slow for the board (dropped frames).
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

// The TLM run equals the RTL run (see the top of the file).
void compare(const fs::path& tlm, const fs::path& rtl) {
  EXPECT_EQ(uwme::test::read_text(tlm / "pairs.csv"), uwme::test::read_text(rtl / "pairs.csv"));
  EXPECT_GT(uwme::test::read_lines(rtl / "pairs.csv").size(), 1u);
  const auto tf = uwme::test::csv_without_column(tlm / "frames.csv", "frame_us");
  ASSERT_GT(tf.size(), 2u);
  EXPECT_EQ(tf, uwme::test::csv_without_column(rtl / "frames.csv", "frame_us"));
  const auto tc = uwme::test::read_csv_cells(tlm / "frames.csv"), rc = uwme::test::read_csv_cells(rtl / "frames.csv");
  ASSERT_EQ(tc.size(), rc.size());
  ASSERT_EQ(tc[0][27], "frame_us");
  for (std::size_t k = 1; k < tc.size(); ++k) {
    const double a = std::stod(tc[k][27]), b = std::stod(rc[k][27]);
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
  expect_tlm_equals_rtl("turbid", seq, "--config '" + (fs::path(UWME_SOURCE_DIR) / "configs/quality.yaml").string() + "'");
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
  for (const auto& row : uwme::test::read_csv_cells(tlm / "frames.csv")) {
    if (row.back() == "dropped") ++dropped;
    else if (row.back() == "ok" && dropped > 0) ++ok_after_drop;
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
