#pragma once
// Random correlation / search windows of various statistics for the MNCC tests
// (test_mncc.cpp, test_mncc_wide.cpp): kind 0 uniform, 1 low contrast, 2 nearly flat,
// 3 binary (0/255: the largest variances, D > 2^64 at n ≥ 23), 4 a 0/255 checkerboard.
#include <algorithm>
#include <cstdint>
#include <random>

#include <opencv2/core.hpp>

namespace uwme_test {

inline cv::Mat random_window(std::mt19937& rng, int n, int kind) {
  cv::Mat m(n, n, CV_8UC1);
  const int base = static_cast<int>(rng() % 256);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      int v = 0;
      switch (kind) {
        case 0: v = static_cast<int>(rng() % 256); break;
        case 1: v = base + static_cast<int>(rng() % 9) - 4; break;
        case 2: v = base + ((rng() % 50) == 0 ? 1 : 0); break;
        case 3: v = (rng() % 2) ? 255 : 0; break;
        default: v = (y * n + x) % 2 ? 255 : 0; break;
      }
      m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
    }
  return m;
}

}  // namespace uwme_test
