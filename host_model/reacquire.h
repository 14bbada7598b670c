#pragma once
// Re-acquisition of a frame against an anchor image (the host's loop closure and its
// recovery after a lost frame; docs/host_model.md, "Anchors").
//
// The accelerator searches ±p px around the host's prediction (eq. 4.3, p = 7 for a
// 29×29 search window): a pose that is further off than that — the drift accumulated
// along a loop when the trajectory comes back over its start, or the motion of frames
// that had too few pairs — leaves every true match outside its search window. The host
// has the anchor's image and the current one, so it measures the offset itself: it warps
// the current frame into the anchor with the believed pose and finds the translation
// that maximises their normalised correlation over a much wider range, at half
// resolution and then at full resolution, and refines it to an affine correction with
// OpenCV's ECC alignment (sub-pixel; the rotation and scale the believed pose missed).
#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "host_model/homography.h"

namespace uwme::host {

struct ReacquireParams {
  int search_px = 32;       // the translations tried: ±search_px in x and y
  double min_score = 0.6;   // the correlation peak must reach this ...
  double min_margin = 0.05; // ... and beat every peak more than 4 px away by this much
  // A frame that has an estimate from its pairs is corrected only by more than this
  // (the 2-px accuracy a pair is judged at, host.refine_px).
  double min_correction_px = 2.0;
  // ... and only when its estimate disagrees with the motion carried on by more than the
  // accelerator's search reach, (search − corr) / 2 (match.search_window,
  // match.corr_window): within it the pairs could see the truth.
  double trust_px = 7.0;
};

struct Reacquired {
  Homography aHc = Homography::Identity();  // corrected: current → anchor pixels
  // The correction at the current frame's centre, in anchor pixels.
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();
  double score = 0;                          // the correlation peak (whole-pixel search)
};

// `current` and `anchor` 8-bit one-channel; `aHc_guess` maps current pixels to anchor
// pixels. nullopt when the part of the current frame that lands inside the anchor
// (search_px in from its border) is smaller than 64×64 px, or the peak is too low or not
// unique (a periodic texture, a featureless seabed).
std::optional<Reacquired> reacquire(const cv::Mat& current, const cv::Mat& anchor, const Homography& aHc_guess,
                                    const ReacquireParams& params);

}  // namespace uwme::host
