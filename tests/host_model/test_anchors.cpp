// The host's long-run aids against exact synthetic truth: sub-pixel match positions, the
// affine motion model, the re-acquisition of a frame against an anchor, and the mosaic
// controller's anchors (loop closure at a renewal, recovery after a lost frame).
#include <cmath>
#include <optional>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "host_model/homography.h"
#include "host_model/mosaic_controller.h"
#include "host_model/reacquire.h"
#include "host_model/subpixel.h"

namespace uwme::host {
namespace {

constexpr int kW = 200, kH = 150;

cv::Mat aerial() {
  return cv::imread(std::string(UWME_OPENCV_SAMPLES_DIR) + "/aero1.jpg", cv::IMREAD_GRAYSCALE);
}

Homography translation(double tx, double ty) {
  Homography h = Homography::Identity();
  h(0, 2) = tx;
  h(1, 2) = ty;
  return h;
}

// The W×H view of `big` whose pixel (x, y) shows big(x0 + x, y0 + y), bilinearly (so a
// fractional x0, y0 is an exact sub-pixel shift of the same content).
cv::Mat view(const cv::Mat& big, double x0, double y0, int w = kW, int h = kH) {
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, x0, 0, 1, y0);
  cv::Mat out;
  cv::warpAffine(big, out, m, {w, h}, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
  return out;
}

TEST(HostSubpixel, RefinesAnIntegerMatchToTheTrueShift) {
  cv::Mat big = aerial();
  ASSERT_FALSE(big.empty());
  cv::GaussianBlur(big, big, {0, 0}, 1.2);  // the camera's blur: a smooth correlation peak
  const cv::Mat current = view(big, 100, 100);
  int refined = 0, tried = 0;
  double worst_integer = 0, worst_fine = 0, sum_integer = 0, sum_fine = 0;
  for (const auto& [dx, dy] : {std::pair{0.3, -0.2}, std::pair{-0.4, 0.45}, std::pair{0.1, 0.0}}) {
    // Reference pixel (x, y) shows current (x − 3 − dx, y + 2 − dy): the true match of a
    // current point c is c + (3 + dx, −2 + dy).
    const cv::Mat reference = view(big, 97 - dx, 102 - dy);
    for (int y = 30; y < kH - 30; y += 20)
      for (int x = 30; x < kW - 30; x += 20) {
        const Eigen::Vector2d truth(x + 3 + dx, y - 2 + dy);
        const cv::Point integer(static_cast<int>(std::lround(truth.x())), static_cast<int>(std::lround(truth.y())));
        ++tried;
        const std::optional<Eigen::Vector2d> fine = subpixel_match(current, {x, y}, reference, integer, 7);
        if (!fine) continue;
        ++refined;
        worst_integer = std::max(worst_integer, (Eigen::Vector2d(integer.x, integer.y) - truth).norm());
        worst_fine = std::max(worst_fine, (*fine - truth).norm());
        sum_integer += (Eigen::Vector2d(integer.x, integer.y) - truth).squaredNorm();
        sum_fine += (*fine - truth).squaredNorm();
      }
  }
  EXPECT_GE(refined, tried * 9 / 10);
  const double rms_integer = std::sqrt(sum_integer / refined), rms_fine = std::sqrt(sum_fine / refined);
  EXPECT_GT(rms_integer, 0.3);  // the integer positions are off by what the test means to remove
  // A parabola through a correlation peak is biased towards the integer (pixel locking), but
  // no refined position is as far off as the integer ones, and on average far closer.
  EXPECT_LT(worst_fine, 0.75 * worst_integer);
  EXPECT_LT(rms_fine, 0.5 * rms_integer) << "integer rms " << rms_integer << ", refined " << rms_fine;
}

TEST(HostSubpixel, GivesNothingWhereAWindowLeavesItsImage) {
  const cv::Mat big = aerial();
  ASSERT_FALSE(big.empty());
  const cv::Mat img = view(big, 50, 50);
  EXPECT_FALSE(subpixel_match(img, {6, 50}, img, {50, 50}, 7));  // current window
  EXPECT_FALSE(subpixel_match(img, {50, 50}, img, {kW - 8, 50}, 7));  // reference ±1 window
  EXPECT_TRUE(subpixel_match(img, {50, 50}, img, {50, 50}, 7));
  const cv::Mat flat(kH, kW, CV_8UC1, cv::Scalar(90));
  EXPECT_FALSE(subpixel_match(flat, {50, 50}, flat, {50, 50}, 7));  // no peak
}

TEST(HostAffine, FitsAnAffineMapExactlyAndRobustlyAndHasNoPerspective) {
  Homography a;
  a << 1.02, -0.05, 12.5, 0.04, 0.99, -7.25, 0, 0, 1;
  std::vector<PointPair> pairs;
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 8; ++x) {
      const Eigen::Vector2d c(20 + 50 * x, 15 + 60 * y);
      pairs.push_back({c, project(a, c)});
    }
  const auto lsq = estimate_affine_lsq(pairs);
  ASSERT_TRUE(lsq);
  EXPECT_LT((*lsq - a).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ((*lsq)(2, 0), 0.0);
  EXPECT_EQ((*lsq)(2, 1), 0.0);
  // A third of the pairs far off: the consensus keeps exactly the others.
  std::vector<PointPair> noisy = pairs;
  for (std::size_t i = 0; i < noisy.size(); i += 3) noisy[i].reference += Eigen::Vector2d(25, -18);
  std::vector<bool> inliers;
  const auto robust = estimate_affine_robust(noisy, RobustMethod::Ransac, 2.0, &inliers);
  ASSERT_TRUE(robust);
  EXPECT_LT((*robust - a).cwiseAbs().maxCoeff(), 1e-6);
  for (std::size_t i = 0; i < noisy.size(); ++i) EXPECT_EQ(inliers[i], i % 3 != 0) << i;
  // Collinear points determine no affine map.
  std::vector<PointPair> line;
  for (int i = 0; i < 6; ++i) line.push_back({Eigen::Vector2d(i, 2 * i), Eigen::Vector2d(i + 1, 2 * i)});
  EXPECT_FALSE(estimate_affine_lsq(line));
  EXPECT_EQ(estimate_motion_lsq(pairs, MotionModel::Affine), lsq);
  EXPECT_EQ(parse_motion_model("affine"), MotionModel::Affine);
  EXPECT_EQ(parse_motion_model("homography"), MotionModel::Homography);
  EXPECT_FALSE(parse_motion_model("similarity"));
}

TEST(HostReacquire, FindsAnOffsetFarBeyondTheAcceleratorsSearch) {
  const cv::Mat big = aerial();
  ASSERT_FALSE(big.empty());
  const cv::Mat anchor = view(big, 100, 100, 420, 288);
  for (const auto& [ox, oy] : {std::pair{23, -17}, std::pair{-30, 5}, std::pair{0, 0}}) {
    // The current frame truly sits at (+40, +25) in the anchor; the host believes (+40 − ox, +25 − oy).
    const cv::Mat current = view(big, 140, 125, 420, 288);
    const std::optional<Reacquired> r = reacquire(current, anchor, translation(40 - ox, 25 - oy), {});
    ASSERT_TRUE(r) << ox << "," << oy;
    EXPECT_LT((r->shift - Eigen::Vector2d(ox, oy)).norm(), 0.05) << r->shift.transpose();
    EXPECT_LT((r->aHc - translation(40, 25)).topRows<2>().cwiseAbs().maxCoeff(), 0.05);
    EXPECT_GT(r->score, 0.9);
  }
  // Beyond the search range, a blank anchor, a view that misses the anchor: nothing.
  const cv::Mat current = view(big, 140, 125, 420, 288);
  ReacquireParams narrow;
  narrow.search_px = 8;
  const auto far = reacquire(current, anchor, translation(40 - 23, 25), narrow);
  EXPECT_TRUE(!far || (far->shift - Eigen::Vector2d(23, 0)).norm() > 1) << "found outside its range";
  EXPECT_FALSE(reacquire(current, cv::Mat(288, 420, CV_8UC1, cv::Scalar(120)), translation(40, 25), {}));
  EXPECT_FALSE(reacquire(current, anchor, translation(400, 0), {}));
}

// A camera flying right over `big` and back: frame k at x(k), y = 20. The estimates the
// controller gets are the truth against its reference plus a bias of `bias_px` per frame
// in x, so the chained pose drifts; the anchors must pull it back.
struct Loop {
  cv::Mat big;
  static double x(int k) { return 10 + 20 * (k <= 12 ? k : 24 - k); }
  cv::Mat frame(int k) const { return view(big, x(k), 20); }
  static Homography truth(int k) { return translation(x(k) - x(0), 0); }
};

ControllerParams anchor_params() {
  ControllerParams p;
  p.mode = ReferenceMode::Keyframe;
  p.overlap_threshold = 0.9;
  p.reanchor = true;
  p.reanchor_gap = 8;
  p.reanchor_interval = 4;
  return p;
}

TEST(HostController, AnAnchorClosesTheLoopWhereThePathComesBack) {
  Loop loop{aerial()};
  ASSERT_FALSE(loop.big.empty());
  MosaicController c(anchor_params(), {kW, kH});
  c.start(loop.frame(0));
  std::optional<FrameUpdate> closure;
  int closed_at = -1;
  double error_before = 0;
  for (int k = 1; k <= 24; ++k) {
    // Every estimate (true rHc against the reference frame) 0.5 px off in x: each
    // reference link adds that to the chain.
    const Homography biased = translation(0.5, 0) * Loop::truth(c.reference().frame).inverse() * Loop::truth(k);
    const FrameUpdate u = c.update(k, loop.frame(k), biased, 50);
    if (u.anchor >= 0 && !closure && k - u.anchor >= 8) {
      closure = u;
      closed_at = k;
      error_before = u.mHc(0, 2) - Loop::truth(k)(0, 2);
      EXPECT_EQ(c.reference().frame, u.anchor);
      EXPECT_EQ(c.reference().source, "frame");
    }
    if (closure && k == closed_at + 1) {  // posed from the anchor: one biased estimate off it
      EXPECT_NEAR(u.mHc(0, 2) - Loop::truth(k)(0, 2),
                  c.pose(closure->anchor)(0, 2) - Loop::truth(closure->anchor)(0, 2) + 0.5, 1e-6);
    }
  }
  ASSERT_TRUE(closure) << "the loop never closed; anchors kept: " << c.anchor_count();
  EXPECT_LE(Loop::x(closed_at) - Loop::x(closure->anchor), 100) << "the anchor must cover the view";
  const double anchor_error = c.pose(closure->anchor)(0, 2) - Loop::truth(closure->anchor)(0, 2);
  EXPECT_GT(error_before - anchor_error, 2.0);  // the chain had drifted from the anchor by then
  // The re-acquisition measured the drift: the shift is the chain's error relative to the
  // anchor's own.
  EXPECT_NEAR(closure->anchor_shift_px, error_before - anchor_error, 0.15);  // ECC: a tenth of a pixel
  EXPECT_LE(c.anchor_count(), 8u);  // one per half view covered, not one per renewal
}

TEST(HostController, ALostFrameIsRecoveredFromTheAnchorThatCoversIt) {
  Loop loop{aerial()};
  ASSERT_FALSE(loop.big.empty());
  for (const bool reanchor : {true, false}) {
    ControllerParams p = anchor_params();
    p.reanchor = reanchor;
    p.predict_velocity = true;
    MosaicController c(p, {kW, kH});
    c.start(loop.frame(0));
    for (int k = 1; k <= 3; ++k) c.update(k, loop.frame(k), c.reference().mHr.inverse() * Loop::truth(k), 50);
    // Frame 4 has no pairs (a fish, a cloud of silt) and is not where constant velocity
    // puts it: 11 px further and 7 px down.
    const int reference_before = c.reference().frame;
    const FrameUpdate lost = c.update(4, view(loop.big, Loop::x(4) + 11, 27), std::nullopt, 0);
    EXPECT_EQ(lost.status, "few_pairs");
    if (reanchor) {
      EXPECT_GE(lost.anchor, 0);
      const Homography where = translation(Loop::x(4) + 11 - Loop::x(0), 7);
      EXPECT_LT((lost.mHc - where).topRows<2>().cwiseAbs().maxCoeff(), 0.05) << "recovered where the frame is";
      EXPECT_NEAR(lost.anchor_shift_px, std::hypot(11, 7), 0.05);
      // The found frame is the next reference (the anchor may be far older), at its pose.
      EXPECT_EQ(c.reference().frame, 4);
      EXPECT_LT((c.reference().mHr - where).topRows<2>().cwiseAbs().maxCoeff(), 0.05);
    } else {
      EXPECT_EQ(lost.anchor, -1);
      // Constant velocity through the lost frame: where it would be without the detour.
      EXPECT_LT((lost.mHc - Loop::truth(4)).cwiseAbs().maxCoeff(), 1e-9) << "the motion goes on";
      EXPECT_EQ(c.reference().frame, reference_before) << "a frame without an estimate is no reference";
    }
  }
}

}  // namespace
}  // namespace uwme::host
