// Real time, told truthfully (docs/timing.md, "Deadlines"): through the real executable,
// every verdict the run prints — budget_met, latency_us, slack_us, report.json's
// "realtime" — is what the run's own schedule.csv says; the reference model's recurrence
// of the loop, the TLM and the RTL drop and miss the same frames; a kept reference sends
// only the prediction down.
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "app/schedule.h"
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
    runs[model] = uwme::test::run_realtime(model, input, 300, uwme::test::thesis_config() + " --set host.cpu_speedup=40", "slow");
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

// The host one frame behind (host.decision_lag = 1, with the constant-velocity prediction
// that two frames of motion need): frame k+1's command goes down as soon as frame k's
// results are in host RAM, decided from frame k−1, so the host's 10.2 ms overlap the next
// frame's matching. The loop turn is then matching + image up + command down: 30 ms even
// with the whole reference image in every command (host.keep_reference = false, the worst
// case), so only frame 1 is late — frame 2's command is decided without lag, after the
// host's work on frame 1: 22.6 + 3.7 + 10.2 + 3.7 > 40 ms. Without the lag, the same
// loop is late on almost every frame. Every view schedules it alike and gives the same
// pairs and poses.
TEST(CliRealtime, AHostOneFrameBehindMeetsEveryDeadline) {
  const auto input = uwme::test::pingpong_input(200);
  const std::string image_every_frame =
      uwme::test::thesis_config() + " --set host.predict_velocity=true --set host.keep_reference=false";
  std::map<std::string, RealtimeRun> runs;
  for (const std::string& model : uwme::test::built_models()) {
    SCOPED_TRACE(model);
    runs[model] = uwme::test::run_realtime(model, input, 200, image_every_frame + " --set host.decision_lag=1", "lag1");
    const RealtimeRun& run = runs[model];
    ASSERT_EQ(run.frames.size(), 200u);
    uwme::test::expect_verdicts_follow_the_schedule(run);
    EXPECT_TRUE(run.dropped.empty());
    EXPECT_EQ(run.missed, std::set<int>{1});
    EXPECT_TRUE(run.report["realtime"]["steady_state"].get<bool>());
    // From frame 3 on the command leaves before the host's work on the frame before ends;
    // frames 1 and 2 are decided as without lag (from frames 0 and 1).
    const auto schedule = uwme::app::read_schedule_csv(run.out / "schedule.csv");
    std::map<std::pair<int, std::string>, std::pair<double, double>> at;
    for (const auto& e : schedule) at[{e.frame, e.stage}] = {e.start_us, e.end_us};
    int overlapped = 0;
    for (int k = 0; k < 199; ++k) {
      const double down = at.at({k + 1, "reference_down"}).first, host_end = at.at({k, "host"}).second;
      if (k <= 1) {
        EXPECT_GE(down, host_end) << "frame " << k + 1 << "'s command before the host decided it";
      }
      if (k >= 2) {
        overlapped += at.at({k + 1, "reference_down"}).second < host_end;
        EXPECT_LT(down, at.at({k, "host"}).first + 1.0) << "frame " << k + 1 << "'s command waited for the host";
      }
    }
    EXPECT_EQ(overlapped, 197) << "a command with the image (3.7 ms) is on the board before the host's 10.2 ms end";
  }
  for (const auto& [model, run] : runs) {
    if (model == "reference") continue;
    SCOPED_TRACE(model);
    const RealtimeRun& ref = runs.at("reference");
    uwme::test::expect_frames_equal_but_timing(ref.out / "frames.csv", run.out / "frames.csv", 50.0);
    EXPECT_EQ(uwme::test::read_text(run.out / "pairs.csv"), uwme::test::read_text(ref.out / "pairs.csv"));
  }
  const RealtimeRun lag0 = uwme::test::run_realtime("reference", input, 200, image_every_frame, "lag0");
  EXPECT_GT(lag0.missed.size(), 150u);
}

// A host too slow for the loop without lag (15.3 ms per frame) keeps up with it: its
// work overlaps the board's next frame. The views agree on every drop and miss.
TEST(CliRealtime, ASlowHostOneFrameBehindKeepsUpInEveryView) {
  const auto input = uwme::test::pingpong_input(300);
  std::map<std::string, RealtimeRun> runs;
  for (const std::string& model : uwme::test::built_models()) {
    SCOPED_TRACE(model);
    runs[model] = uwme::test::run_realtime(
        model, input, 300,
        uwme::test::thesis_config() + " --set host.cpu_speedup=40 --set host.decision_lag=1 --set host.predict_velocity=true",
        "slow_lag1");
    const RealtimeRun& run = runs[model];
    ASSERT_EQ(run.frames.size(), 300u);
    uwme::test::expect_verdicts_follow_the_schedule(run);
    EXPECT_TRUE(run.dropped.empty());
    // Only frame 1: frame 2's command is decided without lag, after the host's 15.3 ms
    // on frame 1, and so comes 1.6 ms late.
    EXPECT_EQ(run.missed, std::set<int>{1});
    EXPECT_DOUBLE_EQ(run.report["realtime"]["sustained_fps"].get<double>(), 25.0);
  }
  for (const auto& [model, run] : runs) EXPECT_EQ(run.missed, runs.at("reference").missed) << model;
}

}  // namespace
