#include "host_model/host_software.h"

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

  // Texture outlier rejection on the raw current image and the reference as sent.
  r.kept.assign(n, true);
  r.similarity.assign(n, std::numeric_limits<double>::quiet_NaN());
  r.threshold = std::numeric_limits<double>::quiet_NaN();
  if (params_.outlier_rejection && n > 0) {
    std::vector<TexturePair> tp;
    tp.reserve(n);
    for (const auto& p : pairs) tp.push_back({{p.cx, p.cy}, {p.rx, p.ry}});
    TextureDecision d = texture_reject(current, r.reference.image, tp, params_.texture);
    r.similarity = std::move(d.similarity);
    r.kept = std::move(d.kept);
    r.threshold = d.threshold;
  }

  std::vector<PointPair> kept_pairs;
  for (std::size_t i = 0; i < n; ++i)
    if (r.kept[i])
      kept_pairs.push_back({Eigen::Vector2d(pairs[i].cx, pairs[i].cy), Eigen::Vector2d(pairs[i].rx, pairs[i].ry)});
  r.kept_count = static_cast<int>(kept_pairs.size());

  if (r.kept_count >= params_.controller.min_pairs) {
    switch (params_.estimator) {
      case Estimator::Dlt: r.estimate = estimate_homography_dlt(kept_pairs); break;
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

std::optional<Estimator> parse_estimator(const std::string& s) {
  if (s == "dlt") return Estimator::Dlt;
  if (s == "ransac") return Estimator::Ransac;
  if (s == "lmeds") return Estimator::Lmeds;
  return std::nullopt;
}

}  // namespace uwme::host
