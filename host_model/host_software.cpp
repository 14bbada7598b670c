#include "host_model/host_software.h"

#include "host_model/subpixel.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>

namespace uwme::host {

HostSoftware::HostSoftware(HostParams params, cv::Size frame_size)
    : params_(std::move(params)), controller_(params_.controller, frame_size) {}

void HostSoftware::first_frame(const cv::Mat& frame0) { controller_.start(frame0); }

HostFrameResult HostSoftware::process(int frame, const cv::Mat& current, const std::vector<AcceleratorPair>& pairs) {
  return process(frame, current, pairs, controller_.reference(), controller_.prediction());
}

void HostSoftware::window_check(HostFrameResult& r, const std::vector<AcceleratorPair>& pairs,
                                const Homography& predicted) const {
  // Is the predicted position far enough inside the reference?
  if (params_.window_margin_px < 0 || r.reference.image.empty()) return;
  const double lo = params_.corr_half + params_.window_margin_px;
  const double hi_x = r.reference.image.cols - 1 - lo, hi_y = r.reference.image.rows - 1 - lo;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Eigen::Vector3d q = predicted * Eigen::Vector3d(pairs[i].cx, pairs[i].cy, 1.0);
    const double x = q.x() / q.z(), y = q.y() / q.z();
    if (!(x >= lo && x <= hi_x && y >= lo && y <= hi_y)) {  // (NaN: outside)
      r.kept[i] = false;
      r.outside[i] = true;
      ++r.outside_count;
    }
  }
}

void HostSoftware::reject_by_texture(HostFrameResult& r, int frame, const cv::Mat& current,
                                     const std::vector<AcceleratorPair>& pairs) {
  // Texture outlier rejection (raw current image, reference as sent) of the rest: the
  // threshold is taken over the pairs that can be right.
  if (!params_.outlier_rejection || pairs.empty()) return;
  std::vector<TexturePair> tp;
  std::vector<std::size_t> index;
  tp.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (!r.kept[i]) continue;
    tp.push_back({{pairs[i].cx, pairs[i].cy}, {pairs[i].rx, pairs[i].ry}});
    index.push_back(i);
  }
  const ReferenceImage& ref = r.reference;
  if (reference_energy_.frame != ref.frame || reference_energy_.source != ref.source ||
      reference_energy_.data != ref.image.data) {
    const bool from_current = ref.source == "frame" && current_energy_.frame == ref.frame;
    reference_energy_ = {ref.frame, ref.source, ref.image.data,
                         from_current ? current_energy_.maps : texture_energies(ref.image, params_.texture)};
  }
  current_energy_ = {frame, texture_energies(current, params_.texture)};
  TextureDecision d = texture_reject(current_energy_.maps, reference_energy_.maps, tp, params_.texture);
  for (std::size_t j = 0; j < index.size(); ++j) {
    r.similarity[index[j]] = d.similarity[j];
    r.kept[index[j]] = d.kept[j];
  }
  r.threshold = d.threshold;
}

HostFrameResult HostSoftware::process(int frame, const cv::Mat& current, const std::vector<AcceleratorPair>& pairs,
                                      const ReferenceImage& matched, const Homography& predicted,
                                      const BoardTextureDecision* board) {
  const auto t0 = std::chrono::steady_clock::now();
  HostFrameResult r;
  // A frame sent without a reference image (a lagging decision from a dropped first
  // frame) is taken as matched against the current one: it has no pairs.
  r.reference = matched.image.empty() ? controller_.reference() : matched;
  const std::size_t n = pairs.size();
  r.kept.assign(n, true);
  r.outside.assign(n, false);
  r.similarity.assign(n, std::numeric_limits<double>::quiet_NaN());
  r.threshold = std::numeric_limits<double>::quiet_NaN();
  if (board != nullptr) {
    // The board's texture unit has checked the windows and rejected by texture already.
    if (board->kept.size() != n || board->outside.size() != n || board->similarity.size() != n)
      throw std::invalid_argument("HostSoftware::process: the board's texture decision has another pair count");
    r.similarity = board->similarity;
    r.kept = board->kept;
    r.outside = board->outside;
    r.outside_count = static_cast<int>(std::count(r.outside.begin(), r.outside.end(), true));
    r.threshold = board->threshold;
  } else {
    window_check(r, pairs, predicted);
    reject_by_texture(r, frame, current, pairs);
  }

  std::vector<PointPair> kept_pairs;  // fitted (sub-pixel reference positions with host.subpixel)
  std::vector<Eigen::Vector2d> kept_at;  // the accelerator's reference positions, judged
  std::vector<std::size_t> kept_index;
  for (std::size_t i = 0; i < n; ++i)
    if (r.kept[i]) {
      const AcceleratorPair& p = pairs[i];
      Eigen::Vector2d at(p.rx, p.ry);
      if (params_.subpixel)
        if (const auto fine = subpixel_match(current, {p.cx, p.cy}, r.reference.image, {p.rx, p.ry}, params_.corr_half))
          at = *fine;
      kept_pairs.push_back({Eigen::Vector2d(p.cx, p.cy), at});
      kept_at.emplace_back(p.rx, p.ry);
      kept_index.push_back(i);
    }
  r.kept_count = static_cast<int>(kept_pairs.size());

  if (r.kept_count >= params_.controller.min_pairs) {
    // A start (the thesis' DLT on every kept pair, or a robust estimator's consensus),
    // then the geometric check of the kept pairs against it.
    std::vector<bool> inliers(kept_pairs.size(), true);
    switch (params_.estimator) {
      case Estimator::Dlt:
        r.estimate = estimate_motion_lsq(kept_pairs, params_.motion_model);
        break;
      case Estimator::Ransac:
      case Estimator::Lmeds: {
        const RobustMethod method = params_.estimator == Estimator::Ransac ? RobustMethod::Ransac : RobustMethod::Lmeds;
        r.estimate = params_.motion_model == MotionModel::Homography
                         ? estimate_homography_robust(kept_pairs, method, params_.ransac_threshold_px, &inliers)
                         : estimate_affine_robust(kept_pairs, method, params_.ransac_threshold_px, &inliers);
        break;
      }
    }
    if (r.estimate) select_consistent(r, kept_pairs, kept_at, kept_index, inliers);
  }
  r.update = controller_.update(frame, current, r.estimate, r.kept_count, &r.reference);
  r.host_wall_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void HostSoftware::select_consistent(HostFrameResult& r, const std::vector<PointPair>& candidates,
                                    const std::vector<Eigen::Vector2d>& matched_at,
                                    const std::vector<std::size_t>& candidate_index, std::vector<bool> inliers) const {
  const auto subset = [&](const std::vector<bool>& mask) {
    std::vector<PointPair> out;
    for (std::size_t i = 0; i < candidates.size(); ++i)
      if (mask[i]) out.push_back(candidates[i]);
    return out;
  };
  // Guided refinement: every round judges all texture-kept pairs against the current
  // estimate (so a pair the start wrongly dropped comes back) and fits the model to those
  // within max(refine_px, refine_sigma robust σ), until the set no longer changes.
  if (params_.refine_px > 0) {
    std::vector<double> res(candidates.size());
    for (int round = 0; round < 10 && r.estimate; ++round) {
      for (std::size_t i = 0; i < candidates.size(); ++i)
        res[i] = (project(*r.estimate, candidates[i].current) - matched_at[i]).norm();
      std::vector<double> sorted = res;
      std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
      const double limit = std::max(params_.refine_px, params_.refine_sigma * 1.4826 * sorted[sorted.size() / 2]);
      std::vector<bool> next(candidates.size());
      for (std::size_t i = 0; i < candidates.size(); ++i) next[i] = res[i] <= limit;
      if (round > 0 && next == inliers) break;
      inliers = std::move(next);
      const std::vector<PointPair> fit = subset(inliers);
      if (static_cast<int>(fit.size()) < params_.controller.min_pairs) {
        r.estimate.reset();
        break;
      }
      r.estimate = estimate_motion_lsq(fit, params_.motion_model);
    }
  }
  r.kept_count = 0;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    r.kept[candidate_index[i]] = inliers[i];
    r.kept_count += inliers[i] ? 1 : 0;
    r.refined_out += inliers[i] ? 0 : 1;
  }
  if (r.kept_count < params_.controller.min_pairs) r.estimate.reset();
}

std::optional<Estimator> parse_estimator(const std::string& s) {
  if (s == "dlt") return Estimator::Dlt;
  if (s == "ransac") return Estimator::Ransac;
  if (s == "lmeds") return Estimator::Lmeds;
  return std::nullopt;
}

}  // namespace uwme::host
