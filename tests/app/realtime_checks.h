#pragma once
// The real-time verdicts of a run (frames.csv budget_met, latency_us, slack_us, report.json
// "realtime") recomputed from what the simulation did (its schedule.csv), as
// docs/timing.md defines them; and a long input made of a generated sequence played
// forth and back.
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace uwme::test {

struct RealtimeRun {
  std::filesystem::path out;
  std::vector<std::map<std::string, std::string>> frames;  // frames.csv rows by column name
  nlohmann::json report;
  std::set<int> dropped, missed;  // dropped rows; processed rows with budget_met = 0
};

// A folder of `frames` links to a 150-frame generated sequence (scene mixed, seed 1)
// played forth, back and forth; made once per test process.
std::filesystem::path pingpong_input(int frames);

// `uwme-sim run --model MODEL --input INPUT --frames N EXTRA --out ...`; fails the test if
// the program does not exit 0.
RealtimeRun run_realtime(const std::string& model, const std::filesystem::path& input, int frames,
                         const std::string& extra, const std::string& name);

// Every verdict of the run against its schedule.csv and its rows: each dropped row is
// counted by reason, each budget_met = 0 row has a negative slack and each 1 a
// non-negative one, slack and latency are those of the recorded schedule.
void expect_verdicts_follow_the_schedule(const RealtimeRun& run);

}  // namespace uwme::test
