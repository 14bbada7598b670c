// SAD, SSD, CC, NCC, MNCC (eq. 4.11–4.15, 4.18) against OpenCV's matchTemplate and
// brute force.
#include "reference_model/criteria.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/reference_model/ref_test_util.h"

namespace {

using namespace uwme;
using namespace uwme_test;

constexpr Criterion kAll[] = {Criterion::SAD, Criterion::SSD, Criterion::CC, Criterion::NCC, Criterion::MNCC};

// Brute force from the equations, in long double (exact for SAD, SSD, CC).
long double brute(Criterion c, const cv::Mat& cur, int cx, int cy, const cv::Mat& ref, int rx, int ry, int n,
                  bool* defined) {
  const int a = (n - 1) / 2;
  long double sad = 0, ssd = 0, cc = 0, c2 = 0, r2 = 0;
  for (int j = -a; j <= a; ++j)
    for (int i = -a; i <= a; ++i) {
      const long double ic = cur.at<std::uint8_t>(cy + j, cx + i), ir = ref.at<std::uint8_t>(ry + j, rx + i);
      sad += std::fabs(ic - ir);   // eq. 4.11
      ssd += (ic - ir) * (ic - ir);  // eq. 4.12
      cc += ic * ir;               // eq. 4.13
      c2 += ic * ic;
      r2 += ir * ir;
    }
  *defined = true;
  switch (c) {
    case Criterion::SAD: return sad;
    case Criterion::SSD: return ssd;
    case Criterion::CC: return cc;
    case Criterion::NCC:  // eq. 4.14
      *defined = c2 > 0 && r2 > 0;
      return *defined ? cc / std::sqrt(c2 * r2) : 0;
    case Criterion::MNCC: {  // eq. 4.18
      bool flat = false;
      const long double v = mncc_ref(cur, cx, cy, ref, rx, ry, n, &flat);
      *defined = !flat;
      return v;
    }
  }
  return 0;
}

int cv_method(Criterion c) {
  switch (c) {
    case Criterion::SSD: return cv::TM_SQDIFF;
    case Criterion::CC: return cv::TM_CCORR;
    case Criterion::NCC: return cv::TM_CCORR_NORMED;
    case Criterion::MNCC: return cv::TM_CCOEFF_NORMED;
    default: return -1;
  }
}

struct Pair {
  cv::Mat cur, ref;
};

std::vector<Pair> pairs() {
  return {{sample_420x288("aero1.jpg"), sample_420x288("aero3.jpg")},
          {sample_420x288("graf1.png"), sample_420x288("graf3.png")},
          {sample_420x288("basketball1.png"), sample_420x288("basketball2.png")}};
}

TEST(Criteria, NamesAndDirection) {
  EXPECT_STREQ(criterion_name(Criterion::SAD), "SAD");
  EXPECT_STREQ(criterion_name(Criterion::SSD), "SSD");
  EXPECT_STREQ(criterion_name(Criterion::CC), "CC");
  EXPECT_STREQ(criterion_name(Criterion::NCC), "NCC");
  EXPECT_STREQ(criterion_name(Criterion::MNCC), "MNCC");
  EXPECT_TRUE(criterion_minimises(Criterion::SAD));
  EXPECT_TRUE(criterion_minimises(Criterion::SSD));
  EXPECT_FALSE(criterion_minimises(Criterion::CC));
  EXPECT_FALSE(criterion_minimises(Criterion::NCC));
  EXPECT_FALSE(criterion_minimises(Criterion::MNCC));
}

TEST(Criteria, ValuesMatchBruteForce) {
  std::mt19937 rng(4);
  for (const Pair& pr : pairs()) {
    for (int n : {7, 15}) {
      const int a = (n - 1) / 2;
      for (int t = 0; t < 300; ++t) {
        const int cx = a + static_cast<int>(rng() % (420 - 2 * a)), cy = a + static_cast<int>(rng() % (288 - 2 * a));
        const int rx = a + static_cast<int>(rng() % (420 - 2 * a)), ry = a + static_cast<int>(rng() % (288 - 2 * a));
        for (Criterion c : kAll) {
          bool defined = true;
          const long double want = brute(c, pr.cur, cx, cy, pr.ref, rx, ry, n, &defined);
          const double got = criterion_value(c, pr.cur, cx, cy, pr.ref, rx, ry, n);
          if (c == Criterion::SAD || c == Criterion::SSD || c == Criterion::CC) {
            ASSERT_EQ(got, static_cast<double>(want)) << criterion_name(c);
          } else if (defined) {
            ASSERT_NEAR(got, static_cast<double>(want), 1e-12) << criterion_name(c);
          }
        }
      }
    }
  }
}

TEST(Criteria, ValuesMatchMatchTemplate) {
  std::mt19937 rng(6);
  int checked = 0;
  for (const Pair& pr : pairs()) {
    for (int n : {7, 11, 15}) {
      const int a = (n - 1) / 2, q = 21, p = 10;
      for (int t = 0; t < 25; ++t) {
        const int cx = p + static_cast<int>(rng() % (420 - 2 * p)), cy = p + static_cast<int>(rng() % (288 - 2 * p));
        if (window_stddev(pr.cur, cx, cy, n) < 4) continue;
        const cv::Mat templ = pr.cur(cv::Rect(cx - a, cy - a, n, n));
        const cv::Mat region = pr.ref(cv::Rect(cx - p, cy - p, q, q));
        for (Criterion c : {Criterion::SSD, Criterion::CC, Criterion::NCC, Criterion::MNCC}) {
          cv::Mat res;
          cv::matchTemplate(region, templ, res, cv_method(c));
          ASSERT_EQ(res.rows, q - 2 * a);
          for (int j = 0; j < res.rows; ++j)
            for (int i = 0; i < res.cols; ++i) {
              const int rx = cx - p + a + i, ry = cy - p + a + j;
              if (c == Criterion::MNCC && window_stddev(pr.ref, rx, ry, n) < 4) continue;
              const double got = criterion_value(c, pr.cur, cx, cy, pr.ref, rx, ry, n);
              const double cvv = res.at<float>(j, i);
              // matchTemplate works in float: SQDIFF and CCORR to ~1e-6 of the signal energy,
              // the normalised scores to ~1e-5.
              const double energy = n * n * 255.0 * 255.0;
              const double tol = (c == Criterion::SSD || c == Criterion::CC) ? 2e-6 * energy + 1.0 : 5e-4;
              ASSERT_NEAR(got, cvv, tol) << criterion_name(c) << " n=" << n << " (" << cx << "," << cy << ")→(" << rx
                                         << "," << ry << ")";
              ++checked;
            }
        }
      }
    }
  }
  EXPECT_GT(checked, 20000);
}

TEST(Criteria, SearchFindsTheBruteForceBest) {
  std::mt19937 rng(9);
  for (const Pair& pr : pairs()) {
    for (auto [n, q] : {std::pair{7, 13}, std::pair{15, 29}, std::pair{9, 25}}) {
      const int a = (n - 1) / 2, p = (q - 1) / 2, reach = p - a;
      for (int t = 0; t < 20; ++t) {
        const cv::Point pt(p + static_cast<int>(rng() % (420 - 2 * p)), p + static_cast<int>(rng() % (288 - 2 * p)));
        const cv::Point centre = pt;
        for (Criterion c : kAll) {
          // Brute force: scan order, strictly better replaces; undefined skipped.
          bool found = false;
          long double best = 0;
          cv::Point arg;
          for (int dy = -reach; dy <= reach; ++dy)
            for (int dx = -reach; dx <= reach; ++dx) {
              bool defined = true;
              const long double v = brute(c, pr.cur, pt.x, pt.y, pr.ref, centre.x + dx, centre.y + dy, n, &defined);
              if (!defined) continue;
              if (!found || (criterion_minimises(c) ? v < best : v > best)) {
                found = true;
                best = v;
                arg = {centre.x + dx, centre.y + dy};
              }
            }
          const CriterionMatch m = criterion_search(c, pr.cur, pt, pr.ref, centre, n, q);
          ASSERT_EQ(m.found, found) << criterion_name(c);
          if (!found) continue;
          if (c == Criterion::NCC || c == Criterion::MNCC) {
            // Long double vs double: a different winner only within rounding of the best.
            ASSERT_NEAR(m.value, static_cast<double>(best), 1e-12) << criterion_name(c);
            if (cv::Point(m.rx, m.ry) != arg) {
              bool d;
              ASSERT_NEAR(static_cast<double>(brute(c, pr.cur, pt.x, pt.y, pr.ref, m.rx, m.ry, n, &d)),
                          static_cast<double>(best), 1e-12);
            }
          } else {
            ASSERT_EQ(cv::Point(m.rx, m.ry), arg) << criterion_name(c) << " n=" << n << " at " << pt;
            ASSERT_EQ(m.value, static_cast<double>(best));
          }
        }
      }
    }
  }
}

TEST(Criteria, SearchAgreesWithMatchTemplateExtremum) {
  std::mt19937 rng(10);
  int points = 0, exact = 0;
  for (const Pair& pr : pairs()) {
    const int n = 11, q = 25, a = 5, p = 12;
    for (int t = 0; t < 60; ++t) {
      const cv::Point pt(p + static_cast<int>(rng() % (420 - 2 * p)), p + static_cast<int>(rng() % (288 - 2 * p)));
      if (window_stddev(pr.cur, pt.x, pt.y, n) < 8) continue;
      const cv::Mat templ = pr.cur(cv::Rect(pt.x - a, pt.y - a, n, n));
      const cv::Mat region = pr.ref(cv::Rect(pt.x - p, pt.y - p, q, q));
      for (Criterion c : {Criterion::SSD, Criterion::CC, Criterion::NCC, Criterion::MNCC}) {
        cv::Mat res;
        cv::matchTemplate(region, templ, res, cv_method(c));
        if (c == Criterion::SSD) res = -res;  // maximise everywhere
        double mx;
        cv::Point loc;
        cv::minMaxLoc(res, nullptr, &mx, nullptr, &loc);
        const CriterionMatch m = criterion_search(c, pr.cur, pt, pr.ref, pt, n, q);
        ASSERT_TRUE(m.found);
        const cv::Point got(m.rx - (pt.x - p + a), m.ry - (pt.y - p + a));
        ++points;
        if (got == loc) {
          ++exact;
          continue;
        }
        // Near-tie only: matchTemplate's score at our winner is within float noise of its max.
        const double scale = (c == Criterion::SSD || c == Criterion::CC) ? 2e-6 * n * n * 65025.0 + 1 : 1e-5;
        ASSERT_GE(res.at<float>(got), mx - scale) << criterion_name(c) << " at " << pt;
      }
    }
  }
  EXPECT_GE(exact, points * 95 / 100);
}

TEST(Criteria, SadFindsAPlantedCopy) {
  const cv::Mat cur = sample_420x288("graf1.png");
  cv::Mat ref = random_image(420, 288, 55);
  const int n = 15, a = 7, q = 29;
  const cv::Point pt(200, 140), plant(205, 134);  // within ±(p − α) = ±7 of the centre
  cur(cv::Rect(pt.x - a, pt.y - a, n, n)).copyTo(ref(cv::Rect(plant.x - a, plant.y - a, n, n)));
  EXPECT_EQ(criterion_value(Criterion::SAD, cur, pt.x, pt.y, ref, plant.x, plant.y, n), 0.0);
  EXPECT_EQ(criterion_value(Criterion::SSD, cur, pt.x, pt.y, ref, plant.x, plant.y, n), 0.0);
  for (Criterion c : kAll) {
    const CriterionMatch m = criterion_search(c, cur, pt, ref, pt, n, q);
    ASSERT_TRUE(m.found);
    EXPECT_EQ(cv::Point(m.rx, m.ry), plant) << criterion_name(c);
    if (c == Criterion::SAD) { EXPECT_EQ(m.value, 0.0); }
    if (c == Criterion::NCC || c == Criterion::MNCC) { EXPECT_NEAR(m.value, 1.0, 1e-12); }
  }
}

TEST(Criteria, TiesGoToTheFirstInScanOrder) {
  const cv::Mat cur = random_image(120, 120, 1);
  cv::Mat ref = random_image(120, 120, 2);
  const int n = 7, a = 3;
  const cv::Point pt(60, 60), first(66, 52), second(54, 63);
  for (cv::Point at : {first, second}) cur(cv::Rect(pt.x - a, pt.y - a, n, n)).copyTo(ref(cv::Rect(at.x - a, at.y - a, n, n)));
  for (Criterion c : {Criterion::SAD, Criterion::SSD, Criterion::NCC, Criterion::MNCC}) {
    const CriterionMatch m = criterion_search(c, cur, pt, ref, pt, n, 29);
    EXPECT_EQ(cv::Point(m.rx, m.ry), first) << criterion_name(c);
  }
}

TEST(Criteria, FlatWindowsAreSkippedByMncc) {
  const cv::Mat flat(60, 60, CV_8UC1, cv::Scalar(100));
  const cv::Mat tex = random_image(60, 60, 3);
  EXPECT_FALSE(criterion_search(Criterion::MNCC, flat, {30, 30}, tex, {30, 30}, 7, 13).found);
  EXPECT_FALSE(criterion_search(Criterion::MNCC, tex, {30, 30}, flat, {30, 30}, 7, 13).found);
  EXPECT_TRUE(criterion_search(Criterion::MNCC, tex, {30, 30}, tex, {30, 30}, 7, 13).found);
  EXPECT_TRUE(criterion_search(Criterion::SAD, flat, {30, 30}, tex, {30, 30}, 7, 13).found);
  // Current rows strictly increasing, reference rows non-increasing with a flat band of
  // 7 rows (38..44): every non-flat candidate scores < 0 (Chebyshev's sum inequality),
  // the flat ones (ry = 41) would score 0 but are not eligible.
  cv::Mat cur(80, 80, CV_8UC1), ref(80, 80, CV_8UC1);
  for (int y = 0; y < 80; ++y) {
    cur.row(y).setTo(10 + 3 * y);
    ref.row(y).setTo(y < 38 ? 240 - 2 * y : (y <= 44 ? 164 : 164 - 2 * (y - 44)));
  }
  const CriterionMatch m = criterion_search(Criterion::MNCC, cur, {40, 40}, ref, {40, 40}, 7, 21);
  ASSERT_TRUE(m.found);
  EXPECT_NE(m.ry, 41);
  EXPECT_LT(m.value, 0.0);
  EXPECT_EQ(criterion_value(Criterion::MNCC, flat, 30, 30, tex, 30, 30, 7), 0.0);
}

}  // namespace
