#include "host_model/mosaic_controller.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace uwme::host {

namespace {

cv::Mat grey_copy(const cv::Mat& img) {
  if (img.channels() == 1) return img.clone();
  cv::Mat g;
  cv::cvtColor(img, g, img.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return g;
}

}  // namespace

MosaicController::MosaicController(ControllerParams params, cv::Size frame_size)
    : params_(params), frame_size_(frame_size) {
  if (frame_size.width <= 0 || frame_size.height <= 0)
    throw std::invalid_argument("MosaicController: frame size must be positive");
}

void MosaicController::start(const cv::Mat& frame0) {
  if (frame0.empty()) throw std::invalid_argument("MosaicController::start: empty frame");
  mosaic_ = Mosaic(16384, params_.blend);
  poses_.clear();
  const Homography id = Homography::Identity();
  mosaic_.add(frame0, id);
  poses_[0] = id;
  last_mHc_ = id;
  prev_mHc_ = id;
  last_frame_ = 0;
  ref_ = ReferenceImage{grey_copy(frame0), id, 0, "frame"};
  anchors_.clear();
  last_closure_ = -1;
  add_anchor(0, ref_.image, id);
  started_ = true;
}

void MosaicController::add_anchor(int frame, const cv::Mat& grey, const Homography& mHc) {
  if (!params_.reanchor || params_.mode == ReferenceMode::Previous) return;
  if (best_anchor(mHc, frame, -1) != nullptr) return;  // an earlier anchor covers this view
  anchors_.push_back(Anchor{frame, grey, mHc});
}

const MosaicController::Anchor* MosaicController::best_anchor(const Homography& mHc, int newest, int skip) const {
  const Anchor* best = nullptr;
  double best_overlap = params_.anchor_overlap;
  for (const Anchor& a : anchors_) {
    if (a.frame > newest) break;  // in frame order
    if (a.frame == skip) continue;
    const double o = overlap_fraction(normalised(a.mHc.inverse() * mHc), frame_size_, a.image.size());
    if (o >= best_overlap) {
      best = &a;
      best_overlap = o;
    }
  }
  return best;
}

std::optional<MosaicController::Reanchoring> MosaicController::try_reanchor(const cv::Mat& grey, const Homography& mHc,
                                                                           int newest, int skip) const {
  const Anchor* a = best_anchor(mHc, newest, skip);
  if (a == nullptr) return std::nullopt;
  const std::optional<Reacquired> r = reacquire(grey, a->image, normalised(a->mHc.inverse() * mHc), params_.reacquire);
  if (!r) return std::nullopt;
  return Reanchoring{a, *r};
}

Homography MosaicController::commit(const Reanchoring& found, FrameUpdate& u) {
  u.new_reference = true;
  u.anchor = found.anchor->frame;
  u.anchor_shift_px = found.result.shift.norm();
  return normalised(found.anchor->mHc * found.result.aHc);
}

Homography MosaicController::velocity_step() const {
  return prev_mHc_.inverse() * last_mHc_;  // frame k−1 -> frame k−2
}

Homography MosaicController::prediction(int ahead) const {
  if (!params_.predict) return Homography::Identity();
  // A track that has gone wild (a wrong estimate the thesis' host accepted) can give a
  // pose whose prediction is no homography the board can hold (h33 = 0, entries beyond
  // its Q39.24 words): then the next simpler one is sent.
  const auto usable_prediction = [](const Homography& h) -> std::optional<Homography> {
    if (!h.allFinite() || h(2, 2) == 0.0) return std::nullopt;
    const Homography n = normalised(h);
    if (!n.allFinite() || n.cwiseAbs().maxCoeff() > 1e9) return std::nullopt;
    return n;
  };
  if (params_.predict_velocity) {
    const Homography step = velocity_step();
    Homography pose = last_mHc_;
    for (int i = 0; i < ahead; ++i) pose = pose * step;
    if (const auto p = usable_prediction(ref_.mHr.inverse() * pose)) return *p;
  }
  if (const auto p = usable_prediction(ref_.mHr.inverse() * last_mHc_)) return *p;
  return Homography::Identity();
}

namespace {

// Scale of a frame-to-frame motion at the image centre (the square root of its area ratio).
double centre_scale(const Homography& step, const Eigen::Vector2d& c) {
  const Eigen::Vector2d p = project(step, c);
  Eigen::Matrix2d j;
  j.col(0) = project(step, c + Eigen::Vector2d(1, 0)) - p;
  j.col(1) = project(step, c + Eigen::Vector2d(0, 1)) - p;
  return std::sqrt(std::abs(j.determinant()));
}

}  // namespace

Eigen::Vector2d MosaicController::centre() const {
  return {0.5 * (frame_size_.width - 1), 0.5 * (frame_size_.height - 1)};
}

Homography MosaicController::carried_pose() const {
  // Through a frame without an estimate the motion goes on (host.predict_velocity) or the
  // camera stands still (eq. 4.3's assumption). Carried on, the last step keeps its
  // rotation and translation but not its scale change: over a long gap a compounded scale
  // would blow up, while an AUV's altitude changes slowly.
  if (!params_.predict_velocity) return last_mHc_;
  Homography step = normalised(velocity_step());
  const double s = centre_scale(step, centre());
  if (std::isfinite(s) && s > 0) {
    Homography unscale = Homography::Identity();  // scaling by 1/s about the image centre
    unscale(0, 0) = unscale(1, 1) = 1.0 / s;
    unscale.block<2, 1>(0, 2) = (1.0 - 1.0 / s) * centre();
    step = unscale * step;
  }
  // A step that is no camera motion between two frames (a wrong estimate the thesis' host
  // accepted) is not carried on.
  if (!maps_near(step) || (project(step, centre()) - centre()).norm() > std::max(frame_size_.width, frame_size_.height))
    return last_mHc_;
  const Homography carried = normalised(last_mHc_ * step);
  return carried.allFinite() && carried(2, 2) != 0.0 ? carried : last_mHc_;
}

bool MosaicController::maps_near(const Homography& h) const {
  // The frame's corners land in front of the camera (w > 0) and within ten frame sizes.
  const double reach = 10.0 * std::max(frame_size_.width, frame_size_.height);
  for (const double x : {-0.5, frame_size_.width - 0.5})
    for (const double y : {-0.5, frame_size_.height - 0.5}) {
      const Eigen::Vector3d q = h * Eigen::Vector3d(x, y, 1.0);
      if (!(q.z() > 0) || !(std::abs(q.x() / q.z()) < reach) || !(std::abs(q.y() / q.z()) < reach)) return false;
    }
  return true;
}

bool MosaicController::plausible(const Homography& mHc) const {
  // A camera over the seabed does not change its altitude by more than max_scale_step
  // from one video frame to the next; a few pairs agreeing on such a motion are wrong.
  if (params_.max_scale_step <= 0) return true;
  const double s = centre_scale(normalised(last_mHc_.inverse() * mHc), centre());
  return std::isfinite(s) && s <= params_.max_scale_step && s >= 1.0 / params_.max_scale_step;
}

bool MosaicController::recover(int frame, const cv::Mat& grey, bool usable, const ReferenceImage& against,
                               FrameUpdate& u) {
  // A frame with few pairs whose estimate agrees with the motion so far (within the
  // accelerator's search reach) is weak, not lost: right after a loop closure, say, its
  // pairs are against an old anchor and fewer.
  const Homography carried = carried_pose();
  if (usable && (project(u.mHc, centre()) - project(carried, centre())).norm() <= params_.reacquire.trust_px)
    return false;
  // Where does the frame lie, seen against the anchor covering most of the believed view?
  // Believed: the pairs' estimate (if any) and the motion carried on (a few pairs can
  // agree on a wrong motion); the better re-acquisition wins.
  std::optional<Reanchoring> best = try_reanchor(grey, u.mHc, frame, -1);
  if (usable)
    if (const std::optional<Reanchoring> other = try_reanchor(grey, carried, frame, -1))
      if (!best || other->result.score > best->result.score) best = other;
  if (!best) return false;
  const Homography found = normalised(best->anchor->mHc * best->result.aHc);
  // With an estimate, only a disagreement beyond a pair's accuracy (at the image centre)
  // overrides it.
  if (usable && (project(found, centre()) - project(u.mHc, centre())).norm() <= params_.reacquire.min_correction_px)
    return false;
  commit(*best, u);  // (its pose is `found`)
  u.mHc = found;
  u.rHc = normalised(against.mHr.inverse() * u.mHc);
  // The found frame itself is the next reference: the anchor may be old (another heading,
  // another altitude), the next frame is close to this one.
  ref_ = ReferenceImage{grey, u.mHc, frame, "frame"};
  return true;
}

bool MosaicController::close_loop(int frame, const cv::Mat& grey, FrameUpdate& u) {
  // The loop closes where an old anchor covers the view: matched against it, the next
  // frames' poses come from the anchor's instead of the chain's. Not the anchor that has
  // just stopped serving (the next reference is new), and one closure per interval.
  if (!params_.reanchor || frame - params_.reanchor_gap < 0 ||
      (last_closure_ >= 0 && frame - last_closure_ < params_.reanchor_interval))
    return false;
  const int skip = ref_.source == "frame" ? ref_.frame : -1;
  const std::optional<Reanchoring> closing = try_reanchor(grey, u.mHc, frame - params_.reanchor_gap, skip);
  if (!closing) return false;
  const Homography correction = normalised(commit(*closing, u) * u.mHc.inverse());
  const Anchor& a = *closing->anchor;
  ref_ = ReferenceImage{a.image, a.mHc, a.frame, "frame"};
  last_closure_ = frame;
  // The next prediction starts from the corrected pose, at the same velocity.
  last_mHc_ = normalised(correction * last_mHc_);
  prev_mHc_ = normalised(correction * prev_mHc_);
  return true;
}

FrameUpdate MosaicController::update(int frame, const cv::Mat& current,
                                     const std::optional<Homography>& rHc_estimate, int kept_pairs,
                                     const ReferenceImage* matched) {
  if (!started_) throw std::logic_error("MosaicController::update before start");
  if (current.empty()) throw std::invalid_argument("MosaicController::update: empty frame");
  // A frame matched against no image (its command said "no reference") keeps the motion.
  const bool older = matched != nullptr && !matched->image.empty() &&
                     (matched->frame != ref_.frame || matched->source != ref_.source ||
                      matched->image.data != ref_.image.data);
  const ReferenceImage& against = older ? *matched : ref_;
  FrameUpdate u;
  const bool usable = rHc_estimate.has_value() && is_valid(*rHc_estimate) &&
                      kept_pairs >= params_.min_pairs && plausible(normalised(against.mHr * *rHc_estimate));
  if (usable) {
    u.rHc = normalised(*rHc_estimate);
    u.mHc = normalised(against.mHr * u.rHc);
    u.status = "ok";
  } else {
    u.mHc = carried_pose();
    u.rHc = normalised(against.mHr.inverse() * u.mHc);
    u.status = "few_pairs";
  }
  const cv::Mat grey = grey_copy(current);
  // Few kept pairs say the matched reference has stopped working (not news once it has
  // been replaced); matching is failing when there is no estimate or it rests on few pairs
  // (a few pairs can agree on a wrong motion when the true one left the search windows).
  const bool weak = usable && kept_pairs < params_.renew_below_kept && !older;
  const bool failing = !usable || weak;
  const bool recovered = failing && params_.reanchor && params_.mode != ReferenceMode::Previous &&
                         recover(frame, grey, usable, against, u);
  u.mosaic_updated = usable && mosaic_.add(current, u.mHc);
  poses_[frame] = u.mHc;
  // After a recovery the velocity is the one from before (not the jump to the found pose).
  prev_mHc_ = recovered ? normalised(u.mHc * velocity_step().inverse()) : last_mHc_;
  last_mHc_ = u.mHc;
  last_frame_ = frame;

  u.overlap = overlap_fraction(u.rHc, current.size(), against.image.size());
  if (recovered) return u;  // the next reference is the found frame
  // Does the newest reference (already decided for the next frame when the decision
  // lags) still overlap this frame?
  const double overlap_newest =
      older ? overlap_fraction(normalised(ref_.mHr.inverse() * u.mHc), current.size(), ref_.image.size()) : u.overlap;

  switch (params_.mode) {
    case ReferenceMode::Previous:
      ref_ = ReferenceImage{grey, u.mHc, frame, "frame"};
      u.new_reference = true;
      break;
    case ReferenceMode::Keyframe:
    case ReferenceMode::Mosaic:
      // A frame without an estimate is no reference: its pose is a guess, its image may
      // be what hid the seabed (silt, a fish, a flash).
      if (usable && (overlap_newest < params_.overlap_threshold || weak)) {
        if (close_loop(frame, grey, u)) break;
        cv::Mat img = params_.mode == ReferenceMode::Keyframe ? grey : mosaic_.cut(u.mHc, current.size(), grey);
        ref_ = ReferenceImage{img, u.mHc, frame,
                              params_.mode == ReferenceMode::Keyframe ? "frame" : "mosaic"};
        u.new_reference = true;
        add_anchor(frame, grey, u.mHc);
      }
      break;
  }
  return u;
}

std::string to_string(ReferenceMode m) {
  switch (m) {
    case ReferenceMode::Mosaic: return "mosaic";
    case ReferenceMode::Keyframe: return "keyframe";
    case ReferenceMode::Previous: return "previous";
  }
  return "?";
}

std::optional<ReferenceMode> parse_reference_mode(const std::string& s) {
  for (ReferenceMode m : {ReferenceMode::Mosaic, ReferenceMode::Keyframe, ReferenceMode::Previous})
    if (to_string(m) == s) return m;
  return std::nullopt;
}

}  // namespace uwme::host
