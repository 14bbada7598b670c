#pragma once
// Harris–Stephens detector as the thesis states it (eq. 4.6–4.7), for comparison with
// the modified Tomasi–Kanade detector: Prewitt gradients, products smoothed by a 3×3
// Gaussian, c = (Jx + Jy) / (Jx·Jy − Jxy²), non-minimum suppression over 3×3, and the
// N smallest c (strongest corners) where the determinant is positive.
#include <vector>

#include <opencv2/core.hpp>

namespace uwme {

struct HarrisCorner {
  int x = 0, y = 0;
  double c = 0;  // eq. 4.7, smaller is stronger
};

// c for every pixel (CV_64F, +inf where undefined or det ≤ 0).
cv::Mat harris_cornerness(const cv::Mat& grey);
std::vector<HarrisCorner> detect_harris(const cv::Mat& grey, int n_points, int margin);

}  // namespace uwme
