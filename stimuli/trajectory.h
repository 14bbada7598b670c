// Vehicle trajectory and the exact plane-to-image geometry of every frame (internal).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "stimuli/generator.h"

namespace uwme::stimuli::detail {

// Camera pose over the world plane z = 0. World axes: x right, y down (the texture's
// axes), z into the seabed; the camera looks down (+z) from z = -altitude.
struct CameraPose {
  double x = 0, y = 0;     // optical centre above the world point (x, y), world pixels
  double altitude = 1;     // world pixels; altitude / focal = world pixels per image pixel at nadir
  double yaw = 0;          // rotation about the optical axis (rad)
  double pitch = 0, roll = 0;  // small tilts (rad)
};

// Poses of frames 0..params.frames-1. Frame 0: nadir view at altitude = focal, yaw 0,
// centred so that G_0 = I (world coordinates = frame-0 pixel coordinates). The pose of
// frame k does not depend on params.frames, except for the revisit loop (its length is
// revisit_frame_of(params)).
std::vector<CameraPose> make_trajectory(const SequenceParams& params);

// Frame at which a revisit trajectory is back at frame 0's pose; -1 for other trajectories.
int revisit_frame_of(const SequenceParams& params);

// Focal length in pixels actually used.
double focal_length(const SequenceParams& params);

// G: frame pixel -> world point (h33 = 1), computed as the inverse of K R [e1 e2 -C].
cv::Matx33d frame_to_world(const CameraPose& pose, const SequenceParams& params);

// Projective map of a point.
inline cv::Point2d apply(const cv::Matx33d& h, double x, double y) {
  const double w = h(2, 0) * x + h(2, 1) * y + h(2, 2);
  return {(h(0, 0) * x + h(0, 1) * y + h(0, 2)) / w, (h(1, 0) * x + h(1, 1) * y + h(1, 2)) / w};
}

inline cv::Matx33d normalised(const cv::Matx33d& h) { return h * (1.0 / h(2, 2)); }

}  // namespace uwme::stimuli::detail
