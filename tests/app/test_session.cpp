// RunSession's pieces that stand on their own.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "app/session.h"

namespace uwme::app {
namespace {

bool by_norm(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

// same_pixels answers what the straightforward cv::norm test answers: every depth, one and
// three channels, equal images, one pixel changed anywhere (first, last, a middle byte of a
// wide pixel), views that are not continuous, other sizes and types, empty images.
TEST(SessionSamePixels, AnswersAsCvNorm) {
  cv::RNG rng(7);
  for (const int depth : {CV_8U, CV_8S, CV_16U, CV_16S, CV_32S, CV_32F, CV_64F})
    for (const int cn : {1, 3}) {
      cv::Mat a(37, 53, CV_MAKETYPE(depth, cn));
      rng.fill(a, cv::RNG::UNIFORM, 0, 100);
      const cv::Mat b = a.clone();
      EXPECT_TRUE(same_pixels(a, b));
      EXPECT_EQ(same_pixels(a, b), by_norm(a, b));
      for (const cv::Point at : {cv::Point(0, 0), cv::Point(52, 36), cv::Point(20, 11)}) {
        cv::Mat c = a.clone();
        c.ptr(at.y)[at.x * c.elemSize() + c.elemSize() - 1] ^= 1;
        EXPECT_FALSE(same_pixels(a, c)) << depth << " " << cn << " " << at;
        EXPECT_EQ(same_pixels(a, c), by_norm(a, c));
      }
      const cv::Mat roi_a = a(cv::Rect(3, 2, 30, 20)), roi_b = b(cv::Rect(3, 2, 30, 20));
      EXPECT_EQ(same_pixels(roi_a, roi_b), by_norm(roi_a, roi_b));
      EXPECT_TRUE(same_pixels(roi_a, roi_b));
      const cv::Mat shifted = b(cv::Rect(4, 2, 30, 20));
      EXPECT_EQ(same_pixels(roi_a, shifted), by_norm(roi_a, shifted));
      EXPECT_FALSE(same_pixels(a, a(cv::Rect(0, 0, 52, 37))));
      EXPECT_FALSE(same_pixels(a, cv::Mat(a.size(), CV_MAKETYPE(depth == CV_8U ? CV_8S : CV_8U, cn), cv::Scalar(0))));
    }
  // Floating point's own cases go to cv::norm: −0 equals +0.
  const cv::Mat plus(4, 4, CV_32F, cv::Scalar(0.0)), minus(4, 4, CV_32F, cv::Scalar(-0.0));
  EXPECT_EQ(same_pixels(plus, minus), by_norm(plus, minus));
  EXPECT_TRUE(same_pixels(cv::Mat(), cv::Mat()));
  EXPECT_EQ(same_pixels(cv::Mat(), cv::Mat()), by_norm(cv::Mat(), cv::Mat()));
}

}  // namespace
}  // namespace uwme::app
