#include "host_model/reacquire.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace uwme::host {

namespace {

constexpr int kMinSide = 64;

// The largest axis-aligned box, search px inside the anchor, where the warped frame is
// valid everywhere: its valid bounding box, shrunk until no invalid pixel is left.
cv::Rect template_box(const cv::Mat& valid, int search) {
  const cv::Rect inner(search, search, valid.cols - 2 * search, valid.rows - 2 * search);
  if (inner.width <= 0 || inner.height <= 0) return {};
  cv::Rect box = cv::boundingRect(valid) & inner;
  for (int i = 0; i < 20 && box.width >= kMinSide && box.height >= kMinSide; ++i) {
    if (cv::countNonZero(valid(box)) == box.area()) return box;
    const int dx = std::max(1, box.width / 20), dy = std::max(1, box.height / 20);
    box = cv::Rect(box.x + dx, box.y + dy, box.width - 2 * dx, box.height - 2 * dy);
  }
  return {};
}

// Best and runner-up (more than `exclusion` cells away) of a correlation map.
void peaks(const cv::Mat& scores, cv::Point& best, double& best_score, double& second, int exclusion) {
  cv::minMaxLoc(scores, nullptr, &best_score, nullptr, &best);
  cv::Mat rest = scores.clone();
  const cv::Rect around(best.x - exclusion, best.y - exclusion, 2 * exclusion + 1, 2 * exclusion + 1);
  rest(around & cv::Rect(0, 0, rest.cols, rest.rows)).setTo(-1.0);
  cv::minMaxLoc(rest, nullptr, &second);
}

}  // namespace

std::optional<Reacquired> reacquire(const cv::Mat& current, const cv::Mat& anchor, const Homography& aHc_guess,
                                    const ReacquireParams& params) {
  if (current.empty() || anchor.empty() || current.type() != CV_8UC1 || anchor.type() != CV_8UC1 ||
      !is_valid(aHc_guess))
    return std::nullopt;
  const int s = params.search_px;
  cv::Mat warped, valid;
  const cv::Mat h = to_cv(aHc_guess);
  cv::warpPerspective(current, warped, h, anchor.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::warpPerspective(cv::Mat(current.size(), CV_8UC1, cv::Scalar(255)), valid, h, anchor.size(), cv::INTER_NEAREST,
                      cv::BORDER_CONSTANT);
  const cv::Rect box = template_box(valid, s);
  if (box.width < kMinSide || box.height < kMinSide) return std::nullopt;

  // Coarse: half resolution over ±search_px.
  const cv::Rect search_box(box.x - s, box.y - s, box.width + 2 * s, box.height + 2 * s);
  cv::Mat templ_half, search_half, scores;
  cv::pyrDown(warped(box), templ_half);
  cv::pyrDown(anchor(search_box), search_half);
  cv::matchTemplate(search_half, templ_half, scores, cv::TM_CCOEFF_NORMED);
  cv::Point coarse;
  double best = 0, second = 0;
  peaks(scores, coarse, best, second, 2);
  if (!(best >= params.min_score) || best - second < params.min_margin) return std::nullopt;
  const int cx = 2 * coarse.x - s, cy = 2 * coarse.y - s;  // full-resolution offset, ±1 px

  // Fine: full resolution, ±2 px around the coarse offset (inside the anchor).
  const cv::Rect fine_box(box.x + cx - 2, box.y + cy - 2, box.width + 4, box.height + 4);
  if ((fine_box & cv::Rect(0, 0, anchor.cols, anchor.rows)) != fine_box) return std::nullopt;
  cv::matchTemplate(anchor(fine_box), warped(box), scores, cv::TM_CCOEFF_NORMED);
  cv::Point fine;
  double fine_score = 0;
  cv::minMaxLoc(scores, nullptr, &fine_score, nullptr, &fine);
  Reacquired r;
  r.score = fine_score;
  Homography correction = Homography::Identity();  // anchor → anchor: what the guess missed
  correction(0, 2) = cx + fine.x - 2;
  correction(1, 2) = cy + fine.y - 2;
  // Sub-pixel, and the rotation and scale the guess missed (a pose carried through lost
  // frames has no altitude change): OpenCV's ECC alignment of the anchor and the warped
  // frame over the box, started at the translation. anchor(x) = warped(W·x), so the
  // correction is W⁻¹. If it does not converge the translation stands.
  cv::Mat w = (cv::Mat_<float>(2, 3) << 1, 0, -correction(0, 2), 0, 1, -correction(1, 2));
  try {
    const cv::Mat mask = cv::Mat::zeros(anchor.size(), CV_8UC1);
    mask(box).setTo(255);
    cv::findTransformECC(anchor, warped, w, cv::MOTION_AFFINE,
                         cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-5), mask, 5);
    Homography ecc = Homography::Identity();
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 3; ++j) ecc(i, j) = w.at<float>(i, j);
    const Homography refined = ecc.inverse();
    // Trusted only near the translation it started from at the box's centre (not a
    // slide along a texture).
    const Eigen::Vector2d mid(box.x + 0.5 * (box.width - 1), box.y + 0.5 * (box.height - 1));
    if (refined.allFinite() && (project(refined, mid) - project(correction, mid)).norm() < 2.0) correction = refined;
  } catch (const cv::Exception& e) {
  }
  r.aHc = normalised(correction * aHc_guess);
  const Eigen::Vector2d c(0.5 * (current.cols - 1), 0.5 * (current.rows - 1));
  r.shift = project(r.aHc, c) - project(aHc_guess, c);
  return r;
}

}  // namespace uwme::host
