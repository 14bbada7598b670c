// MNCC (thesis 6.2.2–6.2.5, eq. 6.5–6.7 and 4.18) against brute force in long double
// and OpenCV's matchTemplate(TM_CCOEFF_NORMED).
#include "reference_model/mncc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "reference_model/bit_widths.h"
#include "tests/reference_model/random_windows.h"
#include "tests/reference_model/ref_test_util.h"

namespace {

using namespace uwme;
using namespace uwme_test;

constexpr double kOne = 1 << 20;
__extension__ typedef unsigned __int128 u128;

// The five sums of eq. 6.6, brute force.
WindowSums bf_sums(const cv::Mat& cur, int cx, int cy, const cv::Mat& ref, int rx, int ry, int n) {
  const int a = (n - 1) / 2;
  WindowSums s;
  for (int j = -a; j <= a; ++j)
    for (int i = -a; i <= a; ++i) {
      const std::int64_t ic = cur.at<std::uint8_t>(cy + j, cx + i), ir = ref.at<std::uint8_t>(ry + j, rx + i);
      s.sum1 += ic;
      s.sum2 += ic * ic;
      s.sum3 += ic * ir;
      s.sum4 += ir * ir;
      s.sum5 += ir;
    }
  return s;
}

struct ExactPpe {
  std::int64_t num = 0;
  std::uint64_t d = 0, q = 0;
  std::int64_t trunc = 0;  // (num << 20) / Q rounded toward zero
  std::int64_t floor = 0;  // ... rounded toward −∞ (differs from trunc only for num < 0)
  bool flat = false;
};

// The PPE arithmetic of the header, written independently: exact integers, the root by
// 128-bit search.
ExactPpe exact_ppe(const WindowSums& s, int n) {
  ExactPpe e;
  const std::int64_t n2 = static_cast<std::int64_t>(n) * n;
  e.num = n2 * s.sum3 - s.sum1 * s.sum5;
  const std::int64_t vc = n2 * s.sum2 - s.sum1 * s.sum1, vr = n2 * s.sum4 - s.sum5 * s.sum5;
  const u128 d = static_cast<u128>(vc) * static_cast<u128>(vr);
  EXPECT_LT(d, static_cast<u128>(1) << widths::m3_bits(n)) << "D exceeds table 6.6's b_M3";
  e.d = static_cast<std::uint64_t>(d);
  if (e.d == 0) {
    e.flat = true;
    return e;
  }
  std::uint64_t q = static_cast<std::uint64_t>(std::sqrt(static_cast<long double>(e.d)));
  while (static_cast<u128>(q) * q > e.d) --q;
  while (static_cast<u128>(q + 1) * (q + 1) <= e.d) ++q;
  e.q = q;
  const std::int64_t shifted = e.num * (std::int64_t{1} << 20);
  const auto qq = static_cast<std::int64_t>(q);
  e.trunc = shifted / qq;
  e.floor = e.trunc - ((shifted % qq != 0 && shifted < 0) ? 1 : 0);
  return e;
}

TEST(Mncc, WindowSumsMatchBruteForce) {
  const cv::Mat c = sample_420x288("graf1.png"), r = sample_420x288("graf3.png");
  std::mt19937 rng(5);
  for (int n : {7, 9, 11, 13, 15}) {
    const int a = (n - 1) / 2;
    for (int t = 0; t < 300; ++t) {
      const int cx = a + static_cast<int>(rng() % (c.cols - 2 * a)), cy = a + static_cast<int>(rng() % (c.rows - 2 * a));
      const int rx = a + static_cast<int>(rng() % (r.cols - 2 * a)), ry = a + static_cast<int>(rng() % (r.rows - 2 * a));
      const WindowSums got = window_sums(c, cx, cy, r, rx, ry, n), want = bf_sums(c, cx, cy, r, rx, ry, n);
      ASSERT_EQ(got.sum1, want.sum1);
      ASSERT_EQ(got.sum2, want.sum2);
      ASSERT_EQ(got.sum3, want.sum3);
      ASSERT_EQ(got.sum4, want.sum4);
      ASSERT_EQ(got.sum5, want.sum5);
      // Table 6.5: sum1/sum5 fit b_acc, sum2..4 fit b_macc.
      ASSERT_LT(got.sum1, std::int64_t{1} << widths::acc_bits(n));
      ASSERT_LT(got.sum5, std::int64_t{1} << widths::acc_bits(n));
      ASSERT_LT(got.sum2, std::int64_t{1} << widths::macc_bits(n));
      ASSERT_LT(got.sum3, std::int64_t{1} << widths::macc_bits(n));
      ASSERT_LT(got.sum4, std::int64_t{1} << widths::macc_bits(n));
    }
  }
  // The all-255 window is the largest the accumulators see.
  const cv::Mat w(15, 15, CV_8UC1, cv::Scalar(255));
  const WindowSums s = window_sums(w, 7, 7, w, 7, 7, 15);
  EXPECT_EQ(s.sum1, 255 * 225);
  EXPECT_EQ(s.sum3, 255 * 255 * 225);
}

TEST(Mncc, PpeScoreIsTheFixedPointOfEq67) {
  std::mt19937 rng(11);
  int negatives_trunc = 0, negatives_floor = 0;
  for (int n : {7, 9, 11, 13, 15}) {
    for (int t = 0; t < 4000; ++t) {
      const cv::Mat c = random_window(rng, n, t % 4), r = random_window(rng, n, (t / 4) % 4);
      const int a = (n - 1) / 2;
      const WindowSums s = bf_sums(c, a, a, r, a, a, n);
      const PpeResult got = ppe_score(s, n);
      const ExactPpe e = exact_ppe(s, n);
      ASSERT_EQ(got.zero_variance, e.flat) << "n=" << n << " t=" << t;
      ASSERT_LE(std::abs(got.score), 1 << 20);
      if (e.flat) {
        ASSERT_EQ(got.score, 0);
        continue;
      }
      // Bit-exact: Q = floor(sqrt(D)), C = (num << 20) / Q with the remainder dropped.
      // For a negative numerator "remainder dropped" may mean truncation toward zero
      // (sign-magnitude divider) or toward −∞ (two's complement); both are accepted.
      if (e.num >= 0 || e.trunc == e.floor) {
        ASSERT_EQ(got.score, e.trunc) << "n=" << n << " num=" << e.num << " D=" << e.d;
      } else {
        ASSERT_TRUE(got.score == e.trunc || got.score == e.floor) << "n=" << n << " num=" << e.num;
        negatives_trunc += got.score == e.trunc;
        negatives_floor += got.score == e.floor;
      }
      // Against the real-valued eq. 6.7: |C − 2^20·C_f| < 1 + 2^20·|C_f| / Q.
      const long double cf = eq67(s, n);
      const long double tol = 1.0L + kOne * std::fabs(cf) / static_cast<long double>(e.q) + 1e-6L;
      ASSERT_LE(std::fabs(got.score - kOne * cf), tol) << "n=" << n << " cf=" << static_cast<double>(cf);
      if (e.q >= (1u << 20)) { ASSERT_LE(std::fabs(got.score / kOne - cf), std::ldexp(1.0, -19)); }
    }
  }
  // One rounding rule must be used consistently.
  EXPECT_TRUE(negatives_trunc == 0 || negatives_floor == 0)
      << "mixed rounding: " << negatives_trunc << " truncated, " << negatives_floor << " floored";
  std::printf("negative scores: %d agree only with truncation toward zero, %d only with floor\n", negatives_trunc,
              negatives_floor);
}

TEST(Mncc, PpeScoreOnRealWindowsWithin2PowMinus19) {
  const cv::Mat c = sample_420x288("aero1.jpg"), r = sample_420x288("aero3.jpg");
  std::mt19937 rng(8);
  int checked = 0;
  for (int n : {7, 11, 15}) {
    const int a = (n - 1) / 2;
    for (int t = 0; t < 2000; ++t) {
      const int cx = a + static_cast<int>(rng() % (c.cols - 2 * a)), cy = a + static_cast<int>(rng() % (c.rows - 2 * a));
      const int rx = std::clamp(cx + static_cast<int>(rng() % 21) - 10, a, c.cols - 1 - a);
      const int ry = std::clamp(cy + static_cast<int>(rng() % 21) - 10, a, c.rows - 1 - a);
      const WindowSums s = bf_sums(c, cx, cy, r, rx, ry, n);
      const PpeResult got = ppe_score(s, n);
      bool flat = false;
      const long double cf = mncc_ref(c, cx, cy, r, rx, ry, n, &flat);
      ASSERT_EQ(got.zero_variance, flat);
      if (flat) continue;
      // Q = floor(sqrt(D)) loses up to one unit of the root, so the relative error of C
      // is up to 1/Q, plus one unit (2^-20) of the truncating division: the score is
      // within 2^-19 of the real value once Q ≥ 2^20 (every textured window), and
      // within 2^-20 + |C|/Q always.
      const ExactPpe e = exact_ppe(s, n);
      ASSERT_LE(std::fabs(got.score / kOne - cf), std::ldexp(1.0, -20) + std::fabs(cf) / e.q + 1e-12L)
          << n << " " << cx << "," << cy;
      if (e.q >= (1u << 20)) {
        ASSERT_LE(std::fabs(got.score / kOne - cf), std::ldexp(1.0, -19)) << n << " " << cx << "," << cy;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 2000);
}

TEST(Mncc, ZeroVarianceIsFlagged) {
  std::mt19937 rng(3);
  for (int n : {7, 15}) {
    const int a = (n - 1) / 2;
    const cv::Mat flat(n, n, CV_8UC1, cv::Scalar(117)), black(n, n, CV_8UC1, cv::Scalar(0)),
        white(n, n, CV_8UC1, cv::Scalar(255));
    const cv::Mat tex = random_window(rng, n, 0);
    for (const cv::Mat* f : {&flat, &black, &white}) {
      for (auto [cur, ref] : {std::pair{f, &tex}, std::pair{&tex, f}, std::pair{f, f}}) {
        const PpeResult p = ppe_score(bf_sums(*cur, a, a, *ref, a, a, n), n);
        EXPECT_TRUE(p.zero_variance);
        EXPECT_EQ(p.score, 0);
      }
    }
    const PpeResult p = ppe_score(bf_sums(tex, a, a, tex, a, a, n), n);
    EXPECT_FALSE(p.zero_variance);
  }
}

TEST(Mncc, IdenticalInvertedAndAffineWindowsScoreExactly) {
  std::mt19937 rng(21);
  for (int n : {7, 9, 11, 13, 15}) {
    const int a = (n - 1) / 2;
    for (int t = 0; t < 200; ++t) {
      const cv::Mat c = random_window(rng, n, t % 4);
      if (exact_ppe(bf_sums(c, a, a, c, a, a, n), n).flat) continue;
      cv::Mat inv = 255 - c;
      EXPECT_EQ(ppe_score(bf_sums(c, a, a, c, a, a, n), n).score, 1 << 20) << n;          // Ir = Ic
      EXPECT_EQ(ppe_score(bf_sums(c, a, a, inv, a, a, n), n).score, -(1 << 20)) << n;     // Ir = 255 − Ic
      const cv::Mat third = c / 3;            // ≤ 85
      const cv::Mat affine = third * 3 + 0;   // Ir = 3·Ic' ≤ 255: an exact affine pair (third, affine)
      cv::Mat offset = third + 100;           // Ir = Ic' + 100 ≤ 185
      if (!exact_ppe(bf_sums(third, a, a, third, a, a, n), n).flat) {
        EXPECT_EQ(ppe_score(bf_sums(third, a, a, affine, a, a, n), n).score, 1 << 20) << n;
        EXPECT_EQ(ppe_score(bf_sums(third, a, a, offset, a, a, n), n).score, 1 << 20) << n;
      }
    }
  }
}

TEST(Mncc, MnccFloatMatchesMatchTemplate) {
  const cv::Mat c = sample_420x288("graf1.png"), r = sample_420x288("graf3.png");
  std::mt19937 rng(12);
  int checked = 0;
  for (int n : {7, 9, 11, 13, 15}) {
    const int a = (n - 1) / 2;
    for (int t = 0; t < 80; ++t) {
      const int cx = 20 + static_cast<int>(rng() % (c.cols - 40)), cy = 20 + static_cast<int>(rng() % (c.rows - 40));
      if (window_stddev(c, cx, cy, n) < 4) continue;
      const cv::Mat templ = c(cv::Rect(cx - a, cy - a, n, n));
      // A 9×9 block of candidates around (cx, cy) in the reference.
      const cv::Mat region = r(cv::Rect(cx - 4 - a, cy - 4 - a, n + 8, n + 8));
      cv::Mat res;
      cv::matchTemplate(region, templ, res, cv::TM_CCOEFF_NORMED);
      ASSERT_EQ(res.rows, 9);
      for (int j = 0; j < 9; ++j)
        for (int i = 0; i < 9; ++i) {
          const int rx = cx - 4 + i, ry = cy - 4 + j;
          if (window_stddev(r, rx, ry, n) < 4) continue;
          const double got = mncc_float(c, cx, cy, r, rx, ry, n);
          ASSERT_NEAR(got, res.at<float>(j, i), 5e-4) << n << " (" << cx << "," << cy << ")→(" << rx << "," << ry << ")";
          ASSERT_NEAR(got, static_cast<double>(mncc_ref(c, cx, cy, r, rx, ry, n)), 1e-9);
          ++checked;
        }
    }
  }
  EXPECT_GT(checked, 10000);
}

// The search window of (2p+1)² pixels in the reference around `centre` and matchTemplate
// over it: res(j, i) is the candidate centred at (sx − p + α + i, sy − p + α + j).
cv::Mat match_template_scores(const cv::Mat& c, const cv::Mat& r, cv::Point pt, cv::Point centre, int n, int q) {
  const int a = (n - 1) / 2, p = (q - 1) / 2;
  cv::Mat res;
  cv::matchTemplate(r(cv::Rect(centre.x - p, centre.y - p, q, q)), c(cv::Rect(pt.x - a, pt.y - a, n, n)), res,
                    cv::TM_CCOEFF_NORMED);
  return res;
}

struct PairCase {
  cv::Mat cur, ref;
  std::string name;
};

std::vector<PairCase> real_pairs() {
  std::vector<PairCase> v;
  const cv::Mat g1 = load_grey("graf1.png"), a1 = load_grey("aero1.jpg");
  // A crop and a shifted crop: cur(x, y) = ref(x + 3, y − 2).
  v.push_back({crop(g1, 150, 120, 420, 288), crop(g1, 147, 122, 420, 288), "graf1 shifted"});
  v.push_back({crop(a1, 100, 90, 420, 288), crop(a1, 105, 86, 420, 288), "aero1 shifted"});
  v.push_back({sample_420x288("aero1.jpg"), sample_420x288("aero3.jpg"), "aero1/aero3"});
  v.push_back({sample_420x288("graf1.png"), sample_420x288("graf3.png"), "graf1/graf3"});
  v.push_back({sample_420x288("rubberwhale1.png"), sample_420x288("rubberwhale2.png"), "rubberwhale1/2"});
  return v;
}

TEST(Mncc, MatchPointAgreesWithMatchTemplateArgmax) {
  for (const MatchParams& mp : {MatchParams{15, 29, -(1 << 20)}, MatchParams{7, 13, -(1 << 20)},
                                MatchParams{11, 21, -(1 << 20)}}) {
    const int n = mp.corr_window, q = mp.search_window, a = (n - 1) / 2, p = (q - 1) / 2;
    for (const PairCase& pc : real_pairs()) {
      int points = 0, exact = 0, near_tie = 0;
      for (int y = p; y < pc.cur.rows - p; y += 17)
        for (int x = p; x < pc.cur.cols - p; x += 19) {
          if (window_stddev(pc.cur, x, y, n) < 6) continue;  // matchTemplate is unreliable on near-flat templates
          const cv::Point pt(x, y), centre = pt;
          const MatchResult m = match_point(pc.cur, pc.ref, pt, centre, mp);
          EXPECT_EQ(m.cx, x);
          EXPECT_EQ(m.cy, y);
          EXPECT_EQ(m.sx, centre.x);
          EXPECT_EQ(m.sy, centre.y);
          const cv::Mat res = match_template_scores(pc.cur, pc.ref, pt, centre, n, q);
          // Candidates whose reference window is near-flat: matchTemplate's score is noise there.
          const auto [best, second, arg] = best_two_scores(res, pc.ref, centre.x - p + a, centre.y - p + a, n);
          if (best < -1) continue;
          ASSERT_TRUE(m.found) << pc.name << " " << x << "," << y;
          ++points;
          const cv::Point want(centre.x - p + a + arg.x, centre.y - p + a + arg.y);
          const int gi = m.rx - (centre.x - p + a), gj = m.ry - (centre.y - p + a);
          ASSERT_TRUE(gi >= 0 && gj >= 0 && gi < res.cols && gj < res.rows) << "candidate outside the search window";
          if (m.rx == want.x && m.ry == want.y) {
            ++exact;
          } else {
            // A different winner is allowed only in a near-tie of matchTemplate's scores.
            ASSERT_LT(best - second, 1e-5) << pc.name << " n=" << n << " point " << x << "," << y << ": got ("
                                            << m.rx << "," << m.ry << ") want (" << want.x << "," << want.y
                                            << ") best " << best << " second " << second;
            ASSERT_GE(res.at<float>(gj, gi), best - 1e-5);
            ++near_tie;
          }
          // The fixed-point score is within 2^-18 of the float score of the winner when the
          // root has at least 20 bits (Q ≥ 2^20), and within 2^-20 + |C|/Q always (see
          // PpeScoreOnRealWindowsWithin2PowMinus19).
          const long double cf = mncc_ref(pc.cur, x, y, pc.ref, m.rx, m.ry, n);
          const ExactPpe e = exact_ppe(window_sums(pc.cur, x, y, pc.ref, m.rx, m.ry, n), n);
          ASSERT_LE(std::fabs(m.score / kOne - cf), std::ldexp(1.0, -20) + std::fabs(cf) / e.q + 1e-12L)
              << pc.name << " " << x << "," << y;
          if (e.q >= (1u << 20)) {
            ASSERT_LE(std::fabs(m.score / kOne - cf), std::ldexp(1.0, -18)) << pc.name << " " << x << "," << y;
          }
        }
      EXPECT_GT(points, 50) << pc.name;
      EXPECT_GE(exact, points - points / 20) << pc.name << ": " << near_tie << " near-ties";
    }
  }
}

TEST(Mncc, ShiftedCropMatchesExactly) {
  const cv::Mat g1 = load_grey("graf1.png");
  const cv::Mat cur = crop(g1, 150, 120, 420, 288), ref = crop(g1, 147, 122, 420, 288);  // cur(x,y) = ref(x+3, y−2)
  MatchParams mp;
  int n = 0;
  for (int y = 14; y < 288 - 14; y += 23)
    for (int x = 14; x < 420 - 14; x += 29) {
      if (window_stddev(cur, x, y, 15) < 1) continue;
      const MatchResult m = match_point(cur, ref, {x, y}, {x, y}, mp);
      ASSERT_TRUE(m.found);
      EXPECT_EQ(m.rx, x + 3);
      EXPECT_EQ(m.ry, y - 2);
      EXPECT_EQ(m.score, 1 << 20);
      EXPECT_TRUE(m.kept);
      ++n;
    }
  EXPECT_GT(n, 100);
}

TEST(Mncc, TiesGoToTheFirstCandidateInScanOrder) {
  const int n = 7, a = 3;
  MatchParams mp{7, 29, -(1 << 20)};  // candidates within ±11 of the centre
  const cv::Mat cur = random_image(100, 100, 31);
  const cv::Point pt(50, 50), centre(50, 50);
  const cv::Mat patch = cur(cv::Rect(pt.x - a, pt.y - a, n, n));
  struct Case {
    cv::Point first, second;  // raster order: first is the earlier
  };
  for (const Case& cs : {Case{{56, 45}, {44, 55}}, Case{{42, 50}, {58, 50}}, Case{{39, 39}, {61, 61}},
                         Case{{61, 41}, {39, 58}}}) {
    cv::Mat ref = random_image(100, 100, 77);
    patch.copyTo(ref(cv::Rect(cs.first.x - a, cs.first.y - a, n, n)));
    patch.copyTo(ref(cv::Rect(cs.second.x - a, cs.second.y - a, n, n)));
    const MatchResult m = match_point(cur, ref, pt, centre, mp);
    ASSERT_TRUE(m.found);
    EXPECT_EQ(m.score, 1 << 20);
    EXPECT_EQ(cv::Point(m.rx, m.ry), cs.first) << "second copy at " << cs.second;
    // And candidate_scores shows both copies scoring 2^20.
    const auto scores = candidate_scores(cur, ref, pt, centre, mp);
    const int per = candidates_per_line(mp);
    auto idx = [&](cv::Point c) { return (c.y - (centre.y - 11)) * per + (c.x - (centre.x - 11)); };
    EXPECT_EQ(scores[idx(cs.first)].score, 1 << 20);
    EXPECT_EQ(scores[idx(cs.second)].score, 1 << 20);
  }
}

TEST(Mncc, MinScoreDropsLowPairs) {
  const cv::Mat c = sample_420x288("aero1.jpg"), r = sample_420x288("aero3.jpg");
  const cv::Point pt(200, 150);
  MatchParams mp;
  const MatchResult loose = match_point(c, r, pt, pt, mp);
  ASSERT_TRUE(loose.found);
  EXPECT_TRUE(loose.kept);
  ASSERT_LT(loose.score, 1 << 20);  // a real pair: no exact copy
  mp.min_score_fixed = loose.score + 1;
  const MatchResult strict = match_point(c, r, pt, pt, mp);
  EXPECT_TRUE(strict.found);
  EXPECT_FALSE(strict.kept);
  EXPECT_EQ(strict.rx, loose.rx);
  EXPECT_EQ(strict.ry, loose.ry);
  EXPECT_EQ(strict.score, loose.score);
  mp.min_score_fixed = loose.score;  // score ≥ min is kept
  EXPECT_TRUE(match_point(c, r, pt, pt, mp).kept);
  mp.min_score_fixed = 1 << 20;
  EXPECT_FALSE(match_point(c, r, pt, pt, mp).kept);
}

TEST(Mncc, FlaggedCandidatesNeverWin) {
  // Current: rows strictly increasing. Reference: rows non-increasing, with a flat band
  // of n rows. By Chebyshev's sum inequality every candidate whose window is not flat
  // scores < 0, and those centred on the band are flat (flagged, C = 0): the winner
  // must be a negative, unflagged candidate.
  const int n = 7, a = 3;
  const MatchParams mp{7, 21, -(1 << 20)};
  cv::Mat cur(80, 80, CV_8UC1), ref(80, 80, CV_8UC1);
  for (int y = 0; y < 80; ++y) {
    cur.row(y).setTo(10 + 3 * y);
    const int band0 = 38, band1 = band0 + n - 1;  // flat rows 38..44: candidates with ry = 41 are flat
    const int v = y < band0 ? 240 - 2 * y : (y <= band1 ? 240 - 2 * band0 : 240 - 2 * band0 - 2 * (y - band1));
    ref.row(y).setTo(v);
  }
  const cv::Point pt(40, 40), centre(40, 40);
  const auto scores = candidate_scores(cur, ref, pt, centre, mp);
  const int per = candidates_per_line(mp), reach = (21 - 1) / 2 - a;
  int flagged = 0;
  for (int j = 0; j < per; ++j)
    for (int i = 0; i < per; ++i) {
      const PpeResult& s = scores[j * per + i];
      const int ry = centre.y - reach + j;
      if (ry == 41) {
        EXPECT_TRUE(s.zero_variance);
        EXPECT_EQ(s.score, 0);
        ++flagged;
      } else {
        EXPECT_FALSE(s.zero_variance);
        EXPECT_LT(s.score, 0);
      }
    }
  EXPECT_EQ(flagged, per);
  const MatchResult m = match_point(cur, ref, pt, centre, mp);
  ASSERT_TRUE(m.found);
  EXPECT_NE(m.ry, 41);
  EXPECT_LT(m.score, 0);
  EXPECT_TRUE(m.kept);  // default minimum −2^20
  // A flat current window: every candidate flagged, nothing found.
  const cv::Mat flat(80, 80, CV_8UC1, cv::Scalar(90));
  const MatchResult none = match_point(flat, ref, pt, centre, mp);
  EXPECT_FALSE(none.found);
  EXPECT_FALSE(none.kept);
}

TEST(Mncc, ClampSearchCentreKeepsTheWindowInside) {
  const int w = 420, h = 288;
  for (int p : {6, 8, 10, 12, 14}) {
    EXPECT_EQ(clamp_search_centre({0, 0}, p, w, h), cv::Point(p, p));
    EXPECT_EQ(clamp_search_centre({w - 1, h - 1}, p, w, h), cv::Point(w - 1 - p, h - 1 - p));
    EXPECT_EQ(clamp_search_centre({-50, 100}, p, w, h), cv::Point(p, 100));        // left
    EXPECT_EQ(clamp_search_centre({w + 30, 100}, p, w, h), cv::Point(w - 1 - p, 100));  // right
    EXPECT_EQ(clamp_search_centre({200, -3}, p, w, h), cv::Point(200, p));          // top
    EXPECT_EQ(clamp_search_centre({200, h + 7}, p, w, h), cv::Point(200, h - 1 - p));   // bottom
    EXPECT_EQ(clamp_search_centre({p, h - 1 - p}, p, w, h), cv::Point(p, h - 1 - p));   // already inside
    EXPECT_EQ(clamp_search_centre({200, 100}, p, w, h), cv::Point(200, 100));
    std::mt19937 rng(p);
    for (int t = 0; t < 2000; ++t) {
      const cv::Point c(static_cast<int>(rng() % 600) - 90, static_cast<int>(rng() % 500) - 100);
      const cv::Point k = clamp_search_centre(c, p, w, h);
      ASSERT_GE(k.x - p, 0);
      ASSERT_GE(k.y - p, 0);
      ASSERT_LE(k.x + p, w - 1);
      ASSERT_LE(k.y + p, h - 1);
      if (c.x - p >= 0 && c.x + p <= w - 1) { ASSERT_EQ(k.x, c.x); }
      if (c.y - p >= 0 && c.y + p <= h - 1) { ASSERT_EQ(k.y, c.y); }
    }
  }
}

TEST(Mncc, CandidateScoresCoverTheSearchWindowInScanOrder) {
  const cv::Mat c = sample_420x288("graf1.png"), r = sample_420x288("graf3.png");
  for (const MatchParams& mp : {MatchParams{7, 13, -(1 << 20)}, MatchParams{9, 17, -(1 << 20)},
                                MatchParams{11, 21, -(1 << 20)}, MatchParams{13, 25, -(1 << 20)},
                                MatchParams{15, 29, -(1 << 20)}, MatchParams{7, 29, -(1 << 20)}}) {
    const int n = mp.corr_window, alpha = (n - 1) / 2, p = (mp.search_window - 1) / 2;
    const int per = mp.search_window - 2 * alpha;
    ASSERT_EQ(candidates_per_line(mp), per);
    ASSERT_EQ(corr_half(mp), alpha);
    ASSERT_EQ(search_half(mp), p);
    const cv::Point pt(210, 140), centre(213, 138);
    const auto scores = candidate_scores(c, r, pt, centre, mp);
    ASSERT_EQ(scores.size(), static_cast<size_t>(per * per)) << "[(2p+1) − 2α]² for " << n << "/" << mp.search_window;
    int best = -1;
    for (int j = 0; j < per; ++j)
      for (int i = 0; i < per; ++i) {
        const int rx = centre.x - (p - alpha) + i, ry = centre.y - (p - alpha) + j;
        const ExactPpe e = exact_ppe(bf_sums(c, pt.x, pt.y, r, rx, ry, n), n);
        const PpeResult& s = scores[j * per + i];
        ASSERT_EQ(s.zero_variance, e.flat);
        if (e.num >= 0) { ASSERT_EQ(s.score, e.trunc) << i << "," << j; }
        else ASSERT_TRUE(s.score == e.trunc || s.score == e.floor) << i << "," << j;
        if (!s.zero_variance && (best < 0 || s.score > scores[best].score)) best = j * per + i;
      }
    const MatchResult m = match_point(c, r, pt, centre, mp);
    ASSERT_TRUE(m.found);
    EXPECT_EQ(m.score, scores[best].score);
    EXPECT_EQ(m.rx, centre.x - (p - alpha) + best % per);
    EXPECT_EQ(m.ry, centre.y - (p - alpha) + best / per);
  }
}

}  // namespace
