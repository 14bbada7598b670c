#pragma once
// The host's work for one frame (thesis 4.2.2, fig. 4.5): take the accelerator's point
// pairs and the current image, reject outliers by texture (4.4), estimate rHc from the
// kept pairs (eq. 4.5), let the mosaic controller update mHc and the mosaic, and hand
// back the next reference image with its a-priori motion (eq. 4.3). The same code runs
// behind every accelerator view.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "host_model/homography.h"
#include "host_model/mosaic_controller.h"
#include "host_model/texture.h"

namespace uwme::host {

enum class Estimator { Dlt, Ransac, Lmeds };

struct HostParams {
  // Pairs whose predicted position (the prediction this frame's search windows were
  // centred with, eq. 4.3) lies less than window_margin_px inside the part of the
  // reference where a correlation window fits ([α, W−1−α] × [α, H−1−α], α = corr_half)
  // cannot hold the true match: the accelerator clamped their search window into the
  // image, or the point is not in the reference at all. They are dropped before texture
  // rejection (kept = false, similarity NaN). A negative margin keeps every pair.
  int corr_half = 7;
  double window_margin_px = 2.0;
  bool outlier_rejection = true;
  TextureParams texture;
  Estimator estimator = Estimator::Dlt;
  // After the start estimate (DLT or the robust estimator's), keep the texture-kept
  // pairs whose reprojection residual is within max(refine_px, refine_sigma · σ)
  // (σ = 1.4826 · median residual of them all), fit the DLT to those, and repeat until
  // the set no longer changes (at most 10 rounds); refine_px ≤ 0: off. A robust start
  // can use refine_sigma = 0 (the gate is then the accuracy asked for); a DLT start on
  // contaminated pairs needs the σ term, or a biased start would drop everything.
  double refine_px = 0;
  double refine_sigma = 3.0;
  double ransac_threshold_px = 2.0;
  // What the estimate may be: a full homography (eq. 4.4), or an affine map (h31 = h32 = 0)
  // whose chained poses do not accumulate perspective (homography.h).
  MotionModel motion_model = MotionModel::Homography;
  // Estimate from each kept pair's sub-pixel reference position (subpixel.h) instead of
  // the accelerator's integer one; pairs.csv keeps the accelerator's.
  bool subpixel = false;
  ControllerParams controller;
};

// A pair as the accelerator sends it (integer positions, PPE score).
struct AcceleratorPair {
  int point = 0;  // index of the corner in the SPE array's order
  int cx = 0, cy = 0, rx = 0, ry = 0;
  int score_fixed = 0;
};

// What the board's texture unit decided for a frame (partition.texture = board,
// reference_model/texture_unit.h), per pair in the order the accelerator sent them.
struct BoardTextureDecision {
  std::vector<double> similarity;  // the unit's C as a fraction (2^-16 units); NaN when outside
  std::vector<bool> kept, outside;
  // The board keeps its threshold (only the flags go up): NaN.
  double threshold = std::numeric_limits<double>::quiet_NaN();
};

struct HostFrameResult {
  ReferenceImage reference;          // what this frame was matched against
  std::vector<double> similarity;    // texture similarity per pair (NaN when rejection is off)
  std::vector<bool> kept;            // per pair, after the window check and outlier rejection
  std::vector<bool> outside;         // per pair: dropped by the window check
  int outside_count = 0;             // pairs dropped by the window check
  int refined_out = 0;               // kept pairs dropped by the residual refinement
  double threshold = 0;              // texture threshold (NaN when off)
  int kept_count = 0;
  std::optional<Homography> estimate;  // rHc from the kept pairs, if any
  FrameUpdate update;
  double host_wall_us = 0;           // measured time of this frame's host work
};

class HostSoftware {
 public:
  HostSoftware(HostParams params, cv::Size frame_size);

  void first_frame(const cv::Mat& frame0);
  const ReferenceImage& reference() const { return controller_.reference(); }
  Homography prediction(int ahead = 1) const { return controller_.prediction(ahead); }
  // Frame k against the reference and prediction the host sent for it: `matched` and
  // `predicted` (the window check's); the first form takes reference() and prediction(),
  // which are those when the host's decision does not lag.
  HostFrameResult process(int frame, const cv::Mat& current, const std::vector<AcceleratorPair>& pairs);
  // `board`: the texture unit's decision, which replaces the host's window check and
  // texture rejection (the rest is the same code).
  HostFrameResult process(int frame, const cv::Mat& current, const std::vector<AcceleratorPair>& pairs,
                          const ReferenceImage& matched, const Homography& predicted,
                          const BoardTextureDecision* board = nullptr);
  const MosaicController& controller() const { return controller_; }
  const HostParams& params() const { return params_; }

 private:
  // Keeps the texture-kept pairs that agree with the estimate (see the .cpp); inliers
  // is the start's verdict (all true after a DLT start).
  void window_check(HostFrameResult& r, const std::vector<AcceleratorPair>& pairs, const Homography& predicted) const;
  void reject_by_texture(HostFrameResult& r, int frame, const cv::Mat& current,
                         const std::vector<AcceleratorPair>& pairs);
  // The gate judges the accelerator's own positions (`matched_at`, what pairs.csv holds
  // and the quality figures rate) at refine_px; the fits use `candidates`.
  void select_consistent(HostFrameResult& r, const std::vector<PointPair>& candidates,
                         const std::vector<Eigen::Vector2d>& matched_at,
                         const std::vector<std::size_t>& candidate_index, std::vector<bool> inliers) const;

  HostParams params_;
  MosaicController controller_;
  // Texture energy maps kept across frames: the reference's while it serves (it is the
  // same image for many frames), and the current frame's, which a reference taken from
  // that frame's raw image reuses.
  struct ReferenceEnergies {
    int frame = -1;
    std::string source;
    const unsigned char* data = nullptr;
    TextureEnergies maps;
  };
  struct FrameEnergies {
    int frame = -1;
    TextureEnergies maps;
  };
  ReferenceEnergies reference_energy_;
  FrameEnergies current_energy_;
};

std::optional<Estimator> parse_estimator(const std::string& s);

}  // namespace uwme::host
