// Harris–Stephens (eq. 4.6–4.7) against an OpenCV pipeline, and on a synthetic image.
#include "reference_model/harris.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/reference_model/ref_test_util.h"

namespace {

using namespace uwme;
using namespace uwme_test;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Prewitt by filter2D, products, 3×3 Gaussian by cv::GaussianBlur (ksize 3, σ from
// ksize: OpenCV's fixed kernel [1/4 1/2 1/4]), eq. 4.7; +inf where det ≤ 0 and in the
// 2-px frame where the windows leave the image.
cv::Mat cv_harris(const cv::Mat& grey) {
  const cv::Mat H = (cv::Mat_<double>(3, 3) << -1, 0, 1, -1, 0, 1, -1, 0, 1);
  const cv::Mat V = (cv::Mat_<double>(3, 3) << -1, -1, -1, 0, 0, 0, 1, 1, 1);
  cv::Mat ix, iy;
  cv::filter2D(grey, ix, CV_64F, H, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::filter2D(grey, iy, CV_64F, V, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::Mat jx, jy, jxy;
  cv::GaussianBlur(ix.mul(ix), jx, cv::Size(3, 3), 0, 0, cv::BORDER_REPLICATE);
  cv::GaussianBlur(iy.mul(iy), jy, cv::Size(3, 3), 0, 0, cv::BORDER_REPLICATE);
  cv::GaussianBlur(ix.mul(iy), jxy, cv::Size(3, 3), 0, 0, cv::BORDER_REPLICATE);
  cv::Mat c(grey.size(), CV_64F, cv::Scalar(kInf));
  for (int y = 2; y < grey.rows - 2; ++y)
    for (int x = 2; x < grey.cols - 2; ++x) {
      const double a = jx.at<double>(y, x), b = jy.at<double>(y, x), d = jxy.at<double>(y, x);
      const double det = a * b - d * d;
      if (det > 0) c.at<double>(y, x) = (a + b) / det;
    }
  return c;
}

TEST(Harris, GaussianBlurIsTheBinomialKernel) {
  // The independent pipeline's 3×3 Gaussian is [1 2 1]ᵀ[1 2 1] / 16, as the thesis means.
  const cv::Mat img = random_image(50, 40, 8);
  cv::Mat f, b, g;
  img.convertTo(f, CV_64F);
  cv::GaussianBlur(f, g, cv::Size(3, 3), 0, 0, cv::BORDER_REPLICATE);
  const cv::Mat k = (cv::Mat_<double>(3, 3) << 1, 2, 1, 2, 4, 2, 1, 2, 1) / 16.0;
  cv::filter2D(f, b, CV_64F, k, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  EXPECT_LT(cv::norm(g, b, cv::NORM_INF), 1e-12);
}

TEST(Harris, CornernessMatchesOpenCVPipeline) {
  std::vector<cv::Mat> imgs;
  for (const auto& n : real_samples()) imgs.push_back(sample_420x288(n));
  imgs.push_back(random_image(97, 61, 12));
  for (const cv::Mat& img : imgs) {
    const cv::Mat got = harris_cornerness(img), want = cv_harris(img);
    ASSERT_EQ(got.type(), CV_64F);
    ASSERT_EQ(got.size(), img.size());
    int bad = 0, finite = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const double g = got.at<double>(y, x), w = want.at<double>(y, x);
        if (std::isinf(w)) {
          if (!(std::isinf(g) && g > 0) && ++bad < 5) ADD_FAILURE() << x << "," << y << ": " << g << " want +inf";
          continue;
        }
        ++finite;
        if (!(std::fabs(g - w) <= 1e-12 * std::fabs(w)) && ++bad < 5)
          ADD_FAILURE() << x << "," << y << ": " << g << " want " << w;
      }
    EXPECT_EQ(bad, 0);
    EXPECT_GT(finite, img.total() / 4);
  }
}

TEST(Harris, DetectIsTheStableSortOfLocalMinima) {
  for (const std::string name : {"graf1.png", "aero1.jpg"}) {
    const cv::Mat img = sample_420x288(name);
    const cv::Mat c = cv_harris(img);
    cv::Mat ero;
    cv::erode(c, ero, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
    for (int margin : {3, 14}) {
      std::vector<HarrisCorner> want;
      for (int y = margin; y < img.rows - margin; ++y)
        for (int x = margin; x < img.cols - margin; ++x) {
          const double v = c.at<double>(y, x);
          if (std::isfinite(v) && v == ero.at<double>(y, x)) want.push_back({x, y, v});
        }
      std::stable_sort(want.begin(), want.end(), [](const HarrisCorner& a, const HarrisCorner& b) { return a.c < b.c; });
      want.resize(100);
      const auto got = detect_harris(img, 100, margin);
      ASSERT_EQ(got.size(), want.size());
      for (size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].x, want[i].x) << name << " #" << i;
        EXPECT_EQ(got[i].y, want[i].y) << name << " #" << i;
        EXPECT_NEAR(got[i].c, want[i].c, 1e-12 * want[i].c);
      }
    }
  }
}

TEST(Harris, FindsTheCornersOfBrightRectangles) {
  cv::Mat img(288, 420, CV_8UC1, cv::Scalar(30));
  const std::vector<cv::Rect> rects = {{40, 30, 80, 50}, {200, 60, 60, 90}, {300, 180, 90, 70}, {60, 170, 50, 60}};
  std::vector<cv::Point> truth;
  for (const auto& r : rects) {
    cv::rectangle(img, r, cv::Scalar(210), cv::FILLED);
    truth.push_back({r.x, r.y});
    truth.push_back({r.x + r.width - 1, r.y});
    truth.push_back({r.x, r.y + r.height - 1});
    truth.push_back({r.x + r.width - 1, r.y + r.height - 1});
  }
  const auto got = detect_harris(img, static_cast<int>(truth.size()), 5);
  ASSERT_EQ(got.size(), truth.size());
  auto near = [](cv::Point a, cv::Point b) { return std::abs(a.x - b.x) <= 2 && std::abs(a.y - b.y) <= 2; };
  for (const auto& g : got) {
    bool ok = false;
    for (const auto& t : truth) ok |= near({g.x, g.y}, t);
    EXPECT_TRUE(ok) << "spurious corner at " << g.x << "," << g.y;
    EXPECT_TRUE(std::isfinite(g.c));
    EXPECT_GT(g.c, 0);
  }
  for (const auto& t : truth) {
    bool ok = false;
    for (const auto& g : got) ok |= near({g.x, g.y}, t);
    EXPECT_TRUE(ok) << "corner " << t << " not found";
  }
  for (size_t i = 1; i < got.size(); ++i) EXPECT_LE(got[i - 1].c, got[i].c) << "smallest c first";
}

}  // namespace
