// uwme-sim as its users run it: exit status, one-line errors naming the culprit, the
// output files of docs/outputs.md, and end-to-end accuracy against the generator's
// ground truth.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "host_model/homography.h"
#include "stimuli/generator.h"
#include "tests/app/cli_runner.h"

namespace fs = std::filesystem;
using uwme::test::run_uwme_sim;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("uwme_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

int column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

bool one_line(const std::string& s) { return !s.empty() && std::count(s.begin(), s.end(), '\n') == 1; }

// A short generated sequence shared by the tests (written once per process).
const fs::path& sequence_dir() {
  static const fs::path dir = [] {
    const fs::path d = temp_dir("sequence");
    uwme::stimuli::SequenceParams p = uwme::stimuli::scene_defaults("mixed");
    p.frames = 16;
    p.seed = 7;
    uwme::stimuli::write_sequence(uwme::stimuli::generate_sequence(p), p, d);
    return d;
  }();
  return dir;
}

// The same scene without moving objects: every pair that texture rejection keeps lies
// on the seabed, so the plain DLT of the thesis applies.
const fs::path& static_scene_dir() {
  static const fs::path dir = [] {
    const fs::path d = temp_dir("static_scene");
    uwme::stimuli::SequenceParams p = uwme::stimuli::scene_defaults("mixed");
    p.frames = 16;
    p.seed = 7;
    p.moving_objects = 0;
    uwme::stimuli::write_sequence(uwme::stimuli::generate_sequence(p), p, d);
    return d;
  }();
  return dir;
}

// Median over frames 1… of the mean grid error of mHc against gt.csv.
double median_pose_error(const fs::path& sequence, const fs::path& out) {
  const auto gt = uwme::stimuli::read_gt_csv(sequence / "gt.csv");
  const auto frames = read_csv(out / "frames.csv");
  const int m11 = column(frames[0], "m11");
  std::vector<double> errors;
  for (std::size_t i = 2; i < frames.size(); ++i) {  // frame 0 is the identity by definition
    const int k = std::stoi(frames[i][static_cast<std::size_t>(column(frames[0], "frame"))]);
    uwme::host::Homography est, truth;
    for (int e = 0; e < 9; ++e) {
      est(e / 3, e % 3) = std::stod(frames[i][m11 + e]);
      truth(e / 3, e % 3) = gt[k](e / 3, e % 3);
    }
    errors.push_back(uwme::host::mean_corner_error(est, truth, cv::Size(420, 288)));
  }
  std::sort(errors.begin(), errors.end());
  return errors.empty() ? 1e9 : errors[errors.size() / 2];
}

std::string run_args(const fs::path& input, const fs::path& out, const std::string& extra = "") {
  return "run --model reference --quiet --input '" + input.string() + "' --out '" + out.string() + "' " + extra;
}

}  // namespace

TEST(Cli, MissingInputNamesThePath) {
  const auto r = run_uwme_sim(run_args("/nonexistent/frames", temp_dir("missing")));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/frames"), std::string::npos) << r.err;
}

TEST(Cli, EmptyFolderIsAnError) {
  const fs::path empty = temp_dir("empty");
  const auto r = run_uwme_sim(run_args(empty, temp_dir("empty_out")));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find(empty.string()), std::string::npos) << r.err;
}

TEST(Cli, ConfigErrorsExitWithStatus2AndNameTheKey) {
  const fs::path out = temp_dir("bad_config");
  struct Case {
    std::string set, key;
  };
  for (const Case& c : {Case{"match.corr_windw=7", "match.corr_windw"}, Case{"match.corr_window=14", "match.corr_window"},
                        Case{"corner.n_points=0", "corner.n_points"}, Case{"match.clock_mhz=fast", "match.clock_mhz"},
                        Case{"match.search_window=15", "match.search_window"}}) {
    const auto r = run_uwme_sim(run_args(sequence_dir(), out, "--set " + c.set));
    EXPECT_EQ(r.status, 2) << c.set;
    EXPECT_TRUE(one_line(r.err)) << c.set << ": " << r.err;
    EXPECT_NE(r.err.find(c.key), std::string::npos) << c.set << ": " << r.err;
  }
}

TEST(Cli, MalformedYamlNamesFileAndLine) {
  const fs::path dir = temp_dir("yaml");
  const fs::path cfg = dir / "bad.yaml";
  std::ofstream(cfg) << "match:\n  corr_window: 7\n  search_window: [13\n";
  const auto r = run_uwme_sim(run_args(sequence_dir(), dir / "out", "--config '" + cfg.string() + "'"));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:"), std::string::npos) << r.err;
}

TEST(Cli, WrongFrameSizeNamesTheFile) {
  const fs::path dir = temp_dir("wrong_size");
  cv::imwrite((dir / "frame_0000.png").string(), cv::Mat(100, 120, CV_8UC1, cv::Scalar(90)));
  const auto r = run_uwme_sim(run_args(dir, temp_dir("wrong_size_out")));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("frame_0000.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("video.resize"), std::string::npos) << r.err;
  // With resizing it runs.
  const auto ok = run_uwme_sim(run_args(dir, temp_dir("wrong_size_ok"), "--set video.resize=true"));
  EXPECT_EQ(ok.status, 0) << ok.err;
}

TEST(Cli, ReferenceRunWritesTheContractFiles) {
  const fs::path out = temp_dir("run");
  const auto r = run_uwme_sim(run_args(sequence_dir(), out));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto frames = read_csv(out / "frames.csv");
  ASSERT_EQ(frames.size(), 17u);  // header + 16 frames
  const std::vector<std::string> frame_header = {
      "frame", "ref_frame", "ref_source", "corners", "pairs", "kept", "h11", "h12", "h13", "h21", "h22", "h23",
      "h31", "h32", "h33", "m11", "m12", "m13", "m21", "m22", "m23", "m31", "m32", "m33", "corner_cycles",
      "match_cycles", "pci_us", "frame_us", "budget_met", "status", "source",
      "latency_us", "slack_us", "pci_bytes_down", "pci_bytes_up", "texture_cycles", "host_cpu_us", "host_wall_us",
      "anchor_frame", "anchor_shift_px"};
  EXPECT_EQ(frames[0], frame_header);
  for (std::size_t i = 1; i < frames.size(); ++i) EXPECT_EQ(frames[i].size(), frame_header.size()) << i;
  const auto pairs = read_csv(out / "pairs.csv");
  const std::vector<std::string> pair_header = {"frame", "ref_frame", "ref_source", "point", "cx", "cy",
                                                "rx", "ry", "score", "score_fixed", "texture_sim", "kept"};
  ASSERT_FALSE(pairs.empty());
  EXPECT_EQ(pairs[0], pair_header);
  EXPECT_GT(pairs.size(), 15u * 20u);  // a textured seabed gives many pairs per frame
  // Each frame row's pair and kept counts agree with pairs.csv.
  const int c_pairs = column(frame_header, "pairs"), c_kept = column(frame_header, "kept");
  const auto p_frame = static_cast<std::size_t>(column(pair_header, "frame")),
             p_kept = static_cast<std::size_t>(column(pair_header, "kept")),
             p_score = static_cast<std::size_t>(column(pair_header, "score")),
             p_score_fixed = static_cast<std::size_t>(column(pair_header, "score_fixed")),
             f_frame = static_cast<std::size_t>(column(frame_header, "frame"));
  std::map<int, int> n_pairs, n_kept;
  for (std::size_t i = 1; i < pairs.size(); ++i) {
    n_pairs[std::stoi(pairs[i][p_frame])]++;
    n_kept[std::stoi(pairs[i][p_frame])] += std::stoi(pairs[i][p_kept]);
  }
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const int k = std::stoi(frames[i][f_frame]);
    EXPECT_EQ(std::stoi(frames[i][c_pairs]), n_pairs[k]) << "frame " << k;
    EXPECT_EQ(std::stoi(frames[i][c_kept]), n_kept[k]) << "frame " << k;
  }
  // Scores are the PPE integer over 2^20.
  for (std::size_t i = 1; i < pairs.size(); i += 37)
    EXPECT_NEAR(std::stod(pairs[i][p_score]), std::stod(pairs[i][p_score_fixed]) / 1048576.0, 1e-9);

  std::ifstream rin(out / "report.json");
  const nlohmann::json report = nlohmann::json::parse(rin);
  EXPECT_EQ(report["sim"]["model"], "reference");
  EXPECT_EQ(report["sim"]["frames"], 16);
  EXPECT_EQ(report["sim"]["interrupted"], false);
  EXPECT_EQ(report["config"]["match"]["corr_window"], 15);
  EXPECT_EQ(report["stages"]["corner"]["latency_cycles"], 2534);    // eq. 6.13, W = 420
  EXPECT_EQ(report["stages"]["match"]["cycles_per_point"], 3389);  // eq. 6.14, 15×15 in 29×29
  EXPECT_TRUE(report["mosaic"]["offset"].is_array());
  const cv::Mat mosaic = cv::imread((out / "mosaic.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(mosaic.empty());
  EXPECT_GT(mosaic.cols, 420);  // the vehicle moved: the mosaic is larger than a frame
}

TEST(Cli, EndToEndHomographyMatchesGroundTruth) {
  // Texture rejection + the 8-unknown DLT (the thesis' host, configs/thesis.yaml) on a
  // static seabed; and the default host.
  for (const std::string& config : {uwme::test::thesis_config(), std::string()}) {
    SCOPED_TRACE(config);
    const fs::path out = temp_dir(config.empty() ? "accuracy" : "accuracy_thesis");
    const auto r = run_uwme_sim(run_args(static_scene_dir(), out, config));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_LE(median_pose_error(static_scene_dir(), out), 0.5);
  }
}

TEST(Cli, EndToEndTheDefaultHostFollowsTheSeabed) {
  // The default host (a RANSAC consensus, keyframes renewed at 90 % overlap) among fish.
  const fs::path out = temp_dir("accuracy_default");
  const auto r = run_uwme_sim(run_args(sequence_dir(), out));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_LE(median_pose_error(sequence_dir(), out), 0.5);
}

TEST(Cli, EndToEndWithMovingObjectsAndRansac) {
  // Fish are correct correspondences that do not follow the seabed, so texture cannot
  // reject them; OpenCV's RANSAC (host.homography=ransac) can, in the thesis' host too.
  const fs::path out = temp_dir("accuracy_fish");
  const auto r =
      run_uwme_sim(run_args(sequence_dir(), out, uwme::test::thesis_config() + " --set host.homography=ransac"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_LE(median_pose_error(sequence_dir(), out), 0.5);
}

TEST(Cli, QualityAgainstGroundTruthIsRecomputableFromTheOutputs) {
  // quality.csv / report.json "quality" from gt.csv beside the frames: recomputed here
  // from pairs.csv, frames.csv and gt.csv alone (keyframe references: raw images, so the
  // true position of c in the reference of frame j is H_j^-1·H_k·c).
  const fs::path out = temp_dir("quality");
  const auto r = run_uwme_sim(run_args(sequence_dir(), out, "--frames 8 --set host.reference=keyframe"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto gt = uwme::stimuli::read_gt_csv(sequence_dir() / "gt.csv");
  const auto pairs = read_csv(out / "pairs.csv");
  ASSERT_GT(pairs.size(), 100u);
  const int f = column(pairs[0], "frame"), rf = column(pairs[0], "ref_frame"), src = column(pairs[0], "ref_source"),
            cx = column(pairs[0], "cx"), kept_col = column(pairs[0], "kept");
  long long n = 0, right = 0, kept = 0, kept_right = 0;
  for (std::size_t i = 1; i < pairs.size(); ++i) {
    ASSERT_EQ(pairs[i][src], "frame");
    const cv::Matx33d truth = gt[std::stoul(pairs[i][rf])].inv() * gt[std::stoul(pairs[i][f])];
    const cv::Vec3d t = truth * cv::Vec3d(std::stod(pairs[i][cx]), std::stod(pairs[i][cx + 1]), 1.0);
    const double d = std::hypot(t[0] / t[2] - std::stod(pairs[i][cx + 2]), t[1] / t[2] - std::stod(pairs[i][cx + 3]));
    const bool ok = d <= 2.0, keep = pairs[i][kept_col] == "1";
    ++n;
    right += ok;
    kept += keep;
    kept_right += ok && keep;
  }
  std::ifstream in(out / "report.json");
  const auto q = nlohmann::json::parse(in).at("quality").at("ground_truth");
  EXPECT_EQ(q.at("pairs").get<long long>(), n);
  EXPECT_EQ(q.at("right").get<long long>(), right);
  EXPECT_EQ(q.at("kept").get<long long>(), kept);
  EXPECT_EQ(q.at("kept_right").get<long long>(), kept_right);
  EXPECT_DOUBLE_EQ(q.at("precision").get<double>(), double(kept_right) / kept);
  EXPECT_DOUBLE_EQ(q.at("recall").get<double>(), double(kept_right) / right);
  // The drift is the last frame's pose error against its ground truth.
  const auto frames = read_csv(out / "frames.csv");
  const int m11 = column(frames[0], "m11");
  uwme::host::Homography est, truth;
  for (int e = 0; e < 9; ++e) {
    est(e / 3, e % 3) = std::stod(frames.back()[m11 + e]);
    truth(e / 3, e % 3) = gt[std::stoul(frames.back()[0])](e / 3, e % 3);
  }
  EXPECT_NEAR(q.at("drift_px").get<double>(), uwme::host::mean_corner_error(est, truth, cv::Size(420, 288)), 1e-6);
  EXPECT_EQ(read_csv(out / "quality.csv").size(), frames.size() - 1);  // header + frames 1..7
}

TEST(Cli, SiftRatingAgreesWithGroundTruth) {
  // quality.sift rates kept pairs against a SIFT + RANSAC homography: on a generated
  // sequence that estimate must say what the ground truth says about the same pairs.
  const fs::path out = temp_dir("quality_sift");
  const auto r = run_uwme_sim(run_args(sequence_dir(), out, "--frames 5 --set quality.sift=true"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out / "report.json");
  const auto q = nlohmann::json::parse(in).at("quality");
  EXPECT_EQ(q.at("sift").at("frames_unrated").get<int>(), 0);
  EXPECT_EQ(q.at("sift").at("kept_pairs_rated").get<long long>(), q.at("ground_truth").at("kept").get<long long>());
  EXPECT_NEAR(q.at("sift").at("agreement").get<double>(), q.at("ground_truth").at("precision").get<double>(), 0.03);
}

TEST(Cli, VizWritesOverlaysAndTimelinesAndVerboseOneLinePerFrame) {
  const fs::path out = temp_dir("viz");
  const auto r = run_uwme_sim(run_args(sequence_dir(), out, "--frames 3 --viz --verbose"));
  ASSERT_EQ(r.status, 0) << r.err;
  for (int k = 0; k < 3; ++k) {
    const cv::Mat match = cv::imread((out / "viz" / cv::format("match_%04d.png", k)).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(match.empty()) << k;
    EXPECT_EQ(match.cols, 2 * 420);  // twice the frame, a caption bar on top
    EXPECT_EQ(match.rows, 2 * 288 + 22);
    EXPECT_FALSE(cv::imread((out / "viz" / cv::format("timeline_%04d.png", k)).string()).empty()) << k;
  }
  // Frame 1 keeps pairs (pairs.csv), so its overlay has green (kept) vectors.
  const cv::Mat m1 = cv::imread((out / "viz" / "match_0001.png").string(), cv::IMREAD_COLOR);
  int green = 0;
  for (int y = 22; y < m1.rows; ++y)
    for (int x = 0; x < m1.cols; ++x) {
      const cv::Vec3b p = m1.at<cv::Vec3b>(y, x);
      green += p[1] > 150 && p[0] < 100 && p[2] < 100;
    }
  EXPECT_GT(green, 50);
  // --verbose: one line per frame, with the status frames.csv has.
  const auto frames = read_csv(out / "frames.csv");
  std::stringstream err(r.err);
  std::vector<std::string> lines;
  for (std::string l; std::getline(err, l);)
    if (l.rfind("frame ", 0) == 0) lines.push_back(l);
  ASSERT_EQ(lines.size(), 3u) << r.err;
  const int status = column(frames[0], "status");
  for (int k = 0; k < 3; ++k) EXPECT_NE(lines[k].find(", " + frames[k + 1][status] + ","), std::string::npos) << lines[k];
}

TEST(Cli, FramesOptionLimitsTheRun) {
  const fs::path out = temp_dir("frames");
  const auto r = run_uwme_sim(run_args(sequence_dir(), out, "--frames 3"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_csv(out / "frames.csv").size(), 4u);
}

TEST(Cli, SameInputGivesIdenticalPairs) {
  const fs::path a = temp_dir("det_a"), b = temp_dir("det_b");
  ASSERT_EQ(run_uwme_sim(run_args(sequence_dir(), a, "--frames 5")).status, 0);
  ASSERT_EQ(run_uwme_sim(run_args(sequence_dir(), b, "--frames 5")).status, 0);
  EXPECT_EQ(read_csv(a / "pairs.csv"), read_csv(b / "pairs.csv"));
}

TEST(Cli, ColourFramesAreConvertedToGrey) {
  const fs::path dir = temp_dir("colour");
  for (int k = 0; k < 4; ++k) {
    const cv::Mat grey = cv::imread((sequence_dir() / cv::format("frame_%04d.png", k)).string(), cv::IMREAD_GRAYSCALE);
    cv::Mat colour;
    cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
    cv::imwrite((dir / cv::format("frame_%04d.png", k)).string(), colour);
  }
  const fs::path out = temp_dir("colour_out"), ref_out = temp_dir("colour_ref");
  const auto r = run_uwme_sim(run_args(dir, out));
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream rin(out / "report.json");
  EXPECT_EQ(nlohmann::json::parse(rin)["input"]["colour_converted_frames"], 4);
  // Grey → BGR → grey is lossless, so the pairs equal those of the grey frames.
  ASSERT_EQ(run_uwme_sim(run_args(sequence_dir(), ref_out, "--frames 4")).status, 0);
  EXPECT_EQ(read_csv(out / "pairs.csv"), read_csv(ref_out / "pairs.csv"));
}

TEST(Cli, VideoFileInput) {
  const fs::path dir = temp_dir("video");
  const fs::path video = dir / "seq.avi";
  {
    cv::VideoWriter w(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, cv::Size(420, 288), true);
    ASSERT_TRUE(w.isOpened());
    for (int k = 0; k < 6; ++k) {
      cv::Mat grey = cv::imread((sequence_dir() / cv::format("frame_%04d.png", k)).string(), cv::IMREAD_GRAYSCALE);
      cv::Mat colour;
      cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
      w.write(colour);
    }
  }
  const fs::path out = dir / "out";
  const auto r = run_uwme_sim(run_args(video, out));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_csv(out / "frames.csv").size(), 7u);
}

TEST(Cli, StimuliCommandWritesFramesAndGroundTruth) {
  const fs::path out = temp_dir("stimuli");
  const auto r = run_uwme_sim("stimuli --out '" + out.string() + "' --frames 3 --seed 5 --scene sand");
  ASSERT_EQ(r.status, 0) << r.err;
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(fs::exists(out / cv::format("frame_%04d.png", k))) << k;
  const auto gt = uwme::stimuli::read_gt_csv(out / "gt.csv");
  ASSERT_EQ(gt.size(), 3u);
  EXPECT_NEAR(cv::norm(gt[0] - cv::Matx33d::eye()), 0.0, 1e-12);
  const auto bad = run_uwme_sim("stimuli --out '" + out.string() + "' --scene lunar");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("lunar"), std::string::npos) << bad.err;
}

TEST(Cli, UnwritableOutputFolderIsAnError) {
  const fs::path file = temp_dir("blocked") / "a_file";
  std::ofstream(file) << "x";
  const auto r = run_uwme_sim(run_args(sequence_dir(), file / "out"));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
}
