#include "host_model/homography.h"

#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>

namespace uwme::host {

namespace {

// Relative singular-value threshold below which the 2n×8 system counts as rank deficient.
constexpr double kRankTolerance = 1e-10;

// Hartley normalisation of one point set: T maps p to s·(p − centroid) with the mean
// distance of the transformed points to the origin equal to √2. Returns false for a
// set whose points all coincide.
bool hartley_transform(const std::vector<Eigen::Vector2d>& pts, Eigen::Matrix3d& t) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  double mean_dist = 0;
  for (const auto& p : pts) mean_dist += (p - c).norm();
  mean_dist /= static_cast<double>(pts.size());
  const double extent = std::max(c.cwiseAbs().maxCoeff(), 1.0);
  if (!(mean_dist > 1e-12 * extent)) return false;
  const double s = std::sqrt(2.0) / mean_dist;
  t << s, 0, -s * c.x(),
       0, s, -s * c.y(),
       0, 0, 1;
  return true;
}

// Both point sets of `pairs`, checked finite, and their Hartley transforms.
bool normalise_pairs(const std::vector<PointPair>& pairs, std::vector<Eigen::Vector2d>& cur,
                     std::vector<Eigen::Vector2d>& ref, Eigen::Matrix3d& tc, Eigen::Matrix3d& tr) {
  const std::size_t n = pairs.size();
  cur.resize(n);
  ref.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    cur[i] = pairs[i].current;
    ref[i] = pairs[i].reference;
    if (!cur[i].allFinite() || !ref[i].allFinite()) return false;
  }
  return hartley_transform(cur, tc) && hartley_transform(ref, tr);
}

// The pairs as OpenCV point lists (current → reference).
void to_cv_points(const std::vector<PointPair>& pairs, std::vector<cv::Point2d>& src, std::vector<cv::Point2d>& dst) {
  src.clear();
  dst.clear();
  src.reserve(pairs.size());
  dst.reserve(pairs.size());
  for (const auto& p : pairs) {
    src.emplace_back(p.current.x(), p.current.y());
    dst.emplace_back(p.reference.x(), p.reference.y());
  }
}

void copy_mask(const cv::Mat& mask, std::size_t n, std::vector<bool>* inliers) {
  if (!inliers || mask.empty()) return;
  for (std::size_t i = 0; i < n; ++i) (*inliers)[i] = mask.at<unsigned char>(static_cast<int>(i)) != 0;
}

}  // namespace

Homography normalised(const Homography& h) {
  if (h(2, 2) == 0.0) return h;
  return h / h(2, 2);
}

bool is_valid(const Homography& h) { return h.allFinite() && h(2, 2) != 0.0; }

Homography from_cv(const cv::Mat& m) {
  CV_Assert(m.rows == 3 && m.cols == 3 && m.channels() == 1);
  cv::Mat d;
  m.convertTo(d, CV_64F);
  Homography h;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) h(r, c) = d.at<double>(r, c);
  return h;
}

cv::Mat to_cv(const Homography& h) {
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = h(r, c);
  return m;
}

std::optional<Homography> estimate_homography_dlt(const std::vector<PointPair>& pairs) {
  const std::size_t n = pairs.size();
  if (n < 4) return std::nullopt;
  std::vector<Eigen::Vector2d> cur, ref;
  Eigen::Matrix3d tc, tr;
  if (!normalise_pairs(pairs, cur, ref, tc, tr)) return std::nullopt;

  // Eq. 4.5 on the normalised coordinates (x, y) → (u, v):
  //   [x y 1 0 0 0 −u·x −u·y] h = u
  //   [0 0 0 x y 1 −v·x −v·y] h = v
  Eigen::MatrixXd a(2 * n, 8);
  Eigen::VectorXd b(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d c = tc * cur[i].homogeneous();
    const Eigen::Vector3d r = tr * ref[i].homogeneous();
    const double x = c.x(), y = c.y(), u = r.x(), v = r.y();
    const auto k = static_cast<Eigen::Index>(2 * i);
    a.row(k) << x, y, 1, 0, 0, 0, -u * x, -u * y;
    a.row(k + 1) << 0, 0, 0, x, y, 1, -v * x, -v * y;
    b(k) = u;
    b(k + 1) = v;
  }

  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  if (!(sv(0) > 0) || sv(7) < kRankTolerance * sv(0)) return std::nullopt;
  const Eigen::VectorXd h = svd.solve(b);

  Eigen::Matrix3d hn;
  hn << h(0), h(1), h(2),
        h(3), h(4), h(5),
        h(6), h(7), 1.0;
  if (!hn.allFinite() || std::abs(hn.determinant()) < 1e-10) return std::nullopt;

  const Homography hd = tr.inverse() * hn * tc;
  if (!hd.allFinite() || std::abs(hd(2, 2)) < 1e-12 * hd.norm()) return std::nullopt;
  return normalised(hd);
}

std::optional<Homography> estimate_homography_robust(const std::vector<PointPair>& pairs,
                                                     RobustMethod method,
                                                     double ransac_threshold_px,
                                                     std::vector<bool>* inliers) {
  if (inliers) inliers->assign(pairs.size(), false);
  if (pairs.size() < 4) return std::nullopt;
  std::vector<cv::Point2d> src, dst;
  to_cv_points(pairs, src, dst);
  const int flag = method == RobustMethod::Ransac ? cv::RANSAC : cv::LMEDS;
  cv::Mat mask;
  cv::Mat h;
  try {
    h = cv::findHomography(src, dst, flag, ransac_threshold_px, mask);
  } catch (const cv::Exception&) {
    return std::nullopt;
  }
  if (h.empty()) return std::nullopt;
  const Homography out = from_cv(h);
  if (!is_valid(out)) return std::nullopt;
  copy_mask(mask, pairs.size(), inliers);
  return normalised(out);
}

std::optional<Homography> estimate_affine_lsq(const std::vector<PointPair>& pairs) {
  const std::size_t n = pairs.size();
  if (n < 3) return std::nullopt;
  std::vector<Eigen::Vector2d> cur, ref;
  Eigen::Matrix3d tc, tr;
  if (!normalise_pairs(pairs, cur, ref, tc, tr)) return std::nullopt;
  // u = a11·x + a12·y + a13, v = a21·x + a22·y + a23 on the normalised coordinates: the
  // two rows share one 3-column design matrix.
  Eigen::MatrixXd a(n, 3);
  Eigen::MatrixXd b(n, 2);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d c = tc * cur[i].homogeneous();
    const Eigen::Vector3d r = tr * ref[i].homogeneous();
    const auto k = static_cast<Eigen::Index>(i);
    a.row(k) << c.x(), c.y(), 1;
    b.row(k) << r.x(), r.y();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  if (!(sv(0) > 0) || sv(2) < kRankTolerance * sv(0)) return std::nullopt;
  const Eigen::MatrixXd x = svd.solve(b);  // 3×2
  Eigen::Matrix3d an;
  an << x(0, 0), x(1, 0), x(2, 0),
        x(0, 1), x(1, 1), x(2, 1),
        0, 0, 1;
  const Homography ad = tr.inverse() * an * tc;
  if (!ad.allFinite() || std::abs(ad.determinant()) < 1e-10) return std::nullopt;
  return normalised(ad);
}

std::optional<Homography> estimate_motion_lsq(const std::vector<PointPair>& pairs, MotionModel model) {
  return model == MotionModel::Homography ? estimate_homography_dlt(pairs) : estimate_affine_lsq(pairs);
}

std::optional<Homography> estimate_affine_robust(const std::vector<PointPair>& pairs, RobustMethod method,
                                                 double ransac_threshold_px, std::vector<bool>* inliers) {
  if (inliers) inliers->assign(pairs.size(), false);
  if (pairs.size() < 3) return std::nullopt;
  std::vector<cv::Point2d> src, dst;
  to_cv_points(pairs, src, dst);
  cv::Mat mask, a;
  try {
    a = cv::estimateAffine2D(src, dst, mask, method == RobustMethod::Ransac ? cv::RANSAC : cv::LMEDS,
                             ransac_threshold_px, 2000, 0.995, 10);
  } catch (const cv::Exception&) {
    return std::nullopt;
  }
  if (a.empty()) return std::nullopt;
  Homography out = Homography::Identity();
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = a.at<double>(r, c);
  if (!out.allFinite() || std::abs(out.determinant()) < 1e-10) return std::nullopt;
  copy_mask(mask, pairs.size(), inliers);
  return out;
}

std::optional<MotionModel> parse_motion_model(const std::string& s) {
  if (s == "homography") return MotionModel::Homography;
  if (s == "affine") return MotionModel::Affine;
  return std::nullopt;
}

Eigen::Vector2d project(const Homography& h, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = h * p.homogeneous();
  return q.hnormalized();
}

double mean_corner_error(const Homography& a, const Homography& b, cv::Size image) {
  constexpr int kGrid = 5;
  double sum = 0;
  for (int j = 0; j < kGrid; ++j) {
    for (int i = 0; i < kGrid; ++i) {
      const Eigen::Vector2d p(i * (image.width - 1) / double(kGrid - 1),
                              j * (image.height - 1) / double(kGrid - 1));
      sum += (project(a, p) - project(b, p)).norm();
    }
  }
  return sum / (kGrid * kGrid);
}

}  // namespace uwme::host
