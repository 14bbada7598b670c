// Real time, told truthfully (docs/timing.md, "Deadlines"): through the real executable,
// every verdict the run prints — budget_met, latency_us, slack_us, report.json's
// "realtime" — is what the run's own schedule.csv says; the reference model's recurrence
// of the loop, the TLM and the RTL drop and miss the same frames; a kept reference sends
// only the prediction down.
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "tests/app/cli_runner.h"
#include "tests/app/realtime_checks.h"

namespace {

using uwme::test::RealtimeRun;

// A host too slow for the loop (host.cpu_speedup = 40: 15.3 ms per frame): frames wait
// for their reference longer and longer until a field finds its frame memory still held
// and is dropped, again and again.
TEST(CliRealtime, ASlowHostDropsAndMissesTheSameFramesInEveryView) {
  const auto input = uwme::test::pingpong_input(300);
  std::map<std::string, RealtimeRun> runs;
  for (const std::string& model : uwme::test::built_models()) {
    SCOPED_TRACE(model);
    runs[model] = uwme::test::run_realtime(model, input, 300, "--set host.cpu_speedup=40", "slow");
    const RealtimeRun& run = runs[model];
    ASSERT_EQ(run.frames.size(), 300u);
    uwme::test::expect_verdicts_follow_the_schedule(run);
    EXPECT_GT(run.dropped.size(), 20u) << "the slow host must make the board drop fields";
    EXPECT_GT(run.missed.size(), 100u);
    EXPECT_FALSE(run.report["realtime"]["steady_state"].get<bool>());
  }
  for (const auto& [model, run] : runs) {
    EXPECT_EQ(run.dropped, runs.at("reference").dropped) << model << " drops other frames than the reference model";
    EXPECT_EQ(run.missed, runs.at("reference").missed) << model << " misses other deadlines than the reference model";
  }
}

// The default loop over 200 frames: nothing dropped; a frame is late only when the host
// switches the reference, whose image then goes down whole (3.7 ms instead of the
// prediction's 72 bytes), and by less than that; a kept reference sends 72 bytes.
void expect_default_loop_keeps_up(const RealtimeRun& run, int frames) {
  ASSERT_EQ(run.frames.size(), static_cast<std::size_t>(frames));
  uwme::test::expect_verdicts_follow_the_schedule(run);
  EXPECT_TRUE(run.dropped.empty());
  const long long image = 420 * 288, prediction = 72;  // 9 Q39.24 words (eq. 4.3)
  for (std::size_t i = 2; i < run.frames.size(); ++i) {
    const auto& row = run.frames[i];
    const bool same_reference = row.at("ref_frame") == run.frames[i - 1].at("ref_frame") &&
                                row.at("ref_source") == run.frames[i - 1].at("ref_source");
    EXPECT_EQ(std::stoll(row.at("pci_bytes_down")), same_reference ? prediction : prediction + image) << "frame " << i;
  }
  for (const int k : run.missed) {
    ASSERT_LT(static_cast<std::size_t>(k + 1), run.frames.size()) << "the last frame has no next reference to wait for";
    EXPECT_EQ(std::stoll(run.frames[static_cast<std::size_t>(k + 1)].at("pci_bytes_down")), prediction + image)
        << "frame " << k << " is late without a reference switch after it";
    EXPECT_GT(std::stod(run.frames[static_cast<std::size_t>(k)].at("slack_us")), -3725.0) << "frame " << k;
  }
  const auto& rt = run.report["realtime"];
  EXPECT_DOUBLE_EQ(rt["sustained_fps"].get<double>(), 25.0);
  EXPECT_TRUE(rt["steady_state"].get<bool>());
}

TEST(CliRealtime, TheDefaultLoopKeepsUpAndOnlyReferenceSwitchesAreLate) {
  const auto input = uwme::test::pingpong_input(200);
  std::map<std::string, RealtimeRun> runs;
  for (const std::string& model : uwme::test::built_models()) {
    SCOPED_TRACE(model);
    runs[model] = uwme::test::run_realtime(model, input, 200, "", "default");
    expect_default_loop_keeps_up(runs[model], 200);
    EXPECT_EQ(runs[model].missed, runs.at("reference").missed) << model;
  }
}

}  // namespace
