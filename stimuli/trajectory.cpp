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

std::vector<CameraPose> make_trajectory(const SequenceParams& p) {
  // The shape of the path comes from the seed only, so a longer sequence extends a
  // shorter one.
  HashRandom rng(stream_seed(p.seed, kTagTrajectory));
  const double heading0 = rng.uniform(0.0, 2.0 * kPi);
  const double bend_phase = rng.uniform(0.0, 2.0 * kPi);
  const double bend_period = rng.uniform(70.0, 110.0);   // frames
  const double speed_phase = rng.uniform(0.0, 2.0 * kPi);
  const double speed_period = rng.uniform(30.0, 50.0);
  const double yaw_phase = rng.uniform(0.0, 2.0 * kPi);
  const double pitch_phase = rng.uniform(0.0, 2.0 * kPi);
  const double roll_phase = rng.uniform(0.0, 2.0 * kPi);
  const double pitch_period = rng.uniform(25.0, 40.0);
  const double roll_period = rng.uniform(35.0, 55.0);

  const double f = focal_length(p);
  const double tilt = p.tilt_deg * kDeg;
  std::vector<CameraPose> poses(static_cast<std::size_t>(p.frames));
  double x = 0.5 * (p.width - 1), y = 0.5 * (p.height - 1);
  for (int k = 0; k < p.frames; ++k) {
    CameraPose& c = poses[static_cast<std::size_t>(k)];
    const double scale = std::pow(1.0 + p.scale_rate, k);  // world px per image px
    c.x = x;
    c.y = y;
    c.altitude = f * scale;
    // Slow yaw plus a small wobble; every oscillation starts at 0 so frame 0 is nadir.
    c.yaw = p.yaw_deg_per_frame * kDeg * k +
            0.1 * kDeg * (std::sin(2.0 * kPi * k / 23.0 + yaw_phase) - std::sin(yaw_phase));
    c.pitch = tilt * (std::sin(2.0 * kPi * k / pitch_period + pitch_phase) - std::sin(pitch_phase));
    c.roll = tilt * (std::sin(2.0 * kPi * k / roll_period + roll_phase) - std::sin(roll_phase));
    // Advance along a gently meandering heading at a gently varying speed.
    const double heading =
        heading0 + p.path_bend_deg * kDeg * std::sin(2.0 * kPi * k / bend_period + bend_phase);
    const double v = p.speed_px * scale * (1.0 + 0.15 * std::sin(2.0 * kPi * k / speed_period + speed_phase));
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
