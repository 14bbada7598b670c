// Video-timing faults (testbench.fault, docs/design.md#video-timing-faults;
// pal_source.h) through `uwme-sim run --model rtl`: the faulted field is dropped with the fault named in report.json, the
// run goes on, and every other frame is what the same sequence gives without the
// broken frame. The independent check: a run without fault of the input folder with
// that frame removed (frames after it renumbered one lower). The host never uses a
// dropped frame as a reference, so frames.csv (all columns but the elapsed times, which
// hold SDRAM refresh phases and the runs' own schedules) and pairs.csv must be equal once
// the frame numbers are mapped.
#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/cli_runner.h"

namespace fs = std::filesystem;
using uwme::test::run_uwme_sim;

namespace {

constexpr int kFrames = 6;
constexpr int kFaultFrame = 2;
const fs::path kDefault = fs::path(UWME_SOURCE_DIR) / "stimuli/default";

std::string frame_name(int k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.png", k);
  return name;
}

// Index of `column` in a CSV header (-1: none).
int column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

// Rows of a CSV without frame_us and without the rows of frame `skip`; frame and
// ref_frame above `skip` renumbered one lower (skip = -1: as written).
std::vector<std::vector<std::string>> mapped_rows(const fs::path& csv, int skip) {
  auto cells = uwme::test::read_csv_cells(csv);
  EXPECT_FALSE(cells.empty()) << csv;
  if (cells.empty()) return {};
  const std::vector<std::string> header = cells[0];
  const int frame = column(header, "frame"), ref = column(header, "ref_frame");
  EXPECT_EQ(frame, 0);
  EXPECT_GE(ref, 0);
  std::vector<std::vector<std::string>> out;
  for (std::size_t r = 1; r < cells.size(); ++r) {
    std::vector<std::string> row = cells[r];
    const int k = std::stoi(row[static_cast<std::size_t>(frame)]);
    if (k == skip) continue;
    auto renumber = [skip](std::string& cell) {
      const int v = std::stoi(cell);
      if (skip >= 0 && v > skip) cell = std::to_string(v - 1);
    };
    renumber(row[static_cast<std::size_t>(frame)]);
    renumber(row[static_cast<std::size_t>(ref)]);
    // Without the elapsed times (frame_us, latency_us, slack_us: the runs' schedules differ).
    std::vector<std::string> kept;
    for (std::size_t c = 0; c < row.size(); ++c) {
      const auto& timed = uwme::test::timed_frame_columns();
      if (std::find(timed.begin(), timed.end(), header[c]) == timed.end()) kept.push_back(row[c]);
    }
    out.push_back(kept);
  }
  return out;
}

class CliFaults : public ::testing::Test {
 protected:
  // The sequence without the fault frame, run without fault once per configuration.
  static fs::path removed_run(const std::string& name, const std::string& args) {
    static std::map<std::string, fs::path> runs;
    if (const auto it = runs.find(args); it != runs.end()) return it->second;
    const fs::path in = uwme::test::fresh_dir("uwme_cli_faults", "removed_in");
    if (fs::is_empty(in))
      for (int k = 0; k < kFrames; ++k)
        if (k != kFaultFrame) fs::copy_file(kDefault / frame_name(k), in / frame_name(k));  // a gap in the numbers
    const fs::path out = uwme::test::fresh_dir("uwme_cli_faults", "removed_" + name);
    const auto r = run_uwme_sim("run --model rtl --quiet --input '" + in.string() + "' --out '" + out.string() + "'" +
                                args);
    EXPECT_EQ(r.status, 0) << r.err;
    return runs[args] = out;
  }

  void expect_dropped_and_rest_exact(const std::string& fault, const std::string& reason, const std::string& name = "",
                                     const std::string& args = "") {
    const fs::path removed = removed_run(name, args);
    const fs::path out = uwme::test::fresh_dir("uwme_cli_faults", fault + name);
    const auto r = run_uwme_sim("run --model rtl --quiet --frames " + std::to_string(kFrames) + " --input '" +
                                kDefault.string() + "' --out '" + out.string() + "' --set testbench.fault=" + fault +
                                " --set testbench.fault_frame=" + std::to_string(kFaultFrame) + args);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;  // an injected fault is expected: no warnings

    const auto cells = uwme::test::read_csv_cells(out / "frames.csv");
    ASSERT_EQ(cells.size(), static_cast<std::size_t>(kFrames + 1));
    const int status = column(cells[0], "status"), pairs = column(cells[0], "pairs");
    ASSERT_GE(status, 0);
    for (int k = 0; k < kFrames; ++k) {
      const auto& row = cells[static_cast<std::size_t>(k + 1)];
      SCOPED_TRACE("frame " + std::to_string(k));
      // The status' first word (notes such as "(resized)" may follow).
      const std::string& st = row[static_cast<std::size_t>(status)];
      EXPECT_EQ(st.substr(0, st.find(' ')), k == kFaultFrame ? "dropped" : k == 0 ? "initial" : "ok");
      if (k == kFaultFrame) {
        EXPECT_EQ(row[static_cast<std::size_t>(pairs)], "0");
        // The reason in frames.csv too, before the input's notes ("; resized").
        const std::string expect = "dropped (video timing (" + reason + ")";
        EXPECT_EQ(st.substr(0, expect.size()), expect);
      }
    }
    const nlohmann::json report = nlohmann::json::parse(uwme::test::read_text(out / "report.json"));
    ASSERT_TRUE(report.contains("dropped")) << report.dump();
    ASSERT_EQ(report["dropped"].size(), 1u) << report["dropped"].dump();
    EXPECT_EQ(report["dropped"][0]["frame"], kFaultFrame);
    EXPECT_EQ(report["dropped"][0]["reason"], "video timing (" + reason + ")");

    EXPECT_EQ(mapped_rows(out / "frames.csv", kFaultFrame), mapped_rows(removed / "frames.csv", -1));
    const auto faulted_pairs = mapped_rows(out / "pairs.csv", kFaultFrame);
    EXPECT_EQ(faulted_pairs, mapped_rows(removed / "pairs.csv", -1));
    EXPECT_GT(faulted_pairs.size(), 100u);  // frames after the fault were matched
  }
};

// Row R of the faults is H / 2 = 144 (pal_source.h, fault_row default).
TEST_F(CliFaults, MissingHsync) { expect_dropped_and_rest_exact("missing_hsync", "missing hsync before row 144"); }
TEST_F(CliFaults, ShortLine) { expect_dropped_and_rest_exact("short_line", "short line at row 144"); }
TEST_F(CliFaults, VsyncGlitch) { expect_dropped_and_rest_exact("vsync_glitch", "vsync glitch at row 144"); }
// The extra line follows the last active row, 287: with N = 100 it comes during the
// read-out (the list is held back); with N = 40 after it (a late status word: the frame
// is processed, then reported dropped).
TEST_F(CliFaults, ExtraLine) { expect_dropped_and_rest_exact("extra_line", "extra line after row 287"); }
TEST_F(CliFaults, ExtraLineAfterTheList) {
  expect_dropped_and_rest_exact("extra_line", "extra line after row 287", "n40", " --set corner.n_points=40");
}
// 210×144 @ 4 MHz: rows every other line, the extra line two lines after the last row.
TEST_F(CliFaults, SmallFormatMissingHsyncAndExtraLine) {
  const std::string small =
      " --set video.width=210 --set video.height=144 --set video.pixel_clock_mhz=4 --set video.resize=true";
  expect_dropped_and_rest_exact("missing_hsync", "missing hsync before row 72", "small", small);
  expect_dropped_and_rest_exact("extra_line", "extra line after row 143", "small", small);
}

// The host's watchdog (testbench.watchdog_frames) in either view: a controlled hang,
// matching at fc = 3 MHz, where 100 points take 100 × 3389 clocks (eq. 6.14) = 113 ms,
// longer than 1.5 frame periods (60 ms). Frame 0 has no reference and finishes; frame 1
// is still in the matcher when the watchdog ends the run: one line naming the block,
// exit status 2, frame 0's rows and report.json on disk.
TEST(CliWatchdog, AHangEndsTheRunWithTheBlockThatHoldsTheFrameInEitherView) {
  for (const std::string model : {"rtl", "tlm"}) {
    SCOPED_TRACE(model);
    const fs::path out = uwme::test::fresh_dir("uwme_cli_faults", "watchdog_" + model);
    const auto r = run_uwme_sim("run --model " + model + " --quiet --frames 3 --input '" + kDefault.string() +
                                "' --out '" + out.string() +
                                "' --set match.clock_mhz=3 --set testbench.watchdog_frames=1.5");
    EXPECT_EQ(r.status, 2) << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;  // one line
    EXPECT_NE(r.err.find("frame 1 stuck in tb.accelerator.matcher ("), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(" of 100 points started, no last result"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("no frame finished in 60 ms"), std::string::npos) << r.err;
    const auto cells = uwme::test::read_csv_cells(out / "frames.csv");
    ASSERT_EQ(cells.size(), 2u);  // the header and frame 0
    EXPECT_EQ(cells[1].at(static_cast<std::size_t>(column(cells[0], "frame"))), "0");
    const nlohmann::json report = nlohmann::json::parse(uwme::test::read_text(out / "report.json"));
    ASSERT_TRUE(report.contains("error")) << report.dump();
    EXPECT_NE(report["error"].get<std::string>().find("tb.accelerator.matcher"), std::string::npos);
  }
}

}  // namespace
