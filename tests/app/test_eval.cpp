// `uwme-sim eval` through the real executable, its figures recomputed here from the
// frames and gt.csv with OpenCV directly (not with the project's criteria, texture or
// homography code):
// - fig. 4.8: SSD, CC, NCC and MNCC right matches with cv::matchTemplate (TM_SQDIFF,
//   TM_CCORR, TM_CCORR_NORMED, TM_CCOEFF_NORMED) on the detected corners;
// - pairs.csv's verdicts from gt.csv; RANSAC's precision and recall with
//   cv::findHomography on those pairs;
// - fig. 4.14 for L5S5 abs_mean (m = 25, s = 2) and the host's ε rule (fig. 4.10) with
//   cv::filter2D / cv::boxFilter and a Pearson correlation written here;
// - table 4.2's vector sizes; bad inputs as exit 2 and one line naming the file.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "reference_model/corner_detector.h"
#include "tests/app/cli_runner.h"

namespace fs = std::filesystem;
using uwme::test::read_csv_cells;
using uwme::test::run_uwme_sim;

namespace {

constexpr int kFrames = 6;
constexpr double kTol = 2.0;  // quality.tolerance_px default
constexpr int kN = 15, kQ = 29;  // match.corr_window, match.search_window defaults

struct Fixture {
  fs::path seq, out;
  std::string err;
  int status = -1;
};

// Two generated scenes, evaluated once for every test.
const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    const fs::path dir = uwme::test::fresh_dir("uwme_eval", "shared");
    x.seq = dir / "seq";
    x.out = dir / "out";
    const auto g = run_uwme_sim("stimuli --out '" + x.seq.string() + "' --frames " + std::to_string(kFrames) +
                                " --seed 3 --scene mixed --scene turbid");
    if (g.status != 0) {
      x.err = g.err;
      return x;
    }
    // The thesis' own setting (configs/thesis.yaml: 34-bit saturating P, its texture rule).
    const auto r = run_uwme_sim("eval --input '" + (x.seq / "mixed").string() + "' --input '" +
                                (x.seq / "turbid").string() + "' --out '" + x.out.string() + "' " +
                                uwme::test::thesis_config());
    x.status = r.status;
    x.err = r.err + r.out;
    return x;
  }();
  return f;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  const std::string& at(const std::vector<std::string>& row, const std::string& name) const {
    return row[static_cast<std::size_t>(col(name))];
  }
  // The row whose columns equal the given values.
  const std::vector<std::string>* find(const std::map<std::string, std::string>& key) const {
    for (const auto& r : rows) {
      bool ok = true;
      for (const auto& [k, v] : key) ok = ok && at(r, k) == v;
      if (ok) return &r;
    }
    return nullptr;
  }
};

Table read_table(const fs::path& p) {
  auto cells = read_csv_cells(p);
  Table t;
  if (cells.empty()) return t;
  t.header = cells.front();
  t.rows.assign(cells.begin() + 1, cells.end());
  return t;
}

std::vector<cv::Matx33d> read_gt(const fs::path& file) {
  std::vector<cv::Matx33d> gt;
  const auto cells = read_csv_cells(file);
  for (std::size_t i = 1; i < cells.size(); ++i) {
    cv::Matx33d h;
    for (int j = 0; j < 9; ++j) h.val[j] = std::stod(cells[i][static_cast<std::size_t>(j + 1)]);
    gt.push_back(h);
  }
  return gt;
}

cv::Mat frame(const fs::path& seq, int k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.png", k);
  return cv::imread((seq / name).string(), cv::IMREAD_GRAYSCALE);
}

// Error of r against the true position of c: H_j⁻¹·H_k·c.
double truth_error(const std::vector<cv::Matx33d>& gt, int k, int j, cv::Point2d c, cv::Point2d r) {
  const cv::Matx33d t = gt[static_cast<std::size_t>(j)].inv() * gt[static_cast<std::size_t>(k)];
  const cv::Vec3d v = t * cv::Vec3d(c.x, c.y, 1.0);
  return std::hypot(v[0] / v[2] - r.x, v[1] / v[2] - r.y);
}

TEST(Eval, WritesTheFourExperiments) {
  const Fixture& f = fixture();
  ASSERT_EQ(f.status, 0) << f.err;
  for (const char* csv : {"criteria.csv", "detectors.csv", "texture.csv", "texture_pairs.csv", "robust.csv",
                          "pairs.csv", "eval.json"})
    EXPECT_TRUE(fs::exists(f.out / csv)) << csv;
  const Table c = read_table(f.out / "criteria.csv");
  for (const char* seq : {"mixed", "turbid", "all"})
    for (const char* crit : {"SAD", "SSD", "CC", "NCC", "MNCC", "MNCC_PPE"}) {
      const auto* r = c.find({{"sequence", seq}, {"criterion", crit}});
      ASSERT_NE(r, nullptr) << seq << " " << crit;
      // Every one of the N = 100 corners of the frames 1..5 is searched (twice for "all").
      const int sequences = std::string(seq) == "all" ? 2 : 1;
      EXPECT_EQ(c.at(*r, "points"), std::to_string(100 * (kFrames - 1) * sequences)) << seq << " " << crit;
    }
  const Table d = read_table(f.out / "detectors.csv");
  EXPECT_NE(d.find({{"sequence", "all"}, {"detector", "tomasi_kanade"}}), nullptr);
  EXPECT_NE(d.find({{"sequence", "all"}, {"detector", "harris_stephens"}}), nullptr);
  const Table r = read_table(f.out / "robust.csv");
  for (const char* m : {"none", "texture", "ransac", "lmeds"}) EXPECT_NE(r.find({{"sequence", "all"}, {"method", m}}), nullptr) << m;

  // Fig. 4.14's grid: 20 operators × 4 neighbourhoods × 3 subsamplings per sequence, with
  // table 4.2's vector sizes: (⌊(m−1)/s⌋ + 1)², nine points for "nine".
  const Table t = read_table(f.out / "texture.csv");
  EXPECT_EQ(t.rows.size(), 3u * 20 * 4 * 3);
  for (const auto& row : t.rows) {
    const int m = std::stoi(t.at(row, "neighbourhood"));
    const std::string s = t.at(row, "subsample");
    const int side = s == "nine" ? 3 : (m - 1) / std::stoi(s) + 1;
    EXPECT_EQ(std::stoi(t.at(row, "vector_size")), side * side) << m << " " << s;
  }
  // Table 4.3: 6 × 6 cells per sequence, diagonal single, below sum, above minimum.
  const Table p = read_table(f.out / "texture_pairs.csv");
  EXPECT_EQ(p.rows.size(), 3u * 36);
  const auto* diag = p.find({{"sequence", "all"}, {"operator1", "L5S5 abs_mean"}, {"operator2", "L5S5 abs_mean"}});
  ASSERT_NE(diag, nullptr);
  EXPECT_EQ(p.at(*diag, "combine"), "single");
  // The diagonal is the single operator of fig. 4.14 at m = 25, s = 2.
  const auto* single = t.find({{"sequence", "all"}, {"mask", "L5S5"}, {"statistic", "abs_mean"},
                               {"neighbourhood", "25"}, {"subsample", "2"}});
  ASSERT_NE(single, nullptr);
  EXPECT_EQ(p.at(*diag, "remaining_right_pct"), t.at(*single, "remaining_right_pct"));

  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0)
    for (const char* png : {"criteria.png", "detectors.png", "texture.png", "texture_pairs.png", "robust.png"}) {
      const cv::Mat img = cv::imread((f.out / png).string());
      EXPECT_FALSE(img.empty()) << png;
    }
}

// Fig. 4.8 recomputed with cv::matchTemplate on the corners of the hardware's detector,
// search window centred on the point, frame k against frame k−1.
TEST(Eval, CriteriaAgreeWithOpenCvMatchTemplate) {
  const Fixture& f = fixture();
  ASSERT_EQ(f.status, 0) << f.err;
  const Table c = read_table(f.out / "criteria.csv");
  for (const char* scene : {"mixed", "turbid"}) {
    const fs::path seq = f.seq / scene;
    const auto gt = read_gt(seq / "gt.csv");
    uwme::CornerParams cp;  // λ = 1000, N = 100, 34-bit saturating P: configs/thesis.yaml
    cp.margin = (kQ - 1) / 2;
    const int p = (kQ - 1) / 2, a = (kN - 1) / 2, reach = p - a;
    const std::vector<std::pair<std::string, int>> methods = {
        {"SSD", cv::TM_SQDIFF}, {"CC", cv::TM_CCORR}, {"NCC", cv::TM_CCORR_NORMED}, {"MNCC", cv::TM_CCOEFF_NORMED}};
    std::map<std::string, int> right;
    for (int k = 1; k < kFrames; ++k) {
      const cv::Mat cur = frame(seq, k), ref = frame(seq, k - 1);
      ASSERT_FALSE(cur.empty());
      for (const auto& corner : uwme::detect_corners(cur, cp)) {
        const cv::Mat templ = cur(cv::Rect(corner.x - a, corner.y - a, kN, kN));
        const cv::Mat area = ref(cv::Rect(corner.x - p, corner.y - p, kQ, kQ));
        for (const auto& [name, method] : methods) {
          cv::Mat res;
          cv::matchTemplate(area, templ, res, method);
          cv::Point lo, hi;
          cv::minMaxLoc(res, nullptr, nullptr, &lo, &hi);
          const cv::Point best = method == cv::TM_SQDIFF ? lo : hi;
          const cv::Point2d r(corner.x - reach + best.x, corner.y - reach + best.y);
          right[name] += truth_error(gt, k, k - 1, cv::Point2d(corner.x, corner.y), r) <= kTol;
        }
      }
    }
    for (const auto& [name, method] : methods) {
      const auto* row = c.find({{"sequence", scene}, {"criterion", name}});
      ASSERT_NE(row, nullptr);
      // matchTemplate works in float: a near-tie may go the other way.
      EXPECT_NEAR(std::stoi(c.at(*row, "right")), right[name], 1) << scene << " " << name;
    }
  }
}

struct PairRow {
  std::string seq;
  int k, j;
  cv::Point c, r;
  bool right;
};

std::vector<PairRow> read_pairs(const fs::path& file) {
  const Table t = read_table(file);
  std::vector<PairRow> out;
  for (const auto& row : t.rows)
    out.push_back({t.at(row, "sequence"), std::stoi(t.at(row, "frame")), std::stoi(t.at(row, "reference")),
                   {std::stoi(t.at(row, "cx")), std::stoi(t.at(row, "cy"))},
                   {std::stoi(t.at(row, "rx")), std::stoi(t.at(row, "ry"))}, t.at(row, "right") == "1"});
  return out;
}

TEST(Eval, PairVerdictsAndRansacRecomputedFromGroundTruth) {
  const Fixture& f = fixture();
  ASSERT_EQ(f.status, 0) << f.err;
  const auto pairs = read_pairs(f.out / "pairs.csv");
  ASSERT_GT(pairs.size(), 100u);
  std::map<std::string, std::vector<cv::Matx33d>> gt;
  for (const char* s : {"mixed", "turbid"}) gt[s] = read_gt(f.seq / s / "gt.csv");
  long long right = 0, kept = 0, kept_right = 0;
  std::map<std::pair<std::string, int>, std::vector<std::size_t>> by_frame;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& q = pairs[i];
    EXPECT_EQ(q.j, q.k - 1);  // consecutive frames
    const bool ok = truth_error(gt[q.seq], q.k, q.j, q.c, q.r) <= kTol;
    EXPECT_EQ(ok, q.right) << q.seq << " frame " << q.k << " (" << q.c.x << "," << q.c.y << ")";
    right += ok;
    by_frame[{q.seq, q.k}].push_back(i);
  }
  for (const auto& [key, idx] : by_frame) {
    std::vector<cv::Point2d> src, dst;
    for (auto i : idx) src.emplace_back(pairs[i].c), dst.emplace_back(pairs[i].r);
    if (src.size() < 4) continue;
    cv::Mat mask;
    const cv::Mat h = cv::findHomography(src, dst, cv::RANSAC, 2.0, mask);  // host.ransac_threshold
    if (h.empty()) continue;
    for (std::size_t n = 0; n < idx.size(); ++n) {
      const bool in = mask.at<unsigned char>(static_cast<int>(n)) != 0;
      kept += in;
      kept_right += in && pairs[idx[n]].right;
    }
  }
  const Table r = read_table(f.out / "robust.csv");
  const auto* row = r.find({{"sequence", "all"}, {"method", "ransac"}});
  ASSERT_NE(row, nullptr);
  EXPECT_EQ(std::stoll(r.at(*row, "right")), right);
  EXPECT_EQ(std::stoll(r.at(*row, "kept")), kept);
  EXPECT_EQ(std::stoll(r.at(*row, "kept_right")), kept_right);
  EXPECT_NEAR(std::stod(r.at(*row, "precision")), double(kept_right) / kept, 1e-4);
  EXPECT_NEAR(std::stod(r.at(*row, "recall")), double(kept_right) / right, 1e-4);
}

// L5S5 as printed in eq. 4.24, the absolute mean over 7×7 (host.outlier.energy_window).
cv::Mat l5s5_abs_mean(const cv::Mat& grey) {
  const cv::Mat k = (cv::Mat_<float>(5, 5) << -1, 0, 2, 0, -1, -4, 0, 8, 0, -4, -6, 0, 12, 0, -6, -4, 0, 8, 0, -4, -1,
                     0, 2, 0, -1);
  cv::Mat g, f, e;
  grey.convertTo(g, CV_32F);
  cv::filter2D(g, f, CV_32F, k, cv::Point(-1, -1), 0, cv::BORDER_REFLECT_101);
  cv::boxFilter(cv::abs(f), e, CV_32F, cv::Size(7, 7), cv::Point(-1, -1), true, cv::BORDER_REFLECT_101);
  return e;
}

// Eq. 4.23 on the 13 × 13 samples of a 25 × 25 neighbourhood taken every 2 pixels.
double similarity(const cv::Mat& e1, cv::Point p1, const cv::Mat& e2, cv::Point p2) {
  std::vector<double> a, b;
  for (int dy = -12; dy <= 12; dy += 2)
    for (int dx = -12; dx <= 12; dx += 2) {
      a.push_back(e1.at<float>(std::clamp(p1.y + dy, 0, e1.rows - 1), std::clamp(p1.x + dx, 0, e1.cols - 1)));
      b.push_back(e2.at<float>(std::clamp(p2.y + dy, 0, e2.rows - 1), std::clamp(p2.x + dx, 0, e2.cols - 1)));
    }
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / a.size();
  const double mb = std::accumulate(b.begin(), b.end(), 0.0) / b.size();
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

TEST(Eval, TextureRejectionRecomputedWithOpenCv) {
  const Fixture& f = fixture();
  ASSERT_EQ(f.status, 0) << f.err;
  const auto pairs = read_pairs(f.out / "pairs.csv");
  std::map<std::pair<std::string, int>, std::vector<std::size_t>> by_frame;
  for (std::size_t i = 0; i < pairs.size(); ++i) by_frame[{pairs[i].seq, pairs[i].k}].push_back(i);
  double pct_sum = 0;
  int rated = 0;
  long long eps_kept = 0, eps_kept_right = 0;
  for (const auto& [key, idx] : by_frame) {
    const fs::path seq = f.seq / key.first;
    const cv::Mat ec = l5s5_abs_mean(frame(seq, key.second)), er = l5s5_abs_mean(frame(seq, key.second - 1));
    std::vector<double> sim;
    for (auto i : idx) sim.push_back(similarity(ec, pairs[i].c, er, pairs[i].r));
    // Thesis 4.4.1: reject everything up to the best-looking wrong pair.
    double worst = -INFINITY;
    int right = 0, wrong = 0, remaining = 0;
    for (std::size_t n = 0; n < idx.size(); ++n) {
      if (pairs[idx[n]].right) ++right;
      else ++wrong, worst = std::max(worst, sim[n]);
    }
    for (std::size_t n = 0; n < idx.size(); ++n) remaining += pairs[idx[n]].right && sim[n] > worst;
    if (right > 0 && wrong > 0) {
      ++rated;
      pct_sum += 100.0 * remaining / right;
    }
    // Fig. 4.10 with ε = 0.1: the mean of the mean similarity and the ε quantile.
    std::vector<double> sorted = sim;
    std::sort(sorted.begin(), sorted.end());
    const double mean = std::accumulate(sorted.begin(), sorted.end(), 0.0) / sorted.size();
    const double pos = 0.1 * (sorted.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(pos), hi = std::min(lo + 1, sorted.size() - 1);
    const double thr = 0.5 * (mean + sorted[lo] + (pos - lo) * (sorted[hi] - sorted[lo]));
    for (std::size_t n = 0; n < idx.size(); ++n)
      if (sim[n] >= thr) ++eps_kept, eps_kept_right += pairs[idx[n]].right;
  }
  ASSERT_GT(rated, 0) << "no frame pair with a wrong pair: the experiment has nothing to show";
  const Table t = read_table(f.out / "texture.csv");
  const auto* row = t.find({{"sequence", "all"}, {"mask", "L5S5"}, {"statistic", "abs_mean"}, {"neighbourhood", "25"},
                            {"subsample", "2"}});
  ASSERT_NE(row, nullptr);
  EXPECT_EQ(std::stoi(t.at(*row, "frame_pairs_rated")), rated);
  EXPECT_NEAR(std::stod(t.at(*row, "remaining_right_pct")), pct_sum / rated, 0.006);
  EXPECT_EQ(std::stoll(t.at(*row, "eps_kept")), eps_kept);
  EXPECT_EQ(std::stoll(t.at(*row, "eps_kept_right")), eps_kept_right);
  // The host's configured operator is L5S5 abs_mean at m = 25, s = 2: robust.csv's
  // texture row keeps the same pairs.
  const Table r = read_table(f.out / "robust.csv");
  const auto* tex = r.find({{"sequence", "all"}, {"method", "texture"}});
  ASSERT_NE(tex, nullptr);
  EXPECT_EQ(std::stoll(r.at(*tex, "kept")), eps_kept);
  EXPECT_EQ(std::stoll(r.at(*tex, "kept_right")), eps_kept_right);
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < s.size()) {
    const auto end = s.find('\n', start);
    out.push_back(s.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

// Thesis 4.4.2's own setting, 25×25 correlation in 61×61 search windows (the software
// model's 128-bit PPE), beside the hardware's 15×15 / 29×29: eval.windows runs both into
// their folders; each folder is what a plain run with the match.* keys writes; the 25/61
// MNCC counts are recomputed with cv::matchTemplate(TM_CCOEFF_NORMED).
TEST(Eval, ThesisWindows25In61BesideTheHardwareSetting) {
  const Fixture& f = fixture();
  ASSERT_EQ(f.status, 0) << f.err;
  const fs::path dir = uwme::test::fresh_dir("uwme_eval", "windows");
  const fs::path seq = f.seq / "mixed";
  constexpr int kPoints = 40, kPairs = 2;  // a few seconds
  const std::string common = "--input '" + seq.string() + "' --frames " + std::to_string(kPairs + 1) +
                             " --set corner.n_points=" + std::to_string(kPoints) + " " + uwme::test::thesis_config();
  const auto both = run_uwme_sim("eval " + common + " --out '" + (dir / "both").string() +
                                 "' --set eval.windows=15/29,25/61");
  ASSERT_EQ(both.status, 0) << both.err << both.out;
  const auto wide = run_uwme_sim("eval " + common + " --out '" + (dir / "wide").string() +
                                 "' --set match.corr_window=25 --set match.search_window=61");
  ASSERT_EQ(wide.status, 0) << wide.err;
  const auto hw = run_uwme_sim("eval " + common + " --out '" + (dir / "hw").string() + "'");
  ASSERT_EQ(hw.status, 0) << hw.err;
  for (const char* file : {"criteria.csv", "detectors.csv", "pairs.csv", "texture_pairs.csv"}) {
    EXPECT_EQ(uwme::test::read_text(dir / "both" / "n25_q61" / file), uwme::test::read_text(dir / "wide" / file))
        << file;
    EXPECT_EQ(uwme::test::read_text(dir / "both" / "n15_q29" / file), uwme::test::read_text(dir / "hw" / file))
        << file;
  }
  const Table w = read_table(dir / "both" / "windows.csv");
  ASSERT_EQ(w.rows.size(), 2u);
  EXPECT_EQ(w.at(w.rows[0], "folder"), "n15_q29");
  EXPECT_EQ(w.at(w.rows[1], "folder"), "n25_q61");
  EXPECT_EQ(w.at(w.rows[1], "corr_window"), "25");
  EXPECT_EQ(w.at(w.rows[1], "search_window"), "61");

  // fig. 4.8's MNCC at 25/61 with OpenCV: the corners with margin p = 30, the argmax of
  // matchTemplate over the 37×37 candidates, right within 2 px of the truth.
  const Table c = read_table(dir / "wide" / "criteria.csv");
  const auto gt = read_gt(seq / "gt.csv");
  constexpr int n = 25, q = 61, p = (q - 1) / 2, a = (n - 1) / 2, reach = p - a;
  uwme::CornerParams cp;
  cp.n_points = kPoints;
  cp.margin = p;
  int right = 0, points = 0;
  for (int k = 1; k <= kPairs; ++k) {
    const cv::Mat cur = frame(seq, k), ref = frame(seq, k - 1);
    for (const auto& corner : uwme::detect_corners(cur, cp)) {
      cv::Mat res;
      cv::matchTemplate(ref(cv::Rect(corner.x - p, corner.y - p, q, q)), cur(cv::Rect(corner.x - a, corner.y - a, n, n)),
                        res, cv::TM_CCOEFF_NORMED);
      ASSERT_EQ(res.rows, 2 * reach + 1);
      cv::Point hi;
      cv::minMaxLoc(res, nullptr, nullptr, nullptr, &hi);
      const cv::Point2d r(corner.x - reach + hi.x, corner.y - reach + hi.y);
      right += truth_error(gt, k, k - 1, cv::Point2d(corner.x, corner.y), r) <= kTol;
      ++points;
    }
  }
  for (const char* name : {"MNCC", "MNCC_PPE"}) {
    const auto* row = c.find({{"sequence", "mixed"}, {"criterion", name}});
    ASSERT_NE(row, nullptr) << name;
    EXPECT_EQ(std::stoi(c.at(*row, "points")), points) << name;
    EXPECT_NEAR(std::stoi(c.at(*row, "right")), right, 1) << name;  // float near-ties
  }
  EXPECT_GT(points, kPairs * kPoints / 2);
}

TEST(Eval, BadInputIsExitTwoAndOneLineNamingTheFile) {
  const Fixture& f = fixture();
  ASSERT_EQ(f.status, 0) << f.err;
  const fs::path dir = uwme::test::fresh_dir("uwme_eval", "bad");
  // A missing folder.
  const fs::path missing = dir / "no_such_sequence";
  auto r = run_uwme_sim("eval --input '" + missing.string() + "' --out '" + (dir / "o1").string() + "'");
  EXPECT_EQ(r.status, 2);
  ASSERT_EQ(lines_of(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find(missing.string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o1" / "criteria.csv"));

  // Frames without gt.csv, after a good sequence: nothing is written.
  const fs::path bare = dir / "bare";
  fs::create_directories(bare);
  for (const char* n : {"frame_0000.png", "frame_0001.png"}) fs::copy_file(f.seq / "mixed" / n, bare / n);
  r = run_uwme_sim("eval --input '" + (f.seq / "mixed").string() + "' --input '" + bare.string() + "' --out '" +
                   (dir / "o2").string() + "'");
  EXPECT_EQ(r.status, 2);
  ASSERT_EQ(lines_of(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find((bare / "gt.csv").string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o2" / "criteria.csv"));

  // A gt.csv with fewer poses than frames.
  std::ofstream(bare / "gt.csv") << "frame,h11,h12,h13,h21,h22,h23,h31,h32,h33\n0,1,0,0,0,1,0,0,0,1\n";
  r = run_uwme_sim("eval --input '" + bare.string() + "' --out '" + (dir / "o3").string() + "'");
  EXPECT_EQ(r.status, 2);
  ASSERT_EQ(lines_of(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find((bare / "gt.csv").string()), std::string::npos) << r.err;
}

}  // namespace
