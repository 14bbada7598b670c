#pragma once
// Loosely-timed view of the corner detector (thesis 6.2.1; RTL view corner_detector.h):
//   video  the field's lines as the frame grabber passes them on (common/video_line_lt.h),
//          kept as the detector's own copy of the field (stored in a frame memory or not);
//   list   at the field's last line, untimed computation on the reference model's kernel
//          (detect_corners, the specification the RTL is bit-exact with), sent to the
//          board controller (CornerListLt) with the RTL's cycle behaviour as its timing:
//          the list is complete timing::corner_end_of_field_cycles(N) pixel clocks after
//          the field's last pixel (8 clocks of drain, N of read-out, 2 of hand-over;
//          docs/timing.md).
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include "reference_model/accelerator.h"
#include "systemc_modules/common/lt_transport.h"

namespace uwme::tlmv {

// A field's corner list, as the SPE array reads it out to the board.
struct CornerListLt : Message<CornerListLt> {
  int image = 0;
  sc_core::sc_time last_pixel;            // the field's last pixel
  std::vector<Corner> corners;            // best first
  std::uint64_t end_of_field_cycles = 0;  // pixel clocks after the last pixel
  std::uint64_t latency_cycles = 0;       // eq. 6.13, pixel arrival -> its P (for report.json)
};

class CornerDetectorLt : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<CornerDetectorLt> video{"video"};
  tlm_utils::simple_initiator_socket<CornerDetectorLt> list{"list"};

  CornerDetectorLt(const sc_core::sc_module_name& name, const AcceleratorParams& params, int width, int height);

  // Eq. 6.13 for this field width (pixel clocks).
  std::uint64_t latency_cycles() const;
  // The list of one field (CV_8UC1, W x H), untimed.
  std::vector<Corner> detect(const cv::Mat& field) const { return detect_corners(field, params_); }

 private:
  void video_line(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);

  CornerParams params_;  // with the margin that keeps every search window inside the image
  cv::Mat field_;
  CornerListLt list_;
};

}  // namespace uwme::tlmv
