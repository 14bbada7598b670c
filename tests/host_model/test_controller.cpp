// The mosaic controller (thesis 4.2.2) on a synthetic translation sequence with exact
// ground truth: frame k is the crop of a real image at x = x0 + k·d, so
// mHc(k) = T(k·d, 0) and rHc(k) = T((k − r)·d, 0) against a reference at frame r.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "host_model/mosaic_controller.h"

namespace uwme::host {
namespace {

constexpr int kW = 200, kH = 150, kStep = 25;  // overlap after j steps: 1 − j/8

Homography translation(double tx, double ty) {
  Homography h = Homography::Identity();
  h(0, 2) = tx;
  h(1, 2) = ty;
  return h;
}

class Sequence {
 public:
  Sequence() {
    cv::Mat big = cv::imread(std::string(UWME_OPENCV_SAMPLES_DIR) + "/aero1.jpg", cv::IMREAD_GRAYSCALE);
    if (big.empty()) return;
    big_ = big;
  }
  bool ok() const { return !big_.empty(); }
  cv::Mat frame(int k) const { return big_(cv::Rect(10 + k * kStep, 20, kW, kH)).clone(); }
  static Homography mHc(int k) { return translation(k * kStep, 0); }

 private:
  cv::Mat big_;
};

bool same_image(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

// Runs frames 1..n with the true rHc against whatever reference the controller holds.
std::vector<FrameUpdate> run(MosaicController& c, const Sequence& s, int n, std::vector<int>* ref_frames) {
  std::vector<FrameUpdate> out;
  c.start(s.frame(0));
  for (int k = 1; k <= n; ++k) {
    const Homography truth = c.reference().mHr.inverse() * Sequence::mHc(k);
    out.push_back(c.update(k, s.frame(k), truth, 50));
    if (ref_frames) ref_frames->push_back(c.reference().frame);
  }
  return out;
}

TEST(HostController, StartMakesFrameZeroTheReference) {
  Sequence s;
  ASSERT_TRUE(s.ok());
  MosaicController c({}, {kW, kH});
  c.start(s.frame(0));
  EXPECT_EQ(c.reference().frame, 0);
  EXPECT_EQ(c.reference().source, "frame");
  EXPECT_TRUE(c.reference().mHr.isIdentity());
  EXPECT_TRUE(same_image(c.reference().image, s.frame(0)));
  EXPECT_TRUE(c.pose(0).isIdentity());
  EXPECT_TRUE(c.prediction().isIdentity());
  EXPECT_EQ(c.mosaic().pixels_written(), kW * kH);
  EXPECT_THROW(c.pose(3), std::out_of_range);
  MosaicController fresh({}, {kW, kH});
  EXPECT_THROW(fresh.update(1, s.frame(1), std::nullopt, 0), std::logic_error);
}

TEST(HostController, PreviousModeAlwaysUsesThePreviousFrame) {
  Sequence s;
  ASSERT_TRUE(s.ok());
  ControllerParams p;
  p.mode = ReferenceMode::Previous;
  MosaicController c(p, {kW, kH});
  std::vector<int> refs;
  const auto ups = run(c, s, 8, &refs);
  for (int k = 1; k <= 8; ++k) {
    const auto& u = ups[k - 1];
    EXPECT_TRUE(u.new_reference);
    EXPECT_EQ(refs[k - 1], k);
    EXPECT_NEAR(u.overlap, 1.0 - 1.0 / 8, 1e-6);  // always one step from its reference
    EXPECT_LT((u.mHc - Sequence::mHc(k)).norm(), 1e-9);
  }
  EXPECT_EQ(c.reference().source, "frame");
  EXPECT_TRUE(same_image(c.reference().image, s.frame(8)));
  EXPECT_LT((c.reference().mHr - Sequence::mHc(8)).norm(), 1e-9);
  EXPECT_EQ(c.mosaic().pixels_written(), static_cast<std::int64_t>(kW + 8 * kStep) * kH);
}

TEST(HostController, KeyframeModeSwitchesWhenTheOverlapFirstDropsBelowTheThreshold) {
  Sequence s;
  ASSERT_TRUE(s.ok());
  ControllerParams p;
  p.mode = ReferenceMode::Keyframe;  // threshold 0.4: overlaps .875 .75 .625 .5 .375 → switch at j = 5
  MosaicController c(p, {kW, kH});
  std::vector<int> refs;
  const auto ups = run(c, s, 12, &refs);
  for (int k = 1; k <= 12; ++k) {
    const auto& u = ups[k - 1];
    const int r = k <= 5 ? 0 : (k <= 10 ? 5 : 10);  // the reference frame k was matched against
    EXPECT_NEAR(u.overlap, 1.0 - (k - r) / 8.0, 1e-6) << k;
    EXPECT_EQ(u.new_reference, k == 5 || k == 10) << k;
    EXPECT_EQ(refs[k - 1], k < 5 ? 0 : (k < 10 ? 5 : 10)) << k;
    EXPECT_EQ(u.status, "ok");
    EXPECT_TRUE(u.mosaic_updated);
  }
  EXPECT_EQ(c.reference().source, "frame");
  EXPECT_TRUE(same_image(c.reference().image, s.frame(10)));
  EXPECT_LT((c.reference().mHr - Sequence::mHc(10)).norm(), 1e-9);
}

TEST(HostController, MosaicModeCutsTheNewReferenceFromTheMosaic) {
  Sequence s;
  ASSERT_TRUE(s.ok());
  MosaicController c({}, {kW, kH});  // mosaic mode, threshold 0.4
  c.start(s.frame(0));
  for (int k = 1; k <= 5; ++k) {
    const auto u = c.update(k, s.frame(k), c.reference().mHr.inverse() * Sequence::mHc(k), 40);
    EXPECT_EQ(u.new_reference, k == 5) << k;
  }
  EXPECT_EQ(c.reference().frame, 5);
  EXPECT_EQ(c.reference().source, "mosaic");
  // The mosaic is consistent (integer translations of one image), so the cut at frame
  // 5's pose is exactly frame 5.
  EXPECT_TRUE(same_image(c.reference().image, s.frame(5)));
  // Now a frame whose estimate is off by 3 px: the mosaic keeps its first data (use
  // first) and the reference cut at the wrong pose is the mosaic's content there, with
  // the uncovered part filled from the raw frame.
  const Homography wrong = c.reference().mHr.inverse() * Sequence::mHc(10) * translation(0, 3);
  const auto u = c.update(10, s.frame(10), wrong, 40);
  EXPECT_TRUE(u.new_reference);
  const cv::Mat expect = c.mosaic().cut(u.mHc, {kW, kH}, s.frame(10));
  EXPECT_TRUE(same_image(c.reference().image, expect));
  EXPECT_EQ(c.reference().frame, 10);
}

TEST(HostController, PredictionIsTheChainedPreviousMotionAndIdentityAfterASwitch) {
  Sequence s;
  ASSERT_TRUE(s.ok());
  for (bool predict : {true, false}) {
    ControllerParams p;
    p.mode = ReferenceMode::Keyframe;
    p.predict = predict;
    MosaicController c(p, {kW, kH});
    c.start(s.frame(0));
    for (int k = 1; k <= 6; ++k) {
      c.update(k, s.frame(k), c.reference().mHr.inverse() * Sequence::mHc(k), 30);
      const Homography pr = c.prediction();
      if (!predict) {
        EXPECT_TRUE(pr.isIdentity());
      } else if (k == 5) {
        EXPECT_TRUE(pr.isApprox(Homography::Identity(), 1e-12)) << "right after the switch";
      } else {
        const int r = k < 5 ? 0 : 5;
        EXPECT_LT((pr - translation((k - r) * kStep, 0)).norm(), 1e-9) << k;  // rHc(k) for frame k+1
      }
    }
  }
}

TEST(HostController, ConstantVelocityPredictionRepeatsTheLastMotion) {
  // 25 px per frame against reference frame 0: after frames 1 and 2, eq. 4.3 predicts
  // frame 3 where frame 2 was (50 px), constant velocity one step further (75 px). Two
  // frames ahead (frame 4, for a decision that lags a frame, host.decision_lag): 50 px,
  // or the step twice (100 px).
  Sequence s;
  ASSERT_TRUE(s.ok());
  for (bool velocity : {false, true}) {
    ControllerParams p;
    p.mode = ReferenceMode::Keyframe;
    p.overlap_threshold = 0.1;
    p.predict_velocity = velocity;
    MosaicController c(p, {kW, kH});
    c.start(s.frame(0));
    for (int k = 1; k <= 2; ++k) c.update(k, s.frame(k), Sequence::mHc(k), 30);
    EXPECT_LT((c.prediction() - translation((velocity ? 3 : 2) * kStep, 0)).norm(), 1e-9) << velocity;
    EXPECT_LT((c.prediction(2) - translation((velocity ? 4 : 2) * kStep, 0)).norm(), 1e-9) << velocity;
  }
}

TEST(HostController, AFrameMatchedAgainstAnOlderReferenceIsPosedFromIt) {
  // A lagging decision: frame 6 was matched against frame 0 (its command was decided
  // after frame 4), while frame 5 has already made frame 5 the reference (keyframe,
  // threshold 0.4: overlap 0.375 at j = 5). Frame 6's pose is mHr(0)·rHc; its overlap
  // is with frame 0 (0.25); the newest reference (frame 5) still overlaps it by 0.875,
  // so no new reference is taken.
  Sequence s;
  ASSERT_TRUE(s.ok());
  ControllerParams p;
  p.mode = ReferenceMode::Keyframe;
  for (const bool with_matched : {true, false}) {
    MosaicController c(p, {kW, kH});
    c.start(s.frame(0));
    const ReferenceImage frame0 = c.reference();
    for (int k = 1; k <= 5; ++k) c.update(k, s.frame(k), Sequence::mHc(k), 50);
    ASSERT_EQ(c.reference().frame, 5);
    const FrameUpdate u = c.update(6, s.frame(6), Sequence::mHc(6), 50, with_matched ? &frame0 : nullptr);
    if (!with_matched) {
      // Without it the same estimate is read against frame 5's pose.
      EXPECT_LT((u.mHc - Sequence::mHc(11)).norm(), 1e-9);
      continue;
    }
    EXPECT_LT((u.mHc - Sequence::mHc(6)).norm(), 1e-9);
    EXPECT_NEAR(u.overlap, 1.0 - 6 / 8.0, 1e-6);
    EXPECT_FALSE(u.new_reference);
    EXPECT_EQ(c.reference().frame, 5);
  }
}

TEST(HostController, FewKeptPairsRenewTheReferenceWhenAsked) {
  // Overlap stays above the threshold (one step: 7/8), so only renew_below_kept acts.
  Sequence s;
  ASSERT_TRUE(s.ok());
  for (int renew : {0, 20}) {
    ControllerParams p;
    p.mode = ReferenceMode::Keyframe;
    p.renew_below_kept = renew;
    MosaicController c(p, {kW, kH});
    c.start(s.frame(0));
    const FrameUpdate u1 = c.update(1, s.frame(1), c.reference().mHr.inverse() * Sequence::mHc(1), 30);
    EXPECT_FALSE(u1.new_reference) << "30 kept pairs are enough";
    const FrameUpdate u2 = c.update(2, s.frame(2), c.reference().mHr.inverse() * Sequence::mHc(2), 19);
    EXPECT_EQ(u2.new_reference, renew > 0);
    EXPECT_EQ(c.reference().frame, renew > 0 ? 2 : 0);
    // A frame that is not usable (fewer than min_pairs) never renews: its pose is a guess.
    const FrameUpdate u3 = c.update(3, s.frame(3), c.reference().mHr.inverse() * Sequence::mHc(3), 3);
    EXPECT_FALSE(u3.new_reference);
  }
}

TEST(HostController, FewPairsKeepsThePreviousMotionAndLeavesTheMosaicAlone) {
  Sequence s;
  ASSERT_TRUE(s.ok());
  ControllerParams p;
  p.mode = ReferenceMode::Keyframe;
  MosaicController c(p, {kW, kH});
  c.start(s.frame(0));
  c.update(1, s.frame(1), Sequence::mHc(1), 20);
  c.update(2, s.frame(2), Sequence::mHc(2), 20);
  const auto written = c.mosaic().pixels_written();
  // Too few kept pairs, and no estimate at all.
  for (int k : {3, 4}) {
    const auto u = k == 3 ? c.update(k, s.frame(k), Sequence::mHc(k), 3) : c.update(k, s.frame(k), std::nullopt, 50);
    EXPECT_EQ(u.status, "few_pairs");
    EXPECT_FALSE(u.mosaic_updated);
    EXPECT_LT((u.mHc - Sequence::mHc(2)).norm(), 1e-12);
    EXPECT_LT((u.rHc - Sequence::mHc(2)).norm(), 1e-12);  // mHr = I
    EXPECT_NEAR(u.overlap, 0.75, 1e-6);
    EXPECT_FALSE(u.new_reference);
    EXPECT_EQ(c.mosaic().pixels_written(), written);
    EXPECT_LT((c.pose(k) - Sequence::mHc(2)).norm(), 1e-12);
  }
  EXPECT_LT((c.prediction() - Sequence::mHc(2)).norm(), 1e-12);
  // Tracking resumes.
  const auto u = c.update(5, s.frame(5), Sequence::mHc(5), 20);
  EXPECT_EQ(u.status, "ok");
  EXPECT_TRUE(u.new_reference);
  EXPECT_EQ(c.reference().frame, 5);
  // In Previous mode a few_pairs frame still becomes the reference, at the kept pose.
  ControllerParams pp;
  pp.mode = ReferenceMode::Previous;
  MosaicController q(pp, {kW, kH});
  q.start(s.frame(0));
  q.update(1, s.frame(1), Sequence::mHc(1), 20);
  const auto f = q.update(2, s.frame(2), std::nullopt, 0);
  EXPECT_EQ(f.status, "few_pairs");
  EXPECT_TRUE(f.new_reference);
  EXPECT_EQ(q.reference().frame, 2);
  EXPECT_LT((q.reference().mHr - Sequence::mHc(1)).norm(), 1e-12);
  EXPECT_TRUE(q.prediction().isApprox(Homography::Identity(), 1e-12));
  EXPECT_EQ(parse_reference_mode("keyframe"), ReferenceMode::Keyframe);
  EXPECT_FALSE(parse_reference_mode("first").has_value());
}

}  // namespace
}  // namespace uwme::host
