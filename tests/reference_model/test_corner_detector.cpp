// Corner detector (thesis 6.2.1, eq. 6.1–6.4, docs/reference_model.md) against OpenCV
// and brute force.
#include "reference_model/corner_detector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "reference_model/bit_widths.h"
#include "tests/reference_model/ref_test_util.h"

namespace {

using namespace uwme;
using namespace uwme_test;

constexpr std::uint64_t kSat34 = (std::uint64_t{1} << 34) - 1;

std::vector<cv::Mat> test_images() {
  std::vector<cv::Mat> v;
  for (const auto& n : real_samples()) v.push_back(sample_420x288(n));
  v.push_back(random_image(420, 288, 1234));
  v.push_back(random_smooth_image(420, 288, 99));
  v.push_back(random_image(61, 47, 7));  // odd, small size
  return v;
}

// A grid of identical bright squares: many NMS survivors with exactly equal P, so the
// N-th place falls inside a run of ties.
cv::Mat tie_image() {
  cv::Mat m(288, 420, CV_8UC1, cv::Scalar(40));
  for (int gy = 0; gy < 8; ++gy)
    for (int gx = 0; gx < 12; ++gx) {
      const int x0 = 20 + gx * 32, y0 = 20 + gy * 32;
      cv::rectangle(m, cv::Rect(x0, y0, 10, 10), cv::Scalar(200), cv::FILLED);
    }
  return m;
}

TEST(CornerDetector, PrewittMatchesFilter2D) {
  CornerParams prm;
  for (const cv::Mat& img : test_images()) {
    ASSERT_FALSE(img.empty());
    const CornernessMaps maps = compute_cornerness_maps(img, prm);
    ASSERT_EQ(maps.width, img.cols);
    ASSERT_EQ(maps.height, img.rows);
    ASSERT_EQ(maps.ix.size(), static_cast<size_t>(img.cols) * img.rows);
    ASSERT_EQ(maps.iy.size(), maps.ix.size());
    const CvCornerness cv = cv_cornerness(img, prm.lambda, prm.p_bits);
    int bad = 0;
    for (int y = 1; y < img.rows - 1; ++y)
      for (int x = 1; x < img.cols - 1; ++x) {
        const size_t k = static_cast<size_t>(y) * img.cols + x;
        if (maps.ix[k] != cv.ix.at<double>(y, x) || maps.iy[k] != cv.iy.at<double>(y, x)) {
          if (++bad < 5)
            ADD_FAILURE() << "(" << x << "," << y << ") ix " << maps.ix[k] << " vs " << cv.ix.at<double>(y, x)
                          << ", iy " << maps.iy[k] << " vs " << cv.iy.at<double>(y, x);
        }
      }
    EXPECT_EQ(bad, 0);
  }
}

TEST(CornerDetector, MapsAreZeroOutsideTheValidRegion) {
  // Header: values outside the valid region are 0 (1-px frame for Ix/Iy, 2-px for
  // a, b, c and P, 3-px for the NMS flag).
  const cv::Mat img = random_image(64, 40, 3);
  const CornernessMaps m = compute_cornerness_maps(img, CornerParams{});
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const size_t k = static_cast<size_t>(y) * img.cols + x;
      const int d = std::min({x, y, img.cols - 1 - x, img.rows - 1 - y});
      if (d < 1) {
        EXPECT_EQ(m.ix[k], 0) << x << "," << y;
        EXPECT_EQ(m.iy[k], 0) << x << "," << y;
      }
      if (d < 2) {
        EXPECT_EQ(m.a[k], 0) << x << "," << y;
        EXPECT_EQ(m.b[k], 0) << x << "," << y;
        EXPECT_EQ(m.c[k], 0) << x << "," << y;
        EXPECT_EQ(m.p[k], 0u) << x << "," << y;
      }
      if (d < 3) { EXPECT_EQ(m.is_max[k], 0) << x << "," << y; }
    }
}

TEST(CornerDetector, WindowSumsMatchBoxFilter) {
  CornerParams prm;
  for (const cv::Mat& img : test_images()) {
    const CornernessMaps maps = compute_cornerness_maps(img, prm);
    const CvCornerness cv = cv_cornerness(img, prm.lambda, prm.p_bits);
    int bad = 0;
    for (int y = 2; y < img.rows - 2; ++y)
      for (int x = 2; x < img.cols - 2; ++x) {
        const size_t k = static_cast<size_t>(y) * img.cols + x;
        if (maps.a[k] != cv.a.at<double>(y, x) || maps.b[k] != cv.b.at<double>(y, x) ||
            maps.c[k] != cv.c.at<double>(y, x)) {
          if (++bad < 5)
            ADD_FAILURE() << "(" << x << "," << y << ") a " << maps.a[k] << "/" << cv.a.at<double>(y, x) << " b "
                          << maps.b[k] << "/" << cv.b.at<double>(y, x) << " c " << maps.c[k] << "/"
                          << cv.c.at<double>(y, x);
        }
      }
    EXPECT_EQ(bad, 0);
  }
}

TEST(CornerDetector, CornernessScalarFollowsEq63And64) {
  // Eq. 6.3: P = (a − λ)(c − λ) − b²; eq. 6.4: kept only if P > 0 and a > λ.
  EXPECT_EQ(cornerness(2000, 0, 2000, 1000, 34), 1000000u);
  EXPECT_EQ(cornerness(2000, 300, 3000, 1000, 34), 1000u * 2000u - 90000u);
  EXPECT_EQ(cornerness(2000, -300, 3000, 1000, 34), 1000u * 2000u - 90000u);  // b enters squared
  EXPECT_EQ(cornerness(2000, 1000, 2000, 1000, 34), 0u);   // P = 0: not > 0
  EXPECT_EQ(cornerness(2000, 1001, 2000, 1000, 34), 0u);   // P < 0
  EXPECT_EQ(cornerness(500, 0, 500, 1000, 34), 0u);        // P = 250000 > 0 but a < λ
  EXPECT_EQ(cornerness(1000, 0, 9000, 1000, 34), 0u);      // a == λ is not > λ
  EXPECT_EQ(cornerness(1001, 0, 9000, 1000, 34), 8000u);
  EXPECT_EQ(cornerness(1500, 0, 1500, 0, 34), 2250000u);   // λ = 0
  // Saturation to p_bits.
  const std::int64_t big = (std::int64_t{1} << 24) - 1;
  EXPECT_EQ(cornerness(big, 0, big, 1000, 34), kSat34);
  EXPECT_EQ(cornerness(big, 0, big, 1000, 48), static_cast<std::uint64_t>((big - 1000) * (big - 1000)));
  EXPECT_EQ(cornerness(3000, 0, 3000, 1000, 20), (1u << 20) - 1);
  EXPECT_EQ(cornerness(2000, 0, 2000, 1000, 20), 1000000u);  // 10^6 < 2^20 - 1
  // Random sums against the formula.
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<std::int64_t> ac(0, (1 << 23)), bb(-(1 << 23), (1 << 23));
  for (int i = 0; i < 100000; ++i) {
    const std::int64_t a = ac(rng), c = ac(rng);
    std::int64_t b = bb(rng);
    if (b * b > a * c) b = b / 64;  // keep b² ≤ a·c often (a real Gram matrix)
    const int lambda = static_cast<int>(rng() % 5000);
    for (int bits : {34, 48, 30}) {
      ASSERT_EQ(cornerness(a, b, c, lambda, bits), static_cast<std::uint64_t>(expected_p(a, b, c, lambda, bits)))
          << a << " " << b << " " << c << " λ=" << lambda << " bits=" << bits;
    }
  }
}

TEST(CornerDetector, CornernessMapMatchesOpenCVForSeveralLambdas) {
  const cv::Mat img = sample_420x288("graf1.png");
  for (int lambda : {0, 1000, 5000, 20000}) {
    CornerParams prm;
    prm.lambda = lambda;
    const CornernessMaps maps = compute_cornerness_maps(img, prm);
    const CvCornerness cv = cv_cornerness(img, lambda, prm.p_bits);
    int bad = 0, positive = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const size_t k = static_cast<size_t>(y) * img.cols + x;
        const auto want = static_cast<std::uint64_t>(cv.p.at<double>(y, x));
        positive += want > 0;
        if (maps.p[k] != want && ++bad < 5)
          ADD_FAILURE() << "λ=" << lambda << " (" << x << "," << y << ") P " << maps.p[k] << " want " << want;
      }
    EXPECT_EQ(bad, 0) << "λ=" << lambda;
    EXPECT_GT(positive, 100) << "λ=" << lambda;
  }
}

TEST(CornerDetector, CornernessSaturatesToPBits) {
  // A 0/255 checkerboard of 2-px squares drives a, c near their maxima; P of eq. 6.3
  // then needs more than 34 bits (table 6.2's synthetic image reaches 34).
  cv::Mat chk(40, 40, CV_8UC1);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) chk.at<std::uint8_t>(y, x) = (((x / 2) + (y / 2)) % 2) ? 255 : 0;
  for (int bits : {34, 28, 20}) {
    CornerParams prm;
    prm.p_bits = bits;
    const CornernessMaps maps = compute_cornerness_maps(chk, prm);
    const CvCornerness cv = cv_cornerness(chk, prm.lambda, bits);
    const std::uint64_t sat = (std::uint64_t{1} << bits) - 1;
    int saturated = 0;
    for (size_t k = 0; k < maps.p.size(); ++k) {
      EXPECT_LE(maps.p[k], sat);
      saturated += maps.p[k] == sat;
    }
    for (int y = 0; y < chk.rows; ++y)
      for (int x = 0; x < chk.cols; ++x)
        ASSERT_EQ(maps.p[static_cast<size_t>(y) * chk.cols + x], static_cast<std::uint64_t>(cv.p.at<double>(y, x)))
            << bits << " bits at " << x << "," << y;
    EXPECT_GT(saturated, 0) << bits << " bits";
  }
}

TEST(CornerDetector, NonMaxSuppressionMatchesDilate) {
  CornerParams prm;
  std::vector<cv::Mat> imgs = test_images();
  imgs.push_back(tie_image());
  for (const cv::Mat& img : imgs) {
    const CornernessMaps maps = compute_cornerness_maps(img, prm);
    // Survivor ⇔ P > 0 and P == dilate(P), with the implementation's own P map...
    cv::Mat pm(img.rows, img.cols, CV_64F);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) pm.at<double>(y, x) = static_cast<double>(maps.p[static_cast<size_t>(y) * img.cols + x]);
    cv::Mat dil;
    cv::dilate(pm, dil, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
    // ...and with the independent one.
    const CvCornerness cv = cv_cornerness(img, prm.lambda, prm.p_bits);
    int bad = 0, survivors = 0;
    for (int y = 3; y < img.rows - 3; ++y)
      for (int x = 3; x < img.cols - 3; ++x) {
        const size_t k = static_cast<size_t>(y) * img.cols + x;
        const double v = pm.at<double>(y, x);
        const int want = (v > 0 && v == dil.at<double>(y, x)) ? 1 : 0;
        survivors += want;
        if ((maps.is_max[k] != want || maps.is_max[k] != cv.is_max.at<std::uint8_t>(y, x)) && ++bad < 5)
          ADD_FAILURE() << "(" << x << "," << y << ") is_max " << int(maps.is_max[k]) << " want " << want;
      }
    EXPECT_EQ(bad, 0);
    if (img.cols > 100) { EXPECT_GT(survivors, 20); }
  }
}

TEST(CornerDetector, EffectiveMarginIsAtLeastThree) {
  CornerParams p;
  for (int m : {-5, 0, 1, 2, 3, 4, 14, 20}) {
    p.margin = m;
    EXPECT_EQ(effective_corner_margin(p), std::max(m, 3)) << m;
  }
}

void expect_same_corners(const std::vector<Corner>& got, const std::vector<BfCorner>& want, int width,
                         const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].x, want[i].x) << what << " #" << i;
    EXPECT_EQ(got[i].y, want[i].y) << what << " #" << i;
    EXPECT_EQ(got[i].p, static_cast<std::uint64_t>(want[i].p)) << what << " #" << i;
    EXPECT_EQ(got[i].address, static_cast<std::uint32_t>(want[i].y * width + want[i].x)) << what << " #" << i;
  }
}

TEST(CornerDetector, DetectCornersIsTheStableSortOfSurvivors) {
  std::vector<cv::Mat> imgs = test_images();
  imgs.push_back(tie_image());
  for (size_t i = 0; i < imgs.size(); ++i) {
    const cv::Mat& img = imgs[i];
    for (int n : {1, 10, 100, 200}) {
      for (int margin : {14, 3, 0, 20}) {
        if (img.cols < 100 && margin > 14) continue;
        CornerParams prm;
        prm.n_points = n;
        prm.margin = margin;
        const CvCornerness cv = cv_cornerness(img, prm.lambda, prm.p_bits);
        const auto want = best_n_stable(survivors_raster(cv, margin), n);
        expect_same_corners(detect_corners(img, prm), want, img.cols,
                            "image " + std::to_string(i) + " N=" + std::to_string(n) + " margin=" + std::to_string(margin));
      }
    }
  }
}

TEST(CornerDetector, DetectCornersTiesGoToTheEarlierPixel) {
  const cv::Mat img = tie_image();
  CornerParams prm;
  prm.n_points = 100;
  const CvCornerness cv = cv_cornerness(img, prm.lambda, prm.p_bits);
  const auto surv = survivors_raster(cv, prm.margin);
  ASSERT_GT(surv.size(), 150u);
  // The 100-th place must fall inside a run of equal P (else this test proves nothing).
  auto sorted = best_n_stable(surv, static_cast<int>(surv.size()));
  ASSERT_EQ(sorted[99].p, sorted[100].p) << "tie image does not put a tie at the cut";
  expect_same_corners(detect_corners(img, prm), best_n_stable(surv, 100), img.cols, "tie image");
}

// Feeding the survivors, in raster order, to either SPE array gives the stable sort.
template <class Array>
std::vector<Corner> feed(Array& arr, const std::vector<BfCorner>& s, int width) {
  for (const auto& c : s) arr.push(static_cast<std::uint64_t>(c.p), static_cast<std::uint32_t>(c.y * width + c.x));
  return arr.contents(width);
}

TEST(CornerDetector, SpeArraysKeepTheNBestOfRealImages) {
  std::vector<cv::Mat> imgs = test_images();
  imgs.push_back(tie_image());
  for (size_t i = 0; i < imgs.size(); ++i) {
    const cv::Mat& img = imgs[i];
    const CvCornerness cv = cv_cornerness(img, 1000, 34);
    const auto surv = survivors_raster(cv, 14);
    for (int n : {2, 10, 100, 200}) {
      const auto want = best_n_stable(surv, n);
      SpeArray full(n);
      EXPECT_EQ(full.size(), n);
      expect_same_corners(feed(full, surv, img.cols), want, img.cols, "full, image " + std::to_string(i));
      TimeSharedSpeArray ts(n);
      EXPECT_EQ(ts.elements(), n / 2);
      expect_same_corners(feed(ts, surv, img.cols), want, img.cols, "time-shared, image " + std::to_string(i));
    }
  }
}

// Compare the contents of an SPE array with the stable sort; returns true if equal.
bool same_corners(const std::vector<Corner>& got, const std::vector<BfCorner>& want, int width) {
  if (got.size() != want.size()) return false;
  for (size_t i = 0; i < got.size(); ++i)
    if (got[i].x != want[i].x || got[i].y != want[i].y || got[i].p != static_cast<std::uint64_t>(want[i].p) ||
        got[i].address != static_cast<std::uint32_t>(want[i].y * width + want[i].x))
      return false;
  return true;
}

template <class Array>
void random_streams_with_ties() {
  std::mt19937 rng(2024);
  const int width = 420;
  int failed = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 * (1 + static_cast<int>(rng() % 60));           // even N from 2 to 120
    const int len = static_cast<int>(rng() % 400);                  // fewer or more than N
    const int distinct = 1 + static_cast<int>(rng() % 6);           // very few values: many ties
    std::vector<BfCorner> s;
    for (int i = 0; i < len; ++i) {
      const int addr = i * 7 + static_cast<int>(rng() % 7);         // increasing: raster order
      s.push_back({addr % width, addr / width, 1 + static_cast<std::int64_t>(rng() % distinct) * 1000});
    }
    const auto want = best_n_stable(s, n);
    Array arr(n);
    if (!same_corners(feed(arr, s, width), want, width) && ++failed <= 3) {
      ADD_FAILURE() << "trial " << trial << ": N=" << n << ", " << len << " pushes, " << distinct << " distinct P";
      expect_same_corners(arr.contents(width), want, width, "trial " + std::to_string(trial));
    }
  }
  EXPECT_EQ(failed, 0) << "of 300 trials";
}

TEST(CornerDetector, SpeArrayOnRandomStreamsWithManyTies) { random_streams_with_ties<SpeArray>(); }
TEST(CornerDetector, TimeSharedSpeArrayOnRandomStreamsWithManyTies) { random_streams_with_ties<TimeSharedSpeArray>(); }

// The smallest case of a tie displaced down the pipeline: P = 5 at addresses 0 and 1,
// then P = 9 at address 2, N = 2. The stable sort keeps {9@2, 5@0}: the earlier of the
// two 5s. An element that lets only a strictly larger value in also keeps the later 5
// against the earlier one pushed down by the 9, and the earlier one is dropped.
TEST(CornerDetector, SpeArraysKeepTheEarlierOfTiesPushedDown) {
  const std::vector<BfCorner> stream = {{0, 0, 5}, {1, 0, 5}, {2, 0, 9}};
  const std::vector<BfCorner> want = {{2, 0, 9}, {0, 0, 5}};
  SpeArray full(2);
  expect_same_corners(feed(full, stream, 420), want, 420, "SpeArray N=2");
  TimeSharedSpeArray ts(2);
  expect_same_corners(feed(ts, stream, 420), want, 420, "TimeSharedSpeArray N=2");
  // N = 4, two runs of ties pushed down twice.
  const std::vector<BfCorner> s2 = {{0, 0, 3}, {1, 0, 3}, {2, 0, 3}, {3, 0, 7}, {4, 0, 8}, {5, 0, 3}};
  const std::vector<BfCorner> w2 = {{4, 0, 8}, {3, 0, 7}, {0, 0, 3}, {1, 0, 3}};
  SpeArray f4(4);
  expect_same_corners(feed(f4, s2, 420), w2, 420, "SpeArray N=4");
  TimeSharedSpeArray t4(4);
  expect_same_corners(feed(t4, s2, 420), w2, 420, "TimeSharedSpeArray N=4");
}

TEST(CornerDetector, SpeArraysClearOnVsync) {
  SpeArray full(8);
  TimeSharedSpeArray ts(8);
  for (int i = 0; i < 20; ++i) {
    full.push(100 + i, i);
    ts.push(100 + i, i);
  }
  EXPECT_EQ(full.contents(420).size(), 8u);
  EXPECT_EQ(ts.contents(420).size(), 8u);
  full.clear();
  ts.clear();
  EXPECT_TRUE(full.contents(420).empty());
  EXPECT_TRUE(ts.contents(420).empty());
  // Fewer pushes than elements: only the filled ones, best first.
  full.push(5, 10);
  full.push(9, 11);
  full.push(5, 12);
  ts.push(5, 10);
  ts.push(9, 11);
  ts.push(5, 12);
  const std::vector<BfCorner> want = {{11, 0, 9}, {10, 0, 5}, {12, 0, 5}};
  expect_same_corners(full.contents(420), want, 420, "full after clear");
  expect_same_corners(ts.contents(420), want, 420, "time-shared after clear");
}

TEST(CornerDetector, TimeSharedDetectorGivesTheSameCorners) {
  for (const cv::Mat& img : {sample_420x288("aero1.jpg"), tie_image()}) {
    CornerParams prm;
    prm.n_points = 100;
    const CvCornerness cv = cv_cornerness(img, prm.lambda, prm.p_bits);
    const auto want = best_n_stable(survivors_raster(cv, prm.margin), prm.n_points);
    prm.spe_mode = SpeMode::TimeShared;
    expect_same_corners(detect_corners(img, prm), want, img.cols, "time-shared detect_corners");
  }
}

TEST(CornerDetector, IntermediateMagnitudesFitTable61) {
  // Table 6.1 for 8-bit pixels: Prewitt products 20 bits, sums 24 bits, P 48 bits.
  const std::int64_t lim_prod = std::int64_t{1} << widths::prewitt_product_bits();
  const std::int64_t lim_sum = std::int64_t{1} << widths::window_sum_bits();
  std::int64_t max_prod = 0, max_sum = 0, max_b = 0;
  std::vector<cv::Mat> imgs = test_images();
  cv::Mat chk(32, 32, CV_8UC1);  // worst case: 0/255 checkerboard
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) chk.at<std::uint8_t>(y, x) = ((x + y) % 2) ? 255 : 0;
  imgs.push_back(chk);
  cv::Mat step(32, 32, CV_8UC1, cv::Scalar(0));  // a diagonal step: Ix = Iy = 765 at once
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      if (x >= 16 && y >= 16) step.at<std::uint8_t>(y, x) = 255;
  imgs.push_back(step);
  for (const cv::Mat& img : imgs) {
    const CornernessMaps m = compute_cornerness_maps(img, CornerParams{});
    for (size_t k = 0; k < m.ix.size(); ++k) {
      const std::int64_t ix = m.ix[k], iy = m.iy[k];
      max_prod = std::max({max_prod, ix * ix, iy * iy, std::abs(ix * iy)});
      max_sum = std::max({max_sum, std::int64_t{m.a[k]}, std::int64_t{m.c[k]}});
      max_b = std::max(max_b, std::abs(std::int64_t{m.b[k]}));
      EXPECT_LT(m.p[k], std::uint64_t{1} << widths::kCornernessBits);
    }
  }
  EXPECT_LT(max_prod, lim_prod);
  EXPECT_LT(max_sum, lim_sum);
  EXPECT_LT(max_b, lim_sum);
  EXPECT_GE(max_prod, 765 * 765 / 2) << "the worst-case images should come close to the bound";
}

}  // namespace

// ---------------------------------------------------------------------------------
// PFormat::Float (corner.p_format = float): the leading-one normalised P register.
namespace {

constexpr int kFullBits = 48;  // table 6.1: P of eq. 6.3 for 8-bit pixels

// Pack by the header's definition, written out independently: the M leading bits of P
// and the right shift that keeps them, exponent above mantissa.
std::uint64_t pack_by_hand(std::uint64_t p, int mantissa_bits) {
  int shift = 0;
  while ((p >> shift) >= (std::uint64_t{1} << mantissa_bits)) ++shift;
  return (static_cast<std::uint64_t>(shift) << mantissa_bits) | (p >> shift);
}

// P values spread over every magnitude up to 2^48, with runs of neighbours.
std::vector<std::uint64_t> log_uniform_p(int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::uint64_t> v;
  for (int i = 0; i < count; ++i) {
    const int bits = static_cast<int>(rng() % (kFullBits + 1));
    const std::uint64_t p = bits == 0 ? 0 : (rng() & ((std::uint64_t{1} << bits) - 1)) | (std::uint64_t{1} << (bits - 1));
    v.push_back(p);
    if (p > 0) v.push_back(p - 1);
    v.push_back(p + 1 < (std::uint64_t{1} << kFullBits) ? p + 1 : p);
  }
  for (int k = 0; k < kFullBits; ++k) {  // every power of two and its neighbours
    const std::uint64_t t = std::uint64_t{1} << k;
    v.insert(v.end(), {t - 1, t, t + 1});
  }
  v.push_back((std::uint64_t{1} << kFullBits) - 1);
  return v;
}

}  // namespace

TEST(CornerDetector, FloatFieldWidthsFollowFromTheFullWidth) {
  // Worked by hand: p_bits = 34 needs shifts up to 48 − 29 = 19, 5 bits (4 bits hold
  // 15 < 48 − 30 = 18); 24 → shifts 0..29 in 5 bits; 40 → 0..12 in 4 bits; 47 → 0..3 in
  // 2 bits; 48 holds the full P (no exponent).
  struct Want { int p_bits, e, m, shift; };
  for (const Want& w : {Want{34, 5, 29, 19}, Want{24, 5, 19, 29}, Want{30, 5, 25, 23}, Want{40, 4, 36, 12},
                        Want{47, 2, 45, 3}, Want{48, 0, 48, 0}, Want{7, 6, 1, 47}}) {
    const PFloatFields f = p_float_fields(w.p_bits);
    EXPECT_EQ(f.exponent_bits, w.e) << w.p_bits;
    EXPECT_EQ(f.mantissa_bits, w.m) << w.p_bits;
    EXPECT_EQ(f.max_shift, w.shift) << w.p_bits;
  }
  EXPECT_EQ(widths::cornerness_full_bits(), kFullBits);
  // For every width: E holds the largest shift, and E − 1 bits would not (the smallest).
  for (int b = 7; b <= 63; ++b) {
    const PFloatFields f = p_float_fields(b);
    ASSERT_EQ(f.exponent_bits + f.mantissa_bits, b);
    ASSERT_GE(f.mantissa_bits, 1);
    ASSERT_EQ(f.max_shift, std::max(0, kFullBits - f.mantissa_bits)) << b;
    ASSERT_LE(f.max_shift, (1 << f.exponent_bits) - 1) << b;
    if (f.exponent_bits > 0) {
      ASSERT_GT(std::max(0, kFullBits - (f.mantissa_bits + 1)), (1 << (f.exponent_bits - 1)) - 1) << b;
    }
  }
  EXPECT_LT(p_float_fields(6).mantissa_bits, 1);  // too narrow: refused
  CornerParams prm;
  prm.p_format = PFormat::Float;
  prm.p_bits = 6;
  EXPECT_THROW(detect_corners(cv::Mat(40, 40, CV_8UC1, cv::Scalar(0)), prm), std::invalid_argument);
}

TEST(CornerDetector, FloatPackingIsExactBelowTheMantissaAndFitsPBits) {
  for (int bits : {34, 24, 30, 40, 47, 48}) {
    const PFloatFields f = p_float_fields(bits);
    const std::uint64_t exact = std::uint64_t{1} << f.mantissa_bits;
    for (std::uint64_t p : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{1000}, exact / 2, exact - 2, exact - 1})
      EXPECT_EQ(pack_cornerness(p, bits, PFormat::Float), p) << bits << " bits, P " << p;
    for (std::uint64_t p : log_uniform_p(20000, static_cast<unsigned>(bits))) {
      const std::uint64_t q = pack_cornerness(p, bits, PFormat::Float);
      ASSERT_EQ(q, pack_by_hand(p, f.mantissa_bits)) << bits << " bits, P " << p;
      ASSERT_LT(q, std::uint64_t{1} << bits) << bits << " bits, P " << p;
      if (p < exact) {
        ASSERT_EQ(q, p);
      }
      // unpack: the P it stands for, truncated by at most the shifted-out bits.
      const std::uint64_t lo = unpack_cornerness(q, bits, PFormat::Float);
      const int shift = static_cast<int>(q >> f.mantissa_bits);
      ASSERT_LE(lo, p);
      ASSERT_LT(p - lo, std::uint64_t{1} << shift);
    }
  }
  // The thesis' 34 bits, by hand: 2^29 is the first shifted value (e = 1, mantissa
  // 2^28), the largest P keeps 29 ones at e = 19.
  EXPECT_EQ(pack_cornerness(std::uint64_t{1} << 29, 34, PFormat::Float), (std::uint64_t{1} << 29) | (std::uint64_t{1} << 28));
  EXPECT_EQ(pack_cornerness((std::uint64_t{1} << 48) - 1, 34, PFormat::Float),
            (std::uint64_t{19} << 29) | ((std::uint64_t{1} << 29) - 1));
  // Saturate is min(P, 2^p_bits − 1), as before.
  EXPECT_EQ(pack_cornerness(std::uint64_t{1} << 40, 34, PFormat::Saturate), kSat34);
  EXPECT_EQ(pack_cornerness(12345, 34, PFormat::Saturate), 12345u);
  // cornerness() is the packing of the full-width P.
  const std::int64_t big = (std::int64_t{1} << 23) - 1;
  EXPECT_EQ(cornerness_full(big, 0, big, 1000), static_cast<std::uint64_t>((big - 1000) * (big - 1000)));
  EXPECT_EQ(cornerness(big, 0, big, 1000, 34, PFormat::Float),
            pack_by_hand(static_cast<std::uint64_t>((big - 1000) * (big - 1000)), 29));
  EXPECT_EQ(cornerness(500, 0, 500, 1000, 34, PFormat::Float), 0u);  // eq. 6.4 as before
}

TEST(CornerDetector, FloatPackingIsMonotonicAndTiesOnlyOnEqualLeadingBits) {
  for (int bits : {34, 24, 40}) {
    const int m = p_float_fields(bits).mantissa_bits;
    std::vector<std::uint64_t> p = log_uniform_p(20000, 77u + static_cast<unsigned>(bits));
    std::sort(p.begin(), p.end());
    for (std::size_t i = 1; i < p.size(); ++i) {
      const std::uint64_t a = pack_cornerness(p[i - 1], bits, PFormat::Float);
      const std::uint64_t b = pack_cornerness(p[i], bits, PFormat::Float);
      ASSERT_LE(a, b) << bits << " bits: P " << p[i - 1] << " < " << p[i];
      // Equal packed values only for P that agree in their M leading bits (the same
      // shift and the same bits above it).
      const int sa = std::max(0, widths::bits_for(p[i - 1]) - m), sb = std::max(0, widths::bits_for(p[i]) - m);
      const bool same_leading = sa == sb && (p[i - 1] >> sa) == (p[i] >> sb);
      ASSERT_EQ(a == b, same_leading) << bits << " bits: P " << p[i - 1] << ", " << p[i];
    }
  }
}

namespace {

// The brute force of detect_corners for the float format: P of the independent OpenCV
// maps at the full width, packed, NMS (dilate) on the packed map, stable sort.
std::vector<BfCorner> float_best_n(const cv::Mat& img, const CornerParams& prm) {
  CvCornerness cv = cv_cornerness(img, prm.lambda, kFullBits);
  for (int y = 0; y < cv.h; ++y)
    for (int x = 0; x < cv.w; ++x) {
      double& v = cv.p.at<double>(y, x);
      v = static_cast<double>(pack_by_hand(static_cast<std::uint64_t>(v), p_float_fields(prm.p_bits).mantissa_bits));
    }
  cv.is_max = nms_by_dilation(cv.p);
  return best_n_stable(survivors_raster(cv, prm.margin), prm.n_points);
}

// Squares of falling contrast from the bottom of the image up (the strongest last in
// raster order), each corner's P far above 2^34: a saturating 34-bit P makes them one
// plateau, ranked by raster order. Faint noise makes the four corners of a square
// differ (a clean square's are equal by symmetry).
cv::Mat plateau_image() {
  cv::Mat m(288, 420, CV_8UC1, cv::Scalar(0));
  for (int k = 0; k < 12; ++k) {
    const int gx = k % 4, gy = 2 - k / 4;  // k = 0 at the bottom row
    const int x0 = 40 + gx * 90, y0 = 40 + gy * 80;
    cv::rectangle(m, cv::Rect(x0, y0, 24, 24), cv::Scalar(235 - 10 * k), cv::FILLED);
  }
  cv::Mat noise(m.size(), CV_8UC1);
  cv::RNG rng(5);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 16);
  return m + noise;
}

}  // namespace

TEST(CornerDetector, FloatDetectorIsTheBruteForceOnThePackedMaps) {
  std::vector<cv::Mat> imgs = test_images();
  imgs.push_back(tie_image());
  imgs.push_back(plateau_image());
  for (size_t i = 0; i < imgs.size(); ++i) {
    for (int bits : {34, 24}) {
      CornerParams prm;
      prm.p_format = PFormat::Float;
      prm.p_bits = bits;
      prm.n_points = 100;
      const std::string what = "image " + std::to_string(i) + ", " + std::to_string(bits) + " bits";
      // The maps: P = the packing of the full-width P, at every pixel.
      const CornernessMaps maps = compute_cornerness_maps(imgs[i], prm);
      CornerParams full = prm;
      full.p_format = PFormat::Saturate;
      full.p_bits = kFullBits;
      const CornernessMaps maps48 = compute_cornerness_maps(imgs[i], full);
      for (size_t k = 0; k < maps.p.size(); ++k)
        ASSERT_EQ(maps.p[k], pack_by_hand(maps48.p[k], p_float_fields(bits).mantissa_bits)) << what << " pixel " << k;
      expect_same_corners(detect_corners(imgs[i], prm), float_best_n(imgs[i], prm), imgs[i].cols, what);
      prm.spe_mode = SpeMode::TimeShared;
      expect_same_corners(detect_corners(imgs[i], prm), float_best_n(imgs[i], prm), imgs[i].cols, what + " ts");
    }
  }
}

TEST(CornerDetector, FloatBreaksTheSaturatedPlateau) {
  const cv::Mat img = plateau_image();
  CornerParams sat;
  sat.n_points = 20;
  CornerParams flt = sat;
  flt.p_format = PFormat::Float;
  CornerParams full = sat;
  full.p_bits = kFullBits;
  const auto s = detect_corners(img, sat);
  const auto f = detect_corners(img, flt);
  const auto w = detect_corners(img, full);
  ASSERT_EQ(s.size(), 20u);
  ASSERT_EQ(f.size(), 20u);
  // Saturated: one plateau of 2^34 − 1, ranked by raster order alone.
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s[i].p, kSat34) << i;
    if (i > 0) {
      EXPECT_LT(s[i - 1].address, s[i].address) << i;
    }
  }
  // Float: the same P register width, P values that differ, ranked by P, not raster order.
  int distinct = 1, out_of_raster = 0;
  for (size_t i = 1; i < f.size(); ++i) {
    EXPECT_GE(f[i - 1].p, f[i].p) << i;
    distinct += f[i].p != f[i - 1].p;
    out_of_raster += f[i].address < f[i - 1].address;
    EXPECT_LT(f[i].p, std::uint64_t{1} << 34);
  }
  EXPECT_GE(distinct, 15);
  EXPECT_GT(out_of_raster, 0);
  int shared = 0;
  for (const Corner& c : f)
    shared += std::count_if(s.begin(), s.end(), [&](const Corner& o) { return o.address == c.address; });
  EXPECT_LT(shared, 20) << "the N best differ";
  // The strongest square (k = 0, bottom row, last in raster order) leads; and the
  // order is the full-width P's (no two of these share their 29 leading bits).
  EXPECT_GE(f[0].y, 200);
  ASSERT_EQ(w.size(), f.size());
  for (size_t i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f[i].address, w[i].address) << i;
    EXPECT_EQ(f[i].p, pack_cornerness(w[i].p, 34, PFormat::Float)) << i;
  }
}

// The shipped sequence (stimuli/default, 30 frames of 420×288): the saturating 34-bit P
// ties a third of the N = 100 corners on plateaus (docs/quality.md, "P format"); the
// float 34-bit register has no ties among them and selects exactly the corners of the
// full-width P (table 6.1), in the same order. Prints the figures of docs/quality.md.
TEST(CornerDetector, FloatSelectsTheFullWidthCornersOnTheShippedSequence) {
  struct Format { const char* name; int bits; PFormat format; };
  const Format formats[3] = {{"saturate-34", 34, PFormat::Saturate}, {"float-34", 34, PFormat::Float},
                             {"saturate-48", 48, PFormat::Saturate}};
  double plateau[3] = {0, 0, 0}, nearest[3] = {0, 0, 0}, cells[3] = {0, 0, 0}, shared[3] = {0, 0, 0};
  int frames = 0;
  for (int k = 0;; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/stimuli/default/frame_%04d.png", k);
    const cv::Mat img = cv::imread(std::string(UWME_SOURCE_DIR) + name, cv::IMREAD_GRAYSCALE);
    if (img.empty()) break;
    ++frames;
    std::vector<Corner> lists[3];
    for (int f = 0; f < 3; ++f) {
      CornerParams prm;  // N = 100, λ = 1000, margin 14 (the program's for 29×29 search windows)
      prm.p_bits = formats[f].bits;
      prm.p_format = formats[f].format;
      lists[f] = detect_corners(img, prm);
      const std::vector<Corner>& l = lists[f];
      std::map<std::uint64_t, int> count;
      for (const Corner& c : l) ++count[c.p];
      std::set<int> cell;
      for (const Corner& c : l) {
        plateau[f] += count[c.p] > 1;
        double d = 1e9;
        for (const Corner& o : l)
          if (&o != &c) d = std::min(d, std::hypot(c.x - o.x, c.y - o.y));
        nearest[f] += d / static_cast<double>(l.size());
        cell.insert((c.y / 32) * 1000 + c.x / 32);
      }
      cells[f] += static_cast<double>(cell.size());
    }
    for (int f = 0; f < 3; ++f)
      for (const Corner& c : lists[f])
        shared[f] += std::count_if(lists[2].begin(), lists[2].end(), [&](const Corner& o) { return o.address == c.address; });
    ASSERT_EQ(lists[1].size(), lists[2].size()) << name;
    for (std::size_t i = 0; i < lists[1].size(); ++i) {
      ASSERT_EQ(lists[1][i].address, lists[2][i].address) << name << " #" << i;
      ASSERT_EQ(lists[1][i].p, pack_cornerness(lists[2][i].p, 34, PFormat::Float)) << name << " #" << i;
    }
  }
  ASSERT_EQ(frames, 30);
  for (int f = 0; f < 3; ++f)
    std::printf("  %-12s in a plateau %5.1f, nearest other %5.1f px, 32x32 cells %5.1f, shared with saturate-48 %5.1f\n",
                formats[f].name, plateau[f] / frames, nearest[f] / frames, cells[f] / frames, shared[f] / frames);
  EXPECT_GT(plateau[0] / frames, 20.0) << "the saturating register ties strong corners";
  EXPECT_EQ(plateau[1], 0.0);
  EXPECT_LT(shared[0] / frames, 90.0);
  EXPECT_GT(cells[1], cells[0]) << "the float register's corners spread over more of the image";
}
