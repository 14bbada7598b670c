// correlation_3x3 (the sub-pixel refinement's scores) against cv::matchTemplate, bit for bit.
#include <cstring>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "host_model/subpixel.h"

namespace uwme::host {
namespace {

cv::Mat load_grey(const char* name) {
  return cv::imread(std::string(UWME_OPENCV_SAMPLES_DIR) + "/" + name, cv::IMREAD_GRAYSCALE);
}

// Every score's bits equal matchTemplate's.
void expect_same_bits(const cv::Mat& search, const cv::Mat& templ, const char* what) {
  cv::Mat want;
  cv::matchTemplate(search, templ, want, cv::TM_CCOEFF_NORMED);
  float got[3][3];
  correlation_3x3(search, templ, got);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const float w = want.at<float>(i, j);
      EXPECT_EQ(std::memcmp(&w, &got[i][j], sizeof(float)), 0) << what << " (" << i << ", " << j << "): " << got[i][j]
                                                                 << " vs matchTemplate " << w;
    }
}

TEST(HostSubpixel, ScoresAreMatchTemplatesBitForBit) {
  cv::Mat a = load_grey("graf1.png"), b = load_grey("graf3.png");
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  cv::resize(a, a, cv::Size(420, 288), 0, 0, cv::INTER_AREA);
  cv::resize(b, b, cv::Size(420, 288), 0, 0, cv::INTER_AREA);
  std::mt19937 rng(11);
  for (const int half : {7, 3, 5, 10}) {
    const int n = 2 * half + 1;
    std::uniform_int_distribution<int> px(4, a.cols - n - 8), py(4, a.rows - n - 8), d(-3, 3);
    for (int it = 0; it < 1500; ++it) {
      const int x = px(rng), y = py(rng);
      const cv::Mat& other = it % 2 ? a : b;  // the same image shifted, and another view
      cv::Mat templ = a(cv::Rect(x, y, n, n));
      cv::Mat search = other(cv::Rect(x - 1 + d(rng), y - 1 + d(rng), n + 2, n + 2));
      expect_same_bits(search, templ, "image windows");
      if (HasFailure()) return;
    }
  }
  // Flat and nearly flat windows and templates, saturated pixels.
  for (int v : {0, 1, 77, 254, 255}) {
    const cv::Mat flat_t(15, 15, CV_8U, cv::Scalar(v)), flat_s(17, 17, CV_8U, cv::Scalar(v));
    expect_same_bits(a(cv::Rect(40, 40, 17, 17)), flat_t, "flat template");
    expect_same_bits(flat_s, a(cv::Rect(40, 40, 15, 15)), "flat window");
    cv::Mat almost = flat_s.clone();
    almost.at<unsigned char>(8, 8) = static_cast<unsigned char>(v == 255 ? 254 : v + 1);
    expect_same_bits(almost, a(cv::Rect(90, 60, 15, 15)), "one pixel off a flat window");
  }
  cv::Mat noise(17, 17, CV_8U), tnoise(15, 15, CV_8U);
  for (int it = 0; it < 300; ++it) {
    cv::randu(noise, 0, 256);
    cv::randu(tnoise, 0, 256);
    expect_same_bits(noise, tnoise, "noise");
  }
}

}  // namespace
}  // namespace uwme::host
