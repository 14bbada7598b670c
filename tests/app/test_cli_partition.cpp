// partition.texture = board through the real executable (docs/partitioning.md), on the
// thesis as published (configs/thesis.yaml, whose host does texture rejection): the
// board's texture unit decides what the host's texture rejection decided on the default
// sequence, its clocks are the unit's closed form worked out here from the thesis'
// definitions (docs/texture_unit.md), the pair records carry one more word, the host's
// CPU model loses the outlier rejection of table 6.9 and the loop's turn shortens; what
// the unit cannot take is refused by name.
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/schedule.h"
#include "tests/app/cli_runner.h"
#include "tests/app/realtime_checks.h"

namespace fs = std::filesystem;

namespace {

const fs::path kDefault = fs::path(UWME_SOURCE_DIR) / "stimuli/default";

struct PartitionRun {
  fs::path out;
  std::vector<std::vector<std::string>> frames, pairs;
  nlohmann::json report;
  std::string cell(const std::vector<std::vector<std::string>>& t, std::size_t row, const char* name) const {
    return t[row][static_cast<std::size_t>(uwme::test::csv_column(t[0], name))];
  }
};

PartitionRun run(const std::string& partition) {
  PartitionRun r;
  r.out = uwme::test::fresh_dir("partition", partition);
  const auto c = uwme::test::run_uwme_sim("run --model reference --input " + kDefault.string() + " " +
                                          uwme::test::thesis_config() + " --set partition.texture=" + partition +
                                          " --out " + r.out.string() + " --quiet");
  EXPECT_EQ(c.status, 0) << c.err;
  r.frames = uwme::test::read_csv_cells(r.out / "frames.csv");
  r.pairs = uwme::test::read_csv_cells(r.out / "pairs.csv");
  r.report = nlohmann::json::parse(uwme::test::read_text(r.out / "report.json"));
  return r;
}

TEST(CliPartition, TheBoardsTextureUnitDecidesAsTheHostAndCostsItsClosedForm) {
  const PartitionRun host = run("host"), board = run("board");
  ASSERT_GT(host.pairs.size(), 1000u);
  ASSERT_EQ(host.pairs.size(), board.pairs.size());
  // The decisions: at least 99 % the same (the fixed point's resolution and the rounded
  // prediction can flip a pair at the threshold or the window's margin).
  std::size_t differ = 0;
  for (std::size_t i = 1; i < host.pairs.size(); ++i) {
    ASSERT_EQ(host.cell(host.pairs, i, "point"), board.cell(board.pairs, i, "point"));
    differ += host.cell(host.pairs, i, "kept") != board.cell(board.pairs, i, "kept");
  }
  EXPECT_LE(differ * 100, host.pairs.size() - 1) << differ << " decisions differ";

  // Per frame: the unit's clocks for the default L5S5, m = 25, s = 2, w = 7: a 31×31 F
  // grid + 3 fill clocks per patch, two patches, a 28-bit root pair (169² · (49·64·255)²
  // < 2^55) and an 18-clock divider per pair of the set; the rank pass (set²), the mean's
  // 32 clocks and one decision clock per pair. The set: the pairs the window check kept
  // (texture_sim is not nan).
  std::map<std::string, std::pair<long long, long long>> set_and_pairs;  // frame -> (set, pairs)
  for (std::size_t i = 1; i < board.pairs.size(); ++i) {
    auto& sp = set_and_pairs[board.cell(board.pairs, i, "frame")];
    sp.first += board.cell(board.pairs, i, "texture_sim") != "nan";
    sp.second += 1;
  }
  const long long per_pair = 2 * (31 * 31 + 3) + 28 + 18;
  for (std::size_t k = 1; k < board.frames.size(); ++k) {
    const std::string frame = board.cell(board.frames, k, "frame");
    const long long cycles = std::stoll(board.cell(board.frames, k, "texture_cycles"));
    const long long host_up = std::stoll(host.cell(host.frames, k, "pci_bytes_up"));
    const long long board_up = std::stoll(board.cell(board.frames, k, "pci_bytes_up"));
    const auto it = set_and_pairs.find(frame);
    if (it == set_and_pairs.end()) {  // frame 0: no reference, nothing to decide
      EXPECT_EQ(cycles, 0) << "frame " << frame;
      continue;
    }
    const auto [set, pairs] = it->second;
    EXPECT_EQ(cycles, set * per_pair + set * set + 32 + pairs) << "frame " << frame;
    EXPECT_EQ(board_up - host_up, 4 * pairs) << "frame " << frame << ": one 4-byte word more per pair";
    EXPECT_EQ(std::stoll(host.cell(host.frames, k, "texture_cycles")), 0);
  }
  // The host: table 6.9's 0.06 s motion estimation and 0.21 s mosaic over
  // host.cpu_speedup = 60, without the 0.34 s outlier rejection.
  EXPECT_NEAR(board.report["stages"]["host"]["model"]["us_per_frame"].get<double>(), (0.06 + 0.21) / 60 * 1e6, 1e-6);
  EXPECT_NEAR(host.report["stages"]["host"]["model"]["us_per_frame"].get<double>(),
              (0.34 + 0.06 + 0.21) / 60 * 1e6, 1e-6);
  EXPECT_LT(board.report["realtime"]["latency_us"]["p50"].get<double>(),
            host.report["realtime"]["latency_us"]["p50"].get<double>() - 3000.0);
  EXPECT_EQ(board.report["partition"]["texture"], "board");
  EXPECT_GT(board.report["resources"]["texture_unit"]["le"].get<long long>(), 0);
  EXPECT_EQ(board.report["resources"]["total"]["le"].get<long long>(),
            host.report["resources"]["total"]["le"].get<long long>() +
                board.report["resources"]["texture_unit"]["le"].get<long long>());
  EXPECT_FALSE(host.report["resources"].contains("texture_unit"));
}

// With the unit on the board every verdict still follows the run's own schedule, and the
// schedule shows the unit's stage between the last match result and the pairs going up.
TEST(CliPartition, VerdictsFollowTheScheduleWithTheUnitsStage) {
  const uwme::test::RealtimeRun run =
      uwme::test::run_realtime("reference", kDefault, 30, uwme::test::thesis_config() + " --set partition.texture=board",
                               "texture_board");
  uwme::test::expect_verdicts_follow_the_schedule(run);
  const auto schedule = uwme::app::read_schedule_csv(run.out / "schedule.csv");
  std::map<std::pair<int, std::string>, std::pair<double, double>> at;
  for (const auto& e : schedule) at[{e.frame, e.stage}] = {e.start_us, e.end_us};
  int frames = 0;
  for (const auto& [key, span] : at) {
    if (key.second != "texture") continue;
    ++frames;
    EXPECT_DOUBLE_EQ(span.first, at.at({key.first, "match"}).second) << "frame " << key.first;
    // The pairs go up at the first PCI edge (33 MHz) after the unit's last decision.
    const double up = at.at({key.first, "pairs_up"}).first;
    EXPECT_GE(up, span.second) << "frame " << key.first;
    EXPECT_LT(up - span.second, 1.0 / 33.0 + 1e-6) << "frame " << key.first;
    EXPECT_GT(span.second - span.first, 900.0) << "frame " << key.first << ": ≥ 120 k clocks at 133 MHz";
  }
  EXPECT_EQ(frames, 29);  // every frame after the first is matched
}

TEST(CliPartition, WhatTheUnitCannotTakeIsRefusedByName) {
  const fs::path out = uwme::test::fresh_dir("partition", "refused");
  const std::string base = "run --model reference --input " + kDefault.string() + " --out " + out.string() + " " +
                           uwme::test::thesis_config() + " --quiet --set partition.texture=board ";
  const std::map<std::string, std::string> refused = {
      {"--set host.outlier.combine=sum", "host.outlier.combine"},
      {"--set host.outlier.enabled=false", "partition.texture"},
      {"--set host.outlier.neighbourhood=101 --set host.outlier.subsample=1 --set host.outlier.energy_window=51",
       "host.outlier.neighbourhood"}};
  for (const auto& [args, key] : refused) {
    const auto c = uwme::test::run_uwme_sim(base + args);
    EXPECT_EQ(c.status, 2) << args;
    EXPECT_NE(c.err.find("'" + key + "'"), std::string::npos) << args << ": " << c.err;
  }
}

}  // namespace
