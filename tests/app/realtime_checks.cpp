#include "tests/app/realtime_checks.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "app/schedule.h"
#include "reference_model/drop_reason.h"
#include "tests/app/cli_runner.h"

namespace uwme::test {

namespace fs = std::filesystem;

fs::path pingpong_input(int frames) {
  const fs::path base = fs::temp_directory_path() / fmt::format("realtime_input_{}", ::getpid());
  const fs::path seq = base / "seq150";
  if (!fs::exists(seq / "frame_0149.png")) {
    const CliResult r = run_uwme_sim(fmt::format("stimuli --out {} --frames 150 --seed 1 --scene mixed", seq.string()));
    EXPECT_EQ(r.status, 0) << r.err;
  }
  const fs::path dir = base / fmt::format("pingpong{}", frames);
  if (fs::exists(dir / fmt::format("frame_{:04d}.png", frames - 1))) return dir;
  fs::create_directories(dir);
  int i = 0, step = 1;
  for (int k = 0; k < frames; ++k) {
    fs::create_symlink(seq / fmt::format("frame_{:04d}.png", i), dir / fmt::format("frame_{:04d}.png", k));
    if (i + step < 0 || i + step > 149) step = -step;
    i += step;
  }
  return dir;
}

namespace {
std::vector<std::map<std::string, std::string>> csv_rows(const fs::path& p) {
  const auto cells = read_csv_cells(p);
  std::vector<std::map<std::string, std::string>> rows;
  for (std::size_t r = 1; r < cells.size(); ++r) {
    std::map<std::string, std::string> row;
    // frames.csv's source column is a plain file name here (no commas): cells line up.
    for (std::size_t c = 0; c < cells[0].size() && c < cells[r].size(); ++c) row[cells[0][c]] = cells[r][c];
    rows.push_back(row);
  }
  return rows;
}
bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }
}  // namespace

RealtimeRun run_realtime(const std::string& model, const fs::path& input, int frames, const std::string& extra,
                         const std::string& name) {
  RealtimeRun run;
  run.out = fresh_dir("realtime", name + "_" + model);
  const CliResult r = run_uwme_sim(fmt::format("run --model {} --input {} --frames {} {} --out {} --quiet", model,
                                               input.string(), frames, extra, run.out.string()));
  EXPECT_EQ(r.status, 0) << r.err;
  run.frames = csv_rows(run.out / "frames.csv");
  run.report = nlohmann::json::parse(read_text(run.out / "report.json"));
  for (const auto& row : run.frames) {
    const int k = std::stoi(row.at("frame"));
    if (starts_with(row.at("status"), "dropped")) run.dropped.insert(k);
    else if (row.at("budget_met") == "0") run.missed.insert(k);
  }
  return run;
}

void expect_verdicts_follow_the_schedule(const RealtimeRun& run) {
  const auto schedule = app::read_schedule_csv(run.out / "schedule.csv");
  std::map<std::pair<int, std::string>, std::pair<double, double>> at;
  for (const auto& e : schedule) at[{e.frame, e.stage}] = {e.start_us, e.end_us};
  const double period = run.report["realtime"]["period_us"].get<double>();
  const int lag = run.report["config"]["host"]["decision_lag"].get<int>();
  std::map<std::string, int> reasons;
  const int last = std::stoi(run.frames.back().at("frame"));
  for (const auto& row : run.frames) {
    const int k = std::stoi(row.at("frame"));
    if (starts_with(row.at("status"), "dropped")) {
      EXPECT_EQ(row.at("budget_met"), "0") << "frame " << k;
      EXPECT_TRUE(row.at("slack_us").empty() && row.at("latency_us").empty()) << "frame " << k;
      EXPECT_EQ(at.count({k, "match"}), 0u) << "a dropped frame was matched: frame " << k;
      // "dropped (frame memory still in use (accelerator behind))" → its reason's name.
      const std::string& s = row.at("status");
      const std::string words = s.substr(s.find(" (") + 2, s.size() - s.find(" (") - 3);
      reasons[drop_reason_name(drop_reason_of_text(words))]++;
      continue;
    }
    // docs/timing.md: deadline = frame k's corner list + one period; done = the command
    // for k + 1 on the board (its reference_down's end) and the host's result for k, which
    // a lagging decision (host.decision_lag = L) needs only L periods later.
    const double deadline = at.at({k, "corner"}).second + period;
    const double host_end = at.at({k, "host"}).second;
    double done = host_end - lag * period;
    if (k < last && at.count({k + 1, "reference_down"})) done = std::max(done, at.at({k + 1, "reference_down"}).second);
    const double slack = std::stod(row.at("slack_us")), latency = std::stod(row.at("latency_us"));
    EXPECT_NEAR(slack, deadline - done, 1e-3) << "frame " << k;
    EXPECT_NEAR(latency, host_end - at.at({k, "capture"}).second, 1e-3) << "frame " << k;
    EXPECT_EQ(row.at("budget_met"), deadline - done >= 0 ? "1" : "0") << "frame " << k << " slack " << slack;
  }
  const nlohmann::json& rt = run.report["realtime"];
  EXPECT_EQ(rt["frames_offered"].get<int>(), static_cast<int>(run.frames.size()));
  EXPECT_EQ(rt["frames_dropped"].get<int>(), static_cast<int>(run.dropped.size()));
  EXPECT_EQ(rt["deadline_misses"].get<int>(), static_cast<int>(run.missed.size()));
  EXPECT_EQ(rt["frames_on_time"].get<int>(),
            static_cast<int>(run.frames.size() - run.dropped.size() - run.missed.size()));
  const auto by_reason = rt["dropped_by_reason"].get<std::map<std::string, int>>();
  EXPECT_EQ(by_reason, reasons);
  EXPECT_EQ(run.report["stages"]["frame"]["frames_within_budget"].get<int>(), rt["frames_on_time"].get<int>());
}

}  // namespace uwme::test
