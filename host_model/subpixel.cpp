#include "host_model/subpixel.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace uwme::host {

namespace {

// Vertex of the parabola through (−1, a), (0, b), (+1, c); nullopt unless b is its maximum.
std::optional<double> parabola_peak(double a, double b, double c) {
  const double curvature = a - 2.0 * b + c;
  if (!(b >= a && b >= c) || !(curvature < 0)) return std::nullopt;
  return std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
}

}  // namespace

std::optional<Eigen::Vector2d> subpixel_match(const cv::Mat& current, cv::Point point, const cv::Mat& reference,
                                              cv::Point match, int half) {
  const cv::Rect templ_box(point.x - half, point.y - half, 2 * half + 1, 2 * half + 1);
  const cv::Rect search_box(match.x - half - 1, match.y - half - 1, 2 * half + 3, 2 * half + 3);
  if ((templ_box & cv::Rect(0, 0, current.cols, current.rows)) != templ_box ||
      (search_box & cv::Rect(0, 0, reference.cols, reference.rows)) != search_box)
    return std::nullopt;
  cv::Mat scores;  // 3×3: the candidate at (1, 1)
  cv::matchTemplate(reference(search_box), current(templ_box), scores, cv::TM_CCOEFF_NORMED);
  const auto s = [&](int dy, int dx) { return static_cast<double>(scores.at<float>(1 + dy, 1 + dx)); };
  const std::optional<double> dx = parabola_peak(s(0, -1), s(0, 0), s(0, 1));
  const std::optional<double> dy = parabola_peak(s(-1, 0), s(0, 0), s(1, 0));
  if (!dx || !dy) return std::nullopt;
  return Eigen::Vector2d(match.x + *dx, match.y + *dy);
}

}  // namespace uwme::host
