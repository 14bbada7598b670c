#pragma once
// Loosely-timed view of the corner detector (thesis 6.2.1; RTL view corner_detector.h):
// untimed computation on the reference model's kernel (detect_corners, the
// specification the RTL is bit-exact with), run on the field as the frame buffer holds
// it, with the RTL's cycle behaviour as its annotated latency: the list is complete
// timing::corner_end_of_field_cycles(N) pixel clocks after the field's last pixel
// (8 clocks of drain, N of read-out, 2 of hand-over; docs/timing.md).
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "reference_model/accelerator.h"

namespace uwme::tlmv {

struct CornerListLt {
  std::vector<Corner> corners;     // best first, as the SPE array reads them out
  std::uint64_t end_of_field_cycles = 0;  // pixel clocks after the last pixel
  std::uint64_t latency_cycles = 0;       // eq. 6.13, pixel arrival -> its P (for report.json)
};

class CornerDetectorLt {
 public:
  explicit CornerDetectorLt(const AcceleratorParams& params);
  CornerListLt detect(const cv::Mat& field) const;  // CV_8UC1, W x H (may alias the frame buffer)

 private:
  CornerParams params_;  // with the margin that keeps every search window inside the image
};

}  // namespace uwme::tlmv
