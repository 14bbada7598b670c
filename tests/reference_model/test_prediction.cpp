// Fixed-point prediction of the search centre (eq. 4.3, prediction.h) against double
// projection.
#include "reference_model/prediction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using uwme::FixedHomography;
constexpr double kScale = 1 << 24;

std::array<double, 9> random_homography(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  return {1 + 0.1 * u(rng), 0.1 * u(rng),      40 * u(rng),
          0.1 * u(rng),     1 + 0.1 * u(rng), 40 * u(rng),
          2e-4 * u(rng),    2e-4 * u(rng),    1.0};
}

TEST(Prediction, FromDoubleQuantisesAndNormalises) {
  std::mt19937 rng(1);
  for (int t = 0; t < 200; ++t) {
    const auto h = random_homography(rng);
    const FixedHomography f = FixedHomography::from_double(h);
    for (int i = 0; i < 9; ++i) ASSERT_EQ(f.q[i], std::llround(h[i] * kScale)) << i;
    EXPECT_EQ(f.q[8], 1 << 24);
    // Scaling the matrix does not change it (h33 normalised to 1).
    std::array<double, 9> h2 = h;
    for (double& v : h2) v *= 2.5;
    const FixedHomography g = FixedHomography::from_double(h2);
    for (int i = 0; i < 9; ++i) EXPECT_LE(std::llabs(g.q[i] - f.q[i]), 1) << i;
    EXPECT_EQ(g.q[8], 1 << 24);
  }
}

TEST(Prediction, ProjectMatchesDoubleProjectionWithLround) {
  std::mt19937 rng(2);
  int halves = 0, checked = 0;
  for (int t = 0; t < 300; ++t) {
    const auto h = random_homography(rng);
    const FixedHomography f = FixedHomography::from_double(h);
    for (int k = 0; k < 300; ++k) {
      const int x = static_cast<int>(rng() % 420), y = static_cast<int>(rng() % 288);
      // The quantised matrix, evaluated exactly: numerators and the denominator are
      // integers (units of 2^-24).
      const long long nu = f.q[0] * x + f.q[1] * y + f.q[2];
      const long long nv = f.q[3] * x + f.q[4] * y + f.q[5];
      const long long w = f.q[6] * x + f.q[7] * y + f.q[8];
      ASSERT_GT(w, 0);
      // Exactly-half quotients may round either way in a reference; skip them.
      if ((2 * nu) % w == 0 && ((2 * nu) / w) % 2 != 0) { ++halves; continue; }
      if ((2 * nv) % w == 0 && ((2 * nv) / w) % 2 != 0) { ++halves; continue; }
      const cv::Point want(static_cast<int>(std::lround(static_cast<long double>(nu) / w)),
                           static_cast<int>(std::lround(static_cast<long double>(nv) / w)));
      const cv::Point got = f.project(x, y);
      ASSERT_EQ(got, want) << "t=" << t << " (" << x << "," << y << ")";
      // And against the unquantised double homography: within half a pixel plus the
      // effect of quantising each coefficient by at most 2^-25.
      const double wd = h[6] * x + h[7] * y + h[8];
      const double ud = (h[0] * x + h[1] * y + h[2]) / wd, vd = (h[3] * x + h[4] * y + h[5]) / wd;
      const double e = std::ldexp(1.0, -25) * (std::abs(x) + std::abs(y) + 1);
      EXPECT_LE(std::fabs(got.x - ud), 0.5 + (e + std::fabs(ud) * e) / (wd - e) + 1e-9);
      EXPECT_LE(std::fabs(got.y - vd), 0.5 + (e + std::fabs(vd) * e) / (wd - e) + 1e-9);
      ++checked;
    }
  }
  EXPECT_GT(checked, 80000);
  std::printf("%d exact-half cases skipped\n", halves);
}

TEST(Prediction, RoundsHalfAwayFromZero) {
  const FixedHomography plus = FixedHomography::from_double({1, 0, 0.5, 0, 1, -0.5, 0, 0, 1});
  EXPECT_EQ(plus.project(3, 3), cv::Point(4, 3));     // 3.5 → 4, 2.5 → 3
  EXPECT_EQ(plus.project(0, 0), cv::Point(1, -1));    // 0.5 → 1, −0.5 → −1
  const FixedHomography minus = FixedHomography::from_double({1, 0, -0.5, 0, 1, -1.5, 0, 0, 1});
  EXPECT_EQ(minus.project(0, 0), cv::Point(-1, -2));  // −0.5 → −1, −1.5 → −2
  EXPECT_EQ(minus.project(2, 2), cv::Point(2, 1));    // 1.5 → 2, 0.5 → 1
  const FixedHomography half = FixedHomography::from_double({0.5, 0, 0, 0, 0.5, 0, 0, 0, 1});
  EXPECT_EQ(half.project(5, -5), cv::Point(3, -3));   // 2.5 → 3, −2.5 → −3
}

TEST(Prediction, IdentityMapsPointsToThemselves) {
  const FixedHomography id = FixedHomography::identity();
  EXPECT_TRUE(id.is_identity());
  EXPECT_TRUE(FixedHomography::from_double({1, 0, 0, 0, 1, 0, 0, 0, 1}).is_identity());
  EXPECT_TRUE(FixedHomography::from_double({3, 0, 0, 0, 3, 0, 0, 0, 3}).is_identity());
  EXPECT_FALSE(FixedHomography::from_double({1, 0, 1, 0, 1, 0, 0, 0, 1}).is_identity());
  EXPECT_FALSE(FixedHomography::from_double({1, 0, 0, 0, 1, 0, 1e-6, 0, 1}).is_identity());
  for (int i = 0; i < 9; ++i) EXPECT_EQ(id.q[i], (i % 4 == 0) ? (1 << 24) : 0) << i;
  for (int y = -20; y < 320; y += 7)
    for (int x = -20; x < 450; x += 5) ASSERT_EQ(id.project(x, y), cv::Point(x, y));
}

TEST(Prediction, PointsAtOrBehindInfinityAreReturnedUnchanged) {
  // w = h31·x + h32·y + 1 with h31 = −1/128 (exact in Q24): w = 0 at x = 128, < 0 beyond.
  const FixedHomography f = FixedHomography::from_double({1, 0, 10, 0, 1, 10, -1.0 / 128, 0, 1});
  EXPECT_EQ(f.project(128, 50), cv::Point(128, 50));  // w == 0
  EXPECT_EQ(f.project(200, 7), cv::Point(200, 7));    // w < 0
  EXPECT_EQ(f.project(400, 280), cv::Point(400, 280));
  const cv::Point p = f.project(64, 0);                 // w = 0.5: (74 / 0.5, 10 / 0.5)
  EXPECT_EQ(p, cv::Point(148, 20));
}

}  // namespace
