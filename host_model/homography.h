#pragma once
// Planar homography estimation for the host (thesis 4.2.2, eq. 4.4–4.5;
// docs/design.md#homography).
//
// Conventions (docs/design.md#coordinates-and-homographies): pixel coordinates, x to the
// right, y down, (0,0) the centre of the top-left pixel. A homography maps current-image
// points to reference-image points (rHc) and is normalised so that h33 = 1.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/core.hpp>

namespace uwme::host {

using Homography = Eigen::Matrix3d;  // rHc, h33 = 1

struct PointPair {
  Eigen::Vector2d current, reference;
};

// Eq. 4.5: the 8-unknown linear system (h33 = 1), solved by least squares on
// Hartley-normalised coordinates (each point set translated to its centroid and scaled
// so that the mean distance to it is √2), then de-normalised and rescaled so h33 = 1.
// nullopt for fewer than 4 pairs, a degenerate point set (all points equal, collinear,
// ...) or a result that is not finite / singular.
std::optional<Homography> estimate_homography_dlt(const std::vector<PointPair>& pairs);

enum class RobustMethod { Ransac, Lmeds };

// Wrapper over cv::findHomography (RANSAC or LMedS), for comparison with the texture
// based rejection. `inliers`, when given, receives one flag per pair (all false on
// failure). nullopt for fewer than 4 pairs or when OpenCV finds no model.
std::optional<Homography> estimate_homography_robust(const std::vector<PointPair>& pairs,
                                                     RobustMethod method,
                                                     double ransac_threshold_px,
                                                     std::vector<bool>* inliers);

// The motion model the host fits. A homography is exact for a plane seen by a pinhole
// camera, but its two perspective unknowns are poorly determined by ~80 integer pairs
// over a 420×288 image: each reference link adds a small random perspective error, and
// chained over hundreds of links those errors turn into a scale error that grows with the
// distance from frame 0 (docs/quality.md, "Long runs"). An affine map (h31 = h32 = 0) has
// no such term; a down-looking camera's perspective within one frame is a fraction of a
// pixel for tilts of a few tenths of a degree.
enum class MotionModel { Homography, Affine };

// The 6-unknown affine least-squares fit (h31 = h32 = 0, h33 = 1) on Hartley-normalised
// coordinates; nullopt for fewer than 3 pairs, a degenerate (collinear) point set or a
// singular result.
std::optional<Homography> estimate_affine_lsq(const std::vector<PointPair>& pairs);

// estimate_homography_dlt or estimate_affine_lsq.
std::optional<Homography> estimate_motion_lsq(const std::vector<PointPair>& pairs, MotionModel model);

// cv::estimateAffine2D (RANSAC or LMedS, refined on the inliers) as a Homography with
// h31 = h32 = 0; `inliers` as for estimate_homography_robust.
std::optional<Homography> estimate_affine_robust(const std::vector<PointPair>& pairs, RobustMethod method,
                                                 double ransac_threshold_px, std::vector<bool>* inliers);

std::optional<MotionModel> parse_motion_model(const std::string& s);  // "homography", "affine"

// H·(x, y, 1) de-homogenised. A point mapped to infinity gives ±inf / NaN components.
Eigen::Vector2d project(const Homography& h, const Eigen::Vector2d& p);

// The error metric used against ground truth: the mean Euclidean distance between
// a(x) and b(x) over a 5×5 grid of points spread evenly over the image
// (x = i·(w−1)/4, y = j·(h−1)/4, i, j = 0..4, so the four corners are included).
double mean_corner_error(const Homography& a, const Homography& b, cv::Size image);

// Helpers.
// H / h33 (returned unchanged if h33 is 0).
Homography normalised(const Homography& h);
Homography from_cv(const cv::Mat& h);    // any 3×3 floating-point cv::Mat
cv::Mat to_cv(const Homography& h);      // 3×3 CV_64F
// True if all nine entries are finite and h33 ≠ 0.
bool is_valid(const Homography& h);

}  // namespace uwme::host
