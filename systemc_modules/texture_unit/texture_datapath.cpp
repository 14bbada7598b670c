// The texture unit's datapath: see texture_datapath.h. Definitions: the header comment of
// reference_model/texture_unit.h (thesis 4.4, eq. 4.19–4.24, fig. 4.10).
#include "systemc_modules/texture_unit/texture_datapath.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>

namespace uwme::rtl {

namespace {

// reflect-101 (OpenCV's BORDER_REFLECT_101) of a coordinate into [0, n): the address
// generator's mapping of a position outside the image onto the patch buffer.
int mirror101(int x, int n) {
  if (n <= 1) return 0;
  while (x < 0 || x >= n) x = x < 0 ? -x : 2 * n - 2 - x;
  return x;
}

// An integer bound equivalent to a real one for int32 positions (±2^40: beyond them all).
constexpr double kFar = 1099511627776.0;
std::int64_t ceil_bound(double v) { return static_cast<std::int64_t>(std::ceil(std::clamp(v, -kFar, kFar))); }
std::int64_t floor_bound(double v) { return static_cast<std::int64_t>(std::floor(std::clamp(v, -kFar, kFar))); }

}  // namespace

TextureDatapath::TextureDatapath(const TextureUnitParams& params, const TextureUnitGeometry& geom, int width,
                                 int height)
    : params_(params), geom_(geom), width_(width), height_(height), coeff_(laws_coefficients(params.mask)),
      side_(2 * geom.f_half + 1) {
  // The window check's bounds: x inside ⇔ lo ≤ x ≤ W−1−lo (reals, texture_outside), for
  // an integer x ⇔ ceil(lo) ≤ x ≤ floor(W−1−lo).
  const double lo = params.corr_half + params.window_margin;
  const double xh = width - 1 - lo, yh = height - 1 - lo;
  never_inside_ = std::isnan(lo) || std::isnan(xh) || std::isnan(yh);
  if (!never_inside_) {
    x_lo_ = y_lo_ = ceil_bound(lo);
    x_hi_ = floor_bound(xh);
    y_hi_ = floor_bound(yh);
  }
  f_.assign(static_cast<std::size_t>(side_) * static_cast<std::size_t>(side_), 0);
  sums_.resize(static_cast<std::size_t>(geom.samples));
  stat_.resize(static_cast<std::size_t>(geom.samples));
}

bool TextureDatapath::outside(std::int32_t px, std::int32_t py) const {
  if (!params_.window_check) return false;
  if (never_inside_) return true;
  return !(px >= x_lo_ && px <= x_hi_ && py >= y_lo_ && py <= y_hi_);
}

// ---- Patch: F, window sums, statistic, sample ------------------------------------------

void TextureDatapath::begin_patch(int patch, cv::Point p) {
  patch_ = patch;
  p_ = p;
  clock_ = 0;
}

void TextureDatapath::patch_clock(const cv::Mat& image) {
  const std::int64_t positions = static_cast<std::int64_t>(side_) * side_;
  const std::int64_t c = clock_++;
  if (c < positions) f_stage(image, static_cast<int>(c));
  else if (c == positions) window_stage();
  else if (c == positions + 1) statistic_stage();
  else if (c == positions + 2) sample_stage();
  else throw std::logic_error("texture datapath: a patch clock past the pipeline");
}

void TextureDatapath::f_stage(const cv::Mat& image, int position) {
  // F at e = (ex, ey), |e| ≤ G: eq. 4.24's mask correlated at reflect(p + e), read from
  // the patch buffer (P(d) = I(reflect(p + d)), |d| ≤ H).
  const int G = geom_.f_half;
  const int ey = position / side_ - G, ex = position % side_ - G;
  const int ry = mirror101(p_.y + ey, height_) - p_.y, rx = mirror101(p_.x + ex, width_) - p_.x;
  std::int64_t acc = 0;
  for (int i = 0; i < 5; ++i) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(mirror101(p_.y + ry + i - 2, height_));
    for (int j = 0; j < 5; ++j)
      acc += std::int64_t{coeff_[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]} *
             row[mirror101(p_.x + rx + j - 2, width_)];
  }
  f_[static_cast<std::size_t>(position)] = acc;
  peaks_.f_abs = std::max(peaks_.f_abs, static_cast<std::uint64_t>(acc < 0 ? -acc : acc));
}

std::int64_t TextureDatapath::f_at(int x, int y) const {
  // The box filter's read of F at image position (x, y): reflected into the image, then
  // the F grid's entry (a reflected position is no farther from p than the window's).
  const int ex = mirror101(x, width_) - p_.x + geom_.f_half, ey = mirror101(y, height_) - p_.y + geom_.f_half;
  if (ex < 0 || ey < 0 || ex >= side_ || ey >= side_) throw std::logic_error("texture datapath: F outside its grid");
  return f_[static_cast<std::size_t>(ey) * static_cast<std::size_t>(side_) + static_cast<std::size_t>(ex)];
}

void TextureDatapath::window_stage() {
  // The w×w window sums of F at every sample position (offsets dy outer, dx inner; the
  // position clamped to the image): ΣF, Σ|F|, Σmax(F, 0), ΣF².
  std::size_t s = 0;
  for (const int dy : geom_.offsets) {
    const int sy = std::clamp(p_.y + dy, 0, height_ - 1);
    for (const int dx : geom_.offsets) {
      const int sx = std::clamp(p_.x + dx, 0, width_ - 1);
      WindowSums w;
      for (int uy = -geom_.g; uy <= geom_.g; ++uy)
        for (int ux = -geom_.g; ux <= geom_.g; ++ux) {
          const std::int64_t x = f_at(sx + ux, sy + uy);
          w.sum += x;
          w.sum_abs += x < 0 ? -x : x;
          w.sum_pos += x > 0 ? x : 0;
          w.sum_sq += x * x;
        }
      sums_[s++] = w;
    }
  }
}

std::uint32_t TextureDatapath::li_root(std::uint64_t radicand, int bits) const {
  // Li's non-restoring root (thesis 6.2.5), `bits` stages: floor(√D) for D < 2^(2·bits).
  if (bits < 1 || bits > 32 || (bits < 32 && (radicand >> (2 * bits)) != 0))
    throw std::logic_error("texture datapath: a radicand above its root's width");
  LiSqrtToken t;
  t.radicand = radicand;
  for (int k = bits - 1; k >= 0; --k) li_sqrt_stage(t, k);
  return t.root;
}

void TextureDatapath::statistic_stage() {
  // The energy of each sample (w² times the host's): AbsMean Σ|F|, PosMean Σmax(F,0),
  // NegMean Σmax(−F,0) = Σmax(F,0) − ΣF, StdDev floor(√(w²·ΣF² − (ΣF)²)) — the radicand
  // is below (w²·|F|max)² = energy_max², so energy_bits root stages hold it.
  const std::int64_t w2 = std::int64_t{params_.energy_window} * params_.energy_window;
  for (std::size_t s = 0; s < sums_.size(); ++s) {
    const WindowSums& w = sums_[s];
    std::uint64_t e = 0;
    switch (params_.statistic) {
      case TextureStatistic::AbsMean: e = static_cast<std::uint64_t>(w.sum_abs); break;
      case TextureStatistic::PosMean: e = static_cast<std::uint64_t>(w.sum_pos); break;
      case TextureStatistic::NegMean: e = static_cast<std::uint64_t>(w.sum_pos - w.sum); break;
      case TextureStatistic::StdDev: {
        const std::int64_t radicand = std::max<std::int64_t>(w2 * w.sum_sq - w.sum * w.sum, 0);  // Cauchy–Schwarz
        e = li_root(static_cast<std::uint64_t>(radicand), geom_.energy_bits);
        break;
      }
    }
    if (e > geom_.energy_max) throw std::logic_error("texture datapath: energy above its width's bound");
    peaks_.energy = std::max(peaks_.energy, e);
    stat_[s] = e;
  }
}

void TextureDatapath::sample_stage() {
  energies_[static_cast<std::size_t>(patch_)] = stat_;
  if (patch_ == 1) correlate();  // the reference energies come out: eq. 4.23's sums
}

// ---- Similarity: the five sums, two roots, the divider ---------------------------------

void TextureDatapath::correlate() {
  // eq. 4.23 (the PPE's form): num = n·Σab − Σa·Σb, Da = n·Σa² − (Σa)², Db = n·Σb² − (Σb)².
  const std::vector<std::uint64_t>& a = energies_[0];
  const std::vector<std::uint64_t>& b = energies_[1];
  i128 sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto x = static_cast<i128>(a[i]), y = static_cast<i128>(b[i]);
    sa += x;
    sb += y;
    saa += x * x;
    sbb += y * y;
    sab += x * y;
  }
  const auto n = static_cast<i128>(a.size());
  num_ = n * sab - sa * sb;
  const i128 da = n * saa - sa * sa, db = n * sbb - sb * sb;
  if (da < 0 || db < 0 || da > static_cast<i128>(UINT64_MAX) || db > static_cast<i128>(UINT64_MAX))
    throw std::logic_error("texture datapath: a variance outside its 64-bit register");
  da_ = static_cast<std::uint64_t>(da);
  db_ = static_cast<std::uint64_t>(db);
  peaks_.variance = std::max({peaks_.variance, da_, db_});
  zero_ = da_ == 0 || db_ == 0;
  root_a_ = LiSqrtToken{};
  root_a_.radicand = da_;
  root_b_ = LiSqrtToken{};
  root_b_.radicand = db_;
  clock_ = 0;  // the similarity phase's clocks from here
}

void TextureDatapath::similarity_clock() {
  const std::int64_t c = clock_++;
  const int rb = geom_.root_bits;
  if (c < rb) {  // √Da, √Db: one result bit each per clock, bit root_bits−1 first
    const int k = rb - 1 - static_cast<int>(c);
    li_sqrt_stage(root_a_, k);
    li_sqrt_stage(root_b_, k);
    if (k == 0) peaks_.root = std::max({peaks_.root, std::uint64_t{root_a_.root}, std::uint64_t{root_b_.root}});
    return;
  }
  const int i = static_cast<int>(c - rb);
  if (i >= kTextureDivideCycles) throw std::logic_error("texture datapath: a similarity clock past the divider");
  if (i == 0) divide_begin();
  divide_bit(kTextureDivideCycles - 1 - i);
  if (i + 1 < kTextureDivideCycles) return;
  // The result register: sign and magnitude, clamped to [−2^16, 2^16]; zero variance: 0.
  const std::uint64_t mag =
      overflow_ ? std::uint64_t{kTextureSimilarityOne} : std::min<std::uint64_t>(quotient_, kTextureSimilarityOne);
  similarity_ = zero_ ? 0 : (negative_ ? -static_cast<std::int32_t>(mag) : static_cast<std::int32_t>(mag));
}

void TextureDatapath::divide_begin() {
  // |num|·2^16 / (√Da·√Db), kTextureDivideCycles quotient bits (|C| < 4·2^16: a floor
  // root is above half the real one); the partial remainder starts with the dividend's
  // bits above them, below the divisor unless the quotient would overflow (saturate).
  negative_ = num_ < 0;
  dividend_ = static_cast<u128>(negative_ ? -num_ : num_) << kTextureSimilarityFractionBits;
  divisor_ = static_cast<u128>(root_a_.root) * static_cast<u128>(root_b_.root);
  rem_ = dividend_ >> kTextureDivideCycles;
  overflow_ = !zero_ && rem_ >= divisor_;
  quotient_ = 0;
}

void TextureDatapath::divide_bit(int bit) {
  // One restoring step: bring down dividend bit `bit`, subtract the divisor if it fits.
  if (zero_ || overflow_) return;
  rem_ = (rem_ << 1) | ((dividend_ >> bit) & 1u);
  if (rem_ >= divisor_) {
    rem_ -= divisor_;
    quotient_ |= std::uint64_t{1} << bit;
  }
}

// ---- Threshold: rank pass, mean, interpolation (fig. 4.10) -----------------------------

void TextureDatapath::begin_threshold(const std::vector<std::int32_t>& set) {
  // t = ε_q·(n−1), lo = t >> 16, hi = min(lo + 1, n − 1), its fraction t & 0xFFFF.
  set_ = set;
  const auto n = static_cast<std::int64_t>(set_.size());
  clock_ = 0;
  rank_ = sum_ = 0;
  s_lo_ = s_hi_ = 0;
  threshold_ = INT32_MIN;
  const std::int64_t t = n > 0 ? std::int64_t{params_.epsilon_q16} * (n - 1) : 0;
  lo_ = t >> kTextureEpsilonFractionBits;
  hi_ = std::min(lo_ + 1, std::max<std::int64_t>(n - 1, 0));
  frac_ = t & ((std::int64_t{1} << kTextureEpsilonFractionBits) - 1);
}

void TextureDatapath::threshold_clock() {
  const auto n = static_cast<std::int64_t>(set_.size());
  const std::int64_t c = clock_++;
  if (c < n * n) rank_clock(c);
  else if (c < n * n + kTextureMeanCycles) mean_clock(static_cast<int>(c - n * n));
  else throw std::logic_error("texture datapath: a threshold clock past the mean");
}

void TextureDatapath::rank_clock(std::int64_t c) {
  // Comparison (i, j): C_j before C_i in ascending order (ties by input order), so C_i's
  // rank after its n comparisons is its index in the sorted set; ΣC on the way.
  const auto n = static_cast<std::int64_t>(set_.size());
  const std::int64_t i = c / n, j = c % n;
  const std::int32_t si = set_[static_cast<std::size_t>(i)], sj = set_[static_cast<std::size_t>(j)];
  if (j == 0) {
    rank_ = 0;
    sum_ += si;
  }
  if (sj < si || (sj == si && j < i)) ++rank_;
  if (j == n - 1) {
    if (rank_ == lo_) s_lo_ = si;
    if (rank_ == hi_) s_hi_ = si;
  }
}

void TextureDatapath::mean_clock(int m) {
  // floor(ΣC / n): a sign-magnitude restoring divider, kTextureMeanCycles quotient bits
  // (|ΣC| ≤ n·2^16, so the quotient fits), one per clock; at the last the threshold.
  const auto n = static_cast<std::uint64_t>(set_.size());
  if (n == 0) return;  // the empty set: INT32_MIN
  if (m == 0) {
    dividend_ = static_cast<u128>(sum_ < 0 ? -sum_ : sum_);
    mean_rem_ = static_cast<std::uint64_t>(dividend_ >> kTextureMeanCycles);
    mean_q_ = 0;
    if (mean_rem_ >= n) throw std::logic_error("texture datapath: the mean's quotient above its width");
  }
  const int bit = kTextureMeanCycles - 1 - m;
  mean_rem_ = (mean_rem_ << 1) | static_cast<std::uint64_t>((dividend_ >> bit) & 1u);
  if (mean_rem_ >= n) {
    mean_rem_ -= n;
    mean_q_ |= std::uint64_t{1} << bit;
  }
  if (m + 1 < kTextureMeanCycles) return;
  const auto q = static_cast<std::int64_t>(mean_q_);
  const std::int64_t mean = sum_ < 0 ? -q - (mean_rem_ != 0 ? 1 : 0) : q;  // floor
  const std::int64_t interp =
      s_lo_ + ((frac_ * (std::int64_t{s_hi_} - s_lo_)) >> kTextureEpsilonFractionBits);
  threshold_ = static_cast<std::int32_t>((mean + interp) >> 1);
}

}  // namespace uwme::rtl
