// Position-based random numbers and gradient noise for the procedural seabed (internal).
//
// Everything here is a pure function of integer seeds and world coordinates, so the
// seabed at a given world point does not depend on how large a region is generated.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace uwme::stimuli::detail {

// SplitMix64 finaliser: a good 64-bit mixing function.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

inline std::uint64_t hash_combine(std::uint64_t h, std::uint64_t v) {
  return mix64(h ^ (v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2)));
}

// Seed of a named sub-stream, e.g. stream_seed(seed, 'r', cell_x, cell_y).
inline std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t tag, std::int64_t a = 0,
                                 std::int64_t b = 0) {
  std::uint64_t h = mix64(seed ^ 0x5eedULL);
  h = hash_combine(h, tag);
  h = hash_combine(h, static_cast<std::uint64_t>(a));
  h = hash_combine(h, static_cast<std::uint64_t>(b));
  return h;
}

// A small deterministic generator (SplitMix64 sequence).
class HashRandom {
 public:
  explicit HashRandom(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    state_ += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  // Standard normal (Box-Muller, one value per call).
  double normal() {
    double u1 = uniform();
    const double u2 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::uint64_t state_;
};

// 2-D gradient (Perlin) noise with a seeded permutation, period 1024 lattice cells.
// Values lie roughly in [-1, 1], mean 0.
class GradientNoise {
 public:
  explicit GradientNoise(std::uint64_t seed);
  double operator()(double x, double y) const;

 private:
  static constexpr int kSize = 1024;
  std::array<std::uint16_t, 2 * kSize> perm_{};
  std::array<float, kSize> gx_{}, gy_{};
};

// Fractal sum of octaves of gradient noise. Each octave is rotated and offset so the
// lattice does not show. base_period: spatial period of the first octave (pixels).
// Output: mean 0, standard deviation about 1, |value| rarely above 3.5.
class Fbm {
 public:
  Fbm(std::uint64_t seed, double base_period, int octaves, double gain = 0.5,
      double lacunarity = 2.0);
  double operator()(double x, double y) const;

 private:
  struct Octave {
    double freq, amp, c, s, ox, oy;
  };
  GradientNoise noise_;
  std::array<Octave, 8> oct_{};
  int n_ = 0;
  double norm_ = 1.0;
};

inline double smoothstep(double e0, double e1, double x) {
  double t = (x - e0) / (e1 - e0);
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return t * t * (3 - 2 * t);
}

inline double clamp01(double x) { return x < 0 ? 0 : (x > 1 ? 1 : x); }

}  // namespace uwme::stimuli::detail
