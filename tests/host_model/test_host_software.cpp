// HostSoftware's window check (host_software.h): pairs whose predicted position lies
// less than window_margin_px inside the reference's correlation-window area
// [α, W−1−α] are dropped before texture rejection. Frames are crops of a real image
// translated by 25 px per frame, so the prediction is known: the identity for frame 1
// (reference frame 0 just taken), T(25, 0) for frame 2.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "host_model/host_software.h"

namespace uwme::host {
namespace {

constexpr int kW = 200, kH = 150, kStep = 25;

cv::Mat crop(const cv::Mat& big, int k) { return big(cv::Rect(10 + k * kStep, 20, kW, kH)).clone(); }

// True pairs of frame k against frame 0 at the given current positions.
std::vector<AcceleratorPair> true_pairs(int k, const std::vector<cv::Point>& at) {
  std::vector<AcceleratorPair> out;
  for (const cv::Point& c : at) out.push_back({static_cast<int>(out.size()), c.x, c.y, c.x + k * kStep, c.y, 0});
  return out;
}

// 30 points on a 5 × 6 grid of the interior (as many pairs as a frame keeps).
std::vector<cv::Point> grid30() {
  std::vector<cv::Point> at;
  for (int y = 20; y <= 130; y += 22)
    for (int x = 20; x <= 160; x += 35) at.push_back({x, y});
  return at;
}

// Frames 0 and 1 (crops of big) through a host with parameters p: frame 1's result.
HostFrameResult second_frame(const cv::Mat& big, const HostParams& p, const std::vector<AcceleratorPair>& pairs) {
  HostSoftware host(p, {kW, kH});
  host.first_frame(crop(big, 0));
  return host.process(1, crop(big, 1), pairs);
}

// The true motion of one frame: T(kStep, 0).
Homography one_step() {
  Homography t = Homography::Identity();
  t(0, 2) = kStep;
  return t;
}

const std::vector<cv::Point> kInterior = {{40, 40}, {60, 100}, {80, 60}, {100, 110}, {120, 30}, {70, 75}, {50, 120}};

TEST(HostSoftware, PairsPredictedOutsideTheReferenceWindowAreaAreDropped) {
  const cv::Mat big = cv::imread(std::string(UWME_OPENCV_SAMPLES_DIR) + "/aero1.jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(big.empty());
  HostParams p;
  p.corr_half = 7;
  p.window_margin_px = 2;  // window area for the predicted position: [9, W − 10] × [9, H − 10]
  p.outlier_rejection = false;
  p.controller.mode = ReferenceMode::Keyframe;
  p.controller.overlap_threshold = 0.1;  // frame 0 stays the reference
  HostSoftware host(p, {kW, kH});
  host.first_frame(crop(big, 0));

  // Frame 1, prediction = identity: x = 8 and x = 191 fall outside, 9 and 190 inside;
  // y = 8 outside, y = 140 (= H − 10) inside.
  std::vector<cv::Point> at = kInterior;
  for (cv::Point c : {cv::Point(8, 50), cv::Point(9, 50), cv::Point(190, 50), cv::Point(191, 50), cv::Point(60, 8),
                      cv::Point(60, 140)})
    at.push_back(c);
  const HostFrameResult r1 = host.process(1, crop(big, 1), true_pairs(1, at));
  const std::vector<bool> expected1 = {true, true, true, true, true, true, true, false, true, true, false, false, true};
  EXPECT_EQ(r1.kept, expected1);
  EXPECT_EQ(r1.outside_count, 3);
  ASSERT_TRUE(r1.estimate.has_value());
  EXPECT_NEAR((*r1.estimate)(0, 2), kStep, 1e-6);

  // Frame 2, prediction = rHc(1) = T(25, 0) (estimated, so not exact to the last bit): a
  // point at x = 164 is predicted at 189, inside; one at x = 166 at 191, outside.
  const std::vector<cv::Point> at2 = {{40, 40}, {60, 100}, {80, 60}, {100, 110}, {164, 50}, {166, 50}};
  const HostFrameResult r2 = host.process(2, crop(big, 2), true_pairs(2, at2));
  EXPECT_EQ(r2.kept, (std::vector<bool>{true, true, true, true, true, false}));
  EXPECT_EQ(r2.outside_count, 1);
}

TEST(HostSoftware, TextureRejectionJudgesOnlyThePairsInsideTheWindowArea) {
  const cv::Mat big = cv::imread(std::string(UWME_OPENCV_SAMPLES_DIR) + "/aero1.jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(big.empty());
  HostParams p;
  p.controller.mode = ReferenceMode::Keyframe;
  p.controller.overlap_threshold = 0.1;
  HostSoftware host(p, {kW, kH});
  const cv::Mat f0 = crop(big, 0), f1 = crop(big, 1);
  host.first_frame(f0);
  std::vector<cv::Point> at = kInterior;
  at.push_back({5, 60});  // outside
  std::vector<AcceleratorPair> pairs = true_pairs(1, at);
  pairs[2].rx += 30;  // a wrong match inside
  const HostFrameResult r = host.process(1, f1, pairs);
  EXPECT_FALSE(r.kept.back());
  EXPECT_TRUE(std::isnan(r.similarity.back()));
  // The decision on the others is texture_reject's on exactly those pairs.
  std::vector<TexturePair> inside;
  for (std::size_t i = 0; i + 1 < pairs.size(); ++i)
    inside.push_back({{pairs[i].cx, pairs[i].cy}, {pairs[i].rx, pairs[i].ry}});
  const TextureDecision d = texture_reject(f1, f0, inside, p.texture);
  EXPECT_DOUBLE_EQ(r.threshold, d.threshold);
  for (std::size_t i = 0; i < inside.size(); ++i) {
    EXPECT_EQ(r.kept[i], d.kept[i]) << i;
    EXPECT_DOUBLE_EQ(r.similarity[i], d.similarity[i]) << i;
  }
  EXPECT_FALSE(r.kept[2]) << "the wrong match inside is rejected by texture";
}

TEST(HostSoftware, ResidualRefinementDropsWhatTheFirstDltCouldNotExplain) {
  // Texture rejection off, 30 true pairs of a 25 px translation on a grid and three
  // gross outliers (as many pairs as a frame keeps): one DLT is pulled off; the
  // refinement drops the three and recovers T(25, 0).
  const cv::Mat big = cv::imread(std::string(UWME_OPENCV_SAMPLES_DIR) + "/aero1.jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(big.empty());
  std::vector<AcceleratorPair> pairs = true_pairs(1, grid30());
  pairs[3].rx += 12;
  pairs[8].ry -= 9;
  pairs[20].rx -= 7;
  for (double refine : {0.0, 2.0}) {
    HostParams p;
    p.outlier_rejection = false;
    p.refine_px = refine;
    const HostFrameResult r = second_frame(big, p, pairs);
    ASSERT_TRUE(r.estimate.has_value());
    const Homography truth = one_step();
    const double err = mean_corner_error(*r.estimate, truth, {kW, kH});
    if (refine == 0) {
      EXPECT_GT(err, 0.5) << "a single DLT is pulled by the outliers";
      EXPECT_EQ(r.kept_count, 30);
    } else {
      EXPECT_LT(err, 1e-6);
      EXPECT_EQ(r.refined_out, 3);
      EXPECT_EQ(r.kept_count, 27);
      EXPECT_FALSE(r.kept[3]);
      EXPECT_FALSE(r.kept[8]);
      EXPECT_FALSE(r.kept[20]);
    }
  }
}

// A robust start and the tolerance gate (the default host: ransac, refine_sigma = 0):
// 30 pairs of frame 1, of which 9 are off by 1 px (right within 2 px), 3 by 3 px and a
// consistent cluster of 6 by 10 px (a matcher locked on the next ripple). RANSAC at
// 0.5 px keeps only the exact pairs; the guided refinement brings the 1-px pairs back
// (every round judges all texture-kept pairs) and drops the 3-px ones and the cluster.
TEST(HostSoftware, GuidedRefinementKeepsExactlyThePairsWithinTheGate) {
  const cv::Mat big = cv::imread(std::string(UWME_OPENCV_SAMPLES_DIR) + "/aero1.jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(big.empty());
  std::vector<AcceleratorPair> pairs = true_pairs(1, grid30());
  std::vector<bool> right(pairs.size(), true);
  for (int i : {1, 5, 9, 13, 17, 21}) pairs[i].rx += (i % 4 == 1) ? 1 : -1;
  for (int i : {3, 11, 19}) pairs[i].ry += 1;
  for (int i : {7, 15, 23}) {
    pairs[i].rx += 3;
    right[i] = false;
  }
  for (int i : {24, 25, 26, 27, 28, 29}) {
    pairs[i].rx += 10;
    right[i] = false;
  }
  for (double refine : {0.0, 2.0}) {
    HostParams p;
    p.outlier_rejection = false;
    p.estimator = Estimator::Ransac;
    p.ransac_threshold_px = 0.5;
    p.refine_px = refine;
    p.refine_sigma = 0;
    const HostFrameResult r = second_frame(big, p, pairs);
    ASSERT_TRUE(r.estimate.has_value());
    const Homography truth = one_step();
    if (refine == 0) {
      // RANSAC's own inliers: the exact pairs only.
      EXPECT_EQ(r.kept_count, 12);
      for (int i : {1, 3, 7, 24}) EXPECT_FALSE(r.kept[static_cast<std::size_t>(i)]) << i;
    } else {
      EXPECT_EQ(r.kept, right);
      EXPECT_EQ(r.kept_count, 21);
      EXPECT_EQ(r.refined_out, 9);
      EXPECT_LT(mean_corner_error(*r.estimate, truth, {kW, kH}), 0.5);
    }
  }
}

// The host keeps the reference's texture energy maps while it serves and reuses the
// current frame's when that frame becomes the reference: in every mode, each frame's
// similarities must be exactly what texture rejection computes afresh from the current
// image and the reference image the frame was matched against.
TEST(HostSoftware, ReusedEnergyMapsGiveTheSimilaritiesOfAFreshComputation) {
  const cv::Mat big = cv::imread(std::string(UWME_OPENCV_SAMPLES_DIR) + "/aero1.jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(big.empty());
  for (ReferenceMode mode : {ReferenceMode::Previous, ReferenceMode::Keyframe, ReferenceMode::Mosaic}) {
    HostParams p;
    p.window_margin_px = -1;  // every pair goes to texture rejection
    p.refine_px = 0;
    p.controller.mode = mode;
    p.controller.overlap_threshold = 0.75;  // a new keyframe / mosaic reference every other frame
    HostSoftware host(p, {kW, kH});
    host.first_frame(crop(big, 0));
    int renewals = 0;
    for (int k = 1; k <= 6; ++k) {
      // Pairs of frame k against the reference it is matched with (translation only).
      const int ref_frame = host.controller().reference().frame;
      std::vector<AcceleratorPair> pairs = true_pairs(k - ref_frame, grid30());
      const cv::Mat current = crop(big, k);
      const HostFrameResult r = host.process(k, current, pairs);
      std::vector<TexturePair> tp;
      for (const AcceleratorPair& q : pairs) tp.push_back({{q.cx, q.cy}, {q.rx, q.ry}});
      const TextureDecision fresh = texture_reject(current, r.reference.image, tp, p.texture);
      ASSERT_EQ(r.similarity.size(), fresh.similarity.size());
      for (std::size_t i = 0; i < fresh.similarity.size(); ++i)
        EXPECT_EQ(r.similarity[i], fresh.similarity[i]) << "frame " << k << ", pair " << i;
      renewals += r.update.new_reference ? 1 : 0;
    }
    EXPECT_GE(renewals, 2) << "the reference must change during the test";
  }
}

}  // namespace
}  // namespace uwme::host
