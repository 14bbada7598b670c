#include "reference_model/mncc.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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
  if (m.corr_window < 3 || m.corr_window % 2 == 0 || m.corr_window > 15)
    throw std::invalid_argument("correlation window must be odd, 3…15 (64-bit PPE)");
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
  const std::uint64_t radicand = static_cast<std::uint64_t>(var_c) * static_cast<std::uint64_t>(var_r);  // b_M3 ≤ 64
  if (radicand == 0) return {0, true};
  const std::int64_t root = isqrt_floor(radicand);  // = Li's non-restoring root (tested)
  // Numerator << 20 (two's complement), division truncated toward zero.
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
struct MatchWorkspace {
  std::vector<std::int16_t> region;  // search window, int16, padded rows
  std::vector<std::int32_t> sum3;    // per candidate, padded rows
  std::vector<std::int64_t> integral, integral_sq;
};
}  // namespace

MatchResult match_point(const cv::Mat& current, const cv::Mat& reference, cv::Point point, cv::Point search_centre,
                        const MatchParams& params) {
  check_params(params);
  const int n = params.corr_window, a = corr_half(params), p = search_half(params);
  check_window(current, point.x, point.y, a, "correlation");
  check_window(reference, search_centre.x, search_centre.y, p, "search");
  const int side = 2 * p + 1;
  const int k = candidates_per_line(params);
  const int k_pad = (k + 7) & ~7;        // candidate columns rounded up for the vector unit
  const int stride = k_pad + n - 1;      // ≥ side; padding columns are zero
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
  std::int16_t cw[15 * 15];
  std::int64_t sum1 = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const std::uint8_t* c = current.ptr<std::uint8_t>(point.y - a + i) + (point.x - a);
    for (int j = 0; j < n; ++j) {
      cw[i * n + j] = c[j];
      sum1 += c[j];
      sum2 += std::int64_t{c[j]} * c[j];
    }
  }
  // sum3 for a whole line of candidates at once: each current pixel multiplies a run of
  // reference pixels (the broadcast of the linear array).
  for (int v = 0; v < k; ++v) {
    std::int32_t* acc = &ws.sum3[static_cast<std::size_t>(v) * k_pad];
    for (int i = 0; i < n; ++i) {
      const std::int16_t* row = &ws.region[static_cast<std::size_t>(v + i) * stride];
      for (int j = 0; j < n; ++j) {
        const std::int32_t cv = cw[i * n + j];
        const std::int16_t* r = row + j;
        for (int u = 0; u < k_pad; ++u) acc[u] += cv * r[u];
      }
    }
  }
  // sum4/sum5 from integral images of the search window.
  const int is = side + 1;
  ws.integral.assign(static_cast<std::size_t>(is) * is, 0);
  ws.integral_sq.assign(static_cast<std::size_t>(is) * is, 0);
  for (int y = 0; y < side; ++y) {
    std::int64_t row = 0, row_sq = 0;
    for (int x = 0; x < side; ++x) {
      const std::int64_t v = ws.region[static_cast<std::size_t>(y) * stride + x];
      row += v;
      row_sq += v * v;
      ws.integral[static_cast<std::size_t>(y + 1) * is + x + 1] = ws.integral[static_cast<std::size_t>(y) * is + x + 1] + row;
      ws.integral_sq[static_cast<std::size_t>(y + 1) * is + x + 1] =
          ws.integral_sq[static_cast<std::size_t>(y) * is + x + 1] + row_sq;
    }
  }
  auto box = [&](const std::vector<std::int64_t>& t, int x0, int y0) {
    const std::size_t r0 = static_cast<std::size_t>(y0) * is, r1 = static_cast<std::size_t>(y0 + n) * is;
    return t[r1 + x0 + n] - t[r0 + x0 + n] - t[r1 + x0] + t[r0 + x0];
  };

  // PPE and max block, candidates in scan order; a later candidate must be strictly
  // better to replace the best.
  const std::int64_t n2 = std::int64_t{n} * n;
  for (int v = 0; v < k; ++v)
    for (int u = 0; u < k; ++u) {
      WindowSums s{sum1, sum2, ws.sum3[static_cast<std::size_t>(v) * k_pad + u], box(ws.integral_sq, u, v),
                   box(ws.integral, u, v)};
      // A candidate whose numerator is ≤ 0 scores ≤ 0 and cannot beat a best ≥ 0.
      if (result.found && result.score >= 0 && n2 * s.sum3 - s.sum1 * s.sum5 <= 0) continue;
      const PpeResult r = ppe_score(s, n);
      if (r.zero_variance) continue;
      if (!result.found || r.score > result.score) {
        result.found = true;
        result.score = r.score;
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
