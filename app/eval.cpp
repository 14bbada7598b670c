// `uwme-sim eval`: the thesis' chapter-4 experiments (figs. 4.7, 4.8, 4.14, tables 4.2,
// 4.3, texture vs RANSAC/LMedS) on sequences with ground truth. See app/eval.h and
// docs/experiments.md for how each is set up.
#include "app/eval.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "app/frame_decoder.h"
#include "app/input.h"
#include "app/outputs.h"
#include "app/params.h"
#include "app/plot_script.h"
#include "app/quality.h"
#include "app/run.h"
#include "host_model/homography.h"
#include "host_model/texture.h"
#include "reference_model/criteria.h"
#include "reference_model/harris.h"
#include "reference_model/prefilter.h"

namespace uwme::app {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// ---------------------------------------------------------------------------------
// Inputs

struct Sequence {
  std::string name;
  fs::path dir;
  std::vector<cv::Mat> frames;        // 8-bit grey, as `run` reads them
  std::vector<cv::Matx33d> gt;        // H_k: frame k -> frame-0 pixels
  std::vector<cv::Mat> objects;       // fish masks (empty Mat: none), for pairs.csv
};

Sequence load_sequence(const fs::path& dir, const Config& cfg, long long max_frames) {
  Sequence s;
  s.dir = dir;
  s.name = dir.filename().empty() ? dir.parent_path().filename().string() : dir.filename().string();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(fmt::format("{}: {}", dir.string(),
                                 fs::exists(dir, ec) ? "not a folder (eval needs a folder of frames with gt.csv)"
                                                     : "no such folder"));
  const fs::path gt_file = QualityMeter::ground_truth_file(dir);
  if (!fs::exists(gt_file, ec))
    throw InputError(fmt::format("{}: not found (eval needs ground truth; `uwme-sim stimuli` writes it)",
                                 gt_file.string()));
  try {
    s.gt = QualityMeter::ground_truth_of(dir);
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
  const cv::Size size(cfg.get_i("video.width"), cfg.get_i("video.height"));
  FrameSource source(dir, size, cfg.get_bool("video.resize"));
  while (max_frames == 0 || static_cast<long long>(s.frames.size()) < max_frames) {
    auto f = source.next();
    if (!f) break;
    s.frames.push_back(*f);
  }
  if (s.frames.size() < 2)
    throw InputError(fmt::format("{}: {} frame(s); eval compares consecutive frames and needs at least two",
                                 dir.string(), s.frames.size()));
  if (s.gt.size() < s.frames.size())
    throw InputError(fmt::format("{}: {} poses for {} frames", gt_file.string(), s.gt.size(), s.frames.size()));
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    const fs::path mask = dir / "objects" / fmt::format("objects_{:04d}.png", k);
    cv::Mat m;
    if (fs::exists(mask, ec)) {
      // Input like the frames, decoded in uwme-frame-decoder like them.
      try {
        m = FrameDecoder::shared().read_image(mask).image;
      } catch (const DecoderError& e) {
        throw InputError(fmt::format("{}: cannot read the object mask ({})", mask.string(), e.what()));
      }
      // The generator writes 8-bit grey masks; a colour one is made grey, another depth ignored.
      if (m.type() == CV_8UC3 || m.type() == CV_8UC4)
        cv::cvtColor(m, m, m.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
      if (m.type() != CV_8UC1) m.release();
    }
    s.objects.push_back(m.size() == s.frames[k].size() ? m : cv::Mat());
  }
  return s;
}

host::Homography to_eigen(const cv::Matx33d& m) { return host::from_cv(cv::Mat(m)); }

// True motion from current frame k to reference frame j: H_j⁻¹·H_k.
host::Homography truth_of(const Sequence& s, int k, int j) {
  return host::normalised(to_eigen(s.gt[static_cast<std::size_t>(j)]).inverse() *
                          to_eigen(s.gt[static_cast<std::size_t>(k)]));
}

double error_px(const host::Homography& t, cv::Point c, cv::Point r) {
  return (host::project(t, Eigen::Vector2d(c.x, c.y)) - Eigen::Vector2d(r.x, r.y)).norm();
}

// ---------------------------------------------------------------------------------
// Accumulators: per sequence, summed into "all".

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double pct(double a, double b) { return b > 0 ? 100.0 * a / b : std::numeric_limits<double>::quiet_NaN(); }

struct CriterionStats {
  long long frame_pairs = 0, points = 0, reachable = 0, right = 0;
  void add(const CriterionStats& o) {
    frame_pairs += o.frame_pairs, points += o.points, reachable += o.reachable, right += o.right;
  }
};

struct DetectorStats {
  long long frame_pairs = 0, corners = 0, repeat_base = 0, repeated = 0, matched = 0, right = 0;
  void add(const DetectorStats& o) {
    frame_pairs += o.frame_pairs, corners += o.corners, repeat_base += o.repeat_base, repeated += o.repeated,
        matched += o.matched, right += o.right;
  }
};

// The oracle threshold of thesis 4.4.1 (highest similarity of a wrong pair), and the
// ε threshold of fig. 4.10 as the host applies it.
struct TextureStats {
  long long frame_pairs = 0, rated = 0, right = 0, wrong = 0, remaining = 0;
  double pct_sum = 0;  // Σ over rated frame pairs of 100·remaining/right
  long long eps_kept = 0, eps_kept_right = 0;
  void add(const TextureStats& o) {
    frame_pairs += o.frame_pairs, rated += o.rated, right += o.right, wrong += o.wrong, remaining += o.remaining,
        pct_sum += o.pct_sum, eps_kept += o.eps_kept, eps_kept_right += o.eps_kept_right;
  }
  double mean_pct() const { return rated > 0 ? pct_sum / rated : std::numeric_limits<double>::quiet_NaN(); }
};

struct RobustStats {
  long long frame_pairs = 0, pairs = 0, right = 0, kept = 0, kept_right = 0, failures = 0, estimated = 0;
  double ms = 0, pose_error_sum = 0;
  void add(const RobustStats& o) {
    frame_pairs += o.frame_pairs, pairs += o.pairs, right += o.right, kept += o.kept, kept_right += o.kept_right,
        failures += o.failures, estimated += o.estimated, ms += o.ms, pose_error_sum += o.pose_error_sum;
  }
};

// Fig. 4.8's criteria, NCC (eq. 4.14) beside them, and the accelerator's own MNCC.
constexpr std::array<Criterion, 5> kCriteria = {Criterion::SAD, Criterion::SSD, Criterion::CC, Criterion::NCC,
                                                Criterion::MNCC};
constexpr int kPpe = static_cast<int>(kCriteria.size());  // index of "MNCC_PPE"
const char* criterion_label(int i) { return i == kPpe ? "MNCC_PPE" : criterion_name(kCriteria[static_cast<std::size_t>(i)]); }

// The 20 operators of fig. 4.14: five masks (eq. 4.24) × four statistics.
constexpr std::array<host::LawsMask, 5> kMasks = {host::LawsMask::L3L3, host::LawsMask::E3E3, host::LawsMask::L5S5,
                                                  host::LawsMask::E5S5, host::LawsMask::E5L5};
constexpr std::array<host::TextureStatistic, 4> kStats = {host::TextureStatistic::AbsMean,
                                                          host::TextureStatistic::StdDev,
                                                          host::TextureStatistic::PosMean,
                                                          host::TextureStatistic::NegMean};
constexpr int kOperators = static_cast<int>(kMasks.size() * kStats.size());
host::TextureOperator operator_of(int i) {
  return {kMasks[static_cast<std::size_t>(i) / kStats.size()], kStats[static_cast<std::size_t>(i) % kStats.size()]};
}
int operator_index(host::LawsMask m, host::TextureStatistic s) {
  int i = 0;
  while (operator_of(i).mask != m || operator_of(i).statistic != s) ++i;
  return i;
}
// Table 4.2's neighbourhoods and subsamplings (0 = nine points).
constexpr std::array<int, 4> kNeighbourhoods = {11, 15, 19, 25};
constexpr std::array<int, 3> kSubsamples = {1, 2, 0};
// The six operators of table 4.3, in its order, at m = 25, s = 2.
const std::array<int, 6>& table43_operators() {
  using M = host::LawsMask;
  using S = host::TextureStatistic;
  static const std::array<int, 6> ops = {
      operator_index(M::L5S5, S::AbsMean), operator_index(M::E3E3, S::AbsMean), operator_index(M::E3E3, S::PosMean),
      operator_index(M::L5S5, S::NegMean), operator_index(M::L5S5, S::PosMean), operator_index(M::E5S5, S::NegMean)};
  return ops;
}
constexpr int kTable43M = 25, kTable43S = 2;
const char* kCombos[3] = {"single", "sum", "min"};

constexpr std::array<const char*, 4> kMethods = {"none", "texture", "ransac", "lmeds"};

struct SequenceResult {
  std::string name;
  int frames = 0;
  std::array<CriterionStats, kCriteria.size() + 1> criteria{};
  std::array<DetectorStats, 2> detectors{};  // 0 Tomasi–Kanade, 1 Harris–Stephens
  // [operator][m][s]
  std::vector<TextureStats> texture = std::vector<TextureStats>(kOperators * kNeighbourhoods.size() * kSubsamples.size());
  // [i][j][combo] over table 4.3's six operators
  std::vector<TextureStats> pairs = std::vector<TextureStats>(6 * 6 * 3);
  std::array<RobustStats, kMethods.size()> robust{};
  double seconds = 0;
  void add(const SequenceResult& o) {
    frames += o.frames;
    for (std::size_t i = 0; i < criteria.size(); ++i) criteria[i].add(o.criteria[i]);
    for (std::size_t i = 0; i < detectors.size(); ++i) detectors[i].add(o.detectors[i]);
    for (std::size_t i = 0; i < texture.size(); ++i) texture[i].add(o.texture[i]);
    for (std::size_t i = 0; i < pairs.size(); ++i) pairs[i].add(o.pairs[i]);
    for (std::size_t i = 0; i < robust.size(); ++i) robust[i].add(o.robust[i]);
    seconds += o.seconds;
  }
};
std::size_t texture_index(int op, std::size_t mi, std::size_t si) {
  return (static_cast<std::size_t>(op) * kNeighbourhoods.size() + mi) * kSubsamples.size() + si;
}
std::size_t pair_index(int i, int j, int combo) { return (static_cast<std::size_t>(i) * 6 + j) * 3 + combo; }

// One row of pairs.csv per MNCC pair of experiments 3 and 4.
struct EvalPair {
  cv::Point c, r;
  double mncc = 0, error = 0;
  bool right = false, on_object = false;
};

// Thesis 4.4.1's measure for one frame pair: the threshold is the highest similarity
// of a wrong pair, every pair at or below it is rejected; the figure is the share of
// the right pairs above it. Frame pairs without a right or a wrong pair are not rated
// (nothing to separate).
void rate_texture(const std::vector<double>& sim, const std::vector<bool>& kept_eps, const std::vector<EvalPair>& p,
                  TextureStats& t) {
  ++t.frame_pairs;
  double worst = -std::numeric_limits<double>::infinity();
  long long right = 0, wrong = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i].right) ++right;
    else {
      ++wrong;
      worst = std::max(worst, sim[i]);
    }
    if (kept_eps[i]) {
      ++t.eps_kept;
      t.eps_kept_right += p[i].right;
    }
  }
  t.right += right;
  t.wrong += wrong;
  if (right == 0 || wrong == 0) return;
  long long remaining = 0;
  for (std::size_t i = 0; i < p.size(); ++i) remaining += p[i].right && sim[i] > worst;
  ++t.rated;
  t.remaining += remaining;
  t.pct_sum += pct(static_cast<double>(remaining), static_cast<double>(right));
}

// Repeatability (Schmid et al.): corners of frame k−1 whose true position in frame k
// has a corner of frame k within the tolerance, over the smaller of the two corner
// counts in the part of the scene both frames can detect in.
void rate_repeatability(const std::vector<cv::Point>& prev, const std::vector<cv::Point>& cur,
                        const host::Homography& prev_to_cur, int margin, cv::Size size, double tol,
                        DetectorStats& d) {
  const auto inside = [&](const Eigen::Vector2d& q) {
    return q.x() >= margin && q.y() >= margin && q.x() <= size.width - 1 - margin && q.y() <= size.height - 1 - margin;
  };
  const host::Homography cur_to_prev = prev_to_cur.inverse();
  long long n_prev = 0, n_cur = 0, repeated = 0;
  for (const auto& c : cur) n_cur += inside(host::project(cur_to_prev, Eigen::Vector2d(c.x, c.y)));
  for (const auto& p : prev) {
    const Eigen::Vector2d q = host::project(prev_to_cur, Eigen::Vector2d(p.x, p.y));
    if (!inside(q)) continue;
    ++n_prev;
    for (const auto& c : cur)
      if ((q - Eigen::Vector2d(c.x, c.y)).norm() <= tol) {
        ++repeated;
        break;
      }
  }
  d.repeat_base += std::min(n_prev, n_cur);
  d.repeated += repeated;
}

// ---------------------------------------------------------------------------------
// The experiments, one function each, on one frame pair (k−1 reference, k current).

// What every experiment reads from the configuration, once per sequence.
struct Setup {
  AcceleratorParams ap;
  host::TextureParams host_texture;
  double tol = 0, min_score = 0, ransac_px = 0;
  int n = 0, q = 0;      // correlation and search windows
  int p = 0, reach = 0;  // search half-width; how far a match can be from the centre
  int margin = 0;        // the detector's margin
  cv::Size size;
};

Setup setup_of(const Config& cfg, cv::Size size) {
  Setup u;
  u.ap = accelerator_params(cfg);
  u.host_texture = host_params(cfg).texture;
  u.tol = cfg.get_double("quality.tolerance_px");
  u.min_score = cfg.get_double("match.min_score");
  u.ransac_px = cfg.get_double("host.ransac_threshold");
  u.n = u.ap.match.corr_window, u.q = u.ap.match.search_window;
  u.p = search_half(u.ap.match), u.reach = u.p - corr_half(u.ap.match);
  u.margin = effective_corner_margin(u.ap.corner);
  u.size = size;
  return u;
}

// What one frame shows every experiment: its corners by both detectors and its 20
// texture energy maps (fig. 4.14's operators).
struct FrameFeatures {
  std::vector<cv::Point> tk, hs;  // Tomasi–Kanade (the hardware's), Harris–Stephens
  std::vector<cv::Mat> energy;    // [operator]
};

FrameFeatures features_of(const cv::Mat& img, const Setup& u) {
  FrameFeatures f;
  for (const Corner& c : detect_corners(img, u.ap.corner)) f.tk.emplace_back(c.x, c.y);
  for (const HarrisCorner& c : detect_harris(img, u.ap.corner.n_points, u.margin)) f.hs.emplace_back(c.x, c.y);
  f.energy.resize(kOperators);
  for (int i = 0; i < kOperators; ++i)
    f.energy[static_cast<std::size_t>(i)] = host::texture_energy(img, operator_of(i), u.host_texture.energy_window);
  return f;
}

// One frame pair: frame k (current, Ic) against frame k−1 (reference, Ir).
struct FramePair {
  const Sequence& s;
  std::size_t k;
  const cv::Mat& mc;        // matching images (prefiltered when the accelerator is)
  const cv::Mat& mr;
  const FrameFeatures& fc;  // current
  const FrameFeatures& fr;  // reference
  host::Homography truth;   // current -> reference
};

// Fig. 4.8: every criterion (eq. 4.11–4.18, and the PPE's fixed-point MNCC) on the
// Tomasi–Kanade points. Returns the MNCC pairs (eq. 4.18) the accelerator would send
// (score ≥ match.min_score), which experiments 3 and 4 start from.
std::vector<EvalPair> compare_criteria(const Setup& u, const FramePair& f,
                                       std::array<CriterionStats, kCriteria.size() + 1>& stats) {
  for (auto& c : stats) ++c.frame_pairs;
  std::vector<EvalPair> pairs;
  for (const cv::Point& c : f.fc.tk) {
    const cv::Point centre = clamp_search_centre(c, u.p, u.size.width, u.size.height);
    const Eigen::Vector2d t = host::project(f.truth, Eigen::Vector2d(c.x, c.y));
    const bool reachable =
        std::abs(t.x() - centre.x) <= u.reach + u.tol && std::abs(t.y() - centre.y) <= u.reach + u.tol;
    for (std::size_t i = 0; i <= kCriteria.size(); ++i) {
      CriterionStats& st = stats[i];
      ++st.points;
      st.reachable += reachable;
      cv::Point r;
      bool found = false;
      double value = 0;
      if (static_cast<int>(i) == kPpe) {
        const MatchResult m = match_point(f.mc, f.mr, c, centre, u.ap.match);
        found = m.found, r = {m.rx, m.ry};
      } else {
        const CriterionMatch m = criterion_search(kCriteria[i], f.mc, c, f.mr, centre, u.n, u.q);
        found = m.found, r = {m.rx, m.ry}, value = m.value;
      }
      if (!found) continue;
      const double e = error_px(f.truth, c, r);
      st.right += e <= u.tol;
      if (i < kCriteria.size() && kCriteria[i] == Criterion::MNCC && value >= u.min_score) {
        EvalPair ep;
        ep.c = c, ep.r = r, ep.mncc = value, ep.error = e, ep.right = e <= u.tol;
        const cv::Mat& obj = f.s.objects[f.k];
        ep.on_object = !obj.empty() && obj.at<std::uint8_t>(c.y, c.x) != 0;
        pairs.push_back(ep);
      }
    }
  }
  return pairs;
}

// pairs.csv's rows of one frame pair.
void append_pairs_csv(const FramePair& f, const std::vector<EvalPair>& pairs, std::string& csv) {
  const int kc = static_cast<int>(f.k), kr = kc - 1;
  for (const auto& ep : pairs)
    csv += fmt::format("{},{},{},{},{},{},{},{:.6f},{:.3f},{:d},{:d}\n", f.s.name, kc, kr, ep.c.x, ep.c.y, ep.r.x,
                       ep.r.y, ep.mncc, ep.error, ep.right, ep.on_object);
}

// Fig. 4.7: modified Tomasi–Kanade vs Harris–Stephens, repeatability and right MNCC
// matches of each detector's points.
void compare_detectors(const Setup& u, const FramePair& f, std::array<DetectorStats, 2>& stats) {
  const host::Homography prev_to_cur = f.truth.inverse();
  const std::array<const std::vector<cv::Point>*, 2> now = {&f.fc.tk, &f.fc.hs}, before = {&f.fr.tk, &f.fr.hs};
  for (std::size_t d = 0; d < 2; ++d) {
    DetectorStats& st = stats[d];
    ++st.frame_pairs;
    st.corners += static_cast<long long>(now[d]->size());
    rate_repeatability(*before[d], *now[d], prev_to_cur, u.margin, u.size, u.tol, st);
    for (const cv::Point& c : *now[d]) {
      const cv::Point centre = clamp_search_centre(c, u.p, u.size.width, u.size.height);
      const CriterionMatch m = criterion_search(Criterion::MNCC, f.mc, c, f.mr, centre, u.n, u.q);
      if (!m.found) continue;
      ++st.matched;
      st.right += error_px(f.truth, c, {m.rx, m.ry}) <= u.tol;
    }
  }
}

std::vector<host::TexturePair> texture_pairs_of(const std::vector<EvalPair>& pairs) {
  std::vector<host::TexturePair> tp;
  for (const auto& ep : pairs) tp.push_back({ep.c, ep.r});
  return tp;
}

// Fig. 4.14 and table 4.2: each of the 20 operators alone, at every neighbourhood m and
// subsampling s, with the oracle threshold of 4.4.1.
void rate_texture_operators(const Setup& u, const FramePair& f, const std::vector<EvalPair>& pairs,
                            std::vector<TextureStats>& stats) {
  const std::vector<host::TexturePair> tp = texture_pairs_of(pairs);
  if (tp.empty()) return;
  for (int op = 0; op < kOperators; ++op) {
    const host::TextureEnergies ec{f.fc.energy[static_cast<std::size_t>(op)], {}};
    const host::TextureEnergies er{f.fr.energy[static_cast<std::size_t>(op)], {}};
    for (std::size_t mi = 0; mi < kNeighbourhoods.size(); ++mi)
      for (std::size_t si = 0; si < kSubsamples.size(); ++si) {
        host::TextureParams params = u.host_texture;
        params.op = operator_of(op), params.op2.reset(), params.combine = host::Combine::None;
        params.neighbourhood = kNeighbourhoods[mi], params.subsample = kSubsamples[si];
        const host::TextureDecision dec = host::texture_reject(ec, er, tp, params);
        rate_texture(dec.similarity, dec.kept, pairs, stats[texture_index(op, mi, si)]);
      }
  }
}

// Table 4.3: table 4.3's six operators in pairs at m = 25, s = 2: diagonal single, below
// it the sum, above it the minimum.
void rate_operator_pairs(const Setup& u, const FramePair& f, const std::vector<EvalPair>& pairs,
                         std::vector<TextureStats>& stats) {
  const std::vector<host::TexturePair> tp = texture_pairs_of(pairs);
  if (tp.empty()) return;
  const auto& six = table43_operators();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      const int combo = i == j ? 0 : i > j ? 1 : 2;
      const auto op1 = static_cast<std::size_t>(six[static_cast<std::size_t>(i)]);
      const auto op2 = static_cast<std::size_t>(six[static_cast<std::size_t>(j)]);
      host::TextureParams params = u.host_texture;
      params.op = operator_of(static_cast<int>(op1));
      params.neighbourhood = kTable43M, params.subsample = kTable43S;
      params.combine = combo == 0 ? host::Combine::None : combo == 1 ? host::Combine::Sum : host::Combine::Min;
      if (combo != 0) params.op2 = operator_of(static_cast<int>(op2));
      else params.op2.reset();
      const host::TextureEnergies ec{f.fc.energy[op1], combo ? f.fc.energy[op2] : cv::Mat()};
      const host::TextureEnergies er{f.fr.energy[op1], combo ? f.fr.energy[op2] : cv::Mat()};
      const host::TextureDecision dec = host::texture_reject(ec, er, tp, params);
      rate_texture(dec.similarity, dec.kept, pairs, stats[pair_index(i, j, combo)]);
    }
}

// Thesis 4.4 / 4.4.2: texture rejection vs RANSAC vs LMedS on the same MNCC pairs
// (kMethods' order), each followed by the homography: precision, recall, time, pose
// error.
void compare_outlier_rejection(const Setup& u, const FramePair& f, const std::vector<EvalPair>& pairs,
                               std::array<RobustStats, kMethods.size()>& stats) {
  const std::vector<host::TexturePair> tp = texture_pairs_of(pairs);
  std::vector<host::PointPair> pp;
  long long right = 0;
  for (const auto& ep : pairs) {
    pp.push_back({Eigen::Vector2d(ep.c.x, ep.c.y), Eigen::Vector2d(ep.r.x, ep.r.y)});
    right += ep.right;
  }
  for (std::size_t m = 0; m < kMethods.size(); ++m) {
    RobustStats& st = stats[m];
    ++st.frame_pairs;
    st.pairs += static_cast<long long>(pp.size());
    st.right += right;
    std::vector<bool> kept(pp.size(), true);
    std::optional<host::Homography> h;
    const auto start = Clock::now();
    if (m == 0) {
      h = host::estimate_homography_dlt(pp);
    } else if (m == 1) {
      // As the host does it: both images' energy maps, similarities, ε threshold, then
      // the DLT on the kept pairs (eq. 4.5).
      if (!tp.empty()) kept = host::texture_reject(f.s.frames[f.k], f.s.frames[f.k - 1], tp, u.host_texture).kept;
      std::vector<host::PointPair> in;
      for (std::size_t i = 0; i < pp.size(); ++i)
        if (kept[i]) in.push_back(pp[i]);
      h = host::estimate_homography_dlt(in);
    } else {
      h = host::estimate_homography_robust(pp, m == 2 ? host::RobustMethod::Ransac : host::RobustMethod::Lmeds,
                                           u.ransac_px, &kept);
    }
    st.ms += std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    for (std::size_t i = 0; i < pp.size(); ++i) {
      st.kept += kept[i];
      st.kept_right += kept[i] && pairs[i].right;
    }
    if (h) {
      ++st.estimated;
      st.pose_error_sum += host::mean_corner_error(*h, f.truth, u.size);
    } else {
      ++st.failures;
    }
  }
}

// One sequence: every experiment on every frame pair, in the order above.
SequenceResult evaluate(const Sequence& s, const Config& cfg, std::string& pairs_csv) {
  const auto t0 = Clock::now();
  SequenceResult res;
  res.name = s.name;
  res.frames = static_cast<int>(s.frames.size());
  const Setup u = setup_of(cfg, s.frames.front().size());

  // Matching images (the accelerator's prefilter when enabled; corners on raw pixels).
  std::vector<cv::Mat> match_img(s.frames.size());
  for (std::size_t k = 0; k < s.frames.size(); ++k)
    match_img[k] = u.ap.prefilter ? gaussian_prefilter(s.frames[k]) : s.frames[k];

  FrameFeatures prev;
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    if (g_stop_signal.load() != 0) break;
    FrameFeatures cur = features_of(s.frames[k], u);
    if (k > 0) {
      const int kc = static_cast<int>(k);
      const FramePair f{s, k, match_img[k], match_img[k - 1], cur, prev, truth_of(s, kc, kc - 1)};
      const std::vector<EvalPair> pairs = compare_criteria(u, f, res.criteria);
      append_pairs_csv(f, pairs, pairs_csv);
      compare_detectors(u, f, res.detectors);
      rate_texture_operators(u, f, pairs, res.texture);
      rate_operator_pairs(u, f, pairs, res.pairs);
      compare_outlier_rejection(u, f, pairs, res.robust);
    }
    prev = std::move(cur);
  }
  res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

// ---------------------------------------------------------------------------------
// Outputs

std::string num(double v, int digits = 3) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string();
}
std::string subsample_name(int s) { return s == 0 ? "nine" : std::to_string(s); }
std::string operator_name(int op) {
  const auto o = operator_of(op);
  return host::to_string(o.mask) + " " + host::to_string(o.statistic);
}

void write_outputs(const fs::path& out, const std::vector<SequenceResult>& seqs, const SequenceResult& all,
                   const std::string& pairs_csv) {
  std::vector<const SequenceResult*> rows;
  for (const auto& s : seqs) rows.push_back(&s);
  rows.push_back(&all);

  std::string c = "sequence,criterion,frame_pairs,points,reachable,right,right_pct\n";
  for (const auto* s : rows)
    for (std::size_t i = 0; i < s->criteria.size(); ++i) {
      const auto& st = s->criteria[i];
      c += fmt::format("{},{},{},{},{},{},{}\n", s->name, criterion_label(static_cast<int>(i)), st.frame_pairs,
                       st.points, st.reachable, st.right, num(pct(st.right, st.points), 2));
    }
  write_file_atomically(out / "criteria.csv", c);

  std::string d = "sequence,detector,frame_pairs,corners,repeat_base,repeated,repeatability_pct,matched,right,right_pct\n";
  const char* detector_names[2] = {"tomasi_kanade", "harris_stephens"};
  for (const auto* s : rows)
    for (std::size_t i = 0; i < 2; ++i) {
      const auto& st = s->detectors[i];
      d += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", s->name, detector_names[i], st.frame_pairs, st.corners,
                       st.repeat_base, st.repeated, num(pct(st.repeated, st.repeat_base), 2), st.matched, st.right,
                       num(pct(st.right, st.corners), 2));
    }
  write_file_atomically(out / "detectors.csv", d);

  std::string t =
      "sequence,mask,statistic,neighbourhood,subsample,vector_size,frame_pairs,frame_pairs_rated,right,wrong,"
      "remaining_right,remaining_right_pct,eps_kept,eps_kept_right,eps_precision,eps_recall\n";
  for (const auto* s : rows)
    for (int op = 0; op < kOperators; ++op)
      for (std::size_t mi = 0; mi < kNeighbourhoods.size(); ++mi)
        for (std::size_t si = 0; si < kSubsamples.size(); ++si) {
          const auto& st = s->texture[texture_index(op, mi, si)];
          const auto o = operator_of(op);
          t += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", s->name, host::to_string(o.mask),
                           host::to_string(o.statistic), kNeighbourhoods[mi], subsample_name(kSubsamples[si]),
                           host::characterisation_size(kNeighbourhoods[mi], kSubsamples[si]), st.frame_pairs, st.rated,
                           st.right, st.wrong, st.remaining, num(st.mean_pct(), 2), st.eps_kept, st.eps_kept_right,
                           num(st.eps_kept > 0 ? static_cast<double>(st.eps_kept_right) / st.eps_kept : kNaN, 4),
                           num(st.right > 0 ? static_cast<double>(st.eps_kept_right) / st.right : kNaN, 4));
        }
  write_file_atomically(out / "texture.csv", t);

  std::string tp = "sequence,operator1,operator2,combine,neighbourhood,subsample,frame_pairs_rated,remaining_right_pct\n";
  const auto& six = table43_operators();
  for (const auto* s : rows)
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        const int combo = i == j ? 0 : i > j ? 1 : 2;
        const auto& st = s->pairs[pair_index(i, j, combo)];
        tp += fmt::format("{},{},{},{},{},{},{},{}\n", s->name, operator_name(six[static_cast<std::size_t>(i)]),
                          operator_name(six[static_cast<std::size_t>(j)]), kCombos[combo], kTable43M, kTable43S,
                          st.rated, num(st.mean_pct(), 2));
      }
  write_file_atomically(out / "texture_pairs.csv", tp);

  std::string r = "sequence,method,frame_pairs,pairs,right,kept,kept_right,precision,recall,ms_per_frame_pair,"
                  "pose_error_px,failures\n";
  for (const auto* s : rows)
    for (std::size_t m = 0; m < kMethods.size(); ++m) {
      const auto& st = s->robust[m];
      r += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", s->name, kMethods[m], st.frame_pairs, st.pairs,
                       st.right, st.kept, st.kept_right,
                       num(st.kept > 0 ? static_cast<double>(st.kept_right) / st.kept : kNaN, 4),
                       num(st.right > 0 ? static_cast<double>(st.kept_right) / st.right : kNaN, 4),
                       num(st.frame_pairs > 0 ? st.ms / st.frame_pairs : kNaN, 4),
                       num(st.estimated > 0 ? st.pose_error_sum / st.estimated : kNaN, 3), st.failures);
    }
  write_file_atomically(out / "robust.csv", r);

  write_file_atomically(out / "pairs.csv",
                        "sequence,frame,reference,cx,cy,rx,ry,mncc,error_px,right,on_object\n" + pairs_csv);
}

nlohmann::json summary_of(const SequenceResult& s) {
  nlohmann::json j;
  j["frames"] = s.frames;
  j["seconds"] = s.seconds;
  for (std::size_t i = 0; i < s.criteria.size(); ++i)
    j["criteria_right_pct"][criterion_label(static_cast<int>(i))] = pct(s.criteria[i].right, s.criteria[i].points);
  const char* det[2] = {"tomasi_kanade", "harris_stephens"};
  for (std::size_t i = 0; i < 2; ++i)
    j["detectors"][det[i]] = {{"repeatability_pct", pct(s.detectors[i].repeated, s.detectors[i].repeat_base)},
                              {"right_pct", pct(s.detectors[i].right, s.detectors[i].corners)}};
  for (std::size_t mi = 0; mi < kNeighbourhoods.size(); ++mi)
    for (std::size_t si = 0; si < kSubsamples.size(); ++si) {
      // Fig. 4.14's best operator per (m, s).
      int best = -1;
      for (int op = 0; op < kOperators; ++op) {
        const double v = s.texture[texture_index(op, mi, si)].mean_pct();
        if (std::isfinite(v) && (best < 0 || v > s.texture[texture_index(best, mi, si)].mean_pct())) best = op;
      }
      if (best >= 0)
        j["texture_best"][fmt::format("m{}_s{}", kNeighbourhoods[mi], subsample_name(kSubsamples[si]))] = {
            {"operator", operator_name(best)},
            {"remaining_right_pct", s.texture[texture_index(best, mi, si)].mean_pct()}};
    }
  for (std::size_t m = 0; m < kMethods.size(); ++m) {
    const auto& st = s.robust[m];
    j["robust"][kMethods[m]] = {
        {"precision", st.kept > 0 ? static_cast<double>(st.kept_right) / st.kept : kNaN},
        {"recall", st.right > 0 ? static_cast<double>(st.kept_right) / st.right : kNaN},
        {"ms_per_frame_pair", st.frame_pairs > 0 ? st.ms / st.frame_pairs : kNaN},
        {"pose_error_px", st.estimated > 0 ? st.pose_error_sum / st.estimated : kNaN}};
  }
  return j;
}


void print_summary(const SequenceResult& all, const fs::path& out) {
  std::printf("uwme-sim eval: %d frames, %lld frame pairs (consecutive frames), %.1f s -> %s\n", all.frames,
              all.criteria[0].frame_pairs, all.seconds, out.string().c_str());
  std::string line = "  fig. 4.8  right matches:";
  for (std::size_t i = 0; i < all.criteria.size(); ++i)
    line += fmt::format(" {} {:.1f} %", criterion_label(static_cast<int>(i)), pct(all.criteria[i].right, all.criteria[i].points));
  std::printf("%s\n", line.c_str());
  const auto& tk = all.detectors[0];
  const auto& hs = all.detectors[1];
  std::printf("  fig. 4.7  Tomasi-Kanade repeatability %.1f %%, right %.1f %%; Harris-Stephens %.1f %%, %.1f %%\n",
              pct(tk.repeated, tk.repeat_base), pct(tk.right, tk.corners), pct(hs.repeated, hs.repeat_base),
              pct(hs.right, hs.corners));
  for (std::size_t mi = 0; mi < kNeighbourhoods.size(); ++mi) {
    int best = -1;
    const std::size_t si = 1;  // s = 2
    for (int op = 0; op < kOperators; ++op) {
      const double v = all.texture[texture_index(op, mi, si)].mean_pct();
      if (std::isfinite(v) && (best < 0 || v > all.texture[texture_index(best, mi, si)].mean_pct())) best = op;
    }
    if (best >= 0)
      std::printf("  fig. 4.14 m=%d s=2: best %s, %.1f %% of the right pairs remain (%lld frame pairs rated)\n",
                  kNeighbourhoods[mi], operator_name(best).c_str(), all.texture[texture_index(best, mi, si)].mean_pct(),
                  all.texture[texture_index(best, mi, si)].rated);
  }
  for (std::size_t m = 0; m < kMethods.size(); ++m) {
    const auto& st = all.robust[m];
    std::printf("  robust    %-7s precision %.3f recall %.3f  %.2f ms/frame pair  pose error %.2f px\n", kMethods[m],
                st.kept > 0 ? static_cast<double>(st.kept_right) / st.kept : kNaN,
                st.right > 0 ? static_cast<double>(st.kept_right) / st.right : kNaN,
                st.frame_pairs > 0 ? st.ms / st.frame_pairs : kNaN,
                st.estimated > 0 ? st.pose_error_sum / st.estimated : kNaN);
  }
}

}  // namespace

namespace {

// Every experiment of one window setting on the loaded sequences into `out`: the CSVs,
// eval.json, the plots, the summary on stdout. Returns eval.json's `all` block, or
// nothing when interrupted (the caller returns 128 + signal).
std::optional<nlohmann::json> evaluate_setting(const Config& cfg, const std::vector<Sequence>& seqs,
                                               const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create ({})", out.string(), ec.message()));

  std::vector<SequenceResult> results;
  SequenceResult all;
  all.name = "all";
  std::string pairs_csv;
  for (const auto& s : seqs) {
    results.push_back(evaluate(s, cfg, pairs_csv));
    all.add(results.back());
    if (g_stop_signal.load() != 0) return std::nullopt;
  }
  write_outputs(out, results, all, pairs_csv);

  nlohmann::json report;
  report["experiments"] = "thesis chapter 4: fig. 4.8 (criteria.csv), fig. 4.7 (detectors.csv), fig. 4.14 and "
                          "table 4.2 (texture.csv), table 4.3 (texture_pairs.csv), texture vs RANSAC/LMedS (robust.csv)";
  report["frame_pairs"] = "consecutive: frame k (current) against frame k-1 (reference), search centred on the point";
  report["tolerance_px"] = cfg.get_double("quality.tolerance_px");
  for (std::size_t i = 0; i < seqs.size(); ++i) {
    nlohmann::json j = summary_of(results[i]);
    j["input"] = fs::absolute(seqs[i].dir).lexically_normal().string();
    report["sequences"][results[i].name] = j;
  }
  report["all"] = summary_of(all);
  report["config"] = cfg.to_json();
  write_file_atomically(out / "eval.json", report.dump(2) + "\n");
  run_plot_script(UWME_PLOT_EVAL_SCRIPT, out, "eval");  // scripts/plot_eval.py
  print_summary(all, out);
  nlohmann::json headline = report["all"];
  headline["table43_diagonal_pct"] = nlohmann::json::object();
  const auto& six = table43_operators();
  for (int i = 0; i < 6; ++i)
    headline["table43_diagonal_pct"][operator_name(six[static_cast<std::size_t>(i)])] =
        all.pairs[pair_index(i, i, 0)].mean_pct();
  headline["texture_l5s5_am_m25_s2_pct"] =
      all.texture[texture_index(table43_operators()[0], kNeighbourhoods.size() - 1, 1)].mean_pct();
  return headline;
}

// windows.csv: one row per eval.windows setting, its headline figures side by side.
void write_windows_csv(const fs::path& out, const std::vector<std::pair<int, int>>& windows,
                       const std::vector<nlohmann::json>& headlines) {
  std::string c = "corr_window,search_window,folder";
  for (int i = 0; i <= kPpe; ++i) c += fmt::format(",right_pct_{}", criterion_label(i));
  c += ",tk_repeatability_pct,tk_right_pct,hs_repeatability_pct,hs_right_pct,texture_l5s5_am_m25_s2_pct";
  for (int i = 0; i < 6; ++i) {  // table 4.3's diagonal, e.g. table43_L5S5_abs_mean
    std::string name = operator_name(table43_operators()[static_cast<std::size_t>(i)]);
    std::replace(name.begin(), name.end(), ' ', '_');
    c += ",table43_" + name;
  }
  for (const char* m : kMethods) c += fmt::format(",{}_precision,{}_recall", m, m);
  c += "\n";
  const auto v = [](const nlohmann::json& j) { return j.is_number() ? num(j.get<double>(), 2) : std::string(); };
  const auto v4 = [](const nlohmann::json& j) { return j.is_number() ? num(j.get<double>(), 4) : std::string(); };
  for (std::size_t w = 0; w < windows.size(); ++w) {
    const nlohmann::json& h = headlines[w];
    c += fmt::format("{},{},n{}_q{}", windows[w].first, windows[w].second, windows[w].first, windows[w].second);
    for (int i = 0; i <= kPpe; ++i) c += "," + v(h["criteria_right_pct"][criterion_label(i)]);
    for (const char* d : {"tomasi_kanade", "harris_stephens"})
      c += "," + v(h["detectors"][d]["repeatability_pct"]) + "," + v(h["detectors"][d]["right_pct"]);
    c += "," + v(h["texture_l5s5_am_m25_s2_pct"]);
    for (int i = 0; i < 6; ++i)
      c += "," + v(h["table43_diagonal_pct"][operator_name(table43_operators()[static_cast<std::size_t>(i)])]);
    for (const char* m : kMethods) c += "," + v4(h["robust"][m]["precision"]) + "," + v4(h["robust"][m]["recall"]);
    c += "\n";
  }
  write_file_atomically(out / "windows.csv", c);
}

}  // namespace

int eval_command(const Config& cfg, const EvalOptions& options) {
  if (options.inputs.empty()) throw ConfigError("--input: at least one sequence folder");
  const long long max_frames = cfg.get_int("sim.frames");
  // Every input is read and checked before anything is written.
  std::vector<Sequence> seqs;
  std::map<std::string, int> names;
  for (const auto& in : options.inputs) {
    seqs.push_back(load_sequence(in, cfg, max_frames));
    const int seen = names[seqs.back().name]++;
    if (seen > 0) seqs.back().name += fmt::format("_{}", seen + 1);
  }
  const std::vector<std::pair<int, int>> windows = eval_windows(cfg);
  if (windows.empty()) {  // the match.* windows alone, into --out itself
    if (!evaluate_setting(cfg, seqs, options.out)) return 128 + g_stop_signal.load();
    return 0;
  }
  // eval.windows: every setting into its own folder, the same sequences, points and
  // keys otherwise (the detector's margin follows each search window, as in `run`).
  std::vector<nlohmann::json> headlines;
  for (const auto& [n, q] : windows) {
    Config c = cfg;
    c.set("match.corr_window", std::to_string(n), "eval.windows");
    c.set("match.search_window", std::to_string(q), "eval.windows");
    c.validate();
    std::printf("uwme-sim eval: %d×%d correlation window in a %d×%d search window\n", n, n, q, q);
    const auto h = evaluate_setting(c, seqs, options.out / fmt::format("n{}_q{}", n, q));
    if (!h) return 128 + g_stop_signal.load();
    headlines.push_back(*h);
  }
  write_windows_csv(options.out, windows, headlines);
  std::printf("uwme-sim eval: %zu window settings side by side -> %s\n", windows.size(),
              (options.out / "windows.csv").string().c_str());
  return 0;
}

}  // namespace uwme::app
