// The long-run check of docs/quality.md (label `long`): 1000-frame generated sequences,
// one travelling and one revisiting its start (mixed, seed 7), run by the TLM model with
// the default configuration. No frame may be lost for lack of pairs after the first 10,
// the drift must stay within 2 % of the path, and the revisiting run must close its loop
// where it comes back over frame 0, its pose error falling after the closure. Every figure is recomputed from frames.csv, gt.csv
// and sequence.yaml (pose error and path as docs/quality.md defines them); the program's
// own figures (report.json, quality.csv) are checked against the recomputation.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "stimuli/generator.h"
#include "tests/app/cli_runner.h"

namespace {

namespace fs = std::filesystem;
namespace st = uwme::stimuli;
using uwme::test::csv_column;
using uwme::test::read_csv_cells;

constexpr int kFrames = 1000;
constexpr int kSettleFrames = 10;     // frames 0..9 are allowed a status other than ok
constexpr double kDriftTarget = 2.0;  // % of the path
constexpr int kReanchorWindow = 50;   // frames after the loop closure in which to re-anchor
constexpr int kLoopGap = 100;         // an anchor this much older closes a loop (host.reanchor_gap)
constexpr double kReanchorFloorPx = 2.0;

// The sequence, kept under the build tree across test runs (generating 1000 frames costs
// more than running them): made again when its gt.csv is missing or no longer the
// generator's ground truth for these parameters (a change of the rendering alone is not
// seen: remove the folder).
fs::path long_sequence(const std::string& trajectory) {
  st::SequenceParams p = st::scene_defaults("mixed");
  p.seed = 7;
  p.frames = kFrames;
  p.trajectory = trajectory;
  const fs::path dir = fs::path(UWME_LONG_RUNS_CACHE) / trajectory;
  bool fresh = fs::exists(dir / fmt::format("frame_{:04d}.png", kFrames - 1)) && fs::exists(dir / "gt.csv");
  if (fresh) {
    try {
      fresh = st::read_gt_csv(dir / "gt.csv") == st::ground_truth(p);
    } catch (const std::exception&) {
      fresh = false;
    }
  }
  if (!fresh) {
    const auto r = uwme::test::run_uwme_sim(fmt::format(
        "stimuli --out '{}' --scene mixed --seed 7 --frames {} --set trajectory={}", dir.string(), kFrames, trajectory));
    EXPECT_EQ(r.status, 0) << r.err;
  }
  return dir;
}

cv::Point2d project(const cv::Matx33d& h, double x, double y) {
  const cv::Vec3d v = h * cv::Vec3d(x, y, 1.0);
  return {v[0] / v[2], v[1] / v[2]};
}

// docs/quality.md: the mean distance between the two mappings over a 5×5 grid of the image.
double pose_error(const cv::Matx33d& estimate, const cv::Matx33d& truth, int width, int height) {
  double sum = 0;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) {
      const double x = i * (width - 1) / 4.0, y = j * (height - 1) / 4.0;
      const cv::Point2d d = project(estimate, x, y) - project(truth, x, y);
      sum += std::hypot(d.x, d.y);
    }
  return sum / 25;
}

double cell(const std::vector<std::string>& row, int c) {
  const auto i = static_cast<std::size_t>(c);
  return c >= 0 && i < row.size() && !row[i].empty() ? std::stod(row[i]) : std::nan("");
}

std::string status_word(const std::string& status) { return status.substr(0, status.find(" (")); }

struct LongRun {
  std::string name;
  int width = 0, height = 0, revisit_frame = -1;
  std::vector<int> frame;                // frames.csv rows
  std::vector<std::string> status;
  std::vector<int> anchor;               // frames.csv anchor_frame (−1: none)
  std::vector<double> error;             // recomputed pose error per row (NaN: no estimate)
  std::map<int, double> reported_error;  // quality.csv pose_error_px by frame
  double path = 0;                       // true path of the image centre to the last row's frame
  nlohmann::json report;
};

// A run's figures from its sequence folder `seq` and its output folder `out`.
LongRun read_long(const std::string& name, const fs::path& seq, const fs::path& out) {
  LongRun run;
  run.name = name;
  for (const std::string& line : uwme::test::read_lines(seq / "sequence.yaml")) {
    const auto value = [&](const char* key) { return std::stoi(line.substr(std::string(key).size())); };
    if (line.rfind("width:", 0) == 0) run.width = value("width:");
    if (line.rfind("height:", 0) == 0) run.height = value("height:");
    if (line.rfind("revisit_frame:", 0) == 0) run.revisit_frame = value("revisit_frame:");
  }
  std::vector<cv::Matx33d> gt;
  const auto gt_cells = read_csv_cells(seq / "gt.csv");
  for (std::size_t i = 1; i < gt_cells.size(); ++i) {
    cv::Matx33d h;
    for (int e = 0; e < 9; ++e) h(e / 3, e % 3) = std::stod(gt_cells[i].at(1 + e));
    gt.push_back(h);
  }

  const auto frames = read_csv_cells(out / "frames.csv");
  if (frames.empty()) return run;
  const int f = csv_column(frames[0], "frame"), s = csv_column(frames[0], "status"), m11 = csv_column(frames[0], "m11");
  const int a = csv_column(frames[0], "anchor_frame");
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const int k = std::stoi(frames[i].at(f));
    cv::Matx33d m;
    for (int e = 0; e < 9; ++e) m(e / 3, e % 3) = cell(frames[i], m11 + e);
    run.frame.push_back(k);
    run.status.push_back(frames[i].at(s));
    run.anchor.push_back(a >= 0 ? std::stoi(frames[i].at(static_cast<std::size_t>(a))) : -1);
    const bool rated = static_cast<std::size_t>(k) < gt.size() && std::isfinite(m(2, 2));
    run.error.push_back(rated ? pose_error(m, gt[k], run.width, run.height) : std::nan(""));
  }
  const cv::Point2d centre((run.width - 1) / 2.0, (run.height - 1) / 2.0);
  for (int k = 1; !run.frame.empty() && k <= run.frame.back() && static_cast<std::size_t>(k) < gt.size(); ++k) {
    const cv::Point2d d = project(gt[k], centre.x, centre.y) - project(gt[k - 1], centre.x, centre.y);
    run.path += std::hypot(d.x, d.y);
  }

  const auto quality = read_csv_cells(out / "quality.csv");
  if (!quality.empty()) {
    const int qf = csv_column(quality[0], "frame"), qe = csv_column(quality[0], "pose_error_px");
    for (std::size_t i = 1; i < quality.size(); ++i) run.reported_error[std::stoi(quality[i].at(qf))] = cell(quality[i], qe);
  }
  run.report = nlohmann::json::parse(uwme::test::read_text(out / "report.json"), nullptr, false);
  return run;
}

LongRun run_long(const std::string& trajectory) {
  const fs::path seq = long_sequence(trajectory);
  const fs::path out = uwme::test::fresh_dir("long_runs", trajectory);
  const auto r = uwme::test::run_uwme_sim(
      fmt::format("run --model tlm --quiet --input '{}' --out '{}'", seq.string(), out.string()));
  EXPECT_EQ(r.status, 0) << r.err;
  return read_long(trajectory, seq, out);
}

void expect_complete(const LongRun& run) {
  ASSERT_EQ(run.frame.size(), static_cast<std::size_t>(kFrames)) << run.name;
  ASSERT_GT(run.width, 0);
  ASSERT_GT(run.height, 0);
  ASSERT_TRUE(std::isfinite(run.error.back())) << run.name << ": the last frame has no estimate";
  ASSERT_TRUE(run.report.is_object() && run.report.contains("quality") &&
              run.report.at("quality").contains("ground_truth"))
      << run.name << ": report.json has no quality.ground_truth";
}

void expect_no_frame_lost(const LongRun& run) {
  std::map<std::string, int> bad, all;
  std::size_t first = run.frame.size();
  for (std::size_t i = 0; i < run.frame.size(); ++i) {
    ++all[status_word(run.status[i])];
    if (run.frame[i] < kSettleFrames || status_word(run.status[i]) == "ok") continue;
    if (first == run.frame.size()) first = i;
    ++bad[status_word(run.status[i])];
  }
  const auto list = [](const std::map<std::string, int>& counts) {
    std::string s;
    for (const auto& [word, n] : counts) s += fmt::format("{}{} {}", s.empty() ? "" : ", ", word, n);
    return s;
  };
  std::printf("[ figures  ] %s: %zu frames; statuses %s\n", run.name.c_str(), run.frame.size(), list(all).c_str());
  if (!bad.empty())
    ADD_FAILURE() << run.name << ": frame " << run.frame[first] << " is '" << run.status[first]
                  << "', not ok; frames from " << kSettleFrames << " on not ok: " << list(bad);
}

void expect_drift_within_target(const LongRun& run) {
  const double drift = run.error.back(), percent = 100.0 * drift / run.path;
  std::printf("[ figures  ] %s: drift %.2f px at frame %d, path %.1f px: %.2f %% (target <= %.0f %%)\n",
              run.name.c_str(), drift, run.frame.back(), run.path, percent, kDriftTarget);
  EXPECT_LE(percent, kDriftTarget) << fmt::format("{}: drift {:.2f} px at frame {} of a {:.1f} px path = {:.2f} %",
                                                  run.name, drift, run.frame.back(), run.path, percent);
  // The program's own figures against the recomputation.
  const auto& g = run.report.at("quality").at("ground_truth");
  EXPECT_EQ(g.value("last_frame", -1), run.frame.back());
  EXPECT_NEAR(g.value("drift_px", 0.0), drift, 1e-3 * drift) << run.name << ": report.json drift_px";
  EXPECT_NEAR(g.value("path_px", 0.0), run.path, 1e-3 * run.path) << run.name << ": report.json path_px";
  EXPECT_NEAR(g.value("drift_percent_of_path", 0.0), percent, 1e-3 * percent)
      << run.name << ": report.json drift_percent_of_path";
  double worst = 0;
  int worst_frame = -1;
  for (std::size_t i = 0; i < run.frame.size(); ++i) {
    const auto it = run.reported_error.find(run.frame[i]);
    if (it == run.reported_error.end() || !std::isfinite(run.error[i])) continue;
    const double rel = std::abs(it->second - run.error[i]) / std::max(run.error[i], 1e-3);
    if (rel > worst) {
      worst = rel;
      worst_frame = run.frame[i];
    }
  }
  EXPECT_LE(worst, 1e-3) << run.name << ": quality.csv pose_error_px of frame " << worst_frame
                         << " differs from the recomputation by " << worst << " relative";
}

// The camera comes back over frame 0's pose at revisit_frame: the host must close the
// loop there — a frame re-acquired against an anchor at least 100 frames older
// (frames.csv anchor_frame), between 100 frames before revisit_frame and 50 after — and
// within the next 50 frames the pose error (from gt.csv, not from the program's word)
// must fall to half what it was at that frame (or to 2 px).
void expect_reanchors(const LongRun& run) {
  const int r = run.revisit_frame;
  ASSERT_GT(r, 0) << "sequence.yaml has no revisit_frame";
  ASSERT_LT(r + kReanchorWindow, kFrames);
  ASSERT_EQ(run.frame[r], r);  // one row per frame, none dropped from frames.csv
  int c = -1;
  for (int k = 0; k < kFrames && c < 0; ++k)
    if (run.anchor[k] >= 0 && k - run.anchor[k] >= kLoopGap) c = k;
  ASSERT_GE(c, 0) << run.name << ": no frame was re-acquired against an anchor " << kLoopGap << " or more frames old";
  EXPECT_GE(c, r - kLoopGap) << run.name << ": the loop closed at frame " << c << ", long before revisit_frame " << r;
  EXPECT_LT(c, r + kReanchorWindow) << run.name << ": the loop closed at frame " << c << ", long after " << r;
  const double before = run.error[c];
  double low = std::nan("");
  int low_frame = -1;
  for (int k = c + 1; k <= c + kReanchorWindow && k < kFrames; ++k) {
    if (std::isnan(run.error[k])) continue;
    if (low_frame < 0 || run.error[k] < low) {
      low = run.error[k];
      low_frame = k;
    }
  }
  const double bound = std::max(kReanchorFloorPx, 0.5 * before);
  std::printf("[ figures  ] %s: loop closed at frame %d against anchor %d (revisit_frame %d): pose error %.2f px "
              "there, smallest in frames %d..%d %.2f px at frame %d, %.2f px at frame %d\n",
              run.name.c_str(), c, run.anchor[c], r, before, c + 1, c + kReanchorWindow, low, low_frame,
              run.error.back(), run.frame.back());
  EXPECT_LE(low, bound) << fmt::format(
      "{}: no re-anchoring: pose error {:.2f} px at frame {} (the loop closure), the smallest in frames {}..{} "
      "{:.2f} px at frame {}, more than max({} px, half of it) = {:.2f} px",
      run.name, before, c, c + 1, c + kReanchorWindow, low, low_frame, kReanchorFloorPx, bound);
}

TEST(CliLongRuns, TravelKeepsItsPairsAndDriftsAtMost2PercentOfThePath) {
  const LongRun run = run_long("travel");
  expect_complete(run);
  if (HasFatalFailure()) return;
  expect_no_frame_lost(run);
  expect_drift_within_target(run);
}

TEST(CliLongRuns, RevisitKeepsItsPairsDriftsAtMost2PercentAndReanchorsOverItsStart) {
  const LongRun run = run_long("revisit");
  expect_complete(run);
  if (HasFatalFailure()) return;
  expect_no_frame_lost(run);
  expect_drift_within_target(run);
  expect_reanchors(run);
}

// Recovery: 15 frames of a 60-frame sequence hidden by a cloud of silt (flat grey: no
// corners) while the camera moves on. Through the cloud the pose goes on at constant
// velocity; after it the old reference is 70 px behind, a few pairs agree on a wrong
// motion, and the host must find the frame again against an anchor (frames.csv
// anchor_frame) — the drift stays within 2 % of the path, against several times that
// without anchors (host.reanchor=false).
TEST(CliLongRuns, AFrameAfterACloudOfSiltIsFoundAgainstAnAnchor) {
  const fs::path seq = uwme::test::fresh_dir("long_runs", "silt");
  auto r = uwme::test::run_uwme_sim(fmt::format("stimuli --out '{}' --scene mixed --seed 1 --frames 60", seq.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  constexpr int kFirst = 30, kLast = 44;
  for (int k = kFirst; k <= kLast; ++k) {
    const fs::path f = seq / fmt::format("frame_{:04d}.png", k);
    const cv::Mat size = cv::imread(f.string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(size.empty()) << f;
    ASSERT_TRUE(cv::imwrite(f.string(), cv::Mat(size.size(), CV_8UC1, cv::Scalar(110))));
  }
  std::map<bool, double> drift;
  for (const bool anchors : {true, false}) {
    const fs::path out = uwme::test::fresh_dir("long_runs", anchors ? "silt_anchors" : "silt_chain");
    r = uwme::test::run_uwme_sim(fmt::format("run --model tlm --quiet --input '{}' --out '{}' --set host.reanchor={}",
                                             seq.string(), out.string(), anchors));
    ASSERT_EQ(r.status, 0) << r.err;
    const LongRun run = read_long(anchors ? "silt, anchors" : "silt, chain", seq, out);
    ASSERT_EQ(run.frame.size(), 60u);
    drift[anchors] = 100.0 * run.error.back() / run.path;
    for (int k = kFirst; k <= kLast; ++k) EXPECT_EQ(status_word(run.status[k]), "few_pairs") << k;
    int found = -1;
    for (int k = kLast + 1; k < 60 && found < 0; ++k)
      if (run.anchor[k] >= 0) found = k;
    std::printf("[ figures  ] %s: pose error %.2f px at frame %d (the cloud's last), %.2f px at the end: drift %.2f %%; "
                "found again at frame %d\n",
                run.name.c_str(), run.error[kLast], kLast, run.error.back(), drift[anchors], found);
    if (anchors) {
      // frames.csv's contract holds on the found frame too: h11..h33 map it to the
      // reference it was matched against (ref_frame's pose), not to the anchor.
      if (found >= 0) {
        const auto cells = read_csv_cells(out / "frames.csv");
        const int f = csv_column(cells[0], "ref_frame"), h11 = csv_column(cells[0], "h11"),
                  m11 = csv_column(cells[0], "m11");
        const auto matrix = [&](int row, int first) {
          cv::Matx33d m;
          for (int e = 0; e < 9; ++e) m(e / 3, e % 3) = cell(cells[static_cast<std::size_t>(row + 1)], first + e);
          return m;
        };
        const int ref = std::stoi(cells[static_cast<std::size_t>(found + 1)].at(static_cast<std::size_t>(f)));
        cv::Matx33d expected = matrix(ref, m11).inv() * matrix(found, m11);
        expected *= 1.0 / expected(2, 2);
        EXPECT_LT(cv::norm(expected - matrix(found, h11), cv::NORM_INF), 1e-6) << "frame " << found << " against " << ref;
      }
      EXPECT_GE(found, kLast + 1);
      EXPECT_LE(found, kLast + 3) << "the first frames after the cloud";
      if (found >= 0) {
        EXPECT_LT(run.error[found], 0.5 * run.error[kLast]) << "found where it is";
      }
    } else {
      EXPECT_EQ(found, -1);
    }
  }
  EXPECT_LE(drift[true], kDriftTarget);
  EXPECT_GT(drift[false], 2.0 * drift[true]) << "the anchors made no difference: the test shows nothing";
}

}  // namespace
