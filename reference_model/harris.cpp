// Harris–Stephens detector as thesis 4.3.1 states it (eq. 4.6–4.7), in double
// precision, for comparison with the accelerator's modified Tomasi–Kanade detector.
//
//   Ix, Iy   Prewitt gradients, masks H and V of eq. 4.6 (H: right column − left
//            column, V: bottom row − top row)
//   Jx = Ix², Jy = Iy², Jxy = Ix·Iy (the thesis prints "IxyIxy"; the product of the
//            two gradients is meant), each smoothed by the 3×3 Gaussian
//            [1 2 1]ᵀ[1 2 1] / 16
//   c        = (Jx + Jy) / (Jx·Jy − Jxy²)   (eq. 4.7), smaller is stronger
//   then non-minimum suppression over 3×3 and the N smallest c.
#include "reference_model/harris.h"

#include <algorithm>
#include <cstdint>
#include <limits>

namespace uwme {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// 3×3 Gaussian weights ([1 2 1]ᵀ[1 2 1]); their sum is 16.
constexpr int kGauss[3][3] = {{1, 2, 1}, {2, 4, 2}, {1, 2, 1}};

}  // namespace

cv::Mat harris_cornerness(const cv::Mat& grey) {
  CV_Assert(grey.type() == CV_8UC1);
  const int w = grey.cols, h = grey.rows;
  cv::Mat c(h, w, CV_64F, cv::Scalar(kInf));
  if (w < 5 || h < 5) return c;

  // Prewitt gradients (eq. 4.6), defined one pixel in from each border.
  std::vector<std::int64_t> ix(static_cast<size_t>(w) * h, 0), iy(ix.size(), 0);
  for (int y = 1; y < h - 1; ++y) {
    const std::uint8_t* up = grey.ptr<std::uint8_t>(y - 1);
    const std::uint8_t* mid = grey.ptr<std::uint8_t>(y);
    const std::uint8_t* dn = grey.ptr<std::uint8_t>(y + 1);
    for (int x = 1; x < w - 1; ++x) {
      ix[static_cast<size_t>(y) * w + x] = (up[x + 1] + mid[x + 1] + dn[x + 1]) - (up[x - 1] + mid[x - 1] + dn[x - 1]);
      iy[static_cast<size_t>(y) * w + x] = (dn[x - 1] + dn[x] + dn[x + 1]) - (up[x - 1] + up[x] + up[x + 1]);
    }
  }

  // Gaussian-smoothed products, defined where the 3×3 window holds only defined
  // gradients (two pixels in from each border). The weighted sums are kept as exact
  // integers (16 × the smoothed value), so the sign of the determinant is exact.
  for (int y = 2; y < h - 2; ++y) {
    double* crow = c.ptr<double>(y);
    for (int x = 2; x < w - 2; ++x) {
      std::int64_t sx = 0, sy = 0, sxy = 0;  // 16·Jx, 16·Jy, 16·Jxy
      for (int j = -1; j <= 1; ++j) {
        for (int i = -1; i <= 1; ++i) {
          const size_t k = static_cast<size_t>(y + j) * w + (x + i);
          const std::int64_t g = kGauss[j + 1][i + 1];
          sx += g * ix[k] * ix[k];
          sy += g * iy[k] * iy[k];
          sxy += g * ix[k] * iy[k];
        }
      }
      const std::int64_t det256 = sx * sy - sxy * sxy;  // 256·(Jx·Jy − Jxy²)
      if (det256 <= 0) continue;                         // undefined or not a corner: +inf
      // c = (Jx + Jy) / (Jx·Jy − Jxy²) = ((sx + sy)/16) / (det256/256) (eq. 4.7)
      crow[x] = 16.0 * static_cast<double>(sx + sy) / static_cast<double>(det256);
    }
  }
  return c;
}

std::vector<HarrisCorner> detect_harris(const cv::Mat& grey, int n_points, int margin) {
  const cv::Mat c = harris_cornerness(grey);
  const int w = c.cols, h = c.rows;
  // c is finite at most two pixels in from the border; the 3×3 suppression needs one
  // more, so the margin is at least 3 (as in the corner detector).
  const int m = std::max(margin, 3);
  std::vector<HarrisCorner> survivors;
  for (int y = m; y < h - m; ++y) {
    for (int x = m; x < w - m; ++x) {
      const double v = c.at<double>(y, x);
      if (!(v < kInf)) continue;
      // Non-minimum suppression: keep v only if it is ≤ each of its 8 neighbours.
      bool is_min = true;
      for (int j = -1; j <= 1 && is_min; ++j)
        for (int i = -1; i <= 1; ++i)
          if ((i || j) && c.at<double>(y + j, x + i) < v) {
            is_min = false;
            break;
          }
      if (is_min) survivors.push_back({x, y, v});
    }
  }
  // Smallest c first; survivors are in raster order, so a stable sort sends ties to the
  // earlier pixel.
  std::stable_sort(survivors.begin(), survivors.end(),
                   [](const HarrisCorner& a, const HarrisCorner& b) { return a.c < b.c; });
  if (n_points >= 0 && static_cast<int>(survivors.size()) > n_points) survivors.resize(n_points);
  return survivors;
}

}  // namespace uwme
