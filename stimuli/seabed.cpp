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
  kTagGrass, kTagGrassTone, kTagGlobal,
  // Appended so the tags above, and the scenes drawn from them, do not change.
  kTagPipe, kTagMattress, kTagStructure, kTagDeckGrain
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

// Man-made structures. Each is a function of world coordinates and of hashed keys (pipe
// index, mattress, block, plank), so its pixels do not depend on the region rendered.

// A family of parallel straight pipelines: direction (c, s), one through (ox, oy).
struct Pipes {
  double ox, oy, c, s, spacing, radius, joint_offset;
  double normal(double wx, double wy) const { return -(wx - ox) * s + (wy - oy) * c; }
  double along(double wx, double wy) const { return (wx - ox) * c + (wy - oy) * s; }
};

// Visible half-width of a pipe buried to 35 % of its radius.
constexpr double kPipeBurial = 0.3;

void composite_pipes(const Pipes& p, const Fbm& tex, const Fbm& speck, const Region& r,
                     cv::Mat& height, cv::Mat& albedo) {
  const double R = p.radius, vis = R * std::sqrt(1.0 - kPipeBurial * kPipeBurial);
  constexpr double kJoint = 40.0;  // field joints: repeated bands along the pipe
  for (int i = 0; i < r.h; ++i) {
    float* hp = height.ptr<float>(i);
    float* ap = albedo.ptr<float>(i);
    const double wy = r.y0 + i;
    for (int j = 0; j < r.w; ++j) {
      const double wx = r.x0 + j;
      const double d0 = p.normal(wx, wy);
      const double m = std::floor(d0 / p.spacing + 0.5);
      const double d = d0 - m * p.spacing;
      if (std::abs(d) > vis + 1.0) continue;
      const double q = d / R;
      double h = R * std::sqrt(std::max(0.0, 1.0 - q * q)) - kPipeBurial * R;
      double al = 0.68 + 0.05 * tex(wx, wy);  // concrete weight coat, paler than sand
      const double sp = speck(wx, wy);
      if (sp > 1.3) al += 0.12 * (sp - 1.3);  // marine growth
      const double tj = p.along(wx, wy) / kJoint + p.joint_offset + 0.37 * m;
      const double dj = std::abs(tj - std::floor(tj + 0.5)) * kJoint;  // px to the nearest joint
      const double joint = smoothstep(2.8, 1.8, dj);
      al += (0.30 - al) * joint;
      h -= 0.8 * joint;
      const double cover = clamp01(0.5 + vis - std::abs(d)) * clamp01((h - hp[j]) * 1.5 + 0.5);
      if (cover <= 0.0) continue;
      ap[j] = static_cast<float>(ap[j] + (al - ap[j]) * cover);
      hp[j] = static_cast<float>(hp[j] + (h - hp[j]) * cover);
    }
  }
}

// An oriented rectangle: centre, orientation (u axis = (c, s)), half sizes.
struct Box {
  double cx, cy, c, s, hu, hv;
};

// f(row pointer index i, column j, u, v) for the region's pixels within a pixel of the box.
template <typename F>
void for_box_pixels(const Box& b, const Region& r, F&& f) {
  const double reach = std::hypot(b.hu, b.hv) + 2.0;
  const int jx0 = std::max(0, static_cast<int>(std::floor(b.cx - reach)) - r.x0);
  const int jx1 = std::min(r.w - 1, static_cast<int>(std::ceil(b.cx + reach)) - r.x0);
  const int iy0 = std::max(0, static_cast<int>(std::floor(b.cy - reach)) - r.y0);
  const int iy1 = std::min(r.h - 1, static_cast<int>(std::ceil(b.cy + reach)) - r.y0);
  for (int i = iy0; i <= iy1; ++i)
    for (int j = jx0; j <= jx1; ++j) {
      const double dx = r.x0 + j - b.cx, dy = r.y0 + i - b.cy;
      const double u = dx * b.c + dy * b.s, v = -dx * b.s + dy * b.c;
      if (std::abs(u) > b.hu + 1.0 || std::abs(v) > b.hv + 1.0) continue;
      f(i, j, u, v);
    }
}

// A concrete mattress: nu x nv equal blocks in a grid (pitch block + gap) tied by ropes,
// draped over what lies beneath (sand, a pipe).
struct Mattress {
  Box box;
  int nu, nv;
  double block, gap;
  std::uint64_t key;
};

Mattress make_mattress(HashRandom& rng, double cx, double cy, double angle, int nu, int nv,
                       std::uint64_t key) {
  Mattress m{};
  m.block = rng.uniform(7.0, 11.0);
  m.gap = rng.uniform(2.0, 3.0);
  m.nu = nu;
  m.nv = nv;
  const double pitch = m.block + m.gap;
  m.box = Box{cx, cy, std::cos(angle), std::sin(angle), 0.5 * (nu * pitch - m.gap),
              0.5 * (nv * pitch - m.gap)};
  m.key = key;
  return m;
}

void composite_mattress(const Mattress& m, const Fbm& tex, const Fbm& speck, const Region& r,
                        cv::Mat& height, cv::Mat& albedo) {
  const double pitch = m.block + m.gap;
  for_box_pixels(m.box, r, [&](int i, int j, double u, double v) {
    const double fu = u + m.box.hu, fv = v + m.box.hv;  // from the mattress' corner
    const int iu = static_cast<int>(std::floor(fu / pitch));
    const int iv = static_cast<int>(std::floor(fv / pitch));
    const double ou = fu - iu * pitch, ov = fv - iv * pitch;  // within the block's pitch
    // Distance inside the block (negative in a gap), and to the outer edge.
    double inside = std::min(std::min(ou, m.block - ou), std::min(ov, m.block - ov));
    if (iu < 0 || iu >= m.nu || iv < 0 || iv >= m.nv) inside = -1.0;
    inside = std::min(inside, std::min(m.box.hu - std::abs(u), m.box.hv - std::abs(v)));
    float& hp = height.ptr<float>(i)[j];
    float& ap = albedo.ptr<float>(i)[j];
    const double wx = r.x0 + j, wy = r.y0 + i;
    if (inside < -0.5) {  // a gap: the ropes run along its middle
      const bool in_box = std::abs(u) < m.box.hu && std::abs(v) < m.box.hv;
      const double du = std::abs(ou - m.block - 0.5 * m.gap), dv = std::abs(ov - m.block - 0.5 * m.gap);
      const double rope = in_box ? smoothstep(1.0, 0.3, std::min(du, dv)) : 0.0;
      ap = static_cast<float>(ap + (0.33 - ap) * 0.6 * rope);
      return;
    }
    HashRandom rng(hash_combine(m.key, static_cast<std::uint64_t>(iu) * 4096u + static_cast<std::uint64_t>(iv)));
    double hb = rng.uniform(2.6, 3.6);
    double al = rng.uniform(0.62, 0.74);
    const bool buried = rng.uniform() < 0.08;  // sand drifted over a block
    if (buried) hb *= 0.3;
    al += 0.04 * tex(wx, wy);
    const double sp = speck(wx, wy);
    if (sp > 1.5) al += 0.12 * (sp - 1.5);
    al -= 0.06 * smoothstep(2.0, 0.0, inside);  // worn, shadowed block edges
    const double cover = clamp01(0.5 + inside) * (buried ? 0.35 : 1.0);
    ap = static_cast<float>(ap + (al - ap) * cover);
    hp = static_cast<float>(hp + hb * smoothstep(-0.5, 1.5, inside));
  });
}

// A wreck's deck: parallel planks along u (butt joints staggered from plank to plank, a
// few missing), raised on the sand, with a beam along each long side.
struct Deck {
  Box box;
  double plank, joint;
  std::uint64_t key;
};

void composite_deck(const Deck& d, const Fbm& grain, const Region& r, cv::Mat& height,
                    cv::Mat& albedo) {
  for_box_pixels(d.box, r, [&](int i, int j, double u, double v) {
    const double edge = std::min(d.box.hu - std::abs(u), d.box.hv - std::abs(v));
    const double cover = clamp01(0.5 + edge);
    if (cover <= 0.0) return;
    float& hp = height.ptr<float>(i)[j];
    float& ap = albedo.ptr<float>(i)[j];
    double h, al;
    if (d.box.hv - std::abs(v) < 3.5) {  // the side beams
      h = 6.0;
      al = 0.27 + 0.03 * grain(u / 6.0, v);
    } else {
      const double fv = v + d.box.hv;
      const int k = static_cast<int>(std::floor(fv / d.plank));
      const double ov = fv - k * d.plank;
      HashRandom rng(hash_combine(d.key, static_cast<std::uint64_t>(k)));
      const double plank_al = rng.uniform(0.30, 0.46);
      const double offset = rng.uniform(0.0, d.joint);
      const bool missing = rng.uniform() < 0.1;
      const double warp = rng.uniform(-0.4, 0.4);
      if (missing) {  // a dark hole into the hull
        h = 1.0;
        al = 0.12;
      } else {
        const double fu = u + d.box.hu + offset;
        const double ou = fu - std::floor(fu / d.joint) * d.joint;
        const double seam = smoothstep(1.3, 0.3, std::min(std::min(ov, d.plank - ov), std::min(ou, d.joint - ou)));
        h = 4.0 + warp - 0.6 * seam;
        al = plank_al + 0.04 * grain(u / 6.0 + 0.37 * k, v) - 0.14 * seam;
      }
    }
    ap = static_cast<float>(ap + (al - ap) * cover);
    hp = static_cast<float>(hp + (h - hp) * cover);
  });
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
  if (scene == "ripples") {  // strongly periodic sand ripples, little else
    s.sand_albedo = 0.55;
    s.sand_grain = 0.03;
    s.sand_patches = 0.04;
    s.ripple_amp = 2.6;
    s.ripple_wavelength = 9.0;
    s.ripple_meander = 0.12;
    s.ripple_amp_base = 0.85;
    s.ripple_amp_mod = 0.15;
    s.rock_prob = 0.0;
    s.gravel_prob = 0.03;
    s.grass_prob = 0.0;
    s.turf = 0.0;
    return s;
  }
  if (scene == "structures") {  // pipelines, concrete mattresses, a wreck's planks on sand
    s.sand_grain = 0.04;
    s.ripple_amp = 0.4;
    s.rock_cell = 90.0;
    s.rock_prob = 0.12;
    s.gravel_prob = 0.15;
    s.grass_prob = 0.0;
    s.turf = 0.0;
    s.pipe_radius = 12.0;
    s.mattress_on_pipe = 0.6;
    s.mattress_prob = 0.3;
    s.deck_prob = 0.35;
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
          const double amp =
              st.ripple_amp * std::max(0.0, st.ripple_amp_base + st.ripple_amp_mod * ampmod(wx, wy));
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

  // 2b. Man-made structures, on top of the sand and stones.
  if (st.pipe_radius > 0) {
    HashRandom prng(stream_seed(seed, kTagPipe));
    const double pa = prng.uniform(0.0, kPi);
    // One pipeline passes within a few tens of pixels of the default frame 0's centre.
    const Pipes pipes{210.0 + prng.uniform(-60.0, 60.0), 144.0 + prng.uniform(-40.0, 40.0),
                      std::cos(pa), std::sin(pa), st.pipe_spacing, st.pipe_radius,
                      prng.uniform(0.0, 1.0)};
    composite_pipes(pipes, rock_tex, rock_speck, r, hmap, amap);
    // Mattresses laid across the pipes: keyed by (pipe, step along it).
    if (st.mattress_on_pipe > 0) {
      const double reach = 130.0;
      double n0 = 1e300, n1 = -1e300, t0 = 1e300, t1 = -1e300;
      for (const double cx : {r.x0 - reach, r.x0 + r.w + reach})
        for (const double cy : {r.y0 - reach, r.y0 + r.h + reach}) {
          n0 = std::min(n0, pipes.normal(cx, cy));
          n1 = std::max(n1, pipes.normal(cx, cy));
          t0 = std::min(t0, pipes.along(cx, cy));
          t1 = std::max(t1, pipes.along(cx, cy));
        }
      for (auto m = static_cast<std::int64_t>(std::floor(n0 / st.pipe_spacing));
           m <= static_cast<std::int64_t>(std::ceil(n1 / st.pipe_spacing)); ++m)
        for (auto k = static_cast<std::int64_t>(std::floor(t0 / st.mattress_step));
             k <= static_cast<std::int64_t>(std::ceil(t1 / st.mattress_step)); ++k) {
          const std::uint64_t key = stream_seed(seed, kTagMattress, m, k);
          HashRandom rng(key);
          if (rng.uniform() >= st.mattress_on_pipe) continue;
          const double t = (static_cast<double>(k) + rng.uniform(0.3, 0.7)) * st.mattress_step;
          const double n = static_cast<double>(m) * st.pipe_spacing;
          const double cx = pipes.ox + t * pipes.c - n * pipes.s;
          const double cy = pipes.oy + t * pipes.s + n * pipes.c;
          const int nu = 4 + static_cast<int>(rng.uniform() * 3.0);
          const int nv = 6 + static_cast<int>(rng.uniform() * 4.0);
          const Mattress mat =
              make_mattress(rng, cx, cy, pa + rng.uniform(-0.05, 0.05), nu, nv, key);
          composite_mattress(mat, rock_tex, rock_speck, r, hmap, amap);
        }
    }
    // Free-standing mattresses and wreck decks, one candidate per cell, kept off the pipes.
    const Fbm deck_grain(stream_seed(seed, kTagDeckGrain), 4.0, 3);
    for_each_cell(r, st.structure_cell, 130.0, [&](std::int64_t cx, std::int64_t cy) {
      const std::uint64_t key = stream_seed(seed, kTagStructure, cx, cy);
      HashRandom rng(key);
      const double kind = rng.uniform();
      if (kind >= st.mattress_prob + st.deck_prob) return;
      const double x = (static_cast<double>(cx) + rng.uniform(0.2, 0.8)) * st.structure_cell;
      const double y = (static_cast<double>(cy) + rng.uniform(0.2, 0.8)) * st.structure_cell;
      const double d0 = pipes.normal(x, y);
      if (std::abs(d0 - std::floor(d0 / st.pipe_spacing + 0.5) * st.pipe_spacing) < 110.0) return;
      const double angle = rng.uniform(0.0, kPi);
      if (kind < st.mattress_prob) {
        const int nu = 5 + static_cast<int>(rng.uniform() * 5.0);
        const int nv = 4 + static_cast<int>(rng.uniform() * 4.0);
        composite_mattress(make_mattress(rng, x, y, angle, nu, nv, key), rock_tex, rock_speck, r,
                           hmap, amap);
      } else {
        Deck d{};
        d.box = Box{x, y, std::cos(angle), std::sin(angle), 0.5 * rng.uniform(90.0, 160.0),
                    0.5 * rng.uniform(40.0, 70.0)};
        d.plank = rng.uniform(6.0, 9.0);
        d.joint = rng.uniform(35.0, 60.0);
        d.key = key;
        composite_deck(d, deck_grain, r, hmap, amap);
      }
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
