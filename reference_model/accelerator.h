#pragma once
// One frame of the accelerator (thesis fig. 6.1) in the reference model: corners of
// the current image, then a full MNCC search for each of them in the reference image.
// The RTL and TLM views must produce exactly this, frame by frame.
#include <vector>

#include <opencv2/core.hpp>

#include "reference_model/corner_detector.h"
#include "reference_model/mncc.h"
#include "reference_model/prediction.h"

namespace uwme {

struct AcceleratorParams {
  CornerParams corner;
  MatchParams match;
  bool prefilter = false;  // smooth both matching images (corners use raw pixels)
};

struct AcceleratorFrame {
  std::vector<Corner> corners;       // best first, as the SPE array holds them
  std::vector<MatchResult> matches;  // one per corner, same order; empty without reference
};

// `reference` empty: the first frame, corners only. `prediction` null: search windows
// centred on the points themselves.
AcceleratorFrame run_accelerator(const cv::Mat& current, const cv::Mat& reference,
                                 const FixedHomography* prediction, const AcceleratorParams& params);

// The corner margin that keeps every point's search window inside the image.
inline int required_corner_margin(const MatchParams& m) { return search_half(m); }

}  // namespace uwme
