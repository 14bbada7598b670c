// Tests of the synthetic underwater sequence generator. The ground truth is checked
// against the pixels by means independent of the generator: OpenCV's own warping,
// AKAZE features + RANSAC, and a Prewitt/Tomasi-Kanade corner detector with MNCC
// matching written here from the SPEC.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stimuli/generator.h"

namespace st = uwme::stimuli;
namespace fs = std::filesystem;

namespace {

// A sequence with every degradation switched off (and no fish).
st::SequenceParams clean(const std::string& scene = "mixed", int frames = 12) {
  st::SequenceParams p = st::scene_defaults(scene);
  p.frames = frames;
  p.blur_sigma = 0;
  p.scattering = 0;
  p.light_strength = 0;
  p.caustics = 0;
  p.contrast = 1;
  p.noise_sigma = 0;
  p.moving_objects = 0;
  return p;
}

// Frame 0 of a clean one-frame sequence of `scene` with `seed`.
cv::Mat clean_first_frame(const std::string& scene, std::uint64_t seed) {
  st::SequenceParams p = clean(scene, 1);
  p.seed = seed;
  return st::generate_sequence(p).frames[0];
}

cv::Point2d map_point(const cv::Matx33d& h, cv::Point2d p) {
  const cv::Vec3d v = h * cv::Vec3d(p.x, p.y, 1.0);
  return {v[0] / v[2], v[1] / v[2]};
}

// frame 0 resampled at H_k p for every pixel p of frame k, and where that is defined
// (with a safety border).
void resample_frame0(const cv::Mat& frame0, const cv::Matx33d& H, cv::Mat& out, cv::Mat& valid) {
  cv::warpPerspective(frame0, out, H, frame0.size(), cv::INTER_CUBIC | cv::WARP_INVERSE_MAP,
                      cv::BORDER_CONSTANT, cv::Scalar(0));
  const cv::Mat ones(frame0.size(), CV_8U, cv::Scalar(255));
  cv::warpPerspective(ones, valid, H, frame0.size(), cv::INTER_NEAREST | cv::WARP_INVERSE_MAP,
                      cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::erode(valid, valid, cv::Mat(), cv::Point(-1, -1), 4);
}

double mean_abs_diff(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  return cv::mean(d, mask)[0];
}

// Mean and max distance between the maps of two homographies over a grid of a region.
std::pair<double, double> reprojection_error(const cv::Matx33d& a, const cv::Matx33d& b, cv::Rect2d region) {
  double sum = 0, mx = 0;
  int n = 0;
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; j <= 10; ++j, ++n) {
      const cv::Point2d p(region.x + region.width * j / 10.0, region.y + region.height * i / 8.0);
      const double e = cv::norm(map_point(a, p) - map_point(b, p));
      sum += e;
      mx = std::max(mx, e);
    }
  return {sum / n, mx};
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("uwme_test_stimuli_" + name + "_" +
                                                  std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(d);
  return d;
}

bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

}  // namespace

TEST(Stimuli, SceneNamesAndDefaults) {
  const std::vector<std::string> names = st::scene_names();
  for (const char* expected : {"rocks", "sand", "algae", "mixed", "turbid"})
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  for (const std::string& n : names) {
    const st::SequenceParams p = st::scene_defaults(n);
    EXPECT_EQ(p.scene, n);
    EXPECT_NO_THROW(st::validate(p)) << n;
    EXPECT_GE(p.speed_px, 3.0) << n;
    EXPECT_LE(p.speed_px, 5.0) << n;
  }
  // The struct's own defaults are the "mixed" scene's.
  const st::SequenceParams d, m = st::scene_defaults("mixed");
  EXPECT_EQ(d.width, 420);
  EXPECT_EQ(d.height, 288);
  EXPECT_EQ(d.frames, 30);
  EXPECT_EQ(d.blur_sigma, m.blur_sigma);
  EXPECT_EQ(d.noise_sigma, m.noise_sigma);
  EXPECT_EQ(m.moving_objects, 2);
  // The turbid scene is the degraded one.
  const st::SequenceParams t = st::scene_defaults("turbid");
  EXPECT_GT(t.scattering, m.scattering);
  EXPECT_LT(t.contrast, m.contrast);
  EXPECT_GT(t.noise_sigma, m.noise_sigma);
}

TEST(Stimuli, UnknownSceneThrowsNamingIt) {
  try {
    st::scene_defaults("coral_reef");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("coral_reef"), std::string::npos) << e.what();
  }
  st::SequenceParams p;
  p.scene = "kelp_forest";
  try {
    st::generate_sequence(p);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kelp_forest"), std::string::npos) << e.what();
  }
  EXPECT_THROW(st::set_param(p, "no_such_key", "1"), std::invalid_argument);
  EXPECT_THROW(st::set_param(p, "noise_sigma", "lots"), std::invalid_argument);
  p = st::SequenceParams{};
  p.scattering = 1.5;
  try {
    st::validate(p);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scattering"), std::string::npos) << e.what();
  }
}

TEST(Stimuli, FirstHomographyIsIdentityAndShapesAreRight) {
  st::SequenceParams p = st::scene_defaults("mixed");
  p.frames = 5;
  const st::Sequence s = st::generate_sequence(p);
  ASSERT_EQ(s.frames.size(), 5u);
  ASSERT_EQ(s.frame_to_frame0.size(), 5u);
  ASSERT_EQ(s.object_masks.size(), 5u);
  EXPECT_EQ(s.frame_to_frame0[0], cv::Matx33d::eye());
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    EXPECT_EQ(s.frames[k].type(), CV_8UC1);
    EXPECT_EQ(s.frames[k].size(), cv::Size(420, 288));
    EXPECT_EQ(s.object_masks[k].type(), CV_8UC1);
    EXPECT_EQ(s.object_masks[k].size(), cv::Size(420, 288));
    EXPECT_EQ(s.frame_to_frame0[k](2, 2), 1.0);
  }
  // The frames do move.
  EXPECT_GT(cv::norm(map_point(s.frame_to_frame0[4], {209.5, 143.5}) - cv::Point2d(209.5, 143.5)), 8.0);
}

// The pixels agree with the ground truth: frame k equals frame 0 resampled through H_k
// (degradation-free, so only interpolation differs), and a 3-pixel error in H is obvious.
TEST(Stimuli, GroundTruthMatchesPixels) {
  for (const std::string scene : {"mixed", "sand"}) {
    const st::SequenceParams p = clean(scene, 12);
    const st::Sequence s = st::generate_sequence(p);
    for (const int k : {1, 6, 11}) {
      const cv::Matx33d& H = s.frame_to_frame0[k];
      cv::Mat pred, valid;
      resample_frame0(s.frames[0], H, pred, valid);
      ASSERT_GT(cv::countNonZero(valid), p.width * p.height / 2) << "overlap too small";
      const double good = mean_abs_diff(s.frames[k], pred, valid);
      const cv::Matx33d shifted = cv::Matx33d(1, 0, 3, 0, 1, 0, 0, 0, 1) * H;
      cv::Mat pred_bad, valid_bad;
      resample_frame0(s.frames[0], shifted, pred_bad, valid_bad);
      const double wrong = mean_abs_diff(s.frames[k], pred_bad, valid_bad & valid);
      RecordProperty(scene + "_mad_" + std::to_string(k), std::to_string(good));
      EXPECT_LT(good, 1.0) << scene << " frame " << k;
      EXPECT_GT(wrong, 5.0 * good) << scene << " frame " << k;
      EXPECT_GT(wrong, 4.0) << scene << " frame " << k;
    }
  }
}

// An independent estimate: AKAZE features + RANSAC between frame 0 and frame k of the
// moderately degraded default sequence (with its fish) recovers H_k: the matched
// features sit where H_k says, and the estimated homography agrees with H_k over the
// region the features cover.
TEST(Stimuli, FeatureHomographyAgreesWithGroundTruth) {
  st::SequenceParams p = st::scene_defaults("mixed");
  p.frames = 16;
  const st::Sequence s = st::generate_sequence(p);
  cv::Ptr<cv::AKAZE> akaze = cv::AKAZE::create(cv::AKAZE::DESCRIPTOR_MLDB, 0, 3, 0.0003f);
  std::vector<cv::KeyPoint> k0;
  cv::Mat d0;
  akaze->detectAndCompute(s.frames[0], cv::noArray(), k0, d0);
  ASSERT_GT(k0.size(), 200u);
  cv::BFMatcher matcher(cv::NORM_HAMMING);
  for (const int k : {5, 10, 15}) {
    std::vector<cv::KeyPoint> kk;
    cv::Mat dk;
    akaze->detectAndCompute(s.frames[k], cv::noArray(), kk, dk);
    std::vector<std::vector<cv::DMatch>> knn;
    matcher.knnMatch(dk, d0, knn, 2);
    std::vector<cv::Point2f> pk, p0;
    for (const auto& m : knn)
      if (m.size() == 2 && m[0].distance < 0.8f * m[1].distance) {
        pk.push_back(kk[m[0].queryIdx].pt);
        p0.push_back(k0[m[0].trainIdx].pt);
      }
    ASSERT_GE(pk.size(), 40u) << "frame " << k;
    cv::Mat inliers;
    const cv::Mat Hest = cv::findHomography(pk, p0, cv::RANSAC, 2.0, inliers, 5000, 0.999);
    ASSERT_FALSE(Hest.empty());
    ASSERT_GE(cv::countNonZero(inliers), 40) << "frame " << k;
    std::vector<double> residual;
    cv::Point2f lo(1e9f, 1e9f), hi(-1e9f, -1e9f);
    for (std::size_t i = 0; i < pk.size(); ++i) {
      if (!inliers.at<std::uint8_t>(static_cast<int>(i))) continue;
      residual.push_back(cv::norm(map_point(s.frame_to_frame0[k], pk[i]) - cv::Point2d(p0[i])));
      lo = {std::min(lo.x, pk[i].x), std::min(lo.y, pk[i].y)};
      hi = {std::max(hi.x, pk[i].x), std::max(hi.y, pk[i].y)};
    }
    std::sort(residual.begin(), residual.end());
    EXPECT_LT(residual[residual.size() / 2], 0.8) << "frame " << k << ": median feature residual vs ground truth";
    EXPECT_LT(residual[residual.size() * 9 / 10], 1.8) << "frame " << k;
    ASSERT_GT((hi.x - lo.x) * (hi.y - lo.y), 0.3 * p.width * p.height) << "features should spread over the frame";
    const auto [mean_err, max_err] =
        reprojection_error(cv::Matx33d(Hest), s.frame_to_frame0[k], cv::Rect2d(lo, hi));
    EXPECT_LT(mean_err, 1.0) << "frame " << k;
    EXPECT_LT(max_err, 2.0) << "frame " << k;
  }
}

// What the accelerator does (docs/reference_model.md), written independently here:
// Prewitt gradients, modified Tomasi-Kanade corners with lambda = 1000 and 3x3 non-maximum suppression, the
// 100 best, MNCC 15x15 in a 29x29 search window of the previous frame. Most matches land
// where the ground truth says.
TEST(Stimuli, TextureSuitsCornerDetectorAndMncc) {
  st::SequenceParams p = st::scene_defaults("mixed");
  p.frames = 4;
  const st::Sequence s = st::generate_sequence(p);
  const int k = 3;
  const cv::Mat& cur = s.frames[k];
  const cv::Mat& ref = s.frames[k - 1];
  cv::Mat f, ix, iy;
  cur.convertTo(f, CV_64F);
  const cv::Mat H = (cv::Mat_<double>(3, 3) << -1, 0, 1, -1, 0, 1, -1, 0, 1);
  cv::filter2D(f, ix, CV_64F, H, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::filter2D(f, iy, CV_64F, H.t(), cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::Mat a, b, c;
  cv::boxFilter(ix.mul(ix), a, CV_64F, {3, 3}, {-1, -1}, false);
  cv::boxFilter(ix.mul(iy), b, CV_64F, {3, 3}, {-1, -1}, false);
  cv::boxFilter(iy.mul(iy), c, CV_64F, {3, 3}, {-1, -1}, false);
  const double lambda = 1000;
  cv::Mat P = (a - lambda).mul(c - lambda) - b.mul(b);
  struct Corner {
    double p;
    int x, y;
  };
  std::vector<Corner> corners;
  const int margin = 14 + 1;  // the search window must stay inside the image
  for (int y = margin; y < cur.rows - margin; ++y)
    for (int x = margin; x < cur.cols - margin; ++x) {
      const double v = P.at<double>(y, x);
      if (v <= 0 || a.at<double>(y, x) <= lambda) continue;
      bool is_max = true;
      for (int dy = -1; dy <= 1 && is_max; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if ((dx || dy) && P.at<double>(y + dy, x + dx) > v) {
            is_max = false;
            break;
          }
      if (is_max) corners.push_back({v, x, y});
    }
  ASSERT_GE(corners.size(), 100u) << "too few corners: the texture is too weak";
  std::sort(corners.begin(), corners.end(), [](const Corner& l, const Corner& r) { return l.p > r.p; });
  corners.resize(100);
  // Ground truth from frame k to frame k-1.
  const cv::Matx33d Hk = s.frame_to_frame0[k - 1].inv() * s.frame_to_frame0[k];
  int good = 0, on_fish = 0;
  for (const Corner& co : corners) {
    if (s.object_masks[k].at<std::uint8_t>(co.y, co.x)) {
      ++on_fish;
      continue;
    }
    const cv::Mat tpl = cur(cv::Rect(co.x - 7, co.y - 7, 15, 15));
    const cv::Mat win = ref(cv::Rect(co.x - 14, co.y - 14, 29, 29));
    cv::Mat score;
    cv::matchTemplate(win, tpl, score, cv::TM_CCOEFF_NORMED);
    cv::Point best;
    cv::minMaxLoc(score, nullptr, nullptr, nullptr, &best);
    const cv::Point2d found(co.x - 7 + best.x, co.y - 7 + best.y);
    const cv::Point2d truth = map_point(Hk, cv::Point2d(co.x, co.y));
    if (cv::norm(found - truth) <= 1.5) ++good;
  }
  const double rate = static_cast<double>(good) / (100 - on_fish);
  RecordProperty("mncc_inlier_rate", std::to_string(rate));
  EXPECT_GT(rate, 0.75) << good << " of " << (100 - on_fish) << " matches agree with the ground truth";
}

TEST(Stimuli, DeterministicForASeed) {
  st::SequenceParams p = st::scene_defaults("mixed");
  p.frames = 4;
  const st::Sequence a = st::generate_sequence(p);
  const st::Sequence b = st::generate_sequence(p);
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    EXPECT_TRUE(same_bytes(a.frames[k], b.frames[k])) << "frame " << k;
    EXPECT_TRUE(same_bytes(a.object_masks[k], b.object_masks[k])) << "mask " << k;
    EXPECT_EQ(a.frame_to_frame0[k], b.frame_to_frame0[k]) << "H " << k;
  }
  p.seed = 2;
  const st::Sequence c = st::generate_sequence(p);
  cv::Mat d;
  cv::absdiff(a.frames[0], c.frames[0], d);
  EXPECT_GT(cv::mean(d)[0], 8.0) << "another seed should give another seabed";
  EXPECT_NE(a.frame_to_frame0[3], c.frame_to_frame0[3]) << "and another trajectory";
}

// A shorter sequence is the start of a longer one: same poses, same pixels (up to the
// rounding of the seabed's final smoothing over a differently sized world).
TEST(Stimuli, ShortSequenceIsPrefixOfLongerOne) {
  st::SequenceParams p = st::scene_defaults("mixed");
  p.frames = 3;
  const st::Sequence a = st::generate_sequence(p);
  p.frames = 9;
  const st::Sequence b = st::generate_sequence(p);
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    EXPECT_EQ(a.frame_to_frame0[k], b.frame_to_frame0[k]);
    cv::Mat d;
    cv::absdiff(a.frames[k], b.frames[k], d);
    double mx = 0;
    cv::minMaxLoc(d, nullptr, &mx);
    EXPECT_LE(mx, 1.0) << "frame " << k;
    EXPECT_TRUE(same_bytes(a.object_masks[k], b.object_masks[k]));
  }
}

TEST(Stimuli, WrittenFilesRoundTrip) {
  st::SequenceParams p = st::scene_defaults("algae");
  p.frames = 3;
  p.width = 160;
  p.height = 120;
  p.noise_sigma = 1.25;
  p.seed = 12345678901234ull;
  const st::Sequence s = st::generate_sequence(p);
  const fs::path dir = fresh_dir("roundtrip");
  fs::create_directories(dir);
  { std::ofstream(dir / "frame_0007.png") << "stale"; }  // from an older, longer sequence
  st::write_sequence(s, p, dir);
  EXPECT_FALSE(fs::exists(dir / "frame_0007.png")) << "stale frames must be removed";
  for (std::size_t k = 0; k < 3; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04zu.png", k);
    const cv::Mat img = cv::imread((dir / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(img.empty()) << name;
    EXPECT_EQ(img.type(), CV_8UC1);
    EXPECT_TRUE(same_bytes(img, s.frames[k])) << name;
    std::snprintf(name, sizeof name, "objects_%04zu.png", k);
    EXPECT_FALSE(fs::exists(dir / name)) << "masks go to the objects/ subfolder";
    const cv::Mat m = cv::imread((dir / "objects" / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(m.empty()) << name;
    EXPECT_TRUE(same_bytes(m, s.object_masks[k])) << name;
  }
  // gt.csv: header, one row per frame, doubles back bit for bit.
  {
    std::ifstream in(dir / "gt.csv");
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header, "frame,h11,h12,h13,h21,h22,h23,h31,h32,h33");
  }
  const std::vector<cv::Matx33d> gt = st::read_gt_csv(dir / "gt.csv");
  ASSERT_EQ(gt.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k)
    for (int i = 0; i < 9; ++i) EXPECT_EQ(gt[k].val[i], s.frame_to_frame0[k].val[i]) << k << "," << i;
  // sequence.yaml gives the parameters back, and they regenerate the same sequence.
  const st::SequenceParams q = st::read_sequence_params(dir / "sequence.yaml");
  EXPECT_EQ(q.scene, "algae");
  EXPECT_EQ(q.width, 160);
  EXPECT_EQ(q.height, 120);
  EXPECT_EQ(q.frames, 3);
  EXPECT_EQ(q.seed, 12345678901234ull);
  EXPECT_EQ(q.noise_sigma, 1.25);
  EXPECT_EQ(q.scale_rate, p.scale_rate);
  EXPECT_EQ(q.yaw_deg_per_frame, p.yaw_deg_per_frame);
  const st::Sequence r = st::generate_sequence(q);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(same_bytes(r.frames[k], s.frames[k])) << k;

  // No fish: no object masks written.
  st::SequenceParams n = p;
  n.moving_objects = 0;
  const fs::path dir2 = fresh_dir("nofish");
  st::write_sequence(st::generate_sequence(n), n, dir2);
  EXPECT_TRUE(fs::exists(dir2 / "frame_0000.png"));
  EXPECT_FALSE(fs::exists(dir2 / "objects"));
  // Rewriting a folder without fish removes the old masks.
  st::write_sequence(st::generate_sequence(n), n, dir);
  EXPECT_FALSE(fs::exists(dir / "objects" / "objects_0000.png"));
  // Every image directly in the folder is a frame: what uwme-sim run --input reads.
  int images = 0;
  for (const auto& e : fs::directory_iterator(dir)) images += e.path().extension() == ".png";
  EXPECT_EQ(images, 3);
  // A malformed gt.csv is reported with its line.
  { std::ofstream(dir2 / "bad.csv") << "frame,h11,h12,h13,h21,h22,h23,h31,h32,h33\n0,1,0,0\n"; }
  try {
    st::read_gt_csv(dir2 / "bad.csv");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:2"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
  fs::remove_all(dir2);
}

// The fish are where the seabed's homography fails, and they move on their own.
TEST(Stimuli, MovingObjectsAreMaskedOutliers) {
  st::SequenceParams p = clean("mixed", 10);
  p.moving_objects = 2;
  const st::Sequence s = st::generate_sequence(p);
  for (std::size_t k = 0; k < s.frames.size(); ++k)
    EXPECT_GT(cv::countNonZero(s.object_masks[k]), 150) << "frame " << k;
  double min_iou = 1.0;
  for (const int k : {3, 6, 9}) {
    const cv::Matx33d& H = s.frame_to_frame0[k];
    // If the fish were painted on the seabed, their mask would follow H.
    cv::Mat carried;
    cv::warpPerspective(s.object_masks[0], carried, H, s.frames[0].size(),
                        cv::INTER_NEAREST | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar(0));
    const double inter = cv::countNonZero(carried & s.object_masks[k]);
    const double uni = cv::countNonZero(carried | s.object_masks[k]);
    min_iou = std::min(min_iou, inter / uni);
    // Large residuals against frame 0 occur on the fish (now or then) and nowhere else.
    cv::Mat pred, valid;
    resample_frame0(s.frames[0], H, pred, valid);
    cv::Mat diff, big;
    cv::absdiff(s.frames[k], pred, diff);
    big = (diff > 25) & valid;
    cv::Mat fish = carried | s.object_masks[k];
    cv::dilate(fish, fish, cv::Mat(), cv::Point(-1, -1), 2);
    const int on = cv::countNonZero(big & fish), off = cv::countNonZero(big & ~fish);
    EXPECT_GT(on, 100) << "frame " << k << ": the fish should break the homography";
    EXPECT_LT(off, 0.002 * p.width * p.height) << "frame " << k << ": residuals off the fish";
  }
  EXPECT_LT(min_iou, 0.3) << "the fish should not move with the seabed";
}

// Fish are independent: adding one changes only the pixels it covers.
TEST(Stimuli, AddingAFishChangesOnlyItsPixels) {
  st::SequenceParams p = st::scene_defaults("mixed");
  p.frames = 3;
  p.moving_objects = 1;
  const st::Sequence one = st::generate_sequence(p);
  p.moving_objects = 2;
  const st::Sequence two = st::generate_sequence(p);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(cv::countNonZero(one.object_masks[k] & ~two.object_masks[k]), 0) << k;
    EXPECT_GT(cv::countNonZero(two.object_masks[k] & ~one.object_masks[k]), 100) << k;
    // Away from the second fish (and its blurred edge) the frames hardly differ: only
    // the faint forward-scattered glow of the fish reaches further.
    cv::Mat near, d;
    cv::dilate(two.object_masks[k] & ~one.object_masks[k], near, cv::Mat(), {-1, -1}, 4);
    cv::absdiff(one.frames[k], two.frames[k], d);
    double mx = 0;
    cv::minMaxLoc(d, nullptr, &mx, nullptr, nullptr, ~near);
    EXPECT_LE(mx, 2.0) << k;
  }
  // Without scattering nothing reaches beyond the fish and its blur.
  p.scattering = 0;
  const st::Sequence two_clear = st::generate_sequence(p);
  p.moving_objects = 1;
  const st::Sequence one_clear = st::generate_sequence(p);
  for (std::size_t k = 0; k < 3; ++k) {
    cv::Mat near;
    cv::dilate(two_clear.object_masks[k] & ~one_clear.object_masks[k], near, cv::Mat(), {-1, -1}, 4);
    EXPECT_EQ(cv::countNonZero((one_clear.frames[k] != two_clear.frames[k]) & ~near), 0) << k;
  }
}

TEST(Stimuli, EveryScenehasUsableContrast) {
  for (const std::string& scene : st::scene_names()) {
    st::SequenceParams p = st::scene_defaults(scene);
    p.frames = 2;
    const st::Sequence s = st::generate_sequence(p);
    for (const cv::Mat& f : s.frames) {
      cv::Scalar mean, sd;
      cv::meanStdDev(f, mean, sd);
      const double saturated = cv::countNonZero(f >= 254) + cv::countNonZero(f <= 1);
      EXPECT_GT(sd[0], scene == "turbid" ? 8.0 : 14.0) << scene;
      EXPECT_GT(mean[0], 70.0) << scene;
      EXPECT_LT(mean[0], 180.0) << scene;
      EXPECT_LT(saturated / f.total(), 0.005) << scene;
    }
  }
}

// The lamp is fixed to the camera: the ratio of a lit frame to an unlit one is the same
// image-space pattern in every frame, strongly non-uniform; so a seabed point's
// brightness changes as it crosses the frame.
TEST(Stimuli, LampMovesWithTheCamera) {
  st::SequenceParams p = clean("rocks", 9);
  p.scale_rate = 0;  // keep the lamp's distance fixed
  const st::Sequence unlit = st::generate_sequence(p);
  p.light_strength = 0.8;
  const st::Sequence lit = st::generate_sequence(p);
  std::vector<cv::Mat> ratio;
  for (const int k : {0, 8}) {
    cv::Mat a, b, r;
    cv::GaussianBlur(lit.frames[k], a, {0, 0}, 6);
    cv::GaussianBlur(unlit.frames[k], b, {0, 0}, 6);
    a.convertTo(a, CV_64F);
    b.convertTo(b, CV_64F);
    cv::divide(a, cv::max(b, 1.0), r);
    ratio.push_back(r(cv::Rect(12, 12, p.width - 24, p.height - 24)).clone());
  }
  double mn, mx;
  cv::minMaxLoc(ratio[0], &mn, &mx);
  EXPECT_GT(mx / mn, 2.0) << "illumination should be strongly non-uniform";
  cv::Mat diff;
  cv::absdiff(ratio[0], ratio[1], diff);
  EXPECT_LT(cv::mean(diff)[0], 0.03 * cv::mean(ratio[0])[0]) << "the lamp pattern should stay put in the image";
}

// Caustics are attached to the seabed (they follow H) but change over time.
TEST(Stimuli, CausticsFollowTheSeabedAndEvolve) {
  st::SequenceParams p = clean("sand", 12);
  const st::Sequence base = st::generate_sequence(p);
  p.caustics = 0.6;
  const st::Sequence lit = st::generate_sequence(p);
  const auto ratio = [&](int k) {
    cv::Mat a, b, r;
    lit.frames[k].convertTo(a, CV_32F);
    base.frames[k].convertTo(b, CV_32F);
    cv::divide(a, cv::max(b, 1.0f), r);
    return r;
  };
  const auto corr = [](const cv::Mat& x, const cv::Mat& y, const cv::Mat& m) {
    cv::Scalar mx, sx, my, sy;
    cv::meanStdDev(x, mx, sx, m);
    cv::meanStdDev(y, my, sy, m);
    cv::Mat px = x - mx[0], py = y - my[0];
    return cv::mean(px.mul(py), m)[0] / (sx[0] * sy[0]);
  };
  const cv::Mat r0 = ratio(0);
  for (const int k : {3, 11}) {
    cv::Mat carried, valid;  // frame 0's caustics brought to frame k through H_k
    cv::warpPerspective(r0, carried, lit.frame_to_frame0[k], r0.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    const cv::Mat ones(r0.size(), CV_8U, cv::Scalar(255));
    cv::warpPerspective(ones, valid, lit.frame_to_frame0[k], r0.size(), cv::INTER_NEAREST | cv::WARP_INVERSE_MAP);
    cv::erode(valid, valid, cv::Mat(), {-1, -1}, 3);
    const cv::Mat rk = ratio(k);
    const double attached = corr(rk, carried, valid), in_image = corr(rk, r0, valid);
    if (k == 3) {
      EXPECT_GT(attached, 0.6);
      EXPECT_GT(attached, in_image + 0.2) << "caustics should move with the seabed, not the camera";
    } else {
      EXPECT_LT(attached, 0.6) << "caustics should change over 11 frames";
    }
  }
}

TEST(Stimuli, OtherFrameSizesWork) {
  for (const cv::Size size : {cv::Size(384, 288), cv::Size(210, 144), cv::Size(640, 480), cv::Size(97, 61)}) {
    st::SequenceParams p = clean("mixed", 4);
    p.width = size.width;
    p.height = size.height;
    p.moving_objects = 1;
    const st::Sequence s = st::generate_sequence(p);
    ASSERT_EQ(s.frames.size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_EQ(s.frames[k].size(), size);
      EXPECT_EQ(s.object_masks[k].size(), size);
    }
    EXPECT_EQ(s.frame_to_frame0[0], cv::Matx33d::eye());
    // Ground truth holds at any size (the fish excluded).
    cv::Mat pred, valid;
    resample_frame0(s.frames[0], s.frame_to_frame0[3], pred, valid);
    cv::Mat fish = s.object_masks[3].clone();
    cv::Mat carried;
    cv::warpPerspective(s.object_masks[0], carried, s.frame_to_frame0[3], size,
                        cv::INTER_NEAREST | cv::WARP_INVERSE_MAP);
    fish |= carried;
    cv::dilate(fish, fish, cv::Mat(), {-1, -1}, 2);
    EXPECT_LT(mean_abs_diff(s.frames[3], pred, valid & ~fish), 1.0) << size;
  }
}

// The default demo sequence: 30 frames travel 100+ px smoothly, with slow yaw and a
// slight scale change, and its PNGs stay under 5 MB.
TEST(Stimuli, DefaultSequenceMovesEnoughAndFitsBudget) {
  const st::SequenceParams p = st::scene_defaults("mixed");
  const auto t0 = std::chrono::steady_clock::now();
  const st::Sequence s = st::generate_sequence(p);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("generate_seconds", std::to_string(secs));
  ASSERT_EQ(s.frames.size(), 30u);
  const cv::Point2d c(209.5, 143.5);
  cv::Point2d prev = c;
  for (std::size_t k = 1; k < 30; ++k) {
    const cv::Point2d q = map_point(s.frame_to_frame0[k], c);
    const double step = cv::norm(q - prev);
    EXPECT_GT(step, 2.0) << k;
    EXPECT_LT(step, 7.0) << k;
    prev = q;
  }
  EXPECT_GT(cv::norm(prev - c), 100.0);
  const cv::Matx33d& H = s.frame_to_frame0[29];
  const double angle = std::atan2(H(1, 0), H(0, 0)) * 180.0 / CV_PI;
  const double scale = std::sqrt(std::abs(H(0, 0) * H(1, 1) - H(0, 1) * H(1, 0)));
  EXPECT_NEAR(std::abs(angle), 29 * p.yaw_deg_per_frame, 1.0);
  EXPECT_NEAR(scale, std::pow(1.0 + p.scale_rate, 29), 0.01);
  EXPECT_NE(H(2, 0), 0.0) << "slight perspective from the vehicle's tilt";
  const fs::path dir = fresh_dir("default");
  st::write_sequence(s, p, dir);
  std::uintmax_t bytes = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) bytes += e.file_size();
  RecordProperty("default_sequence_bytes", std::to_string(bytes));
  EXPECT_LT(bytes, 5u * 1000u * 1000u);
  fs::remove_all(dir);
}

// Trajectories. Mean displacement of the four image corners under H (image pixels).
namespace {
double corner_displacement(const cv::Matx33d& H, int width, int height) {
  double sum = 0;
  for (const cv::Point2d c : {cv::Point2d(0, 0), cv::Point2d(width - 1, 0), cv::Point2d(0, height - 1),
                              cv::Point2d(width - 1, height - 1)})
    sum += cv::norm(map_point(H, c) - c);
  return sum / 4;
}

cv::Point2d centre_in_frame0(const cv::Matx33d& H, int width, int height) {
  return map_point(H, {0.5 * (width - 1), 0.5 * (height - 1)});
}
}  // namespace

TEST(Stimuli, TrajectoryNamesAndValidation) {
  EXPECT_EQ(st::trajectory_names(), (std::vector<std::string>{"meander", "travel", "revisit"}));
  st::SequenceParams p;
  EXPECT_EQ(p.trajectory, "meander");
  EXPECT_EQ(st::revisit_frame(p), -1);
  st::set_param(p, "trajectory", "loop");
  try {
    st::validate(p);
    FAIL() << "unknown trajectory accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory"), std::string::npos) << e.what();
  }
  st::set_param(p, "trajectory", "revisit");
  p.frames = 1000;
  EXPECT_EQ(st::revisit_frame(p), 750);
}

// Values computed by the generator before the trajectory parameter existed.
TEST(Stimuli, MeanderIsUnchanged) {
  st::SequenceParams p = st::scene_defaults("mixed");
  p.frames = 30;
  const cv::Matx33d h29(1.0486191178871278, -0.13616344771341565, 116.18657993227679, 0.13457105761018578,
                        1.0491992780684773, 13.994009498474227, -3.5732749437811973e-06,
                        -2.8569772852703839e-06, 1);
  st::SequenceParams q = st::scene_defaults("sand");
  q.frames = 200;
  q.seed = 3;
  q.moving_objects = 0;
  q.width = 64;
  q.height = 48;
  const cv::Matx33d h199(1.1470258619758642, -1.0049583748756028, -448.48899258647612, 0.95067305237273481,
                         1.0365169808154746, -1002.0516778834207, 2.9771053300736808e-06,
                         0.00011834241610299329, 1);
  for (const auto& [params, expected] : {std::pair{p, h29}, std::pair{q, h199}}) {
    const std::vector<cv::Matx33d> gt = st::ground_truth(params);
    const cv::Matx33d& h = gt.back();
    for (int i = 0; i < 9; ++i)
      EXPECT_NEAR(h.val[i], expected.val[i], 1e-12 * std::max(1.0, std::abs(expected.val[i]))) << i;
  }
}

namespace {
// A 1000-frame `mixed` sequence on `trajectory` (its ground truth only; nothing rendered).
st::SequenceParams long_mixed(const std::string& trajectory, std::uint64_t seed) {
  st::SequenceParams p = st::scene_defaults("mixed");
  p.trajectory = trajectory;
  p.frames = 1000;
  p.seed = seed;
  return p;
}
}  // namespace

TEST(Stimuli, TravelGoesFarInOneDirection) {
  for (const std::uint64_t seed : {1u, 7u, 42u}) {
    const st::SequenceParams p = long_mixed("travel", seed);
    const std::vector<cv::Matx33d> gt = st::ground_truth(p);
    const cv::Point2d start = centre_in_frame0(gt[0], p.width, p.height);
    double prev = 0;
    for (std::size_t k = 100; k < gt.size(); k += 100) {
      const double d = cv::norm(centre_in_frame0(gt[k], p.width, p.height) - start);
      EXPECT_GT(d, prev + 100) << "seed " << seed << " frame " << k << ": not moving away";
      prev = d;
    }
    EXPECT_GT(cv::norm(centre_in_frame0(gt.back(), p.width, p.height) - start), 3.0 * p.width) << seed;
    for (const cv::Matx33d& h : gt) {  // bounded altitude: scale sqrt(det) of the affine part
      const double s = std::sqrt(h(0, 0) * h(1, 1) - h(0, 1) * h(1, 0));
      ASSERT_GT(s, 0.7);
      ASSERT_LT(s, 1.4);
    }
  }
}

TEST(Stimuli, RevisitComesBackOverItsStart) {
  for (const std::uint64_t seed : {1u, 7u, 42u}) {
    const st::SequenceParams p = long_mixed("revisit", seed);
    const int r = st::revisit_frame(p);
    ASSERT_GT(r, 0);
    ASSERT_LT(r, p.frames);
    const std::vector<cv::Matx33d> gt = st::ground_truth(p);
    EXPECT_LT(corner_displacement(gt[r], p.width, p.height), 0.1 * p.width) << seed;
    EXPECT_LT(corner_displacement(gt[r], p.width, p.height), 3.0) << seed;  // a few pixels
    // Far away half-way round; frames after the revisit fly over the first ones again.
    EXPECT_GT(corner_displacement(gt[r / 2], p.width, p.height), 2.0 * p.width) << seed;
    EXPECT_LT(corner_displacement(gt[r + 20].inv() * gt[20], p.width, p.height), 3.0) << seed;
  }
  // Written to sequence.yaml (output only: read back, the parameters are the same).
  st::SequenceParams p = clean("mixed", 8);
  p.trajectory = "revisit";
  p.width = 64;
  p.height = 48;
  const fs::path dir = fresh_dir("revisit");
  st::write_sequence(st::generate_sequence(p), p, dir);
  std::ifstream in(dir / "sequence.yaml");
  const std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(yaml.find("\nrevisit_frame: 6"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("\ntrajectory: \"revisit\""), std::string::npos) << yaml;
  EXPECT_EQ(st::read_sequence_params(dir / "sequence.yaml").trajectory, "revisit");
  fs::remove_all(dir);
}

namespace {
// Frames 1, 6 and 11 of `s` equal frame 0 resampled through their ground truth (at least
// 1/valid_divisor of the frame covered, mean difference under 1 grey level), and each of
// `shifts` (3 px errors) applied to it makes the difference more than `factor` times that.
void expect_pixels_follow_ground_truth(const st::Sequence& s, const st::SequenceParams& p, const std::string& what,
                                       int valid_divisor, const std::vector<cv::Matx33d>& shifts, double factor) {
  for (const int k : {1, 6, 11}) {
    const cv::Matx33d& H = s.frame_to_frame0[k];
    cv::Mat pred, valid;
    resample_frame0(s.frames[0], H, pred, valid);
    ASSERT_GT(cv::countNonZero(valid), p.width * p.height / valid_divisor) << what << " frame " << k;
    const double good = mean_abs_diff(s.frames[k], pred, valid);
    EXPECT_LT(good, 1.0) << what << " frame " << k;
    for (const cv::Matx33d& shift : shifts) {
      cv::Mat pred_bad, valid_bad;
      resample_frame0(s.frames[0], shift * H, pred_bad, valid_bad);
      EXPECT_GT(mean_abs_diff(s.frames[k], pred_bad, valid_bad & valid), factor * good) << what << " frame " << k;
    }
  }
}

const cv::Matx33d kShiftX3(1, 0, 3, 0, 1, 0, 0, 0, 1), kShiftY3(1, 0, 0, 0, 1, 3, 0, 0, 1);
}  // namespace

// The new paths' ground truth is as exact as the meander's.
TEST(Stimuli, TravelAndRevisitGroundTruthMatchesPixels) {
  for (const std::string trajectory : {"travel", "revisit"}) {
    st::SequenceParams p = clean("mixed", 12);
    p.trajectory = trajectory;
    p.frames = trajectory == "revisit" ? 16 : 12;  // a tight loop: it turns fast
    const st::Sequence s = st::generate_sequence(p);
    EXPECT_EQ(s.frame_to_frame0, st::ground_truth(p));
    expect_pixels_follow_ground_truth(s, p, trajectory, 4, {kShiftX3}, 5.0);
  }
}

// The harder scenes: listed, valid, and their ground truth as exact as the others'.
TEST(Stimuli, HarderScenesGroundTruthMatchesPixels) {
  const std::vector<std::string> names = st::scene_names();
  for (const std::string scene : {"ripples", "structures"}) {
    ASSERT_NE(std::find(names.begin(), names.end(), scene), names.end()) << scene;
    EXPECT_EQ(st::scene_defaults(scene).scene, scene);
    const st::SequenceParams p = clean(scene, 12);
    const st::Sequence s = st::generate_sequence(p);
    EXPECT_EQ(s.frame_to_frame0, st::ground_truth(p));
    // A 3 px error shows whichever way it goes (along ripple crests it shows less).
    expect_pixels_follow_ground_truth(s, p, scene, 2, {kShiftX3, kShiftY3}, 3.0);
  }
}

namespace {
// Normalised autocorrelation of an image (mean removed, zero-padded, so not circular);
// the zero shift at (cols, rows) of the 2 cols x 2 rows result.
cv::Mat autocorrelation(const cv::Mat& img) {
  cv::Mat f;
  img.convertTo(f, CV_32F);
  f -= cv::mean(f)[0];
  cv::Mat pad = cv::Mat::zeros(2 * f.rows, 2 * f.cols, CV_32F);
  f.copyTo(pad(cv::Rect(0, 0, f.cols, f.rows)));
  cv::Mat F, P, ac;
  cv::dft(pad, F, cv::DFT_COMPLEX_OUTPUT);
  cv::mulSpectrums(F, F, P, 0, true);
  cv::idft(P, ac, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  ac /= ac.at<float>(0, 0);
  cv::Mat centred(ac.size(), CV_32F);
  for (int y = 0; y < ac.rows; ++y)
    for (int x = 0; x < ac.cols; ++x)
      centred.at<float>((y + f.rows) % ac.rows, (x + f.cols) % ac.cols) = ac.at<float>(y, x);
  return centred;
}

double sample_at(const cv::Mat& m, double x, double y) {
  cv::Mat v;
  cv::getRectSubPix(m, {1, 1}, cv::Point2f(static_cast<float>(x), static_cast<float>(y)), v);
  return v.at<float>(0, 0);
}

struct Periodicity {
  double normal_deg, first_min_px, peak_px, peak;
};

// Along the direction in which the autocorrelation falls fastest (3 px out: a ripple's
// normal), its first minimum and the highest value between it and twice as far.
Periodicity periodicity(const cv::Mat& frame) {
  const cv::Mat ac = autocorrelation(frame);
  const double cx = frame.cols, cy = frame.rows;
  double th = 0, lowest = 1e9;
  for (int t = 0; t < 180; ++t) {
    const double a = t * CV_PI / 180, v = sample_at(ac, cx + 3 * std::cos(a), cy + 3 * std::sin(a));
    if (v < lowest) lowest = v, th = a;
  }
  const auto along = [&](double r) { return sample_at(ac, cx + r * std::cos(th), cy + r * std::sin(th)); };
  Periodicity p{th * 180 / CV_PI, 0, 0, -1};
  double vmin = 1e9;
  for (double r = 1; r <= 12; r += 0.25)
    if (along(r) < vmin) vmin = along(r), p.first_min_px = r;
  for (double r = p.first_min_px; r <= 2 * p.first_min_px + 4; r += 0.25)
    if (along(r) > p.peak) p.peak = along(r), p.peak_px = r;
  return p;
}
}  // namespace

// ripples is periodic: along the ripple normal the autocorrelation of a frame comes back
// to a high secondary peak one wavelength (9 px) out, inside the +-7 px search's reach
// (diagonally up to 9.9 px); the other scenes' textures do not.
TEST(Stimuli, RipplesArePeriodic) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const Periodicity r = periodicity(clean_first_frame("ripples", seed));
    RecordProperty("ripples_" + std::to_string(seed) + "_peak", std::to_string(r.peak));
    EXPECT_NEAR(r.first_min_px, 4.5, 1.0) << "seed " << seed << " normal " << r.normal_deg;
    EXPECT_NEAR(r.peak_px, 9.0, 1.0) << "seed " << seed;
    EXPECT_GT(r.peak, 0.6) << "seed " << seed;
  }
  for (const std::string scene : {"mixed", "rocks", "sand", "structures"}) {
    const Periodicity r = periodicity(st::generate_sequence(clean(scene, 1)).frames[0]);
    EXPECT_LT(r.peak, 0.6) << scene << ": secondary peak " << r.peak << " at " << r.peak_px << " px";
  }
}

namespace {
// The longest straight line of a frame: line segments (OpenCV's LSD) of at least 15 px
// accumulated by their own angle (2 degree bins) and distance from the origin (4 px
// bins), summed over neighbouring bins, so an edge broken into pieces still counts.
double collinear_edge_px(const cv::Mat& frame) {
  std::vector<cv::Vec4f> segs;
  cv::createLineSegmentDetector(cv::LSD_REFINE_STD)->detect(frame, segs);
  std::map<std::pair<int, int>, double> acc;
  for (const cv::Vec4f& l : segs) {
    const double len = std::hypot(l[2] - l[0], l[3] - l[1]);
    if (len < 15) continue;
    double t = std::atan2(l[3] - l[1], l[2] - l[0]);
    if (t < 0) t += CV_PI;
    if (t >= CV_PI) t -= CV_PI;
    const double rho = -0.5 * (l[0] + l[2]) * std::sin(t) + 0.5 * (l[1] + l[3]) * std::cos(t);
    acc[{static_cast<int>(t * 90 / CV_PI), static_cast<int>(std::floor(rho / 4))}] += len;
  }
  double best = 0;
  for (const auto& [key, len] : acc) {
    double sum = 0;
    for (int dt = -1; dt <= 1; ++dt)
      for (int dr = -1; dr <= 1; ++dr) {
        const auto it = acc.find({(key.first + dt + 90) % 90, key.second + dr});
        if (it != acc.end()) sum += it->second;
      }
    best = std::max(best, sum);
  }
  return best;
}
}  // namespace

// structures has long straight edges (a pipeline crosses frame 0, mattress blocks and
// planks are straight), which the natural scenes lack.
TEST(Stimuli, StructuresHaveLongStraightEdges) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const double len = collinear_edge_px(clean_first_frame("structures", seed));
    RecordProperty("structures_" + std::to_string(seed) + "_edge_px", std::to_string(len));
    EXPECT_GT(len, 100.0) << "seed " << seed;
  }
  for (const std::string scene : {"mixed", "rocks", "algae", "sand"})
    for (const std::uint64_t seed : {1u, 2u}) {
      st::SequenceParams p = clean(scene, 1);
      p.seed = seed;
      EXPECT_LT(collinear_edge_px(st::generate_sequence(p).frames[0]), 90.0) << scene << " seed " << seed;
    }
}

// The ripples and structures render the same whatever world region is asked for: a
// sequence is the prefix of a longer one (the world box grows).
TEST(Stimuli, HarderScenesArePrefixStable) {
  for (const std::string scene : {"ripples", "structures"}) {
    st::SequenceParams p = st::scene_defaults(scene);
    p.frames = 2;
    const st::Sequence a = st::generate_sequence(p);
    p.frames = 20;
    const st::Sequence b = st::generate_sequence(p);
    for (std::size_t k = 0; k < a.frames.size(); ++k) {
      cv::Mat d;
      cv::absdiff(a.frames[k], b.frames[k], d);
      double mx = 0;
      cv::minMaxLoc(d, nullptr, &mx);
      EXPECT_LE(mx, 1.0) << scene << " frame " << k;
    }
  }
}
