#pragma once
// The mosaic controller of the thesis (4.2.2, fig. 4.5; `host.reference`,
// docs/design.md#mosaic-controller-and-reference-modes):
// keeps the mosaic and the poses, chains the estimated motion into mosaic coordinates
// (eq. 4.1), gives the a-priori motion for the next frame (eq. 4.3) and chooses the
// reference image the accelerator matches the next frame against.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "host_model/homography.h"
#include "host_model/mosaic.h"
#include "host_model/reacquire.h"

namespace uwme::host {

enum class ReferenceMode { Mosaic, Keyframe, Previous };

struct ControllerParams {
  ReferenceMode mode = ReferenceMode::Mosaic;
  double overlap_threshold = 0.4;  // a new reference when overlap_fraction < this
  bool predict = true;             // a-priori rHc for the next frame; identity if false
  // Constant velocity: predict frame k at mHc(k−1)·mHc(k−2)⁻¹·mHc(k−1) (the last
  // frame-to-frame motion once more) instead of at mHc(k−1) (eq. 4.3: rHc(k−1)·c).
  bool predict_velocity = false;
  int min_pairs = 4;               // fewer kept pairs: the frame is not used
  // An estimate whose scale at the image centre changes by more than this factor from the
  // previous frame's pose is not used either (0: any).
  double max_scale_step = 0;
  // Mosaic / Keyframe: also a new reference when a usable frame kept fewer pairs than
  // this (the reference has stopped working for matching, whatever the overlap); 0: off.
  int renew_below_kept = 0;
  // Where frames overlap, the mosaic keeps the first frame's pixels (the thesis) or the
  // last's; a reference cut from the mosaic follows.
  MosaicBlend blend = MosaicBlend::UseFirst;
  // Anchors (Mosaic / Keyframe; reacquire.h): the raw image of a frame that became a
  // reference, kept with its pose wherever no earlier anchor covers anchor_overlap of the
  // view (so their number grows with the area covered, not with the run's length). At a
  // reference renewal an anchor at least reanchor_gap frames old that covers the view is
  // re-acquired and becomes the reference (the loop closes); after a frame with too few
  // pairs, or fewer than renew_below_kept, the anchor covering most of the believed view
  // is, at any age (recovery).
  bool reanchor = false;
  int reanchor_gap = 100;
  int reanchor_interval = 25;  // frames from one loop closure to the next attempt
  double anchor_overlap = 0.5;
  ReacquireParams reacquire;
};

struct ReferenceImage {
  cv::Mat image;
  Homography mHr = Homography::Identity();
  int frame = 0;
  std::string source;  // "frame": raw image of `frame`; "mosaic": cut at frame `frame`'s pose
};

struct FrameUpdate {
  Homography rHc = Homography::Identity();  // current → the reference it was matched against
  Homography mHc = Homography::Identity();  // current → mosaic (frame-0) coordinates
  double overlap = 1;           // overlap_fraction(rHc) of this frame with its reference
  bool mosaic_updated = false;  // the frame was composited into the mosaic
  bool new_reference = false;   // reference() changed for the next frame
  std::string status;           // "ok" or "few_pairs"
  // The anchor frame this frame was re-acquired against (its image is the next
  // reference), −1 if none, and the correction's length in the anchor's pixels.
  int anchor = -1;
  double anchor_shift_px = 0;
};

class MosaicController {
 public:
  MosaicController(ControllerParams params, cv::Size frame_size);

  // Frame 0: mHc = I, added to the mosaic, becomes the reference ("frame", 0). Resets
  // any previous state.
  void start(const cv::Mat& frame0);

  // The reference the accelerator uses for the next frame.
  const ReferenceImage& reference() const { return ref_; }

  // A-priori rHc for the next frame (eq. 4.3): mHr⁻¹·mHc(k−1), h33 = 1, when
  // `predict`; the identity otherwise. Right after a reference switch this is I.
  // `ahead` frames past the last one processed (2: the host's decision lags a frame,
  // host.decision_lag): the same pose, or with predict_velocity the last frame-to-frame
  // motion repeated `ahead` times.
  Homography prediction(int ahead = 1) const;

  // One frame. With an estimate and kept_pairs ≥ min_pairs: mHc(k) = mHr·rHc(k), the
  // frame is added to the mosaic ("use first"), status "ok". Otherwise the previous
  // motion is kept: mHc(k) = mHc(k−1), rHc = mHr⁻¹·mHc(k), the mosaic is not updated,
  // status "few_pairs". Then the next reference:
  //   Previous: always frame k's raw image (pose mHc(k));
  //   Mosaic / Keyframe: if overlap_fraction(rHc(k)) < overlap_threshold, a new
  //   reference at frame k's pose — Mosaic: cut from the mosaic (fill = frame k's raw
  //   image), Keyframe: frame k's raw image; else unchanged.
  // `matched`: the reference the frame was matched against, when that is no longer
  // reference() (the host's decision lags a frame): rHc and mHc are relative to it, and
  // the overlap rule then asks whether reference() still overlaps frame k.
  // Throws std::logic_error before start().
  FrameUpdate update(int frame, const cv::Mat& current, const std::optional<Homography>& rHc_estimate,
                     int kept_pairs, const ReferenceImage* matched = nullptr);

  const Mosaic& mosaic() const { return mosaic_; }
  // mHc of a processed frame; throws std::out_of_range for an unknown frame.
  const Homography& pose(int frame) const { return poses_.at(frame); }
  bool has_pose(int frame) const { return poses_.count(frame) != 0; }
  int last_frame() const { return last_frame_; }
  const ControllerParams& params() const { return params_; }
  std::size_t anchor_count() const { return anchors_.size(); }
  cv::Size frame_size() const { return frame_size_; }

 private:
  ControllerParams params_;
  cv::Size frame_size_;
  Mosaic mosaic_;
  ReferenceImage ref_;
  std::map<int, Homography> poses_;
  Homography last_mHc_ = Homography::Identity();
  Homography prev_mHc_ = Homography::Identity();  // the frame before last_mHc_'s
  int last_frame_ = -1;
  bool started_ = false;

  struct Anchor {
    int frame = 0;
    cv::Mat image;  // grey, raw
    Homography mHc;
  };
  std::vector<Anchor> anchors_;
  int last_closure_ = -1;  // frame of the last loop closure
  // The anchor of frame at most `newest` (and not `skip`) whose overlap with a view at
  // pose mHc is largest and at least anchor_overlap; nullptr if none.
  const Anchor* best_anchor(const Homography& mHc, int newest, int skip) const;
  struct Reanchoring {
    const Anchor* anchor;
    Reacquired result;
  };
  // Re-acquires `grey` (believed at pose mHc) against the best anchor up to frame
  // `newest` (not `skip`).
  std::optional<Reanchoring> try_reanchor(const cv::Mat& grey, const Homography& mHc, int newest, int skip) const;
  // Says in u that the frame was re-acquired against the anchor (the caller chooses the
  // next reference), and returns the re-acquired pose.
  Homography commit(const Reanchoring& found, FrameUpdate& u);
  // The last frame-to-frame motion: frame k−1 → frame k−2.
  Homography velocity_step() const;
  // The pose of a frame without an estimate.
  Homography carried_pose() const;
  bool plausible(const Homography& mHc) const;  // max_scale_step
  Eigen::Vector2d centre() const;               // of a frame, in its pixels
  // h maps the frame's corners in front of the camera and within ten frame sizes.
  bool maps_near(const Homography& h) const;
  // Recovery of a failing frame (u holds its pose so far); true when found: u's pose,
  // anchor and the next reference (the frame itself) are set.
  bool recover(int frame, const cv::Mat& grey, bool usable, const ReferenceImage& against, FrameUpdate& u);
  // Loop closure at a renewal; true when closed: the anchor is the next reference.
  bool close_loop(int frame, const cv::Mat& grey, FrameUpdate& u);
  void add_anchor(int frame, const cv::Mat& grey, const Homography& mHc);
};

std::string to_string(ReferenceMode m);                            // "mosaic", "keyframe", "previous"
std::optional<ReferenceMode> parse_reference_mode(const std::string& s);

}  // namespace uwme::host
