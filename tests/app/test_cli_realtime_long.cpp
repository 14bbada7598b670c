// The long twin of test_cli_realtime's default loop (label `long`): 1000 frames at the
// default configuration in every view, the figures of docs/timing.md's "Deadlines".
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "tests/app/cli_runner.h"
#include "tests/app/realtime_checks.h"

namespace {

TEST(CliRealtimeLong, TheDefaultLoopKeepsUpOver1000Frames) {
  const auto input = uwme::test::pingpong_input(1000);
  std::map<std::string, uwme::test::RealtimeRun> runs;
  for (const std::string& model : uwme::test::built_models()) {
    SCOPED_TRACE(model);
    runs[model] = uwme::test::run_realtime(model, input, 1000, "", "default1000");
    const auto& run = runs[model];
    ASSERT_EQ(run.frames.size(), 1000u);
    uwme::test::expect_verdicts_follow_the_schedule(run);
    EXPECT_TRUE(run.dropped.empty());
    EXPECT_DOUBLE_EQ(run.report["realtime"]["sustained_fps"].get<double>(), 25.0);
    EXPECT_TRUE(run.report["realtime"]["steady_state"].get<bool>());
    EXPECT_EQ(run.missed, runs.at("reference").missed) << model;
  }
}

}  // namespace
