#pragma once
// Helpers shared by the reference-model tests: real images from opencv-doc, seeded
// random images, and brute-force / OpenCV computations of the SPEC's definitions that
// serve as the independent expected values. Nothing here calls the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "reference_model/mncc.h"

namespace uwme_test {

inline std::string sample_path(const std::string& name) {
  return std::string(UWME_OPENCV_SAMPLES_DIR) + "/" + name;
}

// An opencv-doc sample as 8-bit grey (colour converted by imread). Fails the test
// (and returns an empty Mat) if the file is missing: install opencv-doc.
inline cv::Mat load_grey(const std::string& name) {
  cv::Mat g = cv::imread(sample_path(name), cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(g.empty()) << "cannot read " << sample_path(name) << " (package opencv-doc)";
  return g;
}

inline cv::Mat crop(const cv::Mat& img, int x0, int y0, int w, int h) {
  return img(cv::Rect(x0, y0, w, h)).clone();
}

// The centred w×h crop (every sample used is at least 420×288).
inline cv::Mat crop_centre(const cv::Mat& img, int w, int h) {
  if (img.empty()) return img;
  if (img.cols < w || img.rows < h) {
    cv::Mat r;
    cv::resize(img, r, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    return r;
  }
  return crop(img, (img.cols - w) / 2, (img.rows - h) / 2, w, h);
}

// A PAL-field-sized (420×288) grey sample.
inline cv::Mat sample_420x288(const std::string& name) { return crop_centre(load_grey(name), 420, 288); }

inline const std::vector<std::string>& real_samples() {
  static const std::vector<std::string> s = {"graf1.png", "graf3.png", "aero1.jpg", "aero3.jpg",
                                             "rubberwhale1.png", "basketball1.png"};
  return s;
}

inline cv::Mat random_image(int w, int h, std::uint32_t seed, int lo = 0, int hi = 255) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(lo, hi);
  cv::Mat m(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(d(rng));
  return m;
}

// Random image smoothed a little, so that it has structure at several scales.
inline cv::Mat random_smooth_image(int w, int h, std::uint32_t seed) {
  cv::Mat r = random_image(w, h, seed), s;
  cv::GaussianBlur(r, s, cv::Size(5, 5), 1.2);
  return s;
}

// ---------------------------------------------------------------------------
// Corner detector, computed independently with OpenCV (docs/reference_model.md,
// eq. 6.1–6.4).

struct CvCornerness {
  int w = 0, h = 0;
  cv::Mat ix, iy;          // CV_64F, Prewitt, valid in [1, W−2] × [1, H−2]
  cv::Mat a, b, c;         // CV_64F, 3×3 sums of products, valid in [2, W−3] × [2, H−3]
  cv::Mat p;               // CV_64F, thresholded and saturated P, 0 outside [2, W−3] × [2, H−3]
  cv::Mat is_max;          // CV_8U, 1 where P > 0 and P == 3×3 dilation of P, 0 in the 3-px frame
};

inline std::int64_t expected_p(std::int64_t a, std::int64_t b, std::int64_t c, int lambda, int p_bits) {
  const std::int64_t full = (a - lambda) * (c - lambda) - b * b;  // eq. 6.3
  if (!(full > 0 && a > lambda)) return 0;                         // eq. 6.4
  const std::int64_t sat = (std::int64_t{1} << p_bits) - 1;
  return std::min(full, sat);
}

// The 3×3 non-maximum suppression by OpenCV: 1 where P > 0 and P equals its 3×3
// dilation, 0 in the 3-px frame (CV_64F P in, CV_8U out).
inline cv::Mat nms_by_dilation(const cv::Mat& p) {
  cv::Mat dil;
  cv::dilate(p, dil, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  cv::Mat is_max = cv::Mat::zeros(p.rows, p.cols, CV_8U);
  for (int y = 3; y < p.rows - 3; ++y)
    for (int x = 3; x < p.cols - 3; ++x) {
      const double v = p.at<double>(y, x);
      is_max.at<std::uint8_t>(y, x) = (v > 0 && v == dil.at<double>(y, x)) ? 1 : 0;
    }
  return is_max;
}

inline CvCornerness cv_cornerness(const cv::Mat& grey, int lambda, int p_bits) {
  CvCornerness r;
  r.w = grey.cols;
  r.h = grey.rows;
  // filter2D correlates: H gives right column − left column, V bottom row − top row.
  const cv::Mat H = (cv::Mat_<double>(3, 3) << -1, 0, 1, -1, 0, 1, -1, 0, 1);
  const cv::Mat V = (cv::Mat_<double>(3, 3) << -1, -1, -1, 0, 0, 0, 1, 1, 1);
  cv::filter2D(grey, r.ix, CV_64F, H, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::filter2D(grey, r.iy, CV_64F, V, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  const cv::Mat ixx = r.ix.mul(r.ix), ixy = r.ix.mul(r.iy), iyy = r.iy.mul(r.iy);
  cv::boxFilter(ixx, r.a, CV_64F, cv::Size(3, 3), cv::Point(-1, -1), false, cv::BORDER_REPLICATE);
  cv::boxFilter(ixy, r.b, CV_64F, cv::Size(3, 3), cv::Point(-1, -1), false, cv::BORDER_REPLICATE);
  cv::boxFilter(iyy, r.c, CV_64F, cv::Size(3, 3), cv::Point(-1, -1), false, cv::BORDER_REPLICATE);
  r.p = cv::Mat::zeros(r.h, r.w, CV_64F);
  for (int y = 2; y < r.h - 2; ++y)
    for (int x = 2; x < r.w - 2; ++x)
      r.p.at<double>(y, x) = static_cast<double>(
          expected_p(std::llround(r.a.at<double>(y, x)), std::llround(r.b.at<double>(y, x)),
                     std::llround(r.c.at<double>(y, x)), lambda, p_bits));
  r.is_max = nms_by_dilation(r.p);
  return r;
}

struct BfCorner {
  int x, y;
  std::int64_t p;
};

// NMS survivors at least max(margin, 3) pixels from every border, in raster order.
inline std::vector<BfCorner> survivors_raster(const CvCornerness& m, int margin) {
  const int mg = std::max(margin, 3);
  std::vector<BfCorner> s;
  for (int y = mg; y < m.h - mg; ++y)
    for (int x = mg; x < m.w - mg; ++x)
      if (m.is_max.at<std::uint8_t>(y, x)) s.push_back({x, y, static_cast<std::int64_t>(m.p.at<double>(y, x))});
  return s;
}

// The N best by a stable sort: P descending, raster order on ties.
inline std::vector<BfCorner> best_n_stable(std::vector<BfCorner> s, int n) {
  std::stable_sort(s.begin(), s.end(), [](const BfCorner& a, const BfCorner& b) { return a.p > b.p; });
  if (static_cast<int>(s.size()) > n) s.resize(n);
  return s;
}

// ---------------------------------------------------------------------------
// MNCC of eq. 4.16–4.18 in long double, literally: means, deviations, variances.
inline long double mncc_ref(const cv::Mat& cur, int cx, int cy, const cv::Mat& ref, int rx, int ry, int n,
                            bool* flat = nullptr) {
  const int a = (n - 1) / 2;
  long double mc = 0, mr = 0;
  for (int j = -a; j <= a; ++j)
    for (int i = -a; i <= a; ++i) {
      mc += cur.at<std::uint8_t>(cy + j, cx + i);
      mr += ref.at<std::uint8_t>(ry + j, rx + i);
    }
  mc /= n * n;  // eq. 4.17
  mr /= n * n;
  long double cov = 0, vc = 0, vr = 0;
  for (int j = -a; j <= a; ++j)
    for (int i = -a; i <= a; ++i) {
      const long double dc = cur.at<std::uint8_t>(cy + j, cx + i) - mc;
      const long double dr = ref.at<std::uint8_t>(ry + j, rx + i) - mr;
      cov += dc * dr;
      vc += dc * dc;
      vr += dr * dr;
    }
  vc /= n * n;  // σ² of eq. 4.16
  vr /= n * n;
  const bool is_flat = !(vc > 0) || !(vr > 0);
  if (flat) *flat = is_flat;
  if (is_flat) return 0;
  return cov / (static_cast<long double>(n) * n * std::sqrt(vc * vr));  // eq. 4.18
}

// Eq. 6.7 from a window pair's five sums, in long double (the MNCC tests' reference).
inline long double eq67(const uwme::WindowSums& s, int n) {
  const long double n2 = static_cast<long double>(n) * n;
  const long double num = n2 * s.sum3 - static_cast<long double>(s.sum1) * s.sum5;
  const long double d = (n2 * s.sum2 - static_cast<long double>(s.sum1) * s.sum1) *
                        (n2 * s.sum4 - static_cast<long double>(s.sum5) * s.sum5);
  return d > 0 ? num / std::sqrt(d) : 0;
}

// Standard deviation of the n×n window centred at (x, y).
inline double window_stddev(const cv::Mat& img, int x, int y, int n) {
  const int a = (n - 1) / 2;
  cv::Scalar mean, sd;
  cv::meanStdDev(img(cv::Rect(x - a, y - a, n, n)), mean, sd);
  return sd[0];
}

// The best and second-best of matchTemplate's scores `res` (candidate (i, j) centred at
// (x0 + i, y0 + j) of `ref`), leaving out candidates whose reference window is near-flat
// (matchTemplate's score is noise there); best < −1 when every candidate is flat.
struct BestTwo {
  double best = -2, second = -2;
  cv::Point arg;
};
inline BestTwo best_two_scores(const cv::Mat& res, const cv::Mat& ref, int x0, int y0, int n) {
  BestTwo b;
  for (int j = 0; j < res.rows; ++j)
    for (int i = 0; i < res.cols; ++i) {
      if (window_stddev(ref, x0 + i, y0 + j, n) < 1) continue;
      const double v = res.at<float>(j, i);
      if (v > b.best) {
        b.second = b.best;
        b.best = v;
        b.arg = {i, j};
      } else if (v > b.second) {
        b.second = v;
      }
    }
  return b;
}

}  // namespace uwme_test
