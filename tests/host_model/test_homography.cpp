// Homography estimation (eq. 4.5) against OpenCV and known transforms.
#include <random>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "host_model/homography.h"

namespace uwme::host {
namespace {

// Rotation by `deg` about (cx, cy), isotropic scale, translation and a perspective row.
Homography make_h(double deg, double scale, double tx, double ty, double p1, double p2) {
  const double a = deg * CV_PI / 180.0;
  Homography h;
  h << scale * std::cos(a), -scale * std::sin(a), tx,
       scale * std::sin(a), scale * std::cos(a), ty,
       p1, p2, 1.0;
  return h;
}

std::vector<PointPair> pairs_from(const Homography& h, int n, std::mt19937& rng, double noise = 0,
                                  cv::Size img = {420, 288}) {
  std::uniform_real_distribution<double> ux(0, img.width - 1), uy(0, img.height - 1);
  std::normal_distribution<double> g(0, noise > 0 ? noise : 1);
  std::vector<PointPair> out;
  for (int i = 0; i < n; ++i) {
    PointPair p;
    p.current = {ux(rng), uy(rng)};
    p.reference = project(h, p.current);
    if (noise > 0) {
      p.current += Eigen::Vector2d(g(rng), g(rng));
      p.reference += Eigen::Vector2d(g(rng), g(rng));
    }
    out.push_back(p);
  }
  return out;
}

double rel_diff(const Homography& a, const Homography& b) { return (a - b).norm() / b.norm(); }

TEST(HostHomography, DltMatchesOpenCvFindHomographyOnNoiselessPoints) {
  std::mt19937 rng(1);
  const Homography h = make_h(12, 1.08, 15.5, -9.25, 2e-4, -1.5e-4);
  const auto pairs = pairs_from(h, 40, rng);
  std::vector<cv::Point2d> src, dst;
  for (const auto& p : pairs) {
    src.emplace_back(p.current.x(), p.current.y());
    dst.emplace_back(p.reference.x(), p.reference.y());
  }
  const Homography cvh = from_cv(cv::findHomography(src, dst, 0));
  const auto dlt = estimate_homography_dlt(pairs);
  ASSERT_TRUE(dlt.has_value());
  EXPECT_DOUBLE_EQ((*dlt)(2, 2), 1.0);
  EXPECT_LE(rel_diff(*dlt, cvh), 1e-6);
  EXPECT_LE(rel_diff(*dlt, h), 1e-9);
}

TEST(HostHomography, DltRecoversKnownHomographyFromFourExactPairs) {
  const Homography h = make_h(-25, 0.85, -30, 22, -3e-4, 4e-4);
  const std::vector<Eigen::Vector2d> pts = {{10, 12}, {400, 20}, {390, 270}, {25, 260}};
  std::vector<PointPair> pairs;
  for (const auto& p : pts) pairs.push_back({p, project(h, p)});
  const auto dlt = estimate_homography_dlt(pairs);
  ASSERT_TRUE(dlt.has_value());
  EXPECT_LE(rel_diff(*dlt, h), 1e-9);
  EXPECT_LT(mean_corner_error(*dlt, h, {420, 288}), 1e-8);
  for (const auto& p : pairs) EXPECT_LT((project(*dlt, p.current) - p.reference).norm(), 1e-8);
}

TEST(HostHomography, DltRecoversKnownHomographyFromNoisyPairs) {
  std::mt19937 rng(7);
  const Homography h = make_h(8, 1.05, 12, 6, 1e-4, 2e-4);
  const auto pairs = pairs_from(h, 100, rng, 0.5);  // σ = 0.5 px on both points
  const auto dlt = estimate_homography_dlt(pairs);
  ASSERT_TRUE(dlt.has_value());
  const double err = mean_corner_error(*dlt, h, {420, 288});
  EXPECT_LT(err, 0.5) << "mean grid error " << err << " px";
  // OpenCV's least-squares estimate on the same data is about as good.
  std::vector<cv::Point2d> src, dst;
  for (const auto& p : pairs) {
    src.emplace_back(p.current.x(), p.current.y());
    dst.emplace_back(p.reference.x(), p.reference.y());
  }
  const Homography cvh = from_cv(cv::findHomography(src, dst, 0));
  EXPECT_LT(mean_corner_error(*dlt, cvh, {420, 288}), 0.3);
}

TEST(HostHomography, DltRejectsFewerThanFourPairs) {
  const std::vector<PointPair> three = {{{0, 0}, {1, 1}}, {{10, 0}, {11, 1}}, {{0, 10}, {1, 11}}};
  EXPECT_FALSE(estimate_homography_dlt(three).has_value());
  EXPECT_FALSE(estimate_homography_dlt({}).has_value());
  std::vector<bool> inl;
  EXPECT_FALSE(estimate_homography_robust(three, RobustMethod::Ransac, 3, &inl).has_value());
  EXPECT_EQ(inl.size(), 3u);
}

TEST(HostHomography, DltRejectsDegeneratePointSets) {
  std::vector<PointPair> collinear;
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector2d c(10.0 + 13 * i, 20.0 + 7.5 * i);
    collinear.push_back({c, c + Eigen::Vector2d(3, -2)});
  }
  EXPECT_FALSE(estimate_homography_dlt(collinear).has_value());
  std::vector<PointPair> same(6, PointPair{{5, 5}, {6, 6}});
  EXPECT_FALSE(estimate_homography_dlt(same).has_value());
}

TEST(HostHomography, RobustWrappersRejectGrossOutliers) {
  std::mt19937 rng(3);
  const Homography h = make_h(5, 1.0, 20, -10, 0, 0);
  auto pairs = pairs_from(h, 80, rng, 0.3);
  std::uniform_real_distribution<double> off(40, 80);
  for (int i = 0; i < 16; ++i) pairs[i * 5].reference += Eigen::Vector2d(off(rng), -off(rng));
  for (RobustMethod m : {RobustMethod::Ransac, RobustMethod::Lmeds}) {
    std::vector<bool> inl;
    const auto rh = estimate_homography_robust(pairs, m, 3.0, &inl);
    ASSERT_TRUE(rh.has_value());
    EXPECT_DOUBLE_EQ((*rh)(2, 2), 1.0);
    EXPECT_LT(mean_corner_error(*rh, h, {420, 288}), 1.0);
    ASSERT_EQ(inl.size(), pairs.size());
    for (int i = 0; i < 16; ++i) EXPECT_FALSE(inl[i * 5]) << "outlier " << i * 5;
  }
  // The plain DLT is pulled away by the same outliers.
  EXPECT_GT(mean_corner_error(*estimate_homography_dlt(pairs), h, {420, 288}), 3.0);
}

TEST(HostHomography, ProjectAndMeanCornerErrorOnKnownValues) {
  Homography t = Homography::Identity();
  t(0, 2) = 3;
  t(1, 2) = 4;
  EXPECT_DOUBLE_EQ(mean_corner_error(Homography::Identity(), t, {420, 288}), 5.0);
  // Scale by 2 about the origin: the grid point (x, y) moves by |(x, y)|; the mean over
  // the 5×5 grid is computed here independently.
  Homography s = Homography::Identity();
  s(0, 0) = s(1, 1) = 2;
  double expect = 0;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) expect += std::hypot(i * 99.0 / 4, j * 49.0 / 4);
  EXPECT_NEAR(mean_corner_error(Homography::Identity(), s, {100, 50}), expect / 25, 1e-12);
  Homography p = Homography::Identity() * 2.0;  // homogeneous scale does not matter
  p(2, 0) = 0.002;
  const Eigen::Vector2d x(100, 50);
  EXPECT_NEAR(project(p, x).x(), 200.0 / 2.2, 1e-12);
  EXPECT_NEAR(project(p, x).y(), 100.0 / 2.2, 1e-12);
}

}  // namespace
}  // namespace uwme::host
