// Use-first and use-last mosaic, cut-out and overlap (thesis 4.2.2, eq. 4.1).
#include <algorithm>
#include <cmath>
#include <random>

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

// The straightforward mosaic: every pixel of the canvas box tested and sampled on its own,
// through the Eigen product (the first version of Mosaic::add/cut, before they were
// written row by row). The real one must give the same canvas, bit for bit.
struct PlainMosaic {
  cv::Mat image, written;
  cv::Point offset{0, 0};
  long long pixels = 0;

  template <typename T>
  static double bilinear(const cv::Mat& img, double x, double y) {
    const double cx = std::clamp(x, 0.0, double(img.cols - 1)), cy = std::clamp(y, 0.0, double(img.rows - 1));
    const int x0 = static_cast<int>(std::floor(cx)), y0 = static_cast<int>(std::floor(cy));
    const int x1 = std::min(x0 + 1, img.cols - 1), y1 = std::min(y0 + 1, img.rows - 1);
    const double fx = cx - x0, fy = cy - y0;
    const double top = (1 - fx) * double(img.at<T>(y0, x0)) + fx * double(img.at<T>(y0, x1));
    const double bot = (1 - fx) * double(img.at<T>(y1, x0)) + fx * double(img.at<T>(y1, x1));
    return (1 - fy) * top + fy * bot;
  }

  template <typename T>
  void add(const cv::Mat& frame, const Homography& mHc, bool overwrite) {
    const Homography inv = mHc.inverse();
    // Every mosaic pixel within a wide box around the footprint (frame-0 coordinates).
    std::vector<cv::Point> hits;
    std::vector<cv::Point2d> at;
    for (int Y = -400; Y < 600; ++Y)
      for (int X = -400; X < 600; ++X) {
        const Eigen::Vector3d q = inv * Eigen::Vector3d(X, Y, 1.0);
        if (!(q.z() != 0)) continue;
        const double x = q.x() / q.z(), y = q.y() / q.z();
        if (x >= -0.5 && x < frame.cols - 0.5 && y >= -0.5 && y < frame.rows - 0.5) {
          hits.emplace_back(X, Y);
          at.emplace_back(x, y);
        }
      }
    ASSERT_FALSE(hits.empty());
    const cv::Rect box = cv::boundingRect(hits);
    const cv::Rect have = image.empty() ? box : (cv::Rect(-offset.x, -offset.y, image.cols, image.rows) | box);
    cv::Mat img = cv::Mat::zeros(have.size(), frame.type()), wr = cv::Mat::zeros(have.size(), CV_8U);
    if (!image.empty()) {
      const cv::Rect old(-offset.x - have.x, -offset.y - have.y, image.cols, image.rows);
      image.copyTo(img(old));
      written.copyTo(wr(old));
    }
    image = img;
    written = wr;
    offset = -have.tl();
    for (std::size_t i = 0; i < hits.size(); ++i) {
      const int u = hits[i].x + offset.x, v = hits[i].y + offset.y;
      if (written.at<unsigned char>(v, u) && !overwrite) continue;
      image.at<T>(v, u) = cv::saturate_cast<T>(bilinear<T>(frame, at[i].x, at[i].y));
      pixels += written.at<unsigned char>(v, u) == 0;
      written.at<unsigned char>(v, u) = 255;
    }
  }

  template <typename T>
  cv::Mat cut(const Homography& mHc, cv::Size size, const cv::Mat& fill) const {
    cv::Mat out(size, image.type());
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        out.at<T>(y, x) = fill.at<T>(y, x);
        const Eigen::Vector3d q = mHc * Eigen::Vector3d(x, y, 1.0);
        if (!(q.z() > 0) && !(q.z() < 0)) continue;
        const double u = q.x() / q.z() + offset.x, v = q.y() / q.z() + offset.y;
        if (!std::isfinite(u) || !std::isfinite(v)) continue;
        const double nu = std::floor(u + 0.5), nv = std::floor(v + 0.5);
        if (nu < 0 || nv < 0 || nu >= image.cols || nv >= image.rows) continue;
        if (!written.at<unsigned char>(static_cast<int>(nv), static_cast<int>(nu))) continue;
        const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
        const double fu = u - u0, fv = v - v0;
        double acc = 0, wsum = 0;
        for (int dv = 0; dv <= 1; ++dv)
          for (int du = 0; du <= 1; ++du) {
            const int uu = u0 + du, vv = v0 + dv;
            if (uu < 0 || vv < 0 || uu >= image.cols || vv >= image.rows || !written.at<unsigned char>(vv, uu)) continue;
            const double w = (du ? fu : 1 - fu) * (dv ? fv : 1 - fv);
            acc += w * double(image.at<T>(vv, uu));
            wsum += w;
          }
        if (wsum > 0) out.at<T>(y, x) = cv::saturate_cast<T>(acc / wsum);
      }
    return out;
  }
};

// A random camera pose near the start: rotation, scale, shift, and perspective or not.
Homography random_pose(std::mt19937& rng, bool perspective) {
  std::uniform_real_distribution<double> angle(-0.6, 0.6), scale(0.8, 1.25), shift(-150, 150), persp(-4e-4, 4e-4);
  const double a = angle(rng), s = scale(rng);
  Homography h;
  h << s * std::cos(a), -s * std::sin(a), shift(rng), s * std::sin(a), s * std::cos(a), shift(rng),
      perspective ? persp(rng) : 0.0, perspective ? persp(rng) : 0.0, 1;
  return h;
}

template <typename T>
void expect_same_as_plain(MosaicBlend blend, bool perspective, unsigned seed) {
  std::mt19937 rng(seed);
  cv::Mat frame(96, 140, cv::DataType<T>::type);
  cv::randu(frame, 0, 255);
  cv::GaussianBlur(frame, frame, cv::Size(0, 0), 1.0);
  Mosaic m(16384, blend);
  PlainMosaic plain;
  const bool overwrite = blend == MosaicBlend::UseLast;
  for (int k = 0; k < 8; ++k) {
    const Homography pose = k == 0 ? Homography::Identity() : random_pose(rng, perspective);
    cv::Mat f = frame + cv::Scalar(3 * k);  // each frame its own values
    ASSERT_TRUE(m.add(f, pose));
    plain.add<T>(f, pose, overwrite);
    ASSERT_EQ(m.offset(), plain.offset) << k;
    ASSERT_EQ(m.image().size(), plain.image.size()) << k;
    EXPECT_EQ(cv::norm(m.written(), plain.written, cv::NORM_INF), 0.0) << k;
    EXPECT_EQ(cv::countNonZero(m.image() != plain.image), 0) << k;
    EXPECT_EQ(m.pixels_written(), plain.pixels) << k;
    // A cut at another pose, uncovered pixels from a fill.
    const Homography at = random_pose(rng, perspective);
    cv::Mat fill(frame.size(), frame.type());
    cv::randu(fill, 0, 255);
    const cv::Mat cut = m.cut(at, frame.size(), fill), want = plain.cut<T>(at, frame.size(), fill);
    EXPECT_EQ(cv::countNonZero(cut != want), 0) << k;
  }
}

TEST(HostMosaic, RowByRowWarpAndCutEqualThePlainPerPixelOnes) {
  for (unsigned seed : {1u, 2u, 3u}) {
    expect_same_as_plain<unsigned char>(MosaicBlend::UseFirst, false, seed);
    expect_same_as_plain<unsigned char>(MosaicBlend::UseLast, false, seed);
    expect_same_as_plain<unsigned char>(MosaicBlend::UseFirst, true, seed);
    expect_same_as_plain<unsigned char>(MosaicBlend::UseLast, true, seed);
    expect_same_as_plain<float>(MosaicBlend::UseLast, true, seed);
    expect_same_as_plain<float>(MosaicBlend::UseFirst, false, seed);
  }
}

}  // namespace
}  // namespace uwme::host
