#include "host_model/mosaic_controller.h"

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
  started_ = true;
}

Homography MosaicController::prediction(int ahead) const {
  if (!params_.predict) return Homography::Identity();
  if (params_.predict_velocity) {
    const Homography step = prev_mHc_.inverse() * last_mHc_;  // frame k−1 -> frame k−2
    Homography pose = last_mHc_;
    for (int i = 0; i < ahead; ++i) pose = pose * step;
    if (pose.allFinite()) return normalised(ref_.mHr.inverse() * pose);
  }
  return normalised(ref_.mHr.inverse() * last_mHc_);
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
                      kept_pairs >= params_.min_pairs;
  if (usable) {
    u.rHc = normalised(*rHc_estimate);
    u.mHc = normalised(against.mHr * u.rHc);
    u.mosaic_updated = mosaic_.add(current, u.mHc);
    u.status = "ok";
  } else {
    u.mHc = last_mHc_;
    u.rHc = normalised(against.mHr.inverse() * u.mHc);
    u.mosaic_updated = false;
    u.status = "few_pairs";
  }
  poses_[frame] = u.mHc;
  prev_mHc_ = last_mHc_;
  last_mHc_ = u.mHc;
  last_frame_ = frame;

  u.overlap = overlap_fraction(u.rHc, current.size(), against.image.size());
  // Does the newest reference (already decided for the next frame when the decision
  // lags) still overlap this frame?
  const double overlap_newest =
      older ? overlap_fraction(normalised(ref_.mHr.inverse() * u.mHc), current.size(), ref_.image.size()) : u.overlap;
  // Few kept pairs say the matched reference has stopped working: not news once it has
  // been replaced.
  const bool renew = usable && kept_pairs < params_.renew_below_kept && !older;

  switch (params_.mode) {
    case ReferenceMode::Previous:
      ref_ = ReferenceImage{grey_copy(current), u.mHc, frame, "frame"};
      u.new_reference = true;
      break;
    case ReferenceMode::Keyframe:
    case ReferenceMode::Mosaic:
      if (overlap_newest < params_.overlap_threshold || renew) {
        cv::Mat img = params_.mode == ReferenceMode::Keyframe
                          ? grey_copy(current)
                          : mosaic_.cut(u.mHc, current.size(), grey_copy(current));
        ref_ = ReferenceImage{img, u.mHc, frame,
                              params_.mode == ReferenceMode::Keyframe ? "frame" : "mosaic"};
        u.new_reference = true;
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
