#include "host_model/host_software.h"

#include <algorithm>
#include <chrono>
#include <limits>

namespace uwme::host {

HostSoftware::HostSoftware(HostParams params, cv::Size frame_size)
    : params_(std::move(params)), controller_(params_.controller, frame_size) {}

void HostSoftware::first_frame(const cv::Mat& frame0) { controller_.start(frame0); }

HostFrameResult HostSoftware::process(int frame, const cv::Mat& current, const std::vector<AcceleratorPair>& pairs) {
  const auto t0 = std::chrono::steady_clock::now();
  HostFrameResult r;
  r.reference = controller_.reference();
  const std::size_t n = pairs.size();

  // Window check: is the predicted position far enough inside the reference?
  r.kept.assign(n, true);
  r.outside.assign(n, false);
  r.similarity.assign(n, std::numeric_limits<double>::quiet_NaN());
  r.threshold = std::numeric_limits<double>::quiet_NaN();
  if (params_.window_margin_px >= 0 && !r.reference.image.empty()) {
    const Homography predicted = controller_.prediction();  // unchanged since it was sent
    const double lo = params_.corr_half + params_.window_margin_px;
    const double hi_x = r.reference.image.cols - 1 - lo, hi_y = r.reference.image.rows - 1 - lo;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d q = predicted * Eigen::Vector3d(pairs[i].cx, pairs[i].cy, 1.0);
      const double x = q.x() / q.z(), y = q.y() / q.z();
      if (!(x >= lo && x <= hi_x && y >= lo && y <= hi_y)) {  // (NaN: outside)
        r.kept[i] = false;
        r.outside[i] = true;
        ++r.outside_count;
      }
    }
  }

  // Texture outlier rejection (raw current image, reference as sent) of the rest: the
  // threshold is taken over the pairs that can be right.
  if (params_.outlier_rejection && n > 0) {
    std::vector<TexturePair> tp;
    std::vector<std::size_t> index;
    tp.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!r.kept[i]) continue;
      tp.push_back({{pairs[i].cx, pairs[i].cy}, {pairs[i].rx, pairs[i].ry}});
      index.push_back(i);
    }
    TextureDecision d = texture_reject(current, r.reference.image, tp, params_.texture);
    for (std::size_t j = 0; j < index.size(); ++j) {
      r.similarity[index[j]] = d.similarity[j];
      r.kept[index[j]] = d.kept[j];
    }
    r.threshold = d.threshold;
  }

  std::vector<PointPair> kept_pairs;
  std::vector<std::size_t> kept_index;
  for (std::size_t i = 0; i < n; ++i)
    if (r.kept[i]) {
      kept_pairs.push_back({Eigen::Vector2d(pairs[i].cx, pairs[i].cy), Eigen::Vector2d(pairs[i].rx, pairs[i].ry)});
      kept_index.push_back(i);
    }
  r.kept_count = static_cast<int>(kept_pairs.size());

  if (r.kept_count >= params_.controller.min_pairs) {
    switch (params_.estimator) {
      case Estimator::Dlt:
        r.estimate = estimate_homography_dlt(kept_pairs);
        if (params_.refine_px > 0) refine(r, kept_pairs, kept_index);
        break;
      case Estimator::Ransac:
        r.estimate = estimate_homography_robust(kept_pairs, RobustMethod::Ransac, params_.ransac_threshold_px, nullptr);
        break;
      case Estimator::Lmeds:
        r.estimate = estimate_homography_robust(kept_pairs, RobustMethod::Lmeds, params_.ransac_threshold_px, nullptr);
        break;
    }
  }
  r.update = controller_.update(frame, current, r.estimate, r.kept_count);
  r.host_wall_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void HostSoftware::refine(HostFrameResult& r, std::vector<PointPair>& kept_pairs,
                          std::vector<std::size_t>& kept_index) const {
  for (int round = 0; round < 10 && r.estimate; ++round) {
    std::vector<double> res(kept_pairs.size());
    for (std::size_t i = 0; i < kept_pairs.size(); ++i)
      res[i] = (project(*r.estimate, kept_pairs[i].current) - kept_pairs[i].reference).norm();
    std::vector<double> sorted = res;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double limit = std::max(params_.refine_px, 3.0 * 1.4826 * sorted[sorted.size() / 2]);
    std::vector<PointPair> keep;
    std::vector<std::size_t> keep_index;
    for (std::size_t i = 0; i < kept_pairs.size(); ++i) {
      if (res[i] <= limit) {
        keep.push_back(kept_pairs[i]);
        keep_index.push_back(kept_index[i]);
      } else {
        r.kept[kept_index[i]] = false;
        ++r.refined_out;
      }
    }
    if (keep.size() == kept_pairs.size()) return;
    kept_pairs = std::move(keep);
    kept_index = std::move(keep_index);
    r.kept_count = static_cast<int>(kept_pairs.size());
    if (r.kept_count < params_.controller.min_pairs) {
      r.estimate.reset();
      return;
    }
    r.estimate = estimate_homography_dlt(kept_pairs);
  }
}

std::optional<Estimator> parse_estimator(const std::string& s) {
  if (s == "dlt") return Estimator::Dlt;
  if (s == "ransac") return Estimator::Ransac;
  if (s == "lmeds") return Estimator::Lmeds;
  return std::nullopt;
}

}  // namespace uwme::host
