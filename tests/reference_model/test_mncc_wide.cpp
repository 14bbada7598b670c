// The software model's wide PPE (correlation windows 17…25, thesis 4.4.2's 25×25 in a
// 61×61 search window): D = var_c·var_r beyond 64 bits (b_M3 = 70 at 25×25, eq. 6.10).
// Expected values are independent: the five sums and eq. 6.7 by brute force in __int128
// (root by bisection, not by the code's float-and-correct) and in long double, Li's
// root against the definition q² ≤ x < (q+1)², and cv::matchTemplate(TM_CCOEFF_NORMED)
// for the best match position.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "reference_model/bit_widths.h"
#include "reference_model/isqrt.h"
#include "reference_model/mncc.h"
#include "tests/reference_model/random_windows.h"
#include "tests/reference_model/ref_test_util.h"

namespace {

using namespace uwme;
using namespace uwme_test;
__extension__ typedef unsigned __int128 u128;
__extension__ typedef __int128 s128;

constexpr long double kOne = 1 << 20;
constexpr int kWide[] = {17, 19, 21, 23, 25};

bool is_floor_sqrt(u128 x, std::uint64_t q) {
  // (q+1)² overflows 128 bits only for q = 2^64 − 1, where it exceeds every x.
  const u128 q2 = static_cast<u128>(q) * q;
  if (q == ~std::uint64_t{0}) return q2 <= x;
  return q2 <= x && x < static_cast<u128>(q + 1) * (q + 1);
}

// floor(sqrt(x)) by bisection on [0, 2^64): a different algorithm from the code's.
std::uint64_t bisect_sqrt(u128 x) {
  std::uint64_t lo = 0, hi = ~std::uint64_t{0};
  while (lo < hi) {
    const std::uint64_t mid = lo + (hi - lo) / 2 + 1;
    if (static_cast<u128>(mid) * mid <= x) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

WindowSums bf_sums(const cv::Mat& cur, int cx, int cy, const cv::Mat& ref, int rx, int ry, int n) {
  const int a = (n - 1) / 2;
  WindowSums s;
  for (int j = -a; j <= a; ++j)
    for (int i = -a; i <= a; ++i) {
      const std::int64_t ic = cur.at<std::uint8_t>(cy + j, cx + i), ir = ref.at<std::uint8_t>(ry + j, rx + i);
      s.sum1 += ic, s.sum2 += ic * ic, s.sum3 += ic * ir, s.sum4 += ir * ir, s.sum5 += ir;
    }
  return s;
}

// Eq. 6.7 multiplied through by n², every step in 128-bit integers: C = (num·2^20) / Q,
// Q = floor(sqrt(D)), truncated toward zero (the rule test_mncc.cpp found for n ≤ 15).
struct Exact {
  s128 num = 0;
  u128 d = 0;
  std::uint64_t q = 0;
  std::int64_t c = 0;  // |C| ≤ 2^20
  bool flat = false;
};
Exact exact_ppe(const WindowSums& s, int n) {
  Exact e;
  const s128 n2 = static_cast<s128>(n) * n;
  e.num = n2 * s.sum3 - static_cast<s128>(s.sum1) * s.sum5;
  const s128 vc = n2 * s.sum2 - static_cast<s128>(s.sum1) * s.sum1;
  const s128 vr = n2 * s.sum4 - static_cast<s128>(s.sum5) * s.sum5;
  e.d = static_cast<u128>(vc) * static_cast<u128>(vr);
  if (e.d == 0) {
    e.flat = true;
    return e;
  }
  e.q = bisect_sqrt(e.d);
  const s128 c = (e.num * (s128{1} << 20)) / static_cast<s128>(e.q);  // C++ division truncates toward zero
  EXPECT_TRUE(c >= -(1 << 20) && c <= (1 << 20));
  e.c = static_cast<std::int64_t>(c);
  return e;
}

TEST(MnccWide, Eq610WidthsUpTo25x25) {
  // Eq. 6.9/6.10 evaluated by hand for the windows table 6.5/6.6 stop short of.
  const struct { int n, acc, macc, m1, m3, sq, div; } rows[] = {
      {17, 17, 25, 33, 66, 33, 53}, {19, 17, 25, 33, 66, 33, 53}, {21, 17, 25, 34, 68, 34, 54},
      {23, 18, 26, 35, 70, 35, 55}, {25, 18, 26, 35, 70, 35, 55}};
  for (const auto& r : rows) {
    EXPECT_EQ(widths::acc_bits(r.n), r.acc) << r.n;
    EXPECT_EQ(widths::macc_bits(r.n), r.macc) << r.n;
    EXPECT_EQ(widths::m1_bits(r.n), r.m1) << r.n;
    EXPECT_EQ(widths::m2_bits(r.n), r.m1) << r.n;
    EXPECT_EQ(widths::m3_bits(r.n), r.m3) << r.n;
    EXPECT_EQ(widths::sqrt_bits(r.n), r.sq) << r.n;
    EXPECT_EQ(widths::div_bits(r.n), r.div) << r.n;
    EXPECT_GT(widths::m3_bits(r.n), 64) << "every window above 15 needs a radicand beyond 64 bits";
  }
  EXPECT_EQ(widths::kMaxHardwareCorrWindow, 15);
  EXPECT_EQ(widths::kMaxSoftwareCorrWindow, 25);
  // The all-255 window: the accumulators' largest values fit b_acc / b_macc.
  const cv::Mat w(25, 25, CV_8UC1, cv::Scalar(255));
  const WindowSums s = window_sums(w, 12, 12, w, 12, 12, 25);
  EXPECT_EQ(s.sum1, 255 * 625);
  EXPECT_EQ(s.sum3, 255 * 255 * 625);
  EXPECT_LT(s.sum1, std::int64_t{1} << widths::acc_bits(25));
  EXPECT_LT(s.sum3, std::int64_t{1} << widths::macc_bits(25));
}

TEST(MnccWide, LiRootWideAgreesWithDefinitionAndFastPath) {
  std::mt19937_64 rng(0x25);
  int wide = 0;
  for (int i = 0; i < 200000; ++i) {
    // Radicands of up to 70 bits (b_M3 at 25×25), the magnitudes spread out, some near squares.
    u128 x = (static_cast<u128>(rng()) << 64 | rng()) >> (58 + rng() % 70);
    if (i % 3 == 0) {
      const std::uint64_t k = rng() >> (29 + rng() % 35);
      x = static_cast<u128>(k) * k + (rng() % 3) - (k > 0 ? 1 : 0);
    }
    const std::uint64_t q = li_sqrt_wide(x, widths::sqrt_bits(25)), f = isqrt_floor_wide(x);
    ASSERT_TRUE(is_floor_sqrt(x, q)) << static_cast<unsigned long long>(x >> 64) << ":" << static_cast<unsigned long long>(x);
    ASSERT_EQ(q, f);
    wide += (x >> 64) != 0;
  }
  EXPECT_GT(wide, 10000);
  // li_sqrt is the 32-stage case, and the fast paths agree below 2^64.
  for (std::uint64_t x : {0ull, 1ull, 2ull, 3ull, 4ull, 0xFFFFFFFE00000001ull, 0xFFFFFFFFFFFFFFFFull}) {
    EXPECT_EQ(li_sqrt_wide(x, 32), li_sqrt(x)) << x;
    EXPECT_EQ(isqrt_floor_wide(x), isqrt_floor(x)) << x;
  }
  // The top of the range.
  const u128 top = ~u128{0};
  EXPECT_EQ(isqrt_floor_wide(top), ~std::uint64_t{0});
  EXPECT_EQ(li_sqrt_wide(top, 64), ~std::uint64_t{0});
  const u128 sq = static_cast<u128>(0xFFFFFFFFFull) * 0xFFFFFFFFFull;  // (2^36 − 1)²
  EXPECT_EQ(isqrt_floor_wide(sq), 0xFFFFFFFFFull);
  EXPECT_EQ(isqrt_floor_wide(sq - 1), 0xFFFFFFFFEull);
}

TEST(MnccWide, PpeScoreIsExactEq67In128Bits) {
  std::mt19937 rng(2561);
  int beyond_64 = 0, checked = 0;
  for (int n : kWide) {
    const int a = (n - 1) / 2;
    for (int t = 0; t < 3000; ++t) {
      const cv::Mat c = random_window(rng, n, t % 5), r = random_window(rng, n, (t / 5) % 5);
      const WindowSums s = bf_sums(c, a, a, r, a, a, n);
      const PpeResult got = ppe_score(s, n);
      const Exact e = exact_ppe(s, n);
      ASSERT_EQ(got.zero_variance, e.flat) << "n=" << n << " t=" << t;
      if (e.flat) {
        ASSERT_EQ(got.score, 0);
        continue;
      }
      ASSERT_TRUE(e.d < (u128{1} << widths::m3_bits(n))) << "D exceeds eq. 6.10's b_M3";
      ASSERT_EQ(got.score, e.c) << "n=" << n << " t=" << t;
      ASSERT_LE(std::abs(got.score), 1 << 20);
      beyond_64 += (e.d >> 64) != 0;
      // Against the real-valued eq. 6.7: |C − 2^20·C_f| < 1 + 2^20·|C_f| / Q.
      const long double cf = eq67(s, n);
      ASSERT_LE(std::fabs(got.score - kOne * cf), 1.0L + kOne * std::fabs(cf) / e.q + 1e-6L) << n;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000);
  EXPECT_GT(beyond_64, 500) << "the 128-bit path must be exercised";
  // Identical and inverted windows score exactly ±1, also with D beyond 64 bits.
  for (int n : kWide) {
    const int a = (n - 1) / 2;
    const cv::Mat c = random_window(rng, n, 3), inv = 255 - c;
    ASSERT_TRUE((exact_ppe(bf_sums(c, a, a, c, a, a, n), n).d >> 60) != 0) << "a binary window has D ≥ 2^60";
    EXPECT_EQ(ppe_score(bf_sums(c, a, a, c, a, a, n), n).score, 1 << 20) << n;
    EXPECT_EQ(ppe_score(bf_sums(c, a, a, inv, a, a, n), n).score, -(1 << 20)) << n;
  }
}

// match_point at 25/61 (and 19/41) against matchTemplate's argmax over the same
// candidates, and every candidate's score (candidate_scores) against the brute force.
TEST(MnccWide, MatchPointAgreesWithMatchTemplateArgmax) {
  struct PairCase {
    cv::Mat cur, ref;
    const char* name;
  };
  const cv::Mat g1 = load_grey("graf1.png"), a1 = load_grey("aero1.jpg");
  const PairCase cases[] = {
      {crop(g1, 150, 120, 420, 288), crop(g1, 141, 126, 420, 288), "graf1 shifted (9, -6)"},
      {sample_420x288("aero1.jpg"), sample_420x288("aero3.jpg"), "aero1/aero3"},
      {sample_420x288("rubberwhale1.png"), sample_420x288("rubberwhale2.png"), "rubberwhale1/2"}};
  for (const auto& [n, q] : {std::pair{25, 61}, std::pair{19, 41}}) {
    MatchParams mp;
    mp.corr_window = n, mp.search_window = q, mp.min_score_fixed = -(1 << 20);
    const int a = (n - 1) / 2, p = (q - 1) / 2;
    for (const PairCase& pc : cases) {
      int points = 0, exact = 0;
      for (int y = p; y < pc.cur.rows - p; y += 23)
        for (int x = p; x < pc.cur.cols - p; x += 29) {
          if (window_stddev(pc.cur, x, y, n) < 6) continue;
          const cv::Point pt(x, y);
          const MatchResult m = match_point(pc.cur, pc.ref, pt, pt, mp);
          cv::Mat res;
          cv::matchTemplate(pc.ref(cv::Rect(x - p, y - p, q, q)), pc.cur(cv::Rect(x - a, y - a, n, n)), res,
                            cv::TM_CCOEFF_NORMED);
          const auto [best, second, arg] = best_two_scores(res, pc.ref, x - p + a, y - p + a, n);
          if (best < -1) continue;
          ASSERT_TRUE(m.found);
          ++points;
          const cv::Point want(x - p + a + arg.x, y - p + a + arg.y);
          if (cv::Point(m.rx, m.ry) == want) ++exact;
          else ASSERT_LT(best - second, 1e-5) << pc.name << " n=" << n << " at " << x << "," << y;
          // The winner's score is eq. 6.7 exactly (128-bit brute force).
          const Exact e = exact_ppe(bf_sums(pc.cur, x, y, pc.ref, m.rx, m.ry, n), n);
          ASSERT_EQ(m.score, e.c) << pc.name << " " << x << "," << y;
        }
      EXPECT_GT(points, 30) << pc.name;
      EXPECT_GE(exact, points - points / 20) << pc.name;
    }
  }
  // The shifted crop is found exactly, score 1, at the largest window.
  const PairCase& s = cases[0];
  MatchParams mp;
  mp.corr_window = 25, mp.search_window = 61;
  int found = 0;
  for (int y = 40; y < 288 - 40; y += 37)
    for (int x = 40; x < 420 - 40; x += 41) {
      if (window_stddev(s.cur, x, y, 25) < 1) continue;
      const MatchResult m = match_point(s.cur, s.ref, {x, y}, {x, y}, mp);
      ASSERT_TRUE(m.found);
      EXPECT_EQ(cv::Point(m.rx, m.ry), cv::Point(x + 9, y - 6));
      EXPECT_EQ(m.score, 1 << 20);
      ++found;
    }
  EXPECT_GT(found, 30);
}

TEST(MnccWide, MatchPointEqualsEveryCandidateExhaustively) {
  // match_point screens candidates in floating point; the winner must be the first
  // maximum of the exact scores of every candidate (128-bit brute force), in scan order.
  const cv::Mat c = sample_420x288("graf1.png"), r = sample_420x288("graf3.png");
  std::mt19937 rng(61);
  for (const auto& [n, q] : {std::pair{25, 61}, std::pair{23, 31}, std::pair{17, 33}}) {
    MatchParams mp;
    mp.corr_window = n, mp.search_window = q, mp.min_score_fixed = -(1 << 20);
    const int a = (n - 1) / 2, p = (q - 1) / 2, k = q - 2 * a;
    for (int t = 0; t < 12; ++t) {
      const cv::Point pt(p + static_cast<int>(rng() % (c.cols - 2 * p)), p + static_cast<int>(rng() % (c.rows - 2 * p)));
      const MatchResult m = match_point(c, r, pt, pt, mp);
      const std::vector<PpeResult> all = candidate_scores(c, r, pt, pt, mp);
      ASSERT_EQ(static_cast<int>(all.size()), k * k);
      bool found = false;
      std::int64_t best = 0;
      cv::Point arg;
      for (int v = 0; v < k; ++v)
        for (int u = 0; u < k; ++u) {
          const int rx = pt.x - p + a + u, ry = pt.y - p + a + v;
          const Exact e = exact_ppe(bf_sums(c, pt.x, pt.y, r, rx, ry, n), n);
          const PpeResult& got = all[static_cast<std::size_t>(v * k + u)];
          ASSERT_EQ(got.zero_variance, e.flat);
          if (e.flat) continue;
          ASSERT_EQ(got.score, e.c);
          if (!found || e.c > best) {
            found = true;
            best = e.c;
            arg = {rx, ry};
          }
        }
      ASSERT_EQ(m.found, found);
      if (!found) continue;
      EXPECT_EQ(cv::Point(m.rx, m.ry), arg) << n << "/" << q << " at " << pt;
      EXPECT_EQ(m.score, best);
    }
  }
}

TEST(MnccWide, WindowsBeyond25AreRefused) {
  const cv::Mat c = random_image(200, 200, 1);
  MatchParams mp;
  mp.corr_window = 27, mp.search_window = 61;
  EXPECT_THROW(match_point(c, c, {100, 100}, {100, 100}, mp), std::invalid_argument);
  mp.corr_window = 25;
  EXPECT_NO_THROW(match_point(c, c, {100, 100}, {100, 100}, mp));
}

}  // namespace
