// Use-first and use-last mosaic, cut-out and overlap (thesis 4.2.2, eq. 4.1).
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "host_model/mosaic.h"

namespace uwme::host {
namespace {

Homography translation(double tx, double ty) {
  Homography h = Homography::Identity();
  h(0, 2) = tx;
  h(1, 2) = ty;
  return h;
}

// Written mosaic pixels holding `value`.
int written_with(const Mosaic& m, unsigned char value) {
  return cv::countNonZero((m.image() == value) & m.written());
}

cv::Mat load_grey(const char* name) {
  return cv::imread(std::string(UWME_OPENCV_SAMPLES_DIR) + "/" + name, cv::IMREAD_GRAYSCALE);
}

TEST(HostMosaic, UseFirstWritesEachPixelOnce) {
  Mosaic m;
  const cv::Mat a(80, 100, CV_8U, cv::Scalar(50)), b(80, 100, CV_8U, cv::Scalar(200));
  ASSERT_TRUE(m.add(a, Homography::Identity()));
  EXPECT_EQ(m.pixels_written(), 8000);
  ASSERT_TRUE(m.add(b, translation(40, 30)));
  // Union of two 100×80 rectangles overlapping in 60×50.
  EXPECT_EQ(m.pixels_written(), 2 * 8000 - 60 * 50);
  EXPECT_EQ(m.offset(), cv::Point(0, 0));
  ASSERT_EQ(m.image().size(), cv::Size(140, 110));
  EXPECT_EQ(cv::countNonZero(m.written()), m.pixels_written());
  // The overlap keeps the first frame's value; b only where a did not reach.
  EXPECT_EQ(m.image().at<unsigned char>(50, 70), 50);   // inside both
  EXPECT_EQ(m.image().at<unsigned char>(79, 99), 50);
  EXPECT_EQ(m.image().at<unsigned char>(80, 99), 200);  // below a
  EXPECT_EQ(m.image().at<unsigned char>(30, 100), 200);  // right of a
  EXPECT_EQ(m.written().at<unsigned char>(0, 139), 0);  // in neither
  EXPECT_EQ(m.written().at<unsigned char>(109, 0), 0);
  EXPECT_EQ(written_with(m, 50), 8000);
  EXPECT_EQ(written_with(m, 200), 8000 - 3000);
  // Adding the same frame again writes nothing.
  ASSERT_TRUE(m.add(b, translation(40, 30)));
  EXPECT_EQ(m.pixels_written(), 13000);
}

TEST(HostMosaic, UseLastOverwritesTheOverlap) {
  Mosaic m(16384, MosaicBlend::UseLast);
  const cv::Mat a(80, 100, CV_8U, cv::Scalar(50)), b(80, 100, CV_8U, cv::Scalar(200));
  ASSERT_TRUE(m.add(a, Homography::Identity()));
  ASSERT_TRUE(m.add(b, translation(40, 30)));
  // The same union as with use-first, counted once per pixel ...
  EXPECT_EQ(m.pixels_written(), 2 * 8000 - 60 * 50);
  EXPECT_EQ(cv::countNonZero(m.written()), m.pixels_written());
  // ... but the 60×50 overlap shows b, the last frame; a only where b did not reach.
  EXPECT_EQ(m.image().at<unsigned char>(50, 70), 200);  // inside both
  EXPECT_EQ(m.image().at<unsigned char>(30, 40), 200);  // b's top-left corner
  EXPECT_EQ(m.image().at<unsigned char>(29, 40), 50);   // just above b
  EXPECT_EQ(m.image().at<unsigned char>(30, 39), 50);   // just left of b
  EXPECT_EQ(written_with(m, 50), 8000 - 3000);
  EXPECT_EQ(written_with(m, 200), 8000);
  // A cut at b's pose is b again.
  const cv::Mat cut = m.cut(translation(40, 30), b.size(), cv::Mat());
  EXPECT_EQ(cv::countNonZero(cut != 200), 0);
}

TEST(HostMosaic, CanvasGrowsWithNegativeOffsets) {
  Mosaic m;
  const cv::Mat a(80, 100, CV_8U, cv::Scalar(10)), b(80, 100, CV_8U, cv::Scalar(20)),
      c(80, 100, CV_8U, cv::Scalar(30));
  ASSERT_TRUE(m.add(a, Homography::Identity()));
  ASSERT_TRUE(m.add(b, translation(-30, -20)));
  EXPECT_EQ(m.offset(), cv::Point(30, 20));
  EXPECT_EQ(m.image().size(), cv::Size(130, 100));
  EXPECT_EQ(m.image().at<unsigned char>(0, 0), 20);    // frame-0 (−30, −20)
  EXPECT_EQ(m.image().at<unsigned char>(20, 30), 10);  // frame-0 (0, 0) is still a's
  ASSERT_TRUE(m.add(c, translation(50, -45)));
  EXPECT_EQ(m.offset(), cv::Point(30, 45));
  EXPECT_EQ(m.image().size(), cv::Size(180, 125));
  EXPECT_EQ(m.image().at<unsigned char>(0, 179), 30);
  EXPECT_EQ(m.image().at<unsigned char>(45, 30), 10);
  EXPECT_EQ(m.pixels_written(), cv::countNonZero(m.written()));
  // A half-pixel shift still covers exactly w×h pixels (footprint = pixel area).
  Mosaic h;
  ASSERT_TRUE(h.add(a, translation(-10.5, 0.25)));
  EXPECT_EQ(h.pixels_written(), 8000);
  EXPECT_EQ(h.offset(), cv::Point(11, 0));  // frame-0 x from −11
}

TEST(HostMosaic, CutOfAJustAddedFrameReproducesIt) {
  cv::Mat img = load_grey("graf1.png");
  ASSERT_FALSE(img.empty());
  cv::Mat frame;
  cv::resize(img, frame, cv::Size(420, 288), 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(frame, frame, cv::Size(0, 0), 1.2);
  {
    Mosaic m;
    ASSERT_TRUE(m.add(frame, Homography::Identity()));
    const cv::Mat back = m.cut(Homography::Identity(), frame.size(), cv::Mat());
    EXPECT_EQ(cv::norm(back, frame, cv::NORM_INF), 0.0);
  }
  // A rotated, scaled, perspective pose: two bilinear resamplings, small error.
  Homography pose;
  const double a = 10 * CV_PI / 180, s = 1.1;
  pose << s * std::cos(a), -s * std::sin(a), 35, s * std::sin(a), s * std::cos(a), -60, 1e-4, -5e-5, 1;
  Mosaic m;
  ASSERT_TRUE(m.add(frame, pose));
  EXPECT_GT(m.offset().y, 0);  // the footprint reaches negative frame-0 y
  const cv::Mat fill(frame.size(), CV_8U, cv::Scalar(0));
  const cv::Mat back = m.cut(pose, frame.size(), fill);
  const cv::Rect inner(4, 4, frame.cols - 8, frame.rows - 8);
  cv::Mat diff;
  cv::absdiff(back(inner), frame(inner), diff);
  const double mean = cv::mean(diff)[0];
  double mx = 0;
  cv::minMaxLoc(diff, nullptr, &mx);
  EXPECT_LT(mean, 1.5);
  EXPECT_LE(mx, 25);
  // The footprint area in the mosaic ≈ |det| scale² · w·h.
  EXPECT_NEAR(double(m.pixels_written()) / (420.0 * 288 * s * s), 1.0, 0.05);
}

TEST(HostMosaic, CutTakesUncoveredPixelsFromFill) {
  Mosaic m;
  const cv::Mat a(60, 80, CV_8U, cv::Scalar(100));
  ASSERT_TRUE(m.add(a, Homography::Identity()));
  const cv::Mat fill(60, 80, CV_8U, cv::Scalar(7));
  const cv::Mat c = m.cut(translation(50, 0), a.size(), fill);  // camera 50 px to the right
  for (int x = 0; x < 80; ++x) {
    const int want = x + 50 <= 79 ? 100 : 7;
    EXPECT_EQ(c.at<unsigned char>(30, x), want) << x;
  }
  // Empty mosaic: everything from fill; empty fill: 0.
  EXPECT_EQ(cv::norm(Mosaic().cut(Homography::Identity(), a.size(), fill), fill, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::countNonZero(m.cut(translation(500, 0), a.size(), cv::Mat())), 0);
}

TEST(HostMosaic, AddRefusesUnboundedFootprints) {
  Mosaic m;
  const cv::Mat a(60, 80, CV_8U, cv::Scalar(100));
  Homography h = Homography::Identity();
  h(2, 0) = -1.0 / 40;  // the line at infinity x = 40 crosses the frame
  EXPECT_FALSE(m.add(a, h));
  EXPECT_TRUE(m.empty());
  Homography huge = Homography::Identity() * 1.0;
  huge(0, 0) = huge(1, 1) = 1e4;
  EXPECT_FALSE(m.add(a, huge));
  EXPECT_EQ(m.pixels_written(), 0);
}

TEST(HostMosaic, OverlapFractionOfKnownMotions) {
  const cv::Size s(420, 288);
  EXPECT_NEAR(overlap_fraction(Homography::Identity(), s, s), 1.0, 1e-6);
  EXPECT_NEAR(overlap_fraction(translation(210, 0), s, s), 0.5, 1e-6);
  EXPECT_NEAR(overlap_fraction(translation(-210, 0), s, s), 0.5, 1e-6);
  EXPECT_NEAR(overlap_fraction(translation(0, 144), s, s), 0.5, 1e-6);
  EXPECT_NEAR(overlap_fraction(translation(105, 72), s, s), 0.75 * 0.75, 1e-6);
  EXPECT_EQ(overlap_fraction(translation(500, 0), s, s), 0.0);
  EXPECT_EQ(overlap_fraction(translation(-421, 300), s, s), 0.0);
  // 90° rotation of a square about its centre: full overlap.
  Homography r;
  r << 0, -1, 199, 1, 0, 0, 0, 0, 1;  // (x, y) → (199 − y, x) for a 200×200 image
  EXPECT_NEAR(overlap_fraction(r, {200, 200}, {200, 200}), 1.0, 1e-6);
  // 45° rotation of a square about its centre: the octagon of area (2√2 − 2)·a².
  const double a = CV_PI / 4, c = 99.5;
  Homography q;
  q << std::cos(a), -std::sin(a), c - std::cos(a) * c + std::sin(a) * c,
       std::sin(a), std::cos(a), c - std::sin(a) * c - std::cos(a) * c, 0, 0, 1;
  EXPECT_NEAR(overlap_fraction(q, {200, 200}, {200, 200}), 2 * std::sqrt(2.0) - 2, 1e-5);
  // Scale: a half-size footprint entirely inside the reference covers 1/4 of w·h, but
  // all of it lies in the reference.
  Homography half = Homography::Identity();
  half(0, 0) = half(1, 1) = 0.5;
  EXPECT_NEAR(overlap_fraction(half, s, s), 0.25, 1e-6);
  EXPECT_NEAR(footprint_fraction_in_reference(half, s, s), 1.0, 1e-6);
  // A footprint across the line at infinity.
  Homography inf = Homography::Identity();
  inf(2, 0) = -1.0 / 100;
  EXPECT_EQ(overlap_fraction(inf, s, s), 0.0);
}

}  // namespace
}  // namespace uwme::host
