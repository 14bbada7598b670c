#include "reference_model/corner_detector.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "reference_model/bit_widths.h"
#include "reference_model/simd.h"

namespace uwme {

namespace {

void check_input(const cv::Mat& grey, const CornerParams& params) {
  if (grey.type() != CV_8UC1) throw std::invalid_argument("corner detector: expects an 8-bit grey image");
  if (params.n_points <= 0) throw std::invalid_argument("corner detector: n_points must be positive");
  if (params.p_bits < 1 || params.p_bits > 63) throw std::invalid_argument("corner detector: p_bits out of range");
  if (params.p_format == PFormat::Float && p_float_fields(params.p_bits).mantissa_bits < 1)
    throw std::invalid_argument("corner detector: p_bits too small for the float P format");
}

// Ranking of the SPE array: larger P first, earlier raster address on a tie.
bool better(std::uint64_t pa, std::uint32_t aa, std::uint64_t pb, std::uint32_t ab) {
  return pa > pb || (pa == pb && aa < ab);
}

// Table 6.1 for 8-bit pixels, proven at compile time from the extreme values:
// |Ix|, |Iy| ≤ 3·255, so every product fits 20 bits, every 3×3 sum 24 bits, and the
// full P 48 bits — the int32 / int64 arithmetic below cannot overflow.
constexpr std::int64_t kMaxGradient = 3 * 255;
constexpr std::int64_t kMaxProduct = kMaxGradient * kMaxGradient;
constexpr std::int64_t kMaxSum = 9 * kMaxProduct;
static_assert(widths::bits_for(kMaxProduct) <= widths::prewitt_product_bits(), "table 6.1: Prewitt products");
static_assert(widths::bits_for(kMaxSum) <= widths::window_sum_bits(), "table 6.1: 3x3 sums");
static_assert(widths::bits_for(kMaxSum * kMaxSum) <= widths::cornerness_full_bits(), "table 6.1: P");

}  // namespace

namespace {
// A corner from its SPE entry: the frame-buffer address y·W + x (eq. 6.11) and its P.
Corner corner_at(std::uint64_t p, std::uint32_t address, int width) {
  const auto w = static_cast<std::uint32_t>(width);
  return {static_cast<int>(address % w), static_cast<int>(address / w), p, address};
}
}  // namespace

int effective_corner_margin(const CornerParams& params) { return std::max(params.margin, 3); }

std::uint64_t pack_cornerness(std::uint64_t p_full, int p_bits, PFormat format) {
  if (format == PFormat::Saturate) return std::min(p_full, (std::uint64_t{1} << p_bits) - 1);
  const PFloatFields f = p_float_fields(p_bits);
  if (f.mantissa_bits < 1) throw std::invalid_argument("pack_cornerness: p_bits too small for the float P format");
  const int shift = std::max(0, widths::bits_for(p_full) - f.mantissa_bits);  // leading-one detector
  if (shift > f.max_shift) throw std::invalid_argument("pack_cornerness: P wider than the full width (table 6.1)");
  return (static_cast<std::uint64_t>(shift) << f.mantissa_bits) | (p_full >> shift);
}

std::uint64_t unpack_cornerness(std::uint64_t packed, int p_bits, PFormat format) {
  if (format == PFormat::Saturate) return packed;
  const PFloatFields f = p_float_fields(p_bits);
  const int shift = static_cast<int>(packed >> f.mantissa_bits);
  return (packed & ((std::uint64_t{1} << f.mantissa_bits) - 1)) << shift;
}

std::uint64_t cornerness_full(std::int64_t a, std::int64_t b, std::int64_t c, int lambda) {
  if (a <= lambda) return 0;                                  // eq. 6.4: a > λ
  const std::int64_t p = (a - lambda) * (c - lambda) - b * b;  // eq. 6.3 (fits 48 bits, table 6.1)
  if (p <= 0) return 0;                                       // eq. 6.4: P > 0
  return static_cast<std::uint64_t>(p);
}

std::uint64_t cornerness(std::int64_t a, std::int64_t b, std::int64_t c, int lambda, int p_bits, PFormat format) {
  return pack_cornerness(cornerness_full(a, b, c, lambda), p_bits, format);  // the P register
}

CornernessMaps compute_cornerness_maps(const cv::Mat& grey, const CornerParams& params) {
  check_input(grey, params);
  CornernessMaps m;
  const int w = grey.cols, h = grey.rows;
  m.width = w;
  m.height = h;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  m.ix.assign(n, 0);
  m.iy.assign(n, 0);
  m.a.assign(n, 0);
  m.b.assign(n, 0);
  m.c.assign(n, 0);
  m.p.assign(n, 0);
  m.is_max.assign(n, 0);
  auto px = [&](int x, int y) { return static_cast<std::int32_t>(grey.at<std::uint8_t>(y, x)); };
  auto at = [&](int x, int y) { return static_cast<std::size_t>(y) * w + x; };

  // Prewitt (eq. 6.1): H takes right minus left column, V bottom minus top row.
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 1; x + 1 < w; ++x) {
      std::int32_t gx = 0, gy = 0;
      for (int k = -1; k <= 1; ++k) {
        gx += px(x + 1, y + k) - px(x - 1, y + k);
        gy += px(x + k, y + 1) - px(x + k, y - 1);
      }
      m.ix[at(x, y)] = gx;
      m.iy[at(x, y)] = gy;
    }
  // 3×3 sums of the products (eq. 6.2), then P (eq. 6.3/6.4).
  for (int y = 2; y + 2 < h; ++y)
    for (int x = 2; x + 2 < w; ++x) {
      std::int32_t a = 0, b = 0, c = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const std::int32_t gx = m.ix[at(x + dx, y + dy)], gy = m.iy[at(x + dx, y + dy)];
          a += gx * gx;
          b += gx * gy;
          c += gy * gy;
        }
      m.a[at(x, y)] = a;
      m.b[at(x, y)] = b;
      m.c[at(x, y)] = c;
      m.p[at(x, y)] = cornerness(a, b, c, params.lambda, params.p_bits, params.p_format);
    }
  // 3×3 non-maximum suppression: keep a candidate whose P is not below any neighbour
  // (the packed value, as the P line FIFOs hold it).
  for (int y = 3; y + 3 < h; ++y)
    for (int x = 3; x + 3 < w; ++x) {
      const std::uint64_t p = m.p[at(x, y)];
      if (p == 0) continue;
      bool keep = true;
      for (int dy = -1; dy <= 1 && keep; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if ((dx || dy) && m.p[at(x + dx, y + dy)] > p) {
            keep = false;
            break;
          }
      m.is_max[at(x, y)] = keep ? 1 : 0;
    }
  return m;
}

// ---------------------------------------------------------------------------------
// Fast path: the same arithmetic streamed row by row through small ring buffers (the
// line FIFOs of fig. 6.3), in loops the compiler vectorises. Products and 3×3 sums are
// integers below 2^24 (table 6.1), so float holds them exactly; P's operands are below
// 2^47, so double computes eq. 6.3 exactly. The result is bit-identical to the maps.
namespace {

static_assert(kMaxSum < (1 << 24), "3x3 sums must be exact in float");
static_assert(kMaxSum * kMaxSum < (std::int64_t{1} << 53), "P must be exact in double");

struct Workspace {
  std::vector<float> xx[3], xy[3], yy[3];  // product rows, ring indexed by row % 3
  std::vector<double> p[3];                // P rows, ring indexed by row % 3
  std::vector<float> col_xx, col_xy, col_yy;
  std::vector<std::uint8_t> flags;         // NMS survivors of one row
  std::vector<std::pair<std::uint64_t, std::uint32_t>> candidates;
};

// Prewitt (eq. 6.1) and the three products for one row.
UWME_MULTIVERSION
void products(const std::uint8_t* __restrict up, const std::uint8_t* __restrict mid,
              const std::uint8_t* __restrict dn, int w, float* __restrict xx, float* __restrict xy,
              float* __restrict yy) {
  xx[0] = xy[0] = yy[0] = xx[w - 1] = xy[w - 1] = yy[w - 1] = 0;
  for (int x = 1; x + 1 < w; ++x) {
    const int gx = (up[x + 1] + mid[x + 1] + dn[x + 1]) - (up[x - 1] + mid[x - 1] + dn[x - 1]);
    const int gy = (dn[x - 1] + dn[x] + dn[x + 1]) - (up[x - 1] + up[x] + up[x + 1]);
    const float fx = static_cast<float>(gx), fy = static_cast<float>(gy);
    xx[x] = fx * fx;
    xy[x] = fx * fy;
    yy[x] = fy * fy;
  }
}

UWME_MULTIVERSION
void column_sum(const float* __restrict r0, const float* __restrict r1, const float* __restrict r2, int w,
                float* __restrict out) {
  for (int x = 0; x < w; ++x) out[x] = r0[x] + r1[x] + r2[x];
}

// a, b, c as horizontal 3-sums of the column sums (eq. 6.2), then P (eq. 6.3/6.4).
UWME_MULTIVERSION
void cornerness(const float* __restrict cx, const float* __restrict cxy, const float* __restrict cy, int w,
                double lambda, double limit, double* __restrict p) {
  p[0] = p[1] = p[w - 2] = p[w - 1] = 0;
  for (int x = 2; x + 2 < w; ++x) {
    const double a = static_cast<double>(cx[x - 1] + cx[x] + cx[x + 1]);
    const double b = static_cast<double>(cxy[x - 1] + cxy[x] + cxy[x + 1]);
    const double c = static_cast<double>(cy[x - 1] + cy[x] + cy[x + 1]);
    const double v = (a - lambda) * (c - lambda) - b * b;  // eq. 6.3
    const bool keep = v > 0 && a > lambda;                 // eq. 6.4
    p[x] = keep ? (v < limit ? v : limit) : 0.0;           // saturating P register
  }
}

// Non-maximum suppression flags for x in [x0, x1): P > 0 and not below any neighbour.
UWME_MULTIVERSION
void nms_flags(const double* __restrict up, const double* __restrict mid, const double* __restrict dn, int x0,
               int x1, std::uint8_t* __restrict flags) {
  for (int x = x0; x < x1; ++x) {
    const double p = mid[x];
    // Bitwise & (not &&) so that the loop has no branches and vectorises.
    const bool keep = (p > 0) & (p >= up[x - 1]) & (p >= up[x]) & (p >= up[x + 1]) & (p >= mid[x - 1]) &
                      (p >= mid[x + 1]) & (p >= dn[x - 1]) & (p >= dn[x]) & (p >= dn[x + 1]);
    flags[x] = static_cast<std::uint8_t>(keep);
  }
}

void product_row(const cv::Mat& grey, int y, Workspace& ws) {
  products(grey.ptr<std::uint8_t>(y - 1), grey.ptr<std::uint8_t>(y), grey.ptr<std::uint8_t>(y + 1), grey.cols,
           ws.xx[y % 3].data(), ws.xy[y % 3].data(), ws.yy[y % 3].data());
}

void cornerness_row(int y, int w, const CornerParams& params, Workspace& ws) {
  const int up = (y - 1) % 3, mid = y % 3, dn = (y + 1) % 3;
  column_sum(ws.xx[up].data(), ws.xx[mid].data(), ws.xx[dn].data(), w, ws.col_xx.data());
  column_sum(ws.xy[up].data(), ws.xy[mid].data(), ws.xy[dn].data(), w, ws.col_xy.data());
  column_sum(ws.yy[up].data(), ws.yy[mid].data(), ws.yy[dn].data(), w, ws.col_yy.data());
  const bool saturate = params.p_format == PFormat::Saturate;
  // Float: the full-width P (never above 2^F, table 6.1), packed below.
  const double limit = saturate ? static_cast<double>((std::uint64_t{1} << params.p_bits) - 1)
                                : static_cast<double>(std::uint64_t{1} << widths::cornerness_full_bits());
  double* p = ws.p[y % 3].data();
  cornerness(ws.col_xx.data(), ws.col_xy.data(), ws.col_yy.data(), w, params.lambda, limit, p);
  if (saturate) return;
  // Below 2^M the packed value is P itself; only larger P need the leading-one shift.
  const double exact = static_cast<double>(std::uint64_t{1} << p_float_fields(params.p_bits).mantissa_bits);
  for (int x = 2; x + 2 < w; ++x)
    if (p[x] >= exact)
      p[x] = static_cast<double>(pack_cornerness(static_cast<std::uint64_t>(p[x]), params.p_bits, PFormat::Float));
}

}  // namespace

std::vector<Corner> detect_corners(const cv::Mat& grey, const CornerParams& params) {
  check_input(grey, params);
  const int w = grey.cols, h = grey.rows;
  std::vector<Corner> corners;
  const int margin = effective_corner_margin(params);
  if (w <= 2 * margin || h <= 2 * margin) return corners;

  thread_local Workspace ws;
  for (int i = 0; i < 3; ++i) {
    ws.xx[i].resize(static_cast<std::size_t>(w));
    ws.xy[i].resize(static_cast<std::size_t>(w));
    ws.yy[i].resize(static_cast<std::size_t>(w));
    ws.p[i].assign(static_cast<std::size_t>(w), 0.0);
  }
  ws.col_xx.resize(static_cast<std::size_t>(w));
  ws.col_xy.resize(static_cast<std::size_t>(w));
  ws.col_yy.resize(static_cast<std::size_t>(w));
  ws.flags.assign(static_cast<std::size_t>(w), 0);
  ws.candidates.clear();

  // Row y of products needs pixel rows y±1; P of row y needs products y±1; the
  // non-maximum suppression of row y needs P rows y±1. Rows outside the valid range
  // have P = 0 (rows 0, 1, h-2, h-1), which the margin ≥ 3 never reads as a centre.
  product_row(grey, 1, ws);
  product_row(grey, 2, ws);
  for (int y = 2; y + 2 < h; ++y) {
    product_row(grey, y + 1, ws);
    cornerness_row(y, w, params, ws);
    const int centre = y - 1;  // its P neighbourhood (rows y-2..y) is complete now
    if (centre < margin || centre + margin >= h) continue;
    nms_flags(ws.p[(centre - 1) % 3].data(), ws.p[centre % 3].data(), ws.p[(centre + 1) % 3].data(), margin,
              w - margin, ws.flags.data());
    const double* mid = ws.p[centre % 3].data();
    const std::uint8_t* flags = ws.flags.data();
    for (int x = margin; x + margin < w;) {
      // Survivors are sparse: skip eight clear flags at a time.
      std::uint64_t word;
      if (x + 8 <= w - margin && (std::memcpy(&word, flags + x, 8), word == 0)) {
        x += 8;
        continue;
      }
      if (flags[x])
        ws.candidates.emplace_back(static_cast<std::uint64_t>(mid[x]), static_cast<std::uint32_t>(centre * w + x));
      ++x;
    }
  }

  // The SPE array's result: the N best, best first, ties to the earlier address.
  auto order = [](const auto& l, const auto& r) { return better(l.first, l.second, r.first, r.second); };
  const std::size_t keep = std::min<std::size_t>(ws.candidates.size(), static_cast<std::size_t>(params.n_points));
  std::partial_sort(ws.candidates.begin(), ws.candidates.begin() + static_cast<std::ptrdiff_t>(keep),
                    ws.candidates.end(), order);
  corners.reserve(keep);
  for (std::size_t i = 0; i < keep; ++i) {
    const auto [p, addr] = ws.candidates[i];
    corners.push_back(corner_at(p, addr, w));
  }
  return corners;
}

// ---------------------------------------------------------------------------------
SpeArray::SpeArray(int n_points) {
  if (n_points <= 0) throw std::invalid_argument("SpeArray: n_points must be positive");
  p_.assign(static_cast<std::size_t>(n_points), 0);
  address_.assign(static_cast<std::size_t>(n_points), 0);
  full_.assign(static_cast<std::size_t>(n_points), 0);
}

void SpeArray::clear() { std::fill(full_.begin(), full_.end(), 0); }

void SpeArray::push(std::uint64_t p, std::uint32_t address) {
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!full_[i]) {
      p_[i] = p;
      address_[i] = address;
      full_[i] = 1;
      return;
    }
    if (better(p, address, p_[i], address_[i])) {  // the better one stays; the other moves down
      std::swap(p, p_[i]);
      std::swap(address, address_[i]);
    }
  }
  // Whatever leaves the last element is dropped.
}

std::vector<Corner> SpeArray::contents(int width) const {
  std::vector<Corner> out;
  for (std::size_t i = 0; i < p_.size() && full_[i]; ++i)
    out.push_back(corner_at(p_[i], address_[i], width));
  return out;
}

TimeSharedSpeArray::TimeSharedSpeArray(int n_points) : n_points_(n_points) {
  if (n_points <= 0) throw std::invalid_argument("TimeSharedSpeArray: n_points must be positive");
  const std::size_t elements = static_cast<std::size_t>((n_points + 1) / 2);
  hi_p_.assign(elements, 0);
  lo_p_.assign(elements, 0);
  hi_addr_.assign(elements, 0);
  lo_addr_.assign(elements, 0);
  hi_full_.assign(elements, 0);
  lo_full_.assign(elements, 0);
}

void TimeSharedSpeArray::clear() {
  std::fill(hi_full_.begin(), hi_full_.end(), 0);
  std::fill(lo_full_.begin(), lo_full_.end(), 0);
}

void TimeSharedSpeArray::push(std::uint64_t p, std::uint32_t address) {
  // Each element holds an ordered pair (hi ≥ lo) and compares the incoming value with
  // both in one pixel period; the value it no longer needs moves on.
  for (std::size_t i = 0; i < hi_p_.size(); ++i) {
    if (!hi_full_[i]) {
      hi_p_[i] = p;
      hi_addr_[i] = address;
      hi_full_[i] = 1;
      return;
    }
    if (better(p, address, hi_p_[i], hi_addr_[i])) {
      const bool had_lo = lo_full_[i];
      const std::uint64_t out_p = lo_p_[i];
      const std::uint32_t out_a = lo_addr_[i];
      lo_p_[i] = hi_p_[i];
      lo_addr_[i] = hi_addr_[i];
      lo_full_[i] = 1;
      hi_p_[i] = p;
      hi_addr_[i] = address;
      if (!had_lo) return;
      p = out_p;
      address = out_a;
      continue;
    }
    if (!lo_full_[i]) {
      lo_p_[i] = p;
      lo_addr_[i] = address;
      lo_full_[i] = 1;
      return;
    }
    if (better(p, address, lo_p_[i], lo_addr_[i])) {
      std::swap(p, lo_p_[i]);
      std::swap(address, lo_addr_[i]);
    }
  }
}

std::vector<Corner> TimeSharedSpeArray::contents(int width) const {
  std::vector<Corner> out;
  auto emit = [&](std::uint64_t p, std::uint32_t a) { out.push_back(corner_at(p, a, width)); };
  for (std::size_t i = 0; i < hi_p_.size() && hi_full_[i]; ++i) {
    emit(hi_p_[i], hi_addr_[i]);
    if (!lo_full_[i]) break;
    emit(lo_p_[i], lo_addr_[i]);
  }
  if (static_cast<int>(out.size()) > n_points_) out.resize(static_cast<std::size_t>(n_points_));
  return out;
}

}  // namespace uwme
