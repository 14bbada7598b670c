// One accelerator frame (fig. 6.1): corners, then MNCC search in the reference.
#include "reference_model/accelerator.h"

#include <gtest/gtest.h>

#include "reference_model/prefilter.h"
#include "tests/reference_model/ref_test_util.h"

namespace {

using namespace uwme;
using namespace uwme_test;

// cur(x, y) = ref(x + dx, y + dy): two crops of one larger image.
struct ShiftedPair {
  cv::Mat cur, ref;
  int dx, dy;
};
ShiftedPair shifted(const std::string& name, int ox, int oy, int dx, int dy) {
  const cv::Mat g = load_grey(name);
  return {crop(g, ox, oy, 420, 288), crop(g, ox - dx, oy - dy, 420, 288), dx, dy};
}

void expect_brute_force_corners(const std::vector<Corner>& got, const cv::Mat& img, const CornerParams& cp) {
  const CvCornerness cv = cv_cornerness(img, cp.lambda, cp.p_bits);
  const auto want = best_n_stable(survivors_raster(cv, cp.margin), cp.n_points);
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].x, want[i].x) << i;
    EXPECT_EQ(got[i].y, want[i].y) << i;
    EXPECT_EQ(got[i].p, static_cast<std::uint64_t>(want[i].p)) << i;
  }
}

TEST(Accelerator, WithoutReferenceReturnsCornersOnly) {
  const cv::Mat img = sample_420x288("graf1.png");
  AcceleratorParams prm;  // N = 100, 15×15 / 29×29, margin 14 = p
  ASSERT_EQ(required_corner_margin(prm.match), 14);
  const AcceleratorFrame f = run_accelerator(img, cv::Mat(), nullptr, prm);
  EXPECT_TRUE(f.matches.empty());
  ASSERT_EQ(f.corners.size(), 100u);
  expect_brute_force_corners(f.corners, img, prm.corner);
}

TEST(Accelerator, FindsAKnownShiftAtEveryKeptPoint) {
  for (const ShiftedPair& sp : {shifted("graf1.png", 150, 120, 3, -2), shifted("aero1.jpg", 110, 95, -5, 4),
                                shifted("rubberwhale1.png", 80, 50, 7, 7)}) {
    AcceleratorParams prm;
    const AcceleratorFrame f = run_accelerator(sp.cur, sp.ref, nullptr, prm);
    expect_brute_force_corners(f.corners, sp.cur, prm.corner);
    ASSERT_EQ(f.matches.size(), f.corners.size());
    int kept = 0;
    for (size_t i = 0; i < f.matches.size(); ++i) {
      const MatchResult& m = f.matches[i];
      EXPECT_EQ(m.cx, f.corners[i].x);
      EXPECT_EQ(m.cy, f.corners[i].y);
      EXPECT_EQ(cv::Point(m.sx, m.sy), cv::Point(m.cx, m.cy)) << "no prediction: centred on the point";
      if (!m.kept) continue;
      ++kept;
      EXPECT_EQ(m.rx, m.cx + sp.dx) << "point " << m.cx << "," << m.cy;
      EXPECT_EQ(m.ry, m.cy + sp.dy) << "point " << m.cx << "," << m.cy;
      EXPECT_EQ(m.score, 1 << 20);
    }
    EXPECT_EQ(kept, static_cast<int>(f.matches.size()));  // corners are textured: all found
  }
}

TEST(Accelerator, PredictionCentresTheSearchWindow) {
  // A shift of (9, −6) is beyond a 7×7 / 15×15 search (±4), but the prediction equal to
  // the shift puts the window on it.
  const ShiftedPair sp = shifted("graf1.png", 180, 150, 9, -6);
  AcceleratorParams prm;
  prm.match.corr_window = 7;
  prm.match.search_window = 15;
  prm.corner.margin = 14;
  const FixedHomography pred = FixedHomography::from_double({1, 0, 9, 0, 1, -6, 0, 0, 1});
  const AcceleratorFrame f = run_accelerator(sp.cur, sp.ref, &pred, prm);
  ASSERT_FALSE(f.corners.empty());
  ASSERT_EQ(f.matches.size(), f.corners.size());
  const int p = search_half(prm.match);
  int checked = 0;
  for (const MatchResult& m : f.matches) {
    const cv::Point want_centre(m.cx + 9, m.cy - 6);
    EXPECT_EQ(cv::Point(m.sx, m.sy), clamp_search_centre(want_centre, p, 420, 288));
    if (want_centre.x - p < 0 || want_centre.y - p < 0 || want_centre.x + p > 419 || want_centre.y + p > 287) continue;
    ++checked;
    ASSERT_TRUE(m.found);
    EXPECT_EQ(cv::Point(m.rx, m.ry), cv::Point(m.cx + 9, m.cy - 6));
    EXPECT_EQ(m.score, 1 << 20);
  }
  EXPECT_GT(checked, 50);
  // Without the prediction the same small window cannot reach the match.
  const AcceleratorFrame g = run_accelerator(sp.cur, sp.ref, nullptr, prm);
  int right = 0;
  for (const MatchResult& m : g.matches) right += m.found && m.rx == m.cx + 9 && m.ry == m.cy - 6;
  EXPECT_EQ(right, 0);
}

TEST(Accelerator, PrefilterSmoothsBothMatchingImages) {
  const ShiftedPair sp = shifted("aero1.jpg", 110, 95, 4, 3);
  AcceleratorParams prm;
  prm.prefilter = true;
  const AcceleratorFrame f = run_accelerator(sp.cur, sp.ref, nullptr, prm);
  // Corners still come from the raw pixels.
  expect_brute_force_corners(f.corners, sp.cur, prm.corner);
  // The matches are those of the smoothed pair (smoothing commutes with the shift
  // away from the borders, so the shift is still found exactly).
  const cv::Mat sc = gaussian_prefilter(sp.cur), sr = gaussian_prefilter(sp.ref);
  ASSERT_EQ(f.matches.size(), f.corners.size());
  for (const MatchResult& m : f.matches) {
    const MatchResult want = match_point(sc, sr, {m.cx, m.cy}, {m.cx, m.cy}, prm.match);
    EXPECT_EQ(m.rx, want.rx);
    EXPECT_EQ(m.ry, want.ry);
    EXPECT_EQ(m.score, want.score);
    EXPECT_EQ(m.found, want.found);
    if (m.found) {
      EXPECT_EQ(m.rx, m.cx + 4);
      EXPECT_EQ(m.ry, m.cy + 3);
    }
  }
}

TEST(Accelerator, MinScoreIsApplied) {
  const cv::Mat c = sample_420x288("aero1.jpg"), r = sample_420x288("aero3.jpg");
  AcceleratorParams prm;
  const AcceleratorFrame loose = run_accelerator(c, r, nullptr, prm);
  prm.match.min_score_fixed = static_cast<std::int32_t>(0.9 * (1 << 20));
  const AcceleratorFrame strict = run_accelerator(c, r, nullptr, prm);
  ASSERT_EQ(loose.matches.size(), strict.matches.size());
  int dropped = 0;
  for (size_t i = 0; i < loose.matches.size(); ++i) {
    EXPECT_EQ(loose.matches[i].score, strict.matches[i].score);
    EXPECT_EQ(strict.matches[i].kept, strict.matches[i].found && strict.matches[i].score >= prm.match.min_score_fixed);
    dropped += loose.matches[i].kept && !strict.matches[i].kept;
  }
  EXPECT_GT(dropped, 0);
}

}  // namespace
