// Procedural seabed: a height field and an albedo map built from sand (grain, patches,
// ripples), turf algae, rocks and gravel, shaded by a directional ambient light with cast
// shadows, then seagrass blades laid on top. Every ingredient is a function of absolute
// world coordinates and of hashed per-cell random numbers, so a region's content does
// not depend on the region's size or origin.
#include "stimuli/seabed.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "stimuli/noise.h"

namespace uwme::stimuli::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Tags of the random sub-streams.
enum Tag : std::uint64_t {
  kTagGrain = 1, kTagPatch, kTagWarp, kTagAmp, kTagMicro, kTagTurfMask, kTagTurfTex,
  kTagRock, kTagRockBoundary, kTagRockBump, kTagRockTex, kTagRockSpeck, kTagGravel,
  kTagGrass, kTagGrassTone, kTagGlobal
};

// x such that P(N(0,1) > x) = p, by bisection on erfc (only used once per render).
double upper_quantile(double p) {
  p = std::clamp(p, 1e-6, 1.0 - 1e-6);
  double lo = -8, hi = 8;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double tail = 0.5 * std::erfc(mid / std::sqrt(2.0));
    (tail > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Region {
  int x0, y0, w, h;  // world coordinates of pixel (0,0), size
};

// Cells of size `cell` whose features (radius up to `reach`) may touch the region.
template <typename F>
void for_each_cell(const Region& r, double cell, double reach, F&& f) {
  const auto c0x = static_cast<std::int64_t>(std::floor((r.x0 - reach) / cell));
  const auto c1x = static_cast<std::int64_t>(std::floor((r.x0 + r.w + reach) / cell));
  const auto c0y = static_cast<std::int64_t>(std::floor((r.y0 - reach) / cell));
  const auto c1y = static_cast<std::int64_t>(std::floor((r.y0 + r.h + reach) / cell));
  for (std::int64_t cy = c0y; cy <= c1y; ++cy)
    for (std::int64_t cx = c0x; cx <= c1x; ++cx) f(cx, cy);
}

// A dome-shaped stone, composited into height and albedo where it rises above them.
struct Stone {
  double cx, cy, a, b, c, s;  // centre, semi-axes, orientation cos/sin
  double height;              // peak height (px)
  double albedo;
  double boundary;            // amplitude of the outline's irregularity (0: ellipse)
  double bx, by;              // offset into the boundary noise
  double bump;                // amplitude of surface bumps
};

struct StoneNoise {
  const Fbm* boundary;
  const Fbm* bump;
  const Fbm* tex;
  const Fbm* speck;
  double tex_amp;
};

void composite_stone(const Stone& st, const StoneNoise& nz, const Region& r, cv::Mat& height,
                     cv::Mat& albedo) {
  const double reach = std::max(st.a, st.b) * (1.0 + 2.5 * st.boundary) + 2.0;
  const int jx0 = std::max(0, static_cast<int>(std::floor(st.cx - reach)) - r.x0);
  const int jx1 = std::min(r.w - 1, static_cast<int>(std::ceil(st.cx + reach)) - r.x0);
  const int iy0 = std::max(0, static_cast<int>(std::floor(st.cy - reach)) - r.y0);
  const int iy1 = std::min(r.h - 1, static_cast<int>(std::ceil(st.cy + reach)) - r.y0);
  const double rad = std::max(st.a, st.b);
  for (int i = iy0; i <= iy1; ++i) {
    float* hp = height.ptr<float>(i);
    float* ap = albedo.ptr<float>(i);
    const double wy = r.y0 + i;
    for (int j = jx0; j <= jx1; ++j) {
      const double wx = r.x0 + j;
      const double dx = wx - st.cx, dy = wy - st.cy;
      const double u = dx * st.c + dy * st.s, v = -dx * st.s + dy * st.c;
      const double q = std::sqrt((u / st.a) * (u / st.a) + (v / st.b) * (v / st.b));
      if (q > 1.0 + 2.5 * st.boundary + 2.0 / rad) continue;
      double rr = q;
      if (st.boundary > 0) {
        const double bn = (*nz.boundary)(dx / (1.1 * rad) + st.bx, dy / (1.1 * rad) + st.by);
        rr = q / std::max(0.5, 1.0 + st.boundary * bn);
      }
      // Soft outline over about one pixel so the albedo edge is anti-aliased.
      const double edge = (1.0 - rr) * rad;  // ~distance inside the outline, px
      if (edge <= -1.0) continue;
      const double core = std::max(0.0, 1.0 - rr * rr);
      double h = st.height * std::pow(core, 0.55) - 0.12 * st.height;  // partly buried
      if (st.bump > 0)  // bumps scaled to the stone: a boulder, not a sponge
        h += st.bump * (*nz.bump)(dx / (0.5 * rad) + st.by, dy / (0.5 * rad) + st.bx) *
             std::min(1.0, 3.0 * core);
      const double cover = clamp01(0.5 + edge) * clamp01((h - hp[j]) * 1.5 + 0.5);
      if (cover <= 0.0) continue;
      double al = st.albedo;
      if (nz.tex_amp > 0) {
        al += nz.tex_amp * (*nz.tex)(wx, wy);
        const double sp = (*nz.speck)(wx, wy);
        if (sp > 1.5) al += 0.15 * (sp - 1.5);       // encrusting organisms
        al -= 0.10 * smoothstep(0.65, 1.0, rr);      // weathered rim
      }
      ap[j] = static_cast<float>(ap[j] + (al - ap[j]) * cover);
      if (h > hp[j]) hp[j] = static_cast<float>(hp[j] + (h - hp[j]) * cover);
    }
  }
}

}  // namespace

SceneStyle scene_style(const std::string& scene) {
  SceneStyle s;  // "mixed"
  if (scene == "mixed" || scene == "turbid") return s;
  if (scene == "rocks") {
    s.sand_albedo = 0.46;
    s.ripple_amp = 0.4;
    s.rock_cell = 44.0;
    s.rock_prob = 0.75;
    s.rock_rmin = 8.0;
    s.rock_rmax = 34.0;
    s.gravel_prob = 0.45;
    s.grass_prob = 0.06;
    s.turf = 0.10;
    return s;
  }
  if (scene == "sand") {
    s.sand_albedo = 0.56;
    s.sand_grain = 0.06;
    s.ripple_amp = 2.4;
    s.ripple_wavelength = 22.0;
    s.rock_cell = 120.0;
    s.rock_prob = 0.12;
    s.rock_rmax = 18.0;
    s.gravel_prob = 0.20;
    s.grass_prob = 0.0;
    s.turf = 0.0;
    return s;
  }
  if (scene == "algae") {
    s.sand_albedo = 0.52;
    s.ripple_amp = 0.5;
    s.rock_cell = 90.0;
    s.rock_prob = 0.25;
    s.gravel_prob = 0.15;
    s.grass_cell = 70.0;
    s.grass_prob = 0.8;
    s.grass_blades = 80.0;
    s.turf = 0.30;
    return s;
  }
  throw std::invalid_argument("unknown scene '" + scene + "'");
}

cv::Mat render_seabed(const SceneStyle& st, std::uint64_t seed, int x0, int y0, int width,
                      int height) {
  const int M = kSeabedMargin;
  const Region r{x0 - M, y0 - M, width + 2 * M, height + 2 * M};

  const Fbm grain(stream_seed(seed, kTagGrain), 7.0, 3);
  const Fbm patch(stream_seed(seed, kTagPatch), 150.0, 2);
  const Fbm warp(stream_seed(seed, kTagWarp), 230.0, 2);
  const Fbm ampmod(stream_seed(seed, kTagAmp), 160.0, 2);
  const Fbm micro(stream_seed(seed, kTagMicro), 4.0, 2);
  const Fbm turf_mask(stream_seed(seed, kTagTurfMask), 110.0, 3);
  const Fbm turf_tex(stream_seed(seed, kTagTurfTex), 6.0, 3);
  const Fbm rock_boundary(stream_seed(seed, kTagRockBoundary), 1.0, 2);
  const Fbm rock_bump(stream_seed(seed, kTagRockBump), 1.0, 3);
  const Fbm rock_tex(stream_seed(seed, kTagRockTex), 7.0, 4);
  const Fbm rock_speck(stream_seed(seed, kTagRockSpeck), 3.5, 2);
  const Fbm grass_tone(stream_seed(seed, kTagGrassTone), 9.0, 2);

  HashRandom global(stream_seed(seed, kTagGlobal));
  const double ripple_dir = global.uniform(0.0, kPi);
  const double current_dir = global.uniform(0.0, 2.0 * kPi);  // seagrass lean
  const double rc = std::cos(ripple_dir), rs = std::sin(ripple_dir);
  const double turf_threshold = st.turf > 0 ? upper_quantile(st.turf) : 1e9;

  // Ambient light: from the upper left, 50 degrees above the horizon.
  const double light_az = 235.0 * kPi / 180.0, light_el = 50.0 * kPi / 180.0;
  const double lx = std::cos(light_el) * std::cos(light_az);
  const double ly = std::cos(light_el) * std::sin(light_az);
  const double lz = std::sin(light_el);

  // 1. Sand, ripples and turf algae: per pixel.
  cv::Mat hmap(r.h, r.w, CV_32F), amap(r.h, r.w, CV_32F);
  cv::parallel_for_(cv::Range(0, r.h), [&](const cv::Range& rows) {
    for (int i = rows.start; i < rows.end; ++i) {
      float* hp = hmap.ptr<float>(i);
      float* ap = amap.ptr<float>(i);
      const double wy = r.y0 + i;
      for (int j = 0; j < r.w; ++j) {
        const double wx = r.x0 + j;
        double a = st.sand_albedo + st.sand_patches * patch(wx, wy) + st.sand_grain * grain(wx, wy);
        double h = 0.3 * (st.sand_grain / 0.055) * micro(wx, wy);
        if (st.ripple_amp > 0) {
          const double phase = 2.0 * kPi * ((wx * rc + wy * rs) / st.ripple_wavelength +
                                            st.ripple_meander * warp(wx, wy));
          const double amp = st.ripple_amp * std::max(0.0, 0.7 + 0.3 * ampmod(wx, wy));
          const double rip = std::sin(phase) + 0.3 * std::sin(2.0 * phase + 0.8);
          h += amp * rip;
          a -= 0.035 * amp * smoothstep(-0.3, -1.1, rip);  // detritus gathers in the troughs
        }
        if (st.turf > 0) {
          const double t = smoothstep(turf_threshold, turf_threshold + 0.35, turf_mask(wx, wy));
          if (t > 0) {
            const double tt = turf_tex(wx, wy);
            a += (0.21 + 0.08 * tt - a) * 0.9 * t;
            h += t * (1.0 + 0.6 * tt);
          }
        }
        ap[j] = static_cast<float>(a);
        hp[j] = static_cast<float>(h);
      }
    }
  });

  // 2. Rocks, then gravel, each a stone rising out of the sand.
  const StoneNoise rock_noise{&rock_boundary, &rock_bump, &rock_tex, &rock_speck, 0.07};
  if (st.rock_prob > 0) {
    for_each_cell(r, st.rock_cell, st.rock_rmax * 2.0, [&](std::int64_t cx, std::int64_t cy) {
      HashRandom rng(stream_seed(seed, kTagRock, cx, cy));
      if (rng.uniform() >= st.rock_prob) return;
      Stone s{};
      s.cx = (static_cast<double>(cx) + rng.uniform()) * st.rock_cell;
      s.cy = (static_cast<double>(cy) + rng.uniform()) * st.rock_cell;
      const double rad = st.rock_rmin + (st.rock_rmax - st.rock_rmin) * std::pow(rng.uniform(), 1.6);
      s.a = rad;
      s.b = rad * rng.uniform(0.55, 1.0);
      const double ang = rng.uniform(0.0, kPi);
      s.c = std::cos(ang);
      s.s = std::sin(ang);
      s.height = rad * rng.uniform(0.35, 0.8);
      s.albedo = rng.uniform(0.28, 0.62);
      s.boundary = 0.12;
      s.bx = rng.uniform(0.0, 400.0);
      s.by = rng.uniform(0.0, 400.0);
      s.bump = 0.06 * rad;
      composite_stone(s, rock_noise, r, hmap, amap);
    });
  }
  const StoneNoise gravel_noise{nullptr, nullptr, nullptr, nullptr, 0.0};
  if (st.gravel_prob > 0) {
    for_each_cell(r, st.gravel_cell, 6.0, [&](std::int64_t cx, std::int64_t cy) {
      HashRandom rng(stream_seed(seed, kTagGravel, cx, cy));
      if (rng.uniform() >= st.gravel_prob) return;
      Stone s{};
      s.cx = (static_cast<double>(cx) + rng.uniform()) * st.gravel_cell;
      s.cy = (static_cast<double>(cy) + rng.uniform()) * st.gravel_cell;
      const double rad = rng.uniform(1.0, 2.8);
      s.a = rad;
      s.b = rad * rng.uniform(0.6, 1.0);
      const double ang = rng.uniform(0.0, kPi);
      s.c = std::cos(ang);
      s.s = std::sin(ang);
      s.height = rad * rng.uniform(0.5, 0.9);
      s.albedo = rng.uniform() < 0.5 ? rng.uniform(0.68, 0.9) : rng.uniform(0.12, 0.3);
      composite_stone(s, gravel_noise, r, hmap, amap);
    });
  }

  // 3. Lambertian shading by the ambient light.
  cv::Mat gx, gy;
  cv::Sobel(hmap, gx, CV_32F, 1, 0, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
  cv::Sobel(hmap, gy, CV_32F, 0, 1, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
  constexpr double kAmbient = 0.45;
  const double flat = kAmbient + (1.0 - kAmbient) * lz;

  // 4. Cast shadows: march towards the light over the height field.
  const double dlen = std::hypot(lx, ly);
  const double dx = lx / dlen, dy = ly / dlen, tan_el = lz / dlen;
  // horizon(x) = max over t > 0 of h(x + t d) - t tan(el): a single top-to-bottom sweep,
  // since the light comes from above (dy < 0): horizon(x) = max(h, horizon)(p) - L tan(el)
  // with p the point one row up along the ray, L the horizontal distance to it.
  const double step = 1.0 / -dy, step_x = dx * step, drop = step * tan_el;
  cv::Mat horizon(r.h, r.w, CV_32F, cv::Scalar(-1e9f));
  std::vector<float> top(static_cast<std::size_t>(r.w));
  for (int i = 1; i < r.h; ++i) {
    const float* hp = hmap.ptr<float>(i - 1);
    const float* zp = horizon.ptr<float>(i - 1);
    for (int j = 0; j < r.w; ++j) top[j] = std::max(hp[j], zp[j]);
    float* out = horizon.ptr<float>(i);
    for (int j = 0; j < r.w; ++j) {
      const double xs = j + step_x;
      const int j0 = static_cast<int>(std::floor(xs));
      if (j0 < 0 || j0 + 1 >= r.w) continue;
      const double f = xs - j0;
      out[j] = static_cast<float>(top[j0] + f * (top[j0 + 1] - top[j0]) - drop);
    }
  }

  cv::Mat rad(r.h, r.w, CV_32F);
  for (int i = 0; i < r.h; ++i) {
    const float* hp = hmap.ptr<float>(i);
    const float* ap = amap.ptr<float>(i);
    const float* px = gx.ptr<float>(i);
    const float* py = gy.ptr<float>(i);
    const float* hz = horizon.ptr<float>(i);
    float* out = rad.ptr<float>(i);
    for (int j = 0; j < r.w; ++j) {
      const double nx = -px[j], ny = -py[j];
      const double ndotl = (nx * lx + ny * ly + lz) / std::sqrt(nx * nx + ny * ny + 1.0);
      const double shade = (kAmbient + (1.0 - kAmbient) * std::max(0.0, ndotl)) / flat;
      const double occl = hz[j] - hp[j];
      const double shadow = 1.0 - 0.45 * smoothstep(0.2, 1.5, occl);
      out[j] = static_cast<float>(ap[j] * shade * shadow);
    }
  }

  // 5. Seagrass blades on top, with their own faint shadows.
  if (st.grass_prob > 0) {
    cv::Mat cover(r.h, r.w, CV_8U, cv::Scalar(0));
    constexpr int kShift = 3;
    constexpr double kFix = 1 << kShift;
    for_each_cell(r, st.grass_cell, 110.0, [&](std::int64_t cx, std::int64_t cy) {
      HashRandom rng(stream_seed(seed, kTagGrass, cx, cy));
      if (rng.uniform() >= st.grass_prob) return;
      const double pcx = (static_cast<double>(cx) + rng.uniform()) * st.grass_cell;
      const double pcy = (static_cast<double>(cy) + rng.uniform()) * st.grass_cell;
      const double prad = rng.uniform(18.0, 45.0);
      const int n = static_cast<int>(st.grass_blades * rng.uniform(0.5, 1.5));
      const double lean = current_dir + 0.35 * rng.normal();
      std::vector<cv::Point> pts;
      for (int b = 0; b < n; ++b) {
        double px = pcx + 0.5 * prad * rng.normal();
        double py = pcy + 0.5 * prad * rng.normal();
        const double len = rng.uniform(14.0, 48.0);
        double dir = lean + 0.4 * rng.normal();
        double curv = 0.03 * rng.normal();
        const int thick = rng.uniform() < 0.3 ? 2 : 1;
        pts.clear();
        const int segs = std::max(2, static_cast<int>(len / 3.0));
        for (int k = 0; k <= segs; ++k) {
          pts.emplace_back(static_cast<int>(std::lround((px - r.x0) * kFix)),
                           static_cast<int>(std::lround((py - r.y0) * kFix)));
          dir += curv;
          curv = 0.93 * curv + 0.025 * rng.normal();
          px += 3.0 * std::cos(dir);
          py += 3.0 * std::sin(dir);
        }
        cv::polylines(cover, pts, false, cv::Scalar(255), thick, cv::LINE_AA, kShift);
      }
    });
    cv::Mat cov, shade_of;
    cover.convertTo(cov, CV_32F, 1.0 / 255.0);
    // The blades stand a little above the sand: shadow displaced away from the light.
    const cv::Matx23d m(1, 0, 2.5 * dx, 0, 1, 2.5 * dy);
    cv::warpAffine(cov, shade_of, m, cov.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                   cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::GaussianBlur(shade_of, shade_of, cv::Size(0, 0), 1.2, 1.2, cv::BORDER_REPLICATE);
    for (int i = 0; i < r.h; ++i) {
      const float* cp = cov.ptr<float>(i);
      const float* sp = shade_of.ptr<float>(i);
      float* out = rad.ptr<float>(i);
      const double wy = r.y0 + i;
      for (int j = 0; j < r.w; ++j) {
        if (cp[j] <= 0.0f && sp[j] <= 0.0f) continue;
        const double blade = 0.15 + 0.04 * grass_tone(r.x0 + j, wy);
        double v = out[j] * (1.0 - 0.35 * std::min(1.0f, sp[j]));
        v += (blade - v) * 0.92 * cp[j];
        out[j] = static_cast<float>(v);
      }
    }
  }

  // 6. A little smoothing: the seabed is continuous, the samples band-limited.
  cv::GaussianBlur(rad, rad, cv::Size(0, 0), 0.6, 0.6, cv::BORDER_REPLICATE);
  return rad(cv::Rect(M, M, width, height)).clone();
}

}  // namespace uwme::stimuli::detail
