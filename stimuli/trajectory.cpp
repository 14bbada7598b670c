#include "stimuli/trajectory.h"

#include <algorithm>
#include <cmath>

#include "stimuli/noise.h"

namespace uwme::stimuli::detail {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr std::uint64_t kTagTrajectory = 0x7472616aULL;
}  // namespace

double focal_length(const SequenceParams& p) {
  return p.focal_px > 0 ? p.focal_px : static_cast<double>(std::max(p.width, p.height));
}

int revisit_frame_of(const SequenceParams& p) {
  return p.trajectory == "revisit" ? std::max(1, static_cast<int>(std::lround(0.75 * p.frames))) : -1;
}

namespace {

// The path's random shape, from the seed only (so a longer sequence extends a shorter
// one), drawn in one fixed order for every trajectory kind.
struct PathShape {
  double heading0, bend_phase, bend_period, speed_phase, speed_period, yaw_phase, pitch_phase, roll_phase,
      pitch_period, roll_period, turn, altitude_period;
};

PathShape draw_path_shape(const SequenceParams& p) {
  HashRandom rng(stream_seed(p.seed, kTagTrajectory));
  PathShape s{};
  s.heading0 = rng.uniform(0.0, 2.0 * kPi);
  s.bend_phase = rng.uniform(0.0, 2.0 * kPi);
  s.bend_period = rng.uniform(70.0, 110.0);  // frames
  s.speed_phase = rng.uniform(0.0, 2.0 * kPi);
  s.speed_period = rng.uniform(30.0, 50.0);
  s.yaw_phase = rng.uniform(0.0, 2.0 * kPi);
  s.pitch_phase = rng.uniform(0.0, 2.0 * kPi);
  s.roll_phase = rng.uniform(0.0, 2.0 * kPi);
  s.pitch_period = rng.uniform(25.0, 40.0);
  s.roll_period = rng.uniform(35.0, 55.0);
  s.turn = rng.uniform() < 0.5 ? 1.0 : -1.0;  // revisit: clockwise or not
  s.altitude_period = rng.uniform(300.0, 500.0);  // travel: the altitude's slow swing
  return s;
}

// Closed loop: a circle of circumference ~ speed_px * L flown once in L frames, with the
// same speed variation, a yaw and an altitude that oscillate over L frames (starting at
// the meander's rates) and tilt/wobble periods rounded to divide L, so the pose of frame
// L equals that of frame 0; later frames fly the loop again.
std::vector<CameraPose> make_revisit(const SequenceParams& p) {
  const PathShape shape = draw_path_shape(p);

  const double L = revisit_frame_of(p);
  const auto divisor = [L](double period) { return L / std::max(1.0, std::round(L / period)); };
  const double speed_n = std::max(1.0, std::round(L / shape.speed_period));
  const double pitch_p = divisor(shape.pitch_period), roll_p = divisor(shape.roll_period), wobble_p = divisor(23.0);
  const double f = focal_length(p);
  const double tilt = p.tilt_deg * kDeg;
  const double radius = p.speed_px * L / (2.0 * kPi);
  const double phi0 = shape.heading0 - shape.turn * 0.5 * kPi;  // angle of the start seen from the centre
  const double x0 = 0.5 * (p.width - 1), y0 = 0.5 * (p.height - 1);
  const double cx = x0 - radius * std::cos(phi0), cy = y0 - radius * std::sin(phi0);
  std::vector<CameraPose> poses(static_cast<std::size_t>(p.frames));
  for (int k = 0; k < p.frames; ++k) {
    CameraPose& c = poses[static_cast<std::size_t>(k)];
    const double w = 2.0 * kPi * k / L;
    // Loop phase: 2 pi per L frames, speed +-15 % (speed_n whole periods per loop).
    const double theta =
        w + 0.15 / speed_n * (std::sin(speed_n * w + shape.speed_phase) - std::sin(shape.speed_phase));
    const double phi = phi0 + shape.turn * theta;
    c.x = k == 0 ? x0 : cx + radius * std::cos(phi);
    c.y = k == 0 ? y0 : cy + radius * std::sin(phi);
    c.altitude = f * std::pow(1.0 + p.scale_rate, L / (2.0 * kPi) * std::sin(w));
    c.yaw = p.yaw_deg_per_frame * kDeg * L / (2.0 * kPi) * std::sin(w) +
            0.1 * kDeg * (std::sin(2.0 * kPi * k / wobble_p + shape.yaw_phase) - std::sin(shape.yaw_phase));
    c.pitch = tilt * (std::sin(2.0 * kPi * k / pitch_p + shape.pitch_phase) - std::sin(shape.pitch_phase));
    c.roll = tilt * (std::sin(2.0 * kPi * k / roll_p + shape.roll_phase) - std::sin(shape.roll_phase));
  }
  return poses;
}

}  // namespace

std::vector<CameraPose> make_trajectory(const SequenceParams& p) {
  if (p.trajectory == "revisit") return make_revisit(p);
  const bool travel = p.trajectory == "travel";
  const PathShape shape = draw_path_shape(p);
  // Travel: the heading never swings more than 45 degrees off heading0, and the altitude
  // oscillates (from the meander's climb rate) instead of growing without bound.
  const double bend = (travel ? std::min(p.path_bend_deg, 45.0) : p.path_bend_deg) * kDeg;

  const double f = focal_length(p);
  const double tilt = p.tilt_deg * kDeg;
  std::vector<CameraPose> poses(static_cast<std::size_t>(p.frames));
  double x = 0.5 * (p.width - 1), y = 0.5 * (p.height - 1);
  for (int k = 0; k < p.frames; ++k) {
    CameraPose& c = poses[static_cast<std::size_t>(k)];
    const double scale =  // world px per image px
        travel ? std::pow(1.0 + p.scale_rate,
                          shape.altitude_period / (2.0 * kPi) * std::sin(2.0 * kPi * k / shape.altitude_period))
               : std::pow(1.0 + p.scale_rate, k);
    c.x = x;
    c.y = y;
    c.altitude = f * scale;
    // Slow yaw plus a small wobble; every oscillation starts at 0 so frame 0 is nadir.
    c.yaw = p.yaw_deg_per_frame * kDeg * k +
            0.1 * kDeg * (std::sin(2.0 * kPi * k / 23.0 + shape.yaw_phase) - std::sin(shape.yaw_phase));
    c.pitch =
        tilt * (std::sin(2.0 * kPi * k / shape.pitch_period + shape.pitch_phase) - std::sin(shape.pitch_phase));
    c.roll = tilt * (std::sin(2.0 * kPi * k / shape.roll_period + shape.roll_phase) - std::sin(shape.roll_phase));
    // Advance along a gently meandering heading at a gently varying speed.
    const double heading =
        shape.heading0 + bend * std::sin(2.0 * kPi * k / shape.bend_period + shape.bend_phase);
    const double v =
        p.speed_px * scale * (1.0 + 0.15 * std::sin(2.0 * kPi * k / shape.speed_period + shape.speed_phase));
    x += v * std::cos(heading);
    y += v * std::sin(heading);
  }
  return poses;
}

cv::Matx33d frame_to_world(const CameraPose& c, const SequenceParams& p) {
  const double f = focal_length(p);
  const double cx = 0.5 * (p.width - 1), cy = 0.5 * (p.height - 1);
  const cv::Matx33d K(f, 0, cx, 0, f, cy, 0, 0, 1);
  // Camera-to-world rotation: yaw about the optical axis, then roll (y) and pitch (x).
  const double cz = std::cos(c.yaw), sz = std::sin(c.yaw);
  const double cr = std::cos(c.roll), sr = std::sin(c.roll);
  const double cp = std::cos(c.pitch), sp = std::sin(c.pitch);
  const cv::Matx33d Rz(cz, -sz, 0, sz, cz, 0, 0, 0, 1);
  const cv::Matx33d Ry(cr, 0, sr, 0, 1, 0, -sr, 0, cr);
  const cv::Matx33d Rx(1, 0, 0, 0, cp, -sp, 0, sp, cp);
  const cv::Matx33d R = (Rz * Ry * Rx).t();  // world -> camera
  // x_cam = R (X - C), C = (x, y, -altitude); for a plane point (X, Y, 0):
  // x_img ~ K R [e1 e2 -C] (X, Y, 1)^T.
  const cv::Matx33d M(1, 0, -c.x, 0, 1, -c.y, 0, 0, c.altitude);
  const cv::Matx33d world_to_frame = K * R * M;
  return normalised(world_to_frame.inv(cv::DECOMP_LU));
}

}  // namespace uwme::stimuli::detail
