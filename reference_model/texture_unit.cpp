#include "reference_model/texture_unit.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>
#include <string>

#include "reference_model/bit_widths.h"
#include "reference_model/isqrt.h"

namespace uwme {

namespace {

__extension__ typedef __int128 i128;  // the model's 128-bit sums (widths checked)
__extension__ typedef unsigned __int128 u128;

constexpr TextureKernel kKernels[] = {laws_coefficients(LawsMask::L3L3), laws_coefficients(LawsMask::E3E3),
                                     laws_coefficients(LawsMask::L5S5), laws_coefficients(LawsMask::E5S5),
                                     laws_coefficients(LawsMask::E5L5)};

std::vector<int> sample_offsets(int m, int s) {
  const int h = (m - 1) / 2;
  if (s == 0) return {-h, 0, h};
  std::vector<int> off;
  for (int d = -h; d <= h; d += s) off.push_back(d);
  return off;
}

void check(const TextureUnitParams& p) {
  if (p.neighbourhood < 1 || p.neighbourhood % 2 == 0)
    throw std::invalid_argument("texture unit: neighbourhood must be odd and >= 1");
  if (p.energy_window < 1 || p.energy_window % 2 == 0)
    throw std::invalid_argument("texture unit: energy_window must be odd and >= 1");
  if (p.subsample < 0) throw std::invalid_argument("texture unit: subsample must be >= 0");
  if (p.epsilon_q16 < 0 || p.epsilon_q16 > (1 << kTextureEpsilonFractionBits))
    throw std::invalid_argument("texture unit: epsilon out of [0, 1]");
}

// floor(a / b) for b > 0.
std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

// The patch of `image` around p: P(dx, dy) = I(reflect(p + d)), |d| ≤ H.
class Patch {
 public:
  Patch(const cv::Mat& image, cv::Point p, int half) : p_(p), half_(half), side_(2 * half + 1) {
    px_.resize(static_cast<std::size_t>(side_) * static_cast<std::size_t>(side_));
    for (int dy = -half; dy <= half; ++dy) {
      const unsigned char* row = image.ptr<unsigned char>(reflect101(p.y + dy, image.rows));
      for (int dx = -half; dx <= half; ++dx)
        px_[index(dx, dy)] = row[reflect101(p.x + dx, image.cols)];
    }
  }
  int at(int dx, int dy) const { return px_[index(dx, dy)]; }

 private:
  std::size_t index(int dx, int dy) const {
    return static_cast<std::size_t>(dy + half_) * static_cast<std::size_t>(side_) + static_cast<std::size_t>(dx + half_);
  }
  cv::Point p_;
  int half_, side_;
  std::vector<unsigned char> px_;
};

}  // namespace

int reflect101(int x, int n) {
  if (n <= 1) return 0;
  while (x < 0 || x >= n) x = x < 0 ? -x : 2 * n - 2 - x;
  return x;
}

const TextureKernel& texture_kernel(TextureMask mask) {
  const auto i = static_cast<std::size_t>(mask);
  if (i >= std::size(kKernels)) throw std::invalid_argument("texture unit: unknown mask");
  return kKernels[i];
}

int texture_kernel_gain(TextureMask mask) {
  int g = 0;
  for (const auto& row : texture_kernel(mask))
    for (const int c : row) g += std::abs(c);
  return g;
}

TextureUnitGeometry texture_unit_geometry(const TextureUnitParams& p) {
  check(p);
  TextureUnitGeometry g;
  g.h = (p.neighbourhood - 1) / 2;
  g.g = (p.energy_window - 1) / 2;
  g.patch_half = g.h + g.g + 2;
  g.f_half = g.h + g.g;
  g.offsets = sample_offsets(p.neighbourhood, p.subsample);
  const auto per_axis = static_cast<std::uint64_t>(g.offsets.size());
  g.samples = static_cast<int>(per_axis * per_axis);
  const auto w2 = static_cast<std::uint64_t>(p.energy_window) * static_cast<std::uint64_t>(p.energy_window);
  const auto n = static_cast<std::uint64_t>(g.samples);
  g.f_max = static_cast<std::uint64_t>(texture_kernel_gain(p.mask)) * 255u;
  g.energy_max = w2 * g.f_max;
  g.f_bits = widths::bits_for(g.f_max) + 1;
  g.energy_bits = widths::bits_for(g.energy_max);
  // Σa² and n·Σa² in 128 bits: the datapath keeps them only if they fit 64.
  const u128 e = g.energy_max, sq = e * e * n, var = sq * n;
  auto bits128 = [](u128 v) {
    int b = 1;
    while (b < 128 && (v >> b) != 0) ++b;
    return b;
  };
  g.sum_bits = widths::bits_for(g.energy_max * n);
  g.square_sum_bits = bits128(sq);
  g.variance_bits = bits128(var);
  g.root_bits = (g.variance_bits + 1) / 2;
  // The StdDev radicand w²·ΣF² is below w⁴·|F|max², far below the variance's bound.
  g.fits_64_bits = g.variance_bits <= 64;
  return g;
}

TextureUnitGeometry buildable_texture_unit_geometry(const TextureUnitParams& p, int width, int height) {
  TextureUnitGeometry g = texture_unit_geometry(p);  // throws for an invalid configuration
  if (!g.fits_64_bits)
    throw std::invalid_argument("texture unit: the configuration needs " + std::to_string(g.variance_bits) +
                                "-bit variances, above the datapath's 64 bits (smaller m, w, a denser s or a "
                                "weaker mask)");
  if (width < g.patch_half + 1 || height < g.patch_half + 1)
    throw std::invalid_argument("texture unit: image smaller than the patch's half size + 1");
  return g;
}

std::vector<std::uint64_t> texture_energies_at(const cv::Mat& image, cv::Point p, const TextureUnitParams& params) {
  CV_Assert(image.type() == CV_8UC1 && !image.empty());
  const TextureUnitGeometry g = texture_unit_geometry(params);
  const Patch patch(image, p, g.patch_half);
  const TextureKernel& k = texture_kernel(params.mask);
  // F at every position e (|e| ≤ G) around p: the response at reflect(p + e), from the
  // patch (a reflected position is no farther from p than e).
  const int side = 2 * g.f_half + 1;
  std::vector<std::int64_t> f(static_cast<std::size_t>(side) * static_cast<std::size_t>(side));
  for (int ey = -g.f_half; ey <= g.f_half; ++ey) {
    const int ry = reflect101(p.y + ey, image.rows) - p.y;
    for (int ex = -g.f_half; ex <= g.f_half; ++ex) {
      const int rx = reflect101(p.x + ex, image.cols) - p.x;
      std::int64_t acc = 0;
      for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) acc += k[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] * patch.at(rx + j - 2, ry + i - 2);
      f[static_cast<std::size_t>(ey + g.f_half) * static_cast<std::size_t>(side) + static_cast<std::size_t>(ex + g.f_half)] = acc;
    }
  }
  auto f_at = [&](int x, int y) {  // F at image position (x, y), reflected into the image
    const int ex = reflect101(x, image.cols) - p.x, ey = reflect101(y, image.rows) - p.y;
    return f[static_cast<std::size_t>(ey + g.f_half) * static_cast<std::size_t>(side) + static_cast<std::size_t>(ex + g.f_half)];
  };
  const std::int64_t w2 = std::int64_t{params.energy_window} * params.energy_window;
  std::vector<std::uint64_t> v;
  v.reserve(static_cast<std::size_t>(g.samples));
  for (const int dy : g.offsets) {
    const int sy = std::clamp(p.y + dy, 0, image.rows - 1);
    for (const int dx : g.offsets) {
      const int sx = std::clamp(p.x + dx, 0, image.cols - 1);
      std::int64_t sum = 0, sum_abs = 0, sum_pos = 0, sum_sq = 0;
      for (int uy = -g.g; uy <= g.g; ++uy)
        for (int ux = -g.g; ux <= g.g; ++ux) {
          const std::int64_t x = f_at(sx + ux, sy + uy);
          sum += x;
          sum_abs += x < 0 ? -x : x;
          sum_pos += x > 0 ? x : 0;
          sum_sq += x * x;
        }
      std::uint64_t e = 0;
      switch (params.statistic) {
        case TextureStatistic::AbsMean: e = static_cast<std::uint64_t>(sum_abs); break;
        case TextureStatistic::PosMean: e = static_cast<std::uint64_t>(sum_pos); break;
        case TextureStatistic::NegMean: e = static_cast<std::uint64_t>(sum_pos - sum); break;  // Σmax(−F, 0)
        case TextureStatistic::StdDev: {
          const std::int64_t radicand = w2 * sum_sq - sum * sum;  // ≥ 0 (Cauchy–Schwarz)
          e = isqrt_floor(static_cast<std::uint64_t>(std::max<std::int64_t>(radicand, 0)));
          break;
        }
      }
      if (e > g.energy_max) throw std::logic_error("texture unit: energy above its width's bound");
      v.push_back(e);
    }
  }
  return v;
}

std::int32_t texture_similarity(const std::vector<std::uint64_t>& a, const std::vector<std::uint64_t>& b,
                                bool* zero_variance) {
  if (a.size() != b.size() || a.empty()) throw std::invalid_argument("texture unit: vectors of different sizes");
  const auto n = static_cast<i128>(a.size());
  i128 sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto x = static_cast<i128>(a[i]), y = static_cast<i128>(b[i]);
    sa += x;
    sb += y;
    saa += x * x;
    sbb += y * y;
    sab += x * y;
  }
  const i128 num = n * sab - sa * sb;
  const i128 da = n * saa - sa * sa, db = n * sbb - sb * sb;
  if (da > static_cast<i128>(UINT64_MAX) || db > static_cast<i128>(UINT64_MAX))
    throw std::logic_error("texture unit: variance above 64 bits (the configuration exceeds the datapath)");
  const bool zero = da == 0 || db == 0;
  if (zero_variance) *zero_variance = zero;
  if (zero) return 0;
  const auto qa = static_cast<i128>(isqrt_floor(static_cast<std::uint64_t>(da)));
  const auto qb = static_cast<i128>(isqrt_floor(static_cast<std::uint64_t>(db)));
  const i128 c = (num * kTextureSimilarityOne) / (qa * qb);  // truncated toward zero
  return static_cast<std::int32_t>(std::clamp<i128>(c, -kTextureSimilarityOne, kTextureSimilarityOne));
}

std::int32_t texture_threshold(std::vector<std::int32_t> set, std::int32_t epsilon_q16) {
  if (set.empty()) return INT32_MIN;
  std::sort(set.begin(), set.end());
  const auto n = static_cast<std::int64_t>(set.size());
  std::int64_t sum = 0;
  for (const std::int32_t c : set) sum += c;
  const std::int64_t mean = floor_div(sum, n);
  const std::int64_t t = std::int64_t{epsilon_q16} * (n - 1);
  const std::int64_t lo = t >> kTextureEpsilonFractionBits;
  const std::int64_t hi = std::min(lo + 1, n - 1);
  const std::int64_t frac = t & ((std::int64_t{1} << kTextureEpsilonFractionBits) - 1);
  const std::int64_t q = set[static_cast<std::size_t>(lo)] +
                         ((frac * (set[static_cast<std::size_t>(hi)] - set[static_cast<std::size_t>(lo)])) >>
                          kTextureEpsilonFractionBits);
  return static_cast<std::int32_t>((mean + q) >> 1);
}

bool texture_outside(cv::Point predicted, int width, int height, const TextureUnitParams& params) {
  if (!params.window_check) return false;
  const double lo = params.corr_half + params.window_margin;
  const double x = predicted.x, y = predicted.y;
  return !(x >= lo && x <= width - 1 - lo && y >= lo && y <= height - 1 - lo);
}

TextureUnitFrame run_texture_unit(const cv::Mat& current, const cv::Mat& reference,
                                  const std::vector<TextureUnitInput>& pairs, const TextureUnitParams& params) {
  TextureUnitFrame out;
  out.pairs.resize(pairs.size());
  std::vector<std::int32_t> set;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const TextureUnitInput& in = pairs[i];
    TexturePairResult& r = out.pairs[i];
    r.outside = texture_outside(in.predicted, reference.cols, reference.rows, params);
    if (r.outside) continue;
    const auto a = texture_energies_at(current, {in.cx, in.cy}, params);
    const auto b = texture_energies_at(reference, {in.rx, in.ry}, params);
    r.similarity = texture_similarity(a, b, &r.zero_variance);
    set.push_back(r.similarity);
  }
  out.in_set = static_cast<int>(set.size());
  out.threshold = texture_threshold(set, params.epsilon_q16);
  for (TexturePairResult& r : out.pairs) r.kept = !r.outside && r.similarity >= out.threshold;
  return out;
}

std::int64_t texture_patch_cycles(const TextureUnitGeometry& g) {
  const std::int64_t side = 2 * g.f_half + 1;
  return side * side + kTextureFillCycles;
}

std::int64_t texture_pair_cycles(const TextureUnitGeometry& g) {
  return 2 * texture_patch_cycles(g) + g.root_bits + kTextureDivideCycles;
}

std::int64_t texture_frame_cycles(const TextureUnitGeometry& g, int pairs, int in_set) {
  return std::int64_t{in_set} * texture_pair_cycles(g) + std::int64_t{in_set} * in_set + kTextureMeanCycles + pairs;
}

std::int64_t texture_first_fetch_cycles(std::int64_t words) { return words + kTextureFirstFetchOverheadCycles; }

TextureStageClocks texture_stage_clocks(const TextureUnitGeometry& g, const std::vector<TextureUnitInput>& in,
                                        const TextureUnitFrame& out, int width, int height) {
  if (out.pairs.size() != in.size())
    throw std::invalid_argument("texture_stage_clocks: " + std::to_string(out.pairs.size()) + " results for " +
                                std::to_string(in.size()) + " pairs");
  TextureStageClocks c;
  const auto pairs = static_cast<int>(in.size());
  int in_set = 0, first = -1;
  for (int i = 0; i < pairs; ++i) {
    if (out.pairs[static_cast<std::size_t>(i)].outside) continue;
    if (first < 0) first = i;
    ++in_set;
  }
  c.compute = texture_frame_cycles(g, pairs, in_set);
  if (pairs == 0) {
    c.other = kTextureEmptyMarkerCycles;
  } else if (first < 0) {
    c.other = pairs;  // every transfer before the threshold, nothing fetched
  } else {
    const TextureUnitInput& p = in[static_cast<std::size_t>(first)];
    c.other = first + 1;
    c.first_fetch = texture_first_fetch_cycles(texture_patch_words({p.cx, p.cy}, width, height, g.patch_half));
  }
  return c;
}

std::int64_t texture_patch_words(cv::Point p, int width, int height, int patch_half) {
  // Pixel (x, y) is byte y·W + x of the memory (eq. 6.11), four to a word: with W not a
  // multiple of 4 a row's first and last pixels fall in words of their own offsets.
  const int y0 = std::max(0, p.y - patch_half), y1 = std::min(height - 1, p.y + patch_half);
  const int x0 = std::max(0, p.x - patch_half), x1 = std::min(width - 1, p.x + patch_half);
  std::int64_t words = 0;
  for (std::int64_t y = y0; y <= y1; ++y) words += (y * width + x1) / 4 - (y * width + x0) / 4 + 1;
  return words;
}

}  // namespace uwme
