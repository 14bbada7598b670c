#include "app/quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

#include "stimuli/generator.h"

namespace uwme::app {

namespace {

host::Homography to_eigen(const cv::Matx33d& m) { return host::from_cv(cv::Mat(m)); }

Eigen::Vector2d map(const host::Homography& h, double x, double y) {
  return (h * Eigen::Vector3d(x, y, 1.0)).hnormalized();
}

// SIFT + ratio test + RANSAC, refined on the inliers (cv::findHomography refines with
// Levenberg-Marquardt); nullopt with fewer than kMinInliers inliers.
constexpr int kMinInliers = 20;
std::optional<host::Homography> sift_homography(const cv::Mat& current, const cv::Mat& reference) {
  // A low contrast threshold (0.01 instead of 0.04): underwater frames are dim and hazy.
  static const cv::Ptr<cv::SIFT> sift = cv::SIFT::create(0, 3, 0.01);
  std::vector<cv::KeyPoint> kc, kr;
  cv::Mat dc, dr;
  sift->detectAndCompute(current, cv::noArray(), kc, dc);
  sift->detectAndCompute(reference, cv::noArray(), kr, dr);
  if (kc.size() < 4 || kr.size() < 4) return std::nullopt;
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(dc, dr, knn, 2);
  std::vector<cv::Point2f> pc, pr;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance >= 0.75f * m[1].distance) continue;  // Lowe's ratio test
    pc.push_back(kc[static_cast<std::size_t>(m[0].queryIdx)].pt);
    pr.push_back(kr[static_cast<std::size_t>(m[0].trainIdx)].pt);
  }
  if (pc.size() < static_cast<std::size_t>(kMinInliers)) return std::nullopt;
  cv::Mat mask;
  const cv::Mat h = cv::findHomography(pc, pr, cv::RANSAC, 1.5, mask, 10000, 0.9999);
  if (h.empty() || cv::countNonZero(mask) < kMinInliers) return std::nullopt;
  return host::normalised(host::from_cv(h));
}

void put_number(std::FILE* f, double v) {
  if (std::isfinite(v)) std::fprintf(f, ",%.6g", v);
  else std::fputs(",", f);
}

}  // namespace

std::vector<cv::Matx33d> QualityMeter::ground_truth_of(const std::filesystem::path& input) {
  std::error_code ec;
  if (!std::filesystem::is_directory(input, ec)) return {};
  const std::filesystem::path gt = ground_truth_file(input);
  if (!std::filesystem::exists(gt, ec)) return {};
  return stimuli::read_gt_csv(gt);
}

std::filesystem::path QualityMeter::ground_truth_file(const std::filesystem::path& input) { return input / "gt.csv"; }

QualityMeter::QualityMeter(const QualityParams& params, std::vector<cv::Matx33d> gt, cv::Size frame_size)
    : params_(params), gt_(std::move(gt)), size_(frame_size) {}

void QualityMeter::open(const std::filesystem::path& out_dir) {
  if (!enabled() || csv_ != nullptr) return;
  const std::filesystem::path path = out_dir / "quality.csv";
  csv_ = std::fopen(path.string().c_str(), "wb");
  if (csv_ == nullptr) throw std::runtime_error(path.string() + ": cannot create");
  std::fputs("frame,pairs,kept,right,kept_right,precision,recall,pose_error_px,sift_inliers_ok,sift_agree,"
             "sift_median_px\n",
             csv_);
  std::fflush(csv_);
}

QualityMeter::~QualityMeter() {
  if (csv_ != nullptr) std::fclose(csv_);
}

void QualityMeter::frame(int k, const cv::Mat& current, const std::vector<host::AcceleratorPair>& pairs,
                         const host::HostFrameResult& host) {
  if (!enabled()) return;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool have_gt = k >= 0 && static_cast<std::size_t>(k) < gt_.size();
  int right = 0, kept = 0, kept_right = 0;
  double pose_error = nan;
  if (have_gt) {
    const host::Homography Hk = to_eigen(gt_[static_cast<std::size_t>(k)]);
    const host::ReferenceImage& ref = host.reference;
    // Reference pixel -> frame-0 coordinates: the reference frame's true pose for a raw
    // image, the pose it was cut at for a mosaic cut.
    host::Homography to_world = ref.mHr;
    if (ref.source == "frame" && static_cast<std::size_t>(ref.frame) < gt_.size())
      to_world = to_eigen(gt_[static_cast<std::size_t>(ref.frame)]);
    const host::Homography truth = to_world.inverse() * Hk;  // current -> reference, true
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const auto& p = pairs[i];
      const Eigen::Vector2d t = map(truth, p.cx, p.cy);
      const bool ok = (t - Eigen::Vector2d(p.rx, p.ry)).norm() <= params_.tolerance_px;
      const bool keep = i < host.kept.size() && host.kept[i];
      right += ok;
      kept += keep;
      kept_right += ok && keep;
    }
    pairs_ += static_cast<long long>(pairs.size());
    right_ += right;
    kept_ += kept;
    kept_right_ += kept_right;
    pose_error = host::mean_corner_error(host.update.mHc, Hk, size_);
    pose_error_sum_ += pose_error;
    pose_error_max_ = std::max(pose_error_max_, pose_error);
    ++pose_frames_;
    last_pose_error_ = pose_error;
    last_frame_ = k;
  } else {
    for (std::size_t i = 0; i < pairs.size() && i < host.kept.size(); ++i) kept += host.kept[i];
  }

  int sift_ok = -1, sift_agree = -1;
  double sift_median = nan;
  if (params_.sift) {
    ++sift_frames_;
    const std::optional<host::Homography> h = sift_homography(current, host.reference.image);
    if (!h) {
      ++sift_unrated_;
      sift_ok = 0;
    } else {
      sift_ok = 1;
      sift_agree = 0;
      std::vector<double> dist;
      for (std::size_t i = 0; i < pairs.size() && i < host.kept.size(); ++i) {
        if (!host.kept[i]) continue;
        const Eigen::Vector2d t = map(*h, pairs[i].cx, pairs[i].cy);
        dist.push_back((t - Eigen::Vector2d(pairs[i].rx, pairs[i].ry)).norm());
        const bool ok = dist.back() <= params_.tolerance_px;
        ++sift_kept_;
        sift_agree_ += ok;
        sift_agree += ok;
      }
      if (!dist.empty()) {
        std::nth_element(dist.begin(), dist.begin() + static_cast<std::ptrdiff_t>(dist.size() / 2), dist.end());
        sift_median = dist[dist.size() / 2];
      }
    }
  }

  std::fprintf(csv_, "%d,%zu,%d", k, pairs.size(), kept);
  if (have_gt) {
    std::fprintf(csv_, ",%d,%d", right, kept_right);
    put_number(csv_, kept > 0 ? double(kept_right) / kept : nan);
    put_number(csv_, right > 0 ? double(kept_right) / right : nan);
    put_number(csv_, pose_error);
  } else {
    std::fputs(",,,,,", csv_);
  }
  if (sift_ok >= 0) std::fprintf(csv_, ",%d", sift_ok);
  else std::fputs(",", csv_);
  if (sift_agree >= 0) std::fprintf(csv_, ",%d", sift_agree);
  else std::fputs(",", csv_);
  put_number(csv_, sift_median);
  std::fputc('\n', csv_);
  std::fflush(csv_);
}

nlohmann::json QualityMeter::summary() const {
  if (!enabled()) return nullptr;
  nlohmann::json q = {{"tolerance_px", params_.tolerance_px}};
  if (!gt_.empty()) {
    // Path length: true frame-to-frame motion of the image centre, frame 0 .. last rated.
    double path = 0;
    const cv::Vec3d centre((size_.width - 1) / 2.0, (size_.height - 1) / 2.0, 1.0);
    for (int k = 1; k <= last_frame_ && static_cast<std::size_t>(k) < gt_.size(); ++k) {
      const cv::Vec3d a = gt_[static_cast<std::size_t>(k - 1)] * centre, b = gt_[static_cast<std::size_t>(k)] * centre;
      path += std::hypot(a[0] / a[2] - b[0] / b[2], a[1] / a[2] - b[1] / b[2]);
    }
    q["ground_truth"] = {
        {"pairs", pairs_},
        {"right", right_},
        {"kept", kept_},
        {"kept_right", kept_right_},
        {"precision", kept_ > 0 ? double(kept_right_) / kept_ : 0.0},
        {"recall", right_ > 0 ? double(kept_right_) / right_ : 0.0},
        {"right_before_rejection", pairs_ > 0 ? double(right_) / pairs_ : 0.0},
        {"pose_error_px_mean", pose_frames_ > 0 ? pose_error_sum_ / pose_frames_ : 0.0},
        {"pose_error_px_max", pose_error_max_},
        {"drift_px", last_pose_error_},
        {"path_px", path},
        {"drift_percent_of_path", path > 0 ? 100.0 * last_pose_error_ / path : 0.0},
        {"last_frame", last_frame_}};
  }
  if (params_.sift) {
    q["sift"] = {{"frames", sift_frames_},
                 {"frames_unrated", sift_unrated_},
                 {"kept_pairs_rated", sift_kept_},
                 {"kept_pairs_agreeing", sift_agree_},
                 {"agreement", sift_kept_ > 0 ? double(sift_agree_) / sift_kept_ : 0.0}};
  }
  return q;
}

}  // namespace uwme::app
