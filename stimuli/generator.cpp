// Scene defaults, parameter handling and the sequence generator's top level.
#include "stimuli/generator.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "stimuli/render.h"
#include "stimuli/seabed.h"
#include "stimuli/trajectory.h"

namespace uwme::stimuli {
namespace {

const std::vector<std::string>& names() {
  static const std::vector<std::string> n{"rocks", "sand", "algae", "mixed", "turbid", "ripples",
                                          "structures"};
  return n;
}

std::string joined_names() {
  std::string s;
  for (const std::string& n : names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

const std::vector<std::string>& trajectories() {
  static const std::vector<std::string> n{"meander", "travel", "revisit"};
  return n;
}

bool known_scene(const std::string& scene) {
  for (const std::string& n : names())
    if (n == scene) return true;
  return false;
}

[[noreturn]] void bad(const std::string& key, const std::string& why) {
  throw std::invalid_argument("stimuli parameter '" + key + "': " + why);
}

std::string format_double(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, r.ptr);
}

template <typename T>
T parse_number(const std::string& key, const std::string& text) {
  T v{};
  const char* b = text.data();
  const char* e = b + text.size();
  while (b < e && (*b == ' ' || *b == '\t')) ++b;
  while (e > b && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r')) --e;
  if (b < e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, v);
  if (r.ec != std::errc() || r.ptr != e || b == e) bad(key, "'" + text + "' is not a valid number");
  return v;
}

struct Field {
  const char* name;
  std::function<std::string(const SequenceParams&)> get;
  std::function<void(SequenceParams&, const std::string&)> set;
};

#define UWME_DOUBLE_FIELD(f)                                                              \
  Field {                                                                                 \
    #f, [](const SequenceParams& p) { return format_double(p.f); },                       \
        [](SequenceParams& p, const std::string& v) { p.f = parse_number<double>(#f, v); } \
  }
#define UWME_INT_FIELD(f)                                                                 \
  Field {                                                                                 \
    #f, [](const SequenceParams& p) { return std::to_string(p.f); },                      \
        [](SequenceParams& p, const std::string& v) { p.f = parse_number<int>(#f, v); }    \
  }

const std::vector<Field>& fields() {
  static const std::vector<Field> f{
      Field{"scene", [](const SequenceParams& p) { return p.scene; },
            [](SequenceParams& p, const std::string& v) { p.scene = v; }},
      UWME_INT_FIELD(width),
      UWME_INT_FIELD(height),
      UWME_INT_FIELD(frames),
      Field{"seed", [](const SequenceParams& p) { return std::to_string(p.seed); },
            [](SequenceParams& p, const std::string& v) { p.seed = parse_number<std::uint64_t>("seed", v); }},
      UWME_DOUBLE_FIELD(blur_sigma),
      UWME_DOUBLE_FIELD(scattering),
      UWME_DOUBLE_FIELD(light_strength),
      UWME_DOUBLE_FIELD(caustics),
      UWME_DOUBLE_FIELD(contrast),
      UWME_DOUBLE_FIELD(noise_sigma),
      UWME_INT_FIELD(moving_objects),
      UWME_DOUBLE_FIELD(speed_px),
      UWME_DOUBLE_FIELD(yaw_deg_per_frame),
      UWME_DOUBLE_FIELD(scale_rate),
      UWME_DOUBLE_FIELD(path_bend_deg),
      UWME_DOUBLE_FIELD(tilt_deg),
      UWME_DOUBLE_FIELD(focal_px),
      Field{"trajectory", [](const SequenceParams& p) { return p.trajectory; },
            [](SequenceParams& p, const std::string& v) { p.trajectory = v; }},
  };
  return f;
}
#undef UWME_DOUBLE_FIELD
#undef UWME_INT_FIELD

void check_range(const char* key, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi)
    bad(key, format_double(v) + " is outside [" + format_double(lo) + ", " + format_double(hi) + "]");
}

}  // namespace

std::vector<std::string> scene_names() { return names(); }

std::vector<std::string> trajectory_names() { return trajectories(); }

int revisit_frame(const SequenceParams& params) { return detail::revisit_frame_of(params); }

SequenceParams scene_defaults(const std::string& scene) {
  if (!known_scene(scene))
    throw std::invalid_argument("unknown scene '" + scene + "' (known: " + joined_names() + ")");
  SequenceParams p;  // the "mixed" defaults
  p.scene = scene;
  if (scene == "rocks") {
    p.scattering = 0.15;
    p.light_strength = 0.55;
    p.caustics = 0.1;
    p.contrast = 0.9;
    p.moving_objects = 1;
    p.speed_px = 3.5;
    p.yaw_deg_per_frame = 0.3;
    p.scale_rate = 0.0015;
  } else if (scene == "sand") {
    p.scattering = 0.25;
    p.light_strength = 0.45;
    p.caustics = 0.25;  // sandy shallows: the sun's caustics are strong
    p.moving_objects = 1;
    p.speed_px = 4.5;
    p.yaw_deg_per_frame = 0.2;
    p.path_bend_deg = 15.0;
  } else if (scene == "algae") {
    p.scattering = 0.25;
    p.speed_px = 3.5;
    p.yaw_deg_per_frame = -0.25;
    p.scale_rate = 0.001;
  } else if (scene == "turbid") {
    p.blur_sigma = 1.4;
    p.scattering = 0.6;
    p.light_strength = 0.6;
    p.caustics = 0.0;
    p.contrast = 0.6;
    p.noise_sigma = 3.5;
    p.speed_px = 3.5;
    p.yaw_deg_per_frame = 0.2;
  } else if (scene == "ripples") {
    p.scattering = 0.25;
    p.light_strength = 0.45;
    p.caustics = 0.1;  // weak: the test is the ripples' periodicity, not the light
    p.moving_objects = 1;
    p.yaw_deg_per_frame = 0.2;
    p.path_bend_deg = 15.0;
  }
  return p;
}

void validate(const SequenceParams& p) {
  if (!known_scene(p.scene))
    bad("scene", "unknown scene '" + p.scene + "' (known: " + joined_names() + ")");
  check_range("width", p.width, 16, 8192);
  check_range("height", p.height, 16, 8192);
  check_range("frames", p.frames, 1, 100000);
  check_range("blur_sigma", p.blur_sigma, 0, 20);
  check_range("scattering", p.scattering, 0, 1);
  check_range("light_strength", p.light_strength, 0, 1);
  check_range("caustics", p.caustics, 0, 1);
  check_range("contrast", p.contrast, 0, 4);
  check_range("noise_sigma", p.noise_sigma, 0, 100);
  check_range("moving_objects", p.moving_objects, 0, 64);
  check_range("speed_px", p.speed_px, 0, 0.25 * std::min(p.width, p.height));
  check_range("yaw_deg_per_frame", p.yaw_deg_per_frame, -10, 10);
  check_range("scale_rate", p.scale_rate, -0.05, 0.05);
  check_range("path_bend_deg", p.path_bend_deg, 0, 180);
  check_range("tilt_deg", p.tilt_deg, 0, 10);
  check_range("focal_px", p.focal_px, 0, 1e6);
  if (std::find(trajectories().begin(), trajectories().end(), p.trajectory) == trajectories().end())
    bad("trajectory", "unknown trajectory '" + p.trajectory + "' (known: meander, travel, revisit)");
  if (p.trajectory == "revisit" && p.frames < 8) bad("frames", "the revisit loop needs at least 8 frames");
  if (p.focal_px > 0 && p.focal_px < 0.25 * std::max(p.width, p.height))
    bad("focal_px", "too short for the frame (less than a quarter of its size)");
}

std::vector<std::string> param_names() {
  std::vector<std::string> n;
  for (const Field& f : fields()) n.emplace_back(f.name);
  return n;
}

void set_param(SequenceParams& params, const std::string& key, const std::string& value) {
  for (const Field& f : fields())
    if (key == f.name) {
      f.set(params, value);
      return;
    }
  throw std::invalid_argument("unknown stimuli parameter '" + key + "'");
}

namespace detail {
// Used by io.cpp to write sequence.yaml in the same order and format.
std::vector<std::pair<std::string, std::string>> param_values(const SequenceParams& p) {
  std::vector<std::pair<std::string, std::string>> v;
  for (const Field& f : fields()) v.emplace_back(f.name, f.get(p));
  return v;
}
}  // namespace detail

namespace {
// G_k and H_k of every frame.
void make_geometry(const SequenceParams& params, Sequence& seq) {
  using namespace detail;
  const std::vector<CameraPose> poses = make_trajectory(params);
  const auto n = static_cast<std::size_t>(params.frames);
  seq.frame_to_world.resize(n);
  seq.frame_to_frame0.resize(n);
  for (std::size_t k = 0; k < n; ++k) seq.frame_to_world[k] = frame_to_world(poses[k], params);
  // Frame 0 is the nadir view that defines world coordinates: G_0 = I (exactly, which the
  // construction also gives). Then H_k = G_0^-1 G_k = G_k.
  seq.frame_to_world[0] = cv::Matx33d::eye();
  const cv::Matx33d G0inv = seq.frame_to_world[0].inv(cv::DECOMP_LU);
  for (std::size_t k = 0; k < n; ++k) seq.frame_to_frame0[k] = normalised(G0inv * seq.frame_to_world[k]);
  seq.frame_to_frame0[0] = cv::Matx33d::eye();
}
}  // namespace

std::vector<cv::Matx33d> ground_truth(const SequenceParams& params) {
  validate(params);
  Sequence seq;
  make_geometry(params, seq);
  return seq.frame_to_frame0;
}

Sequence generate_sequence(const SequenceParams& params) {
  validate(params);
  using namespace detail;
  Sequence seq;
  make_geometry(params, seq);
  const auto n = static_cast<std::size_t>(params.frames);

  // Guard against footprints so large the world texture would not fit in memory.
  double minx = 1e300, miny = 1e300, maxx = -1e300, maxy = -1e300;
  for (const cv::Matx33d& g : seq.frame_to_world)
    for (const cv::Point2d q : {cv::Point2d(0, 0), cv::Point2d(params.width, 0),
                                cv::Point2d(0, params.height), cv::Point2d(params.width, params.height)}) {
      const cv::Point2d w = apply(g, q.x, q.y);
      minx = std::min(minx, w.x);
      maxx = std::max(maxx, w.x);
      miny = std::min(miny, w.y);
      maxy = std::max(maxy, w.y);
    }
  if ((maxx - minx) * (maxy - miny) > 1.0e8)
    bad("frames", "the trajectory covers " + format_double(std::round(maxx - minx)) + " x " +
                      format_double(std::round(maxy - miny)) +
                      " world pixels, too large a seabed; use fewer frames or a lower speed_px");

  SequenceRenderer renderer(params, seq.frame_to_world);
  seq.frames.resize(n);
  seq.object_masks.resize(n);
  for (std::size_t k = 0; k < n; ++k) renderer.render(static_cast<int>(k), seq.frames[k], seq.object_masks[k]);
  return seq;
}

}  // namespace uwme::stimuli
