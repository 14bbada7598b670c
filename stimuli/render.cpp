// Image formation, in the order light meets it (thesis §4.2.1):
//   seabed radiance (world)  x caustics (world-attached, animated)
//   -> fish swimming above the seabed
//   -> x lamp fixed to the camera (non-uniform, falls off with altitude)
//   -> scattering: forward-scattered glow + back-scattered veiling light
//   -> optics blur -> exposure -> contrast -> sensor noise -> 8-bit quantisation.
#include "stimuli/render.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "stimuli/trajectory.h"

namespace uwme::stimuli::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWorldBlur = 0.6;      // band limit of the world texture (world px)
constexpr double kExposure = 0.46;      // mean radiance frame 0 is exposed to
constexpr double kContrastPivot = 0.45; // grey level the contrast factor pivots about
constexpr std::uint64_t kTagLamp = 0x6c616d70ULL, kTagNoise = 0x6e6f6973ULL,
                        kTagCaustic = 0x63617573ULL, kTagSkin = 0x736b696eULL;

// Local scale (world px per image px) of G at the frame centre.
double local_scale(const cv::Matx33d& G, double cx, double cy) {
  const cv::Point2d a = apply(G, cx - 0.5, cy), b = apply(G, cx + 0.5, cy);
  const cv::Point2d c = apply(G, cx, cy - 0.5), d = apply(G, cx, cy + 0.5);
  const double j11 = b.x - a.x, j21 = b.y - a.y, j12 = d.x - c.x, j22 = d.y - c.y;
  return std::sqrt(std::abs(j11 * j22 - j12 * j21));
}

// Catmull-Rom weights.
inline void cubic_weights(double f, double w[4]) {
  const double f2 = f * f, f3 = f2 * f;
  w[0] = 0.5 * (-f3 + 2 * f2 - f);
  w[1] = 0.5 * (3 * f3 - 5 * f2 + 2);
  w[2] = 0.5 * (-3 * f3 + 4 * f2 + f);
  w[3] = 0.5 * (f3 - f2);
}

// Heavy blur (tens of pixels) through a reduced copy: the veiling glow.
cv::Mat wide_blur(const cv::Mat& src, double sigma) {
  const int factor = 8;
  const cv::Size small(std::max(1, src.cols / factor), std::max(1, src.rows / factor));
  cv::Mat s, out;
  cv::resize(src, s, small, 0, 0, cv::INTER_AREA);
  const double sx = sigma * small.width / src.cols, sy = sigma * small.height / src.rows;
  cv::GaussianBlur(s, s, cv::Size(0, 0), std::max(0.3, sx), std::max(0.3, sy), cv::BORDER_REFLECT);
  cv::resize(s, out, src.size(), 0, 0, cv::INTER_LINEAR);
  return out;
}

inline double ridge(double n) {  // bright where the noise crosses zero: a caustic net
  const double a = 1.0 - std::min(1.0, std::abs(n));
  const double a2 = a * a, a4 = a2 * a2;
  return a4 * a4;
}

}  // namespace

SequenceRenderer::SequenceRenderer(const SequenceParams& p, std::vector<cv::Matx33d> G)
    : p_(p), G_(std::move(G)) {
  const int W = p_.width, H = p_.height;
  // World region: the footprint of every frame, with margin for interpolation and blur.
  double minx = 1e300, miny = 1e300, maxx = -1e300, maxy = -1e300;
  for (const cv::Matx33d& g : G_) {
    for (const cv::Point2d q : {cv::Point2d(-0.5, -0.5), cv::Point2d(W - 0.5, -0.5),
                                cv::Point2d(-0.5, H - 0.5), cv::Point2d(W - 0.5, H - 0.5)}) {
      const cv::Point2d w = apply(g, q.x, q.y);
      minx = std::min(minx, w.x);
      maxx = std::max(maxx, w.x);
      miny = std::min(miny, w.y);
      maxy = std::max(maxy, w.y);
    }
  }
  const int margin = 10;
  origin_ = cv::Point(static_cast<int>(std::floor(minx)) - margin,
                      static_cast<int>(std::floor(miny)) - margin);
  const int ww = static_cast<int>(std::ceil(maxx)) + margin - origin_.x + 1;
  const int wh = static_cast<int>(std::ceil(maxy)) + margin - origin_.y + 1;
  world_ = render_seabed(scene_style(p_.scene), p_.seed, origin_.x, origin_.y, ww, wh);

  // Lamp fixed to the vehicle, beside the camera: an off-centre elliptical spot with
  // smooth fall-off, normalised to mean 1 over the frame.
  HashRandom rng(stream_seed(p_.seed, kTagLamp));
  const double la = rng.uniform(0.0, 2.0 * kPi), lr = rng.uniform(0.10, 0.18);
  const double lcx = 0.5 * (W - 1) + lr * W * std::cos(la);
  const double lcy = 0.5 * (H - 1) + lr * H * std::sin(la);
  const double rot = rng.uniform(0.0, kPi), cr = std::cos(rot), sr = std::sin(rot);
  const double su = 0.40 * std::max(W, H), sv = 0.32 * std::max(W, H);
  lamp_.create(H, W, CV_32F);
  for (int y = 0; y < H; ++y) {
    float* lp = lamp_.ptr<float>(y);
    for (int x = 0; x < W; ++x) {
      const double dx = x - lcx, dy = y - lcy;
      const double u = (dx * cr + dy * sr) / su, v = (-dx * sr + dy * cr) / sv;
      lp[x] = static_cast<float>(std::exp(-0.5 * (u * u + v * v)));
    }
  }
  lamp_ *= 1.0 / cv::mean(lamp_)[0];
  const double ls = p_.light_strength;
  cv::Mat beam = lamp_ * ls + (1.0 - ls);
  backscatter_ = wide_blur(beam, 0.15 * (W + H));

  fish_ = make_fish(p_);
  skin_ = std::make_unique<Fbm>(stream_seed(p_.seed, kTagSkin), 4.0, 3);
  caustic_a_ = std::make_unique<GradientNoise>(stream_seed(p_.seed, kTagCaustic, 1));
  caustic_b_ = std::make_unique<GradientNoise>(stream_seed(p_.seed, kTagCaustic, 2));
  double sum = 0;
  int n = 0;
  for (int i = 0; i < 96; ++i)
    for (int j = 0; j < 96; ++j, ++n)
      sum += ridge((*caustic_a_)(i * 0.173 + 0.05, j * 0.173 + 0.11)) +
             ridge((*caustic_b_)(i * 0.173 + 0.07, j * 0.173 + 0.03));
  caustic_mean_ = sum / n;
}

void SequenceRenderer::sample_world(int k, cv::Mat& radiance) const {
  const int W = p_.width, H = p_.height;
  const cv::Matx33d T(1, 0, -origin_.x, 0, 1, -origin_.y, 0, 0, 1);
  cv::Matx33d M = T * G_[static_cast<std::size_t>(k)];  // frame px -> world texture px
  const double s = local_scale(M, 0.5 * (W - 1), 0.5 * (H - 1));

  // Anti-aliasing: when the camera is higher than at frame 0 the world is minified;
  // widen its band limit so the image keeps the same sharpness.
  cv::Mat src = world_;
  if (s > 1.005) {
    const double sigma = kWorldBlur * std::sqrt(s * s - 1.0);
    double minx = 1e300, miny = 1e300, maxx = -1e300, maxy = -1e300;
    for (const cv::Point2d q : {cv::Point2d(0, 0), cv::Point2d(W - 1, 0), cv::Point2d(0, H - 1),
                                cv::Point2d(W - 1, H - 1)}) {
      const cv::Point2d w = apply(M, q.x, q.y);
      minx = std::min(minx, w.x);
      maxx = std::max(maxx, w.x);
      miny = std::min(miny, w.y);
      maxy = std::max(maxy, w.y);
    }
    const int pad = 4 + static_cast<int>(std::ceil(3 * sigma));
    cv::Rect roi(cv::Point(static_cast<int>(std::floor(minx)) - pad, static_cast<int>(std::floor(miny)) - pad),
                 cv::Point(static_cast<int>(std::ceil(maxx)) + pad + 1, static_cast<int>(std::ceil(maxy)) + pad + 1));
    roi &= cv::Rect(0, 0, world_.cols, world_.rows);
    cv::GaussianBlur(world_(roi), src, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
    M = cv::Matx33d(1, 0, -roi.x, 0, 1, -roi.y, 0, 0, 1) * M;
  }

  radiance.create(H, W, CV_32F);
  const int sw = src.cols, sh = src.rows;
  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      float* out = radiance.ptr<float>(y);
      for (int x = 0; x < W; ++x) {
        const cv::Point2d w = apply(M, x, y);
        const double fx = std::floor(w.x), fy = std::floor(w.y);
        double wx[4], wy[4];
        cubic_weights(w.x - fx, wx);
        cubic_weights(w.y - fy, wy);
        const int ix = static_cast<int>(fx) - 1, iy = static_cast<int>(fy) - 1;
        double acc = 0;
        for (int r = 0; r < 4; ++r) {
          const float* row = src.ptr<float>(std::clamp(iy + r, 0, sh - 1));
          double line = 0;
          for (int c = 0; c < 4; ++c) line += wx[c] * row[std::clamp(ix + c, 0, sw - 1)];
          acc += wy[r] * line;
        }
        out[x] = static_cast<float>(acc);
      }
    }
  });
}

void SequenceRenderer::apply_caustics(int k, cv::Mat& radiance) const {
  if (p_.caustics <= 0) return;
  const cv::Matx33d& G = G_[static_cast<std::size_t>(k)];
  const double t = k, amount = 1.6 * p_.caustics;
  // Two nets of zero-crossings of gradient noise drifting in different directions: the
  // pattern is attached to the seabed but changes from frame to frame.
  const double la = 1.0 / 38.0, lb = 1.0 / 31.0;
  cv::parallel_for_(cv::Range(0, p_.height), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      float* out = radiance.ptr<float>(y);
      for (int x = 0; x < p_.width; ++x) {
        const cv::Point2d w = apply(G, x, y);
        const double a = ridge((*caustic_a_)((w.x + 1.1 * t) * la, (w.y + 0.4 * t) * la));
        const double b = ridge((*caustic_b_)((0.8 * w.x - 0.6 * w.y - 0.9 * t) * lb,
                                             (0.6 * w.x + 0.8 * w.y + 0.7 * t) * lb));
        const double light = std::max(0.2, 1.0 + amount * (a + b - caustic_mean_));
        out[x] = static_cast<float>(out[x] * light);
      }
    }
  });
}

void SequenceRenderer::render(int k, cv::Mat& out, cv::Mat& mask) {
  const int W = p_.width, H = p_.height;
  const auto expose = [&](int frame, bool with_fish, cv::Mat& rad, cv::Mat& m) {
    sample_world(frame, rad);
    apply_caustics(frame, rad);
    m = cv::Mat::zeros(H, W, CV_8U);
    if (with_fish)
      for (const Fish& f : fish_) draw_fish(f, frame, *skin_, rad, m);
    // Lamp: its share of the light falls off with the square of the altitude.
    const double ls = p_.light_strength;
    if (ls > 0) {
      const double s = local_scale(G_[static_cast<std::size_t>(frame)], 0.5 * (W - 1), 0.5 * (H - 1));
      cv::Mat light = lamp_ * (ls / (s * s)) + (1.0 - ls);
      cv::multiply(rad, light, rad);
    }
    // Scattering: photons deflected on the way (a wide glow of the scene itself) and the
    // lamp's light scattered back by the water (veiling light), replacing direct light.
    const double sc = std::clamp(p_.scattering, 0.0, 1.0);
    if (sc > 0) {
      const cv::Mat glow = wide_blur(rad, 0.05 * (W + H));
      cv::Mat veil;
      cv::addWeighted(glow, 0.55, backscatter_, 0.45 * 0.55, 0.0, veil);
      cv::addWeighted(rad, 1.0 - sc, veil, sc, 0.0, rad);
    }
    if (p_.blur_sigma > 0)
      cv::GaussianBlur(rad, rad, cv::Size(0, 0), p_.blur_sigma, p_.blur_sigma, cv::BORDER_REFLECT);
  };

  if (gain_ <= 0) {  // auto-exposure, locked on frame 0 (without fish, so they do not change it)
    cv::Mat rad0, m0;
    expose(0, false, rad0, m0);
    gain_ = kExposure / std::max(1e-3, cv::mean(rad0)[0]);
  }

  cv::Mat rad;
  expose(k, true, rad, mask);
  const double c = (p_.contrast > 0) ? p_.contrast : 1.0;
  // grey = 255 * (pivot + c * (gain * rad - pivot))
  rad.convertTo(rad, CV_32F, 255.0 * c * gain_, 255.0 * kContrastPivot * (1.0 - c));
  if (p_.noise_sigma > 0) {
    cv::RNG rng(stream_seed(p_.seed, kTagNoise, k));
    cv::Mat noise(H, W, CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, p_.noise_sigma);
    rad += noise;
  }
  rad.convertTo(out, CV_8U);  // rounds and saturates
}

}  // namespace uwme::stimuli::detail
