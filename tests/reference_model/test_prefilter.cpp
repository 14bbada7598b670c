// Optional 3×3 Gaussian prefilter (thesis 4.2.2, docs/design.md#prefilter) against
// cv::filter2D.
#include "reference_model/prefilter.h"

#include <gtest/gtest.h>

#include "tests/reference_model/ref_test_util.h"

namespace {

using namespace uwme_test;

// [1 2 1; 2 4 2; 1 2 1], borders replicated, then (v + 8) >> 4 on the integer sum. OpenCV 4.6
// filter2D rejects CV_32S (no 32S→32S path), so the sum is done in CV_32F: exact up to 4080.
cv::Mat expected_prefilter(const cv::Mat& grey) {
  const cv::Mat k = (cv::Mat_<float>(3, 3) << 1, 2, 1, 2, 4, 2, 1, 2, 1);
  cv::Mat src32, sum;
  grey.convertTo(src32, CV_32F);  // filter2D has no CV_32S kernel path; sums ≤ 4080 are exact in float
  cv::filter2D(src32, sum, CV_32F, k, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::Mat s32;
  sum.convertTo(s32, CV_32S);
  cv::Mat out(grey.size(), CV_8UC1);
  for (int y = 0; y < grey.rows; ++y)
    for (int x = 0; x < grey.cols; ++x) out.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>((s32.at<int>(y, x) + 8) >> 4);
  return out;
}

TEST(Prefilter, MatchesFilter2DWithRounding) {
  std::vector<cv::Mat> imgs;
  for (const auto& n : real_samples()) imgs.push_back(sample_420x288(n));
  imgs.push_back(random_image(420, 288, 5));
  imgs.push_back(random_image(3, 3, 6));
  imgs.push_back(random_image(1, 7, 7));
  imgs.push_back(cv::Mat(20, 20, CV_8UC1, cv::Scalar(255)));
  for (const cv::Mat& img : imgs) {
    const cv::Mat got = uwme::gaussian_prefilter(img);
    ASSERT_EQ(got.type(), CV_8UC1);
    ASSERT_EQ(got.size(), img.size());
    const cv::Mat want = expected_prefilter(img);
    cv::Mat diff;
    cv::compare(got, want, diff, cv::CMP_NE);
    EXPECT_EQ(cv::countNonZero(diff), 0) << img.cols << "x" << img.rows;
  }
}

TEST(Prefilter, RoundsHalvesUp) {
  // One bright pixel of 8 on 0: the centre sums to 4·8 = 32 → 2; a 4-neighbour to
  // 2·8 = 16 → 1; a diagonal to 8 → (8 + 8) >> 4 = 1 (a half, rounded up).
  cv::Mat m(5, 5, CV_8UC1, cv::Scalar(0));
  m.at<std::uint8_t>(2, 2) = 8;
  const cv::Mat g = uwme::gaussian_prefilter(m);
  EXPECT_EQ(g.at<std::uint8_t>(2, 2), 2);
  EXPECT_EQ(g.at<std::uint8_t>(2, 1), 1);
  EXPECT_EQ(g.at<std::uint8_t>(1, 1), 1);
  EXPECT_EQ(g.at<std::uint8_t>(0, 0), 0);
  m.at<std::uint8_t>(2, 2) = 7;  // diagonal: 7 + 8 = 15 → 0
  EXPECT_EQ(uwme::gaussian_prefilter(m).at<std::uint8_t>(1, 1), 0);
}

}  // namespace
