#include "reference_model/mncc.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "reference_model/simd.h"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if UWME_HAVE_AVX2_DISPATCH
#include <immintrin.h>
#endif

#include <fmt/format.h>

#include "reference_model/bit_widths.h"
#include "reference_model/isqrt.h"

namespace uwme {

namespace {

void check_window(const cv::Mat& img, int x, int y, int half, const char* what) {
  if (x - half < 0 || y - half < 0 || x + half >= img.cols || y + half >= img.rows)
    throw std::invalid_argument(fmt::format("{} window of half-size {} at ({}, {}) leaves the {}×{} image", what,
                                            half, x, y, img.cols, img.rows));
}

void check_params(const MatchParams& m) {
  if (m.corr_window < 3 || m.corr_window % 2 == 0 || m.corr_window > widths::kMaxSoftwareCorrWindow)
    throw std::invalid_argument(fmt::format("correlation window must be odd, 3…{} (the software PPE)",
                                            widths::kMaxSoftwareCorrWindow));
  if (m.search_window <= m.corr_window || m.search_window % 2 == 0)
    throw std::invalid_argument("search window must be odd and larger than the correlation window");
}

}  // namespace

PpeResult ppe_score(const WindowSums& s, int n) {
  // Eq. 6.7, multiplied through by n²: every operand is an integer.
  const std::int64_t n2 = std::int64_t{n} * n;
  const std::int64_t num = n2 * s.sum3 - s.sum1 * s.sum5;   // b_M2 + 1 bits, signed
  const std::int64_t var_c = n2 * s.sum2 - s.sum1 * s.sum1; // b_M1 bits, ≥ 0
  const std::int64_t var_r = n2 * s.sum4 - s.sum5 * s.sum5; // b_M1 bits, ≥ 0
  // D has b_M3 bits: 64 up to n = 15 (the hardware's PPE), 70 at n = 25, so it is
  // formed in 128 bits. Below 2^64 the root is the 64-bit one the hardware computes, so
  // n ≤ 15 gives the same integers as a 64-bit PPE.
  const uint128 radicand = static_cast<uint128>(var_c) * static_cast<uint128>(var_r);
  if (radicand == 0) return {0, true};
  const auto root = static_cast<std::int64_t>(  // = Li's non-restoring root (tested), b_SQRT ≤ 35 bits
      (radicand >> 64) == 0 ? isqrt_floor(static_cast<std::uint64_t>(radicand)) : isqrt_floor_wide(radicand));
  // Numerator << 20 (two's complement), division truncated toward zero. The dividend
  // has b_DIV + 1 ≤ 56 bits for n ≤ 25 (bit_widths.h's static_asserts), so a 64-bit
  // division is exact: the wide window needs no 128-bit divider.
  const std::int64_t score = (num * widths::kScoreOne) / root;
  return {static_cast<std::int32_t>(score), false};
}

WindowSums window_sums(const cv::Mat& current, int cx, int cy, const cv::Mat& reference, int rx, int ry, int n) {
  const int a = (n - 1) / 2;
  check_window(current, cx, cy, a, "current");
  check_window(reference, rx, ry, a, "reference");
  WindowSums s;
  for (int i = -a; i <= a; ++i) {
    const std::uint8_t* c = current.ptr<std::uint8_t>(cy + i) + cx;
    const std::uint8_t* r = reference.ptr<std::uint8_t>(ry + i) + rx;
    for (int j = -a; j <= a; ++j) {
      const std::int64_t ic = c[j], ir = r[j];
      s.sum1 += ic;
      s.sum2 += ic * ic;
      s.sum3 += ic * ir;
      s.sum4 += ir * ir;
      s.sum5 += ir;
    }
  }
  return s;
}

cv::Point clamp_search_centre(cv::Point centre, int p, int width, int height) {
  return {std::clamp(centre.x, p, std::max(p, width - 1 - p)), std::clamp(centre.y, p, std::max(p, height - 1 - p))};
}

std::vector<PpeResult> candidate_scores(const cv::Mat& current, const cv::Mat& reference, cv::Point point,
                                        cv::Point search_centre, const MatchParams& params) {
  check_params(params);
  const int n = params.corr_window, a = corr_half(params), p = search_half(params);
  check_window(reference, search_centre.x, search_centre.y, p, "search");
  const int k = candidates_per_line(params);
  std::vector<PpeResult> out;
  out.reserve(static_cast<std::size_t>(k) * k);
  for (int v = 0; v < k; ++v)
    for (int u = 0; u < k; ++u) {
      const int rx = search_centre.x - p + a + u, ry = search_centre.y - p + a + v;
      out.push_back(ppe_score(window_sums(current, point.x, point.y, reference, rx, ry, n), n));
    }
  return out;
}

namespace {

#if defined(__SSE2__)
// The window's pixel pairs (c[j], c[j+1]) broadcast for _mm_madd_epi16, once per point.
void broadcast_pairs(const std::int16_t* cw, int n, int n_even, __m128i* coeff) {
  const int pairs = n_even / 2;
  for (int i = 0; i < n; ++i)
    for (int jp = 0; jp < pairs; ++jp) {
      const std::uint32_t lo = static_cast<std::uint16_t>(cw[i * n_even + 2 * jp]);
      const std::uint32_t hi = static_cast<std::uint16_t>(cw[i * n_even + 2 * jp + 1]);
      coeff[i * pairs + jp] = _mm_set1_epi32(static_cast<int>(lo | (hi << 16)));
    }
}

// acc[u] = Σ_i Σ_j c[i][j] · region[i][j + u] for u < k_pad (a multiple of 8): sum3 of one
// line of candidates. _mm_madd_epi16 forms c[j]·r[j+u] + c[j+1]·r[j+1+u] for four u at
// once (products ≤ 2·255², no overflow); eight candidates at a time keep their two
// accumulators in registers. PAIRS = n_even / 2 is a template argument so that the
// innermost loop unrolls.
template <int PAIRS>
void sum3_line(const __m128i* coeff, int n, const std::int16_t* region, int stride, int k_pad, std::int32_t* acc) {
  for (int u0 = 0; u0 < k_pad; u0 += 8) {
    __m128i s0 = _mm_setzero_si128(), s1 = _mm_setzero_si128();
    for (int i = 0; i < n; ++i) {
      const std::int16_t* row = region + static_cast<std::ptrdiff_t>(i) * stride + u0;
      const __m128i* c = coeff + i * PAIRS;
      for (int jp = 0; jp < PAIRS; ++jp) {
        const __m128i r0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + 2 * jp));
        const __m128i r1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + 2 * jp + 1));
        s0 = _mm_add_epi32(s0, _mm_madd_epi16(c[jp], _mm_unpacklo_epi16(r0, r1)));
        s1 = _mm_add_epi32(s1, _mm_madd_epi16(c[jp], _mm_unpackhi_epi16(r0, r1)));
      }
    }
    _mm_storeu_si128(reinterpret_cast<__m128i*>(acc + u0), s0);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(acc + u0 + 4), s1);
  }
}

using Sum3Line = void (*)(const __m128i*, int, const std::int16_t*, int, int, std::int32_t*);
Sum3Line sum3_kernel(int n_even) {
  switch (n_even / 2) {
    case 2: return sum3_line<2>;
    case 3: return sum3_line<3>;
    case 4: return sum3_line<4>;
    case 5: return sum3_line<5>;
    case 6: return sum3_line<6>;
    case 7: return sum3_line<7>;
    case 8: return sum3_line<8>;
    // n = 17…25, the software model's wider windows
    case 9: return sum3_line<9>;
    case 10: return sum3_line<10>;
    case 11: return sum3_line<11>;
    case 12: return sum3_line<12>;
    default: return sum3_line<13>;
  }
}

#if UWME_HAVE_AVX2_DISPATCH
// The same sum, sixteen candidates at a time with 256-bit registers. The 256-bit unpack
// works within 128-bit lanes, so s0 holds candidates u0..3 | u0+8..11 and s1 holds
// u0+4..7 | u0+12..15; the stores put them back in order. k_pad is a multiple of 16.
__attribute__((target("avx2"))) void broadcast_pairs_avx2(const std::int16_t* cw, int n, int n_even,
                                                           __m256i* coeff) {
  const int pairs = n_even / 2;
  for (int i = 0; i < n; ++i)
    for (int jp = 0; jp < pairs; ++jp) {
      const std::uint32_t lo = static_cast<std::uint16_t>(cw[i * n_even + 2 * jp]);
      const std::uint32_t hi = static_cast<std::uint16_t>(cw[i * n_even + 2 * jp + 1]);
      coeff[i * pairs + jp] = _mm256_set1_epi32(static_cast<int>(lo | (hi << 16)));
    }
}

template <int PAIRS>
__attribute__((target("avx2"))) void sum3_line_avx2(const __m256i* coeff, int n, const std::int16_t* region,
                                                     int stride, int k_pad, std::int32_t* acc) {
  for (int u0 = 0; u0 < k_pad; u0 += 16) {
    __m256i s0 = _mm256_setzero_si256(), s1 = _mm256_setzero_si256();
    for (int i = 0; i < n; ++i) {
      const std::int16_t* row = region + static_cast<std::ptrdiff_t>(i) * stride + u0;
      const __m256i* c = coeff + i * PAIRS;
      for (int jp = 0; jp < PAIRS; ++jp) {
        const __m256i r0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + 2 * jp));
        const __m256i r1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + 2 * jp + 1));
        s0 = _mm256_add_epi32(s0, _mm256_madd_epi16(c[jp], _mm256_unpacklo_epi16(r0, r1)));
        s1 = _mm256_add_epi32(s1, _mm256_madd_epi16(c[jp], _mm256_unpackhi_epi16(r0, r1)));
      }
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(acc + u0), _mm256_permute2x128_si256(s0, s1, 0x20));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(acc + u0 + 8), _mm256_permute2x128_si256(s0, s1, 0x31));
  }
}

using Sum3Block = void (*)(const __m256i*, int, const std::int16_t*, int, int, std::int32_t*);
Sum3Block sum3_kernel_avx2(int n_even) {
  switch (n_even / 2) {
    case 2: return sum3_line_avx2<2>;
    case 3: return sum3_line_avx2<3>;
    case 4: return sum3_line_avx2<4>;
    case 5: return sum3_line_avx2<5>;
    case 6: return sum3_line_avx2<6>;
    case 7: return sum3_line_avx2<7>;
    case 8: return sum3_line_avx2<8>;
    case 9: return sum3_line_avx2<9>;
    case 10: return sum3_line_avx2<10>;
    case 11: return sum3_line_avx2<11>;
    case 12: return sum3_line_avx2<12>;
    default: return sum3_line_avx2<13>;
  }
}

bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif
#else
// Portable version of the same sum (no SIMD).
void sum3_line_scalar(const std::int16_t* cw, int n, int n_even, const std::int16_t* region, int stride, int k_pad,
                      std::int32_t* acc) {
  for (int u = 0; u < k_pad; ++u) acc[u] = 0;
  for (int i = 0; i < n; ++i) {
    const std::int16_t* row = region + static_cast<std::ptrdiff_t>(i) * stride;
    for (int j = 0; j < n; ++j) {
      const std::int32_t c = cw[i * n_even + j];
      for (int u = 0; u < k_pad; ++u) acc[u] += c * row[j + u];
    }
  }
}
#endif

struct MatchWorkspace {
  std::vector<std::int16_t> region;  // search window, int16, padded rows
  std::vector<std::int32_t> sum3;    // per candidate, padded rows
  std::vector<std::int32_t> col, col_sq;  // column sums of n search-window rows
  std::vector<double> s3, s4, s5;           // per candidate, as doubles (exact: < 2^53)
  std::vector<double> estimate, bound, lower;  // real-valued score, its error bound, score − bound
};

// The floating-point screen of the PPE (see match_point). Every input is an integer
// below 2^53, so num and the reference variance are exact; only the root and the
// quotient are rounded, far inside the bound. Flat windows get −inf.
UWME_MULTIVERSION
void screen_candidates(const double* __restrict s3, const double* __restrict s4, const double* __restrict s5,
                       int count, double n2, double sum1, double var_c, double* __restrict estimate,
                       double* __restrict bound, double* __restrict lower) {
  constexpr double kOne = static_cast<double>(widths::kScoreOne);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count; ++i) {
    const double num = n2 * s3[i] - sum1 * s5[i];
    const double var_r = n2 * s4[i] - s5[i] * s5[i];
    const double d = var_c * var_r;
    const double root = std::sqrt(d);
    const bool valid = d > 0;
    const bool bounded = root > 2;
    // Selected denominators, so that no division can trap and the loop has no branches.
    const double r = (valid ? num : -1.0) * kOne / (valid ? root : 1.0);
    const double e = bounded ? 1.0 + kOne / (bounded ? root - 1.0 : 1.0) + 1e-6 : kInf;
    estimate[i] = valid ? r : -kInf;
    bound[i] = valid ? e : 0.0;
    lower[i] = valid ? r - e : -kInf;
  }
}
}  // namespace

MatchResult match_point(const cv::Mat& current, const cv::Mat& reference, cv::Point point, cv::Point search_centre,
                        const MatchParams& params) {
  check_params(params);
  const int n = params.corr_window, a = corr_half(params), p = search_half(params);
  check_window(current, point.x, point.y, a, "correlation");
  check_window(reference, search_centre.x, search_centre.y, p, "search");
  const int side = 2 * p + 1;
  const int k = candidates_per_line(params);
  const int k_pad = (k + 15) & ~15;      // candidate columns rounded up for the vector unit
  const int stride = k_pad + n + 1;      // > side; padding columns are zero
  MatchResult result;
  result.cx = point.x;
  result.cy = point.y;
  result.sx = search_centre.x;
  result.sy = search_centre.y;

  thread_local MatchWorkspace ws;
  ws.region.assign(static_cast<std::size_t>(side) * stride, 0);
  ws.sum3.assign(static_cast<std::size_t>(k) * k_pad, 0);
  for (int y = 0; y < side; ++y) {
    const std::uint8_t* r = reference.ptr<std::uint8_t>(search_centre.y - p + y) + (search_centre.x - p);
    std::int16_t* d = &ws.region[static_cast<std::size_t>(y) * stride];
    for (int x = 0; x < side; ++x) d[x] = r[x];
  }

  // PE work: sum1/sum2 of the correlation window are the same for every candidate.
  // The window is kept with an even row length (a zero column for odd n) so that the
  // sum3 kernel can take its pixels in pairs.
  const int n_even = n + (n & 1);
  constexpr int kMaxN = widths::kMaxSoftwareCorrWindow, kMaxPairs = (kMaxN + 1) / 2;
  std::int16_t cw[(kMaxN + 1) * kMaxN] = {};
  std::int64_t sum1 = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const std::uint8_t* c = current.ptr<std::uint8_t>(point.y - a + i) + (point.x - a);
    for (int j = 0; j < n; ++j) {
      cw[i * n_even + j] = c[j];
      sum1 += c[j];
      sum2 += std::int64_t{c[j]} * c[j];
    }
  }
  // sum3 for a whole line of candidates at once: each current pixel multiplies a run of
  // reference pixels (the broadcast of the linear array).
#if defined(__SSE2__)
#if UWME_HAVE_AVX2_DISPATCH
  if (cpu_has_avx2()) {
    alignas(32) __m256i coeff[kMaxN * kMaxPairs];
    broadcast_pairs_avx2(cw, n, n_even, coeff);
    const Sum3Block line = sum3_kernel_avx2(n_even);
    for (int v = 0; v < k; ++v)
      line(coeff, n, &ws.region[static_cast<std::size_t>(v) * stride], stride, k_pad,
           &ws.sum3[static_cast<std::size_t>(v) * k_pad]);
  } else
#endif
  {
    __m128i coeff[kMaxN * kMaxPairs];
    broadcast_pairs(cw, n, n_even, coeff);
    const Sum3Line line = sum3_kernel(n_even);
    for (int v = 0; v < k; ++v)
      line(coeff, n, &ws.region[static_cast<std::size_t>(v) * stride], stride, k_pad,
           &ws.sum3[static_cast<std::size_t>(v) * k_pad]);
  }
#else
  for (int v = 0; v < k; ++v)
    sum3_line_scalar(cw, n, n_even, &ws.region[static_cast<std::size_t>(v) * stride], stride, k_pad,
                     &ws.sum3[static_cast<std::size_t>(v) * k_pad]);
#endif
  // sum4/sum5 of every candidate by sliding sums over the search window: column sums of
  // n rows, then running sums of n columns (integers < 2^31, exact).
  const int candidates = k * k;
  ws.s3.resize(static_cast<std::size_t>(candidates));
  ws.s4.resize(static_cast<std::size_t>(candidates));
  ws.s5.resize(static_cast<std::size_t>(candidates));
  ws.col.assign(static_cast<std::size_t>(side), 0);
  ws.col_sq.assign(static_cast<std::size_t>(side), 0);
  for (int i = 0; i < n; ++i) {
    const std::int16_t* r = &ws.region[static_cast<std::size_t>(i) * stride];
    for (int x = 0; x < side; ++x) {
      ws.col[static_cast<std::size_t>(x)] += r[x];
      ws.col_sq[static_cast<std::size_t>(x)] += r[x] * r[x];
    }
  }
  for (int v = 0; v < k; ++v) {
    if (v > 0) {
      const std::int16_t* in = &ws.region[static_cast<std::size_t>(v + n - 1) * stride];
      const std::int16_t* out = &ws.region[static_cast<std::size_t>(v - 1) * stride];
      for (int x = 0; x < side; ++x) {
        ws.col[static_cast<std::size_t>(x)] += in[x] - out[x];
        ws.col_sq[static_cast<std::size_t>(x)] += in[x] * in[x] - out[x] * out[x];
      }
    }
    std::int32_t h = 0, h_sq = 0;
    for (int j = 0; j < n; ++j) {
      h += ws.col[static_cast<std::size_t>(j)];
      h_sq += ws.col_sq[static_cast<std::size_t>(j)];
    }
    for (int u = 0; u < k; ++u) {
      const std::size_t i = static_cast<std::size_t>(v * k + u);
      ws.s3[i] = ws.sum3[static_cast<std::size_t>(v) * k_pad + u];
      ws.s4[i] = h_sq;
      ws.s5[i] = h;
      if (u + 1 < k) {
        h += ws.col[static_cast<std::size_t>(u + n)] - ws.col[static_cast<std::size_t>(u)];
        h_sq += ws.col_sq[static_cast<std::size_t>(u + n)] - ws.col_sq[static_cast<std::size_t>(u)];
      }
    }
  }

  // PPE and max block. The exact PPE result of a candidate lies within
  //   |C − r| ≤ 1 + 2^20 / (√D − 1),   r = num·2^20 / √D   (truncation, floor of the root)
  // of its real-valued score r, so a cheap floating-point pass finds the candidates that
  // could still be the maximum, and only those go through the exact PPE arithmetic, in
  // scan order (a later candidate must be strictly better to replace the best). The
  // result is exactly that of evaluating every candidate (candidate_scores).
  ws.bound.resize(static_cast<std::size_t>(candidates));
  ws.estimate.resize(static_cast<std::size_t>(candidates));
  ws.lower.resize(static_cast<std::size_t>(candidates));
  screen_candidates(ws.s3.data(), ws.s4.data(), ws.s5.data(), candidates, static_cast<double>(n) * n,
                    static_cast<double>(sum1), static_cast<double>(std::int64_t{n} * n * sum2 - sum1 * sum1),
                    ws.estimate.data(), ws.bound.data(), ws.lower.data());
  double best_lower = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < candidates; ++i) best_lower = std::max(best_lower, ws.lower[static_cast<std::size_t>(i)]);
  for (int v = 0; v < k; ++v)
    for (int u = 0; u < k; ++u) {
      const int i = v * k + u;
      const double r = ws.estimate[static_cast<std::size_t>(i)];
      if (r == -std::numeric_limits<double>::infinity() || r + ws.bound[static_cast<std::size_t>(i)] < best_lower)
        continue;
      const std::size_t ci = static_cast<std::size_t>(i);
      const WindowSums s{sum1, sum2, static_cast<std::int64_t>(ws.s3[ci]), static_cast<std::int64_t>(ws.s4[ci]),
                         static_cast<std::int64_t>(ws.s5[ci])};
      const PpeResult pr = ppe_score(s, n);
      if (pr.zero_variance) continue;
      if (!result.found || pr.score > result.score) {
        result.found = true;
        result.score = pr.score;
        result.rx = search_centre.x - p + a + u;
        result.ry = search_centre.y - p + a + v;
      }
    }
  result.kept = result.found && result.score >= params.min_score_fixed;
  return result;
}

double mncc_float(const cv::Mat& current, int cx, int cy, const cv::Mat& reference, int rx, int ry, int n) {
  const int a = (n - 1) / 2;
  check_window(current, cx, cy, a, "current");
  check_window(reference, rx, ry, a, "reference");
  double mc = 0, mr = 0;
  for (int i = -a; i <= a; ++i)
    for (int j = -a; j <= a; ++j) {
      mc += current.at<std::uint8_t>(cy + i, cx + j);
      mr += reference.at<std::uint8_t>(ry + i, rx + j);
    }
  mc /= n * n;
  mr /= n * n;
  double cov = 0, vc = 0, vr = 0;  // eq. 4.18, the n² factors cancel
  for (int i = -a; i <= a; ++i)
    for (int j = -a; j <= a; ++j) {
      const double dc = current.at<std::uint8_t>(cy + i, cx + j) - mc;
      const double dr = reference.at<std::uint8_t>(ry + i, rx + j) - mr;
      cov += dc * dr;
      vc += dc * dc;
      vr += dr * dr;
    }
  if (vc <= 0 || vr <= 0) return 0;
  return cov / std::sqrt(vc * vr);
}

}  // namespace uwme
