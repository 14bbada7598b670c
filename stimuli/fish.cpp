#include "stimuli/fish.h"

#include <algorithm>
#include <cmath>

#include "stimuli/noise.h"

namespace uwme::stimuli::detail {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr std::uint64_t kTagFish = 0x66697368ULL;
}  // namespace

std::vector<Fish> make_fish(const SequenceParams& p) {
  std::vector<Fish> out;
  const double W = p.width, H = p.height;
  const double size = std::clamp(std::min(W, H) / 288.0, 0.45, 2.5);
  for (int i = 0; i < p.moving_objects; ++i) {
    HashRandom rng(stream_seed(p.seed, kTagFish, i));
    Fish f;
    f.length = rng.uniform(28.0, 46.0) * size;
    f.width = f.length * rng.uniform(0.22, 0.3);
    // Dark fish (even i) and pale, silvery fish (odd i): both contrast with a mid-grey
    // seabed, and a sequence with two fish has one of each.
    const double u = rng.uniform();
    f.tone = (i % 2 == 0) ? 0.12 + 0.12 * u : 0.72 + 0.14 * u;
    f.stripe_amp = rng.uniform(0.015, 0.045);
    f.stripe_period = f.length * rng.uniform(0.18, 0.3);
    f.cx = W * (0.5 + rng.uniform(-0.08, 0.08));
    f.cy = H * (0.5 + rng.uniform(-0.08, 0.08));
    f.ax = W * rng.uniform(0.18, 0.3);
    f.ay = H * rng.uniform(0.18, 0.3);
    const double speed = rng.uniform(2.5, 4.5) * size;  // px / frame at the fastest
    f.wx = speed / f.ax * rng.uniform(0.6, 1.0);
    f.wy = speed / f.ay * rng.uniform(0.6, 1.0);
    if (rng.uniform() < 0.5) f.wx = -f.wx;
    f.phx = rng.uniform(0.0, 2.0 * kPi);
    f.phy = rng.uniform(0.0, 2.0 * kPi);
    f.tail_rate = rng.uniform(0.7, 1.2);
    f.tail_phase = rng.uniform(0.0, 2.0 * kPi);
    f.tex_x = rng.uniform(0.0, 500.0);
    f.tex_y = rng.uniform(0.0, 500.0);
    out.push_back(f);
  }
  return out;
}

cv::Point2d fish_position(const Fish& f, double k) {
  return {f.cx + f.ax * std::sin(f.wx * k + f.phx), f.cy + f.ay * std::sin(f.wy * k + f.phy)};
}

double fish_heading(const Fish& f, double k) {
  const double vx = f.ax * f.wx * std::cos(f.wx * k + f.phx);
  const double vy = f.ay * f.wy * std::cos(f.wy * k + f.phy);
  return std::atan2(vy, vx);
}

void draw_fish(const Fish& f, int k, const Fbm& skin, cv::Mat& radiance, cv::Mat& mask) {
  const cv::Point2d c = fish_position(f, k);
  const double head = fish_heading(f, k);
  const double ch = std::cos(head), sh = std::sin(head);
  const double L = f.length, hw0 = 0.5 * f.width;
  const double beat = f.tail_phase + f.tail_rate * k;
  const double reach = 0.8 * L + 2.0;
  const int x0 = std::max(0, static_cast<int>(std::floor(c.x - reach)));
  const int x1 = std::min(radiance.cols - 1, static_cast<int>(std::ceil(c.x + reach)));
  const int y0 = std::max(0, static_cast<int>(std::floor(c.y - reach)));
  const int y1 = std::min(radiance.rows - 1, static_cast<int>(std::ceil(c.y + reach)));
  const double eye_u = 0.34 * L;
  for (int y = y0; y <= y1; ++y) {
    float* rp = radiance.ptr<float>(y);
    std::uint8_t* mp = mask.ptr<std::uint8_t>(y);
    for (int x = x0; x <= x1; ++x) {
      const double dx = x - c.x, dy = y - c.y;
      const double u = dx * ch + dy * sh;    // along the body, head at +u
      const double v = -dx * sh + dy * ch;   // across
      // The body bends more towards the tail as it beats.
      const double s = std::max(0.0, (0.25 * L - u) / L);
      const double vb = v - 0.09 * L * s * s * std::sin(beat - 2.5 * s);
      const double av = std::abs(vb);
      // Body: a spindle, fuller towards the head.
      const double t = u / (0.5 * L);
      double hw = 0.0;
      if (std::abs(t) < 1.0) hw = hw0 * std::sqrt(1.0 - t * t) * (1.0 + 0.15 * t);
      double cover = std::clamp(hw - av + 0.5, 0.0, 1.0);
      if (hw <= 0.0) cover = 0.0;
      // Tail fin: a forked fan behind the peduncle.
      const double e = (-0.42 * L - u) / (0.26 * L);
      if (e > -0.1 && e < 1.1) {
        const double tw = 0.05 * L + 0.3 * L * std::max(0.0, e);
        double ct = std::clamp(tw - av + 0.5, 0.0, 1.0) *
                    std::clamp((1.0 - e) * 0.26 * L + 0.5, 0.0, 1.0);
        if (e > 0.55) ct *= std::clamp(av - 0.3 * L * (e - 0.55) + 0.5, 0.0, 1.0);  // fork
        cover = std::max(cover, 0.85 * ct);
      }
      if (cover <= 0.0) continue;
      // Skin: base tone, darker back (seen from above), bars, texture, eyes.
      double tone = f.tone;
      if (hw > 0) tone *= 1.0 - 0.22 * std::max(0.0, 1.0 - av / hw);
      tone += f.stripe_amp * std::sin(2.0 * kPi * u / f.stripe_period);
      tone += 0.05 * skin(u / 2.5 + f.tex_x, vb / 2.5 + f.tex_y);
      const double eye_v = 0.55 * hw0;
      const double de = std::min(std::hypot(u - eye_u, vb - eye_v), std::hypot(u - eye_u, vb + eye_v));
      tone += (0.04 - tone) * std::clamp(0.045 * L - de + 0.5, 0.0, 1.0);
      tone = std::clamp(tone, 0.02, 1.0);
      rp[x] = static_cast<float>(rp[x] + (tone - rp[x]) * cover);
      if (cover >= 0.5) mp[x] = 255;
    }
  }
}

}  // namespace uwme::stimuli::detail
