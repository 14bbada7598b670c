#include "systemc_modules/corner_detector/corner_detector_lt.h"

#include <algorithm>
#include <cstring>

#include "reference_model/timing.h"
#include "systemc_modules/common/video_line_lt.h"

namespace uwme::tlmv {

CornerDetectorLt::CornerDetectorLt(const sc_core::sc_module_name& name, const AcceleratorParams& params, int width,
                                   int height)
    : sc_core::sc_module(name), params_(params.corner), field_(height, width, CV_8UC1, cv::Scalar(0)) {
  params_.margin = std::max(params_.margin, required_corner_margin(params.match));
  video.register_b_transport(this, &CornerDetectorLt::video_line);
}

std::uint64_t CornerDetectorLt::latency_cycles() const {
  return static_cast<std::uint64_t>(timing::corner_latency_cycles(field_.cols));
}

void CornerDetectorLt::video_line(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  const VideoLineExtension* line = video_line_of(trans, field_.cols);
  if (line == nullptr || line->row >= field_.rows) {
    trans.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  std::memcpy(field_.ptr(line->row), trans.get_data_ptr(), trans.get_data_length());
  if (!line->last_row) return;
  list_.image = line->image;
  list_.last_pixel = sc_core::sc_time_stamp() + delay;
  list_.corners = detect(field_);
  list_.end_of_field_cycles = static_cast<std::uint64_t>(timing::corner_end_of_field_cycles(params_.n_points));
  list_.latency_cycles = latency_cycles();
  send(list, list_, delay);
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace uwme::tlmv
