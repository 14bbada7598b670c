#include "systemc_modules/corner_detector/corner_detector_lt.h"

#include <algorithm>

#include "reference_model/timing.h"

namespace uwme::tlmv {

CornerDetectorLt::CornerDetectorLt(const AcceleratorParams& params) : params_(params.corner) {
  params_.margin = std::max(params_.margin, required_corner_margin(params.match));
}

CornerListLt CornerDetectorLt::detect(const cv::Mat& field) const {
  CornerListLt out;
  out.corners = detect_corners(field, params_);
  out.end_of_field_cycles = static_cast<std::uint64_t>(timing::corner_end_of_field_cycles(params_.n_points));
  out.latency_cycles = static_cast<std::uint64_t>(timing::corner_latency_cycles(field.cols));
  return out;
}

}  // namespace uwme::tlmv
