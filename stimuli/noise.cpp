#include "stimuli/noise.h"

namespace uwme::stimuli::detail {

GradientNoise::GradientNoise(std::uint64_t seed) {
  HashRandom rng(mix64(seed ^ 0x6e6f697365ULL));
  std::array<std::uint16_t, kSize> p{};
  for (int i = 0; i < kSize; ++i) p[i] = static_cast<std::uint16_t>(i);
  for (int i = kSize - 1; i > 0; --i) {  // Fisher-Yates
    const int j = static_cast<int>(rng.next() % static_cast<std::uint64_t>(i + 1));
    std::swap(p[i], p[j]);
  }
  for (int i = 0; i < 2 * kSize; ++i) perm_[i] = p[i % kSize];
  for (int i = 0; i < kSize; ++i) {
    const double a = rng.uniform(0.0, 6.283185307179586);
    gx_[i] = static_cast<float>(std::cos(a));
    gy_[i] = static_cast<float>(std::sin(a));
  }
}

double GradientNoise::operator()(double x, double y) const {
  const double fx = std::floor(x), fy = std::floor(y);
  const int ix = static_cast<int>(fx) & (kSize - 1);
  const int iy = static_cast<int>(fy) & (kSize - 1);
  const double dx = x - fx, dy = y - fy;
  const int ix1 = (ix + 1) & (kSize - 1), iy1 = (iy + 1) & (kSize - 1);
  const int a = perm_[ix], b = perm_[ix1];
  const int g00 = perm_[a + iy], g01 = perm_[a + iy1];
  const int g10 = perm_[b + iy], g11 = perm_[b + iy1];
  const double n00 = gx_[g00] * dx + gy_[g00] * dy;
  const double n10 = gx_[g10] * (dx - 1) + gy_[g10] * dy;
  const double n01 = gx_[g01] * dx + gy_[g01] * (dy - 1);
  const double n11 = gx_[g11] * (dx - 1) + gy_[g11] * (dy - 1);
  // Quintic fade.
  const double u = dx * dx * dx * (dx * (dx * 6 - 15) + 10);
  const double v = dy * dy * dy * (dy * (dy * 6 - 15) + 10);
  const double nx0 = n00 + u * (n10 - n00);
  const double nx1 = n01 + u * (n11 - n01);
  return 1.4142135623730951 * (nx0 + v * (nx1 - nx0));
}

Fbm::Fbm(std::uint64_t seed, double base_period, int octaves, double gain, double lacunarity)
    : noise_(seed) {
  HashRandom rng(mix64(seed ^ 0x66626dULL));
  n_ = octaves < 1 ? 1 : (octaves > 8 ? 8 : octaves);
  double freq = 1.0 / base_period, amp = 1.0, sum = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double a = rng.uniform(0.0, 6.283185307179586);
    oct_[i] = Octave{freq, amp, std::cos(a), std::sin(a), rng.uniform(0.0, 512.0),
                     rng.uniform(0.0, 512.0)};
    sum += amp * amp;
    freq *= lacunarity;
    amp *= gain;
  }
  norm_ = 3.27 / std::sqrt(sum);  // standard deviation ~1 whatever the octaves
}

double Fbm::operator()(double x, double y) const {
  double v = 0.0;
  for (int i = 0; i < n_; ++i) {
    const Octave& o = oct_[i];
    const double u = (o.c * x - o.s * y) * o.freq + o.ox;
    const double w = (o.s * x + o.c * y) * o.freq + o.oy;
    v += o.amp * noise_(u, w);
  }
  return v * norm_;
}

}  // namespace uwme::stimuli::detail
