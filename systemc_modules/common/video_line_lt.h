#pragma once
// The loosely-timed video protocol (docs/tlm.md): the camera (testbench/pal_source_lt.h)
// sends each active row of a field as one write transaction of W bytes at address
// row·W to the frame grabber (frame_grabber/frame_grabber_lt.h), which passes it on to
// the corner detector (corner_detector/corner_detector_lt.h); the annotated delay is the
// time of the row's last sample. This extension carries the camera's timing of the row.
#include <systemc>

#include "systemc_modules/common/lt_transport.h"

namespace uwme::tlmv {

struct VideoLineExtension : Message<VideoLineExtension> {
  int image = 0;            // index of the image in the stream
  int row = 0;              // active row, 0 .. H − 1
  bool last_row = false;
  sc_core::sc_time vsync;   // when the field's vsync was sampled
};

}  // namespace uwme::tlmv

namespace uwme::tlmv {

// The line `trans` carries if it is one (a write of `width` bytes with its extension);
// otherwise nullptr, and `trans` answers with an error.
inline const VideoLineExtension* video_line_of(tlm::tlm_generic_payload& trans, int width) {
  const auto* line = trans.get_extension<VideoLineExtension>();
  const bool ok = line != nullptr && trans.is_write() && trans.get_data_length() == static_cast<unsigned int>(width);
  trans.set_response_status(ok ? tlm::TLM_OK_RESPONSE : tlm::TLM_GENERIC_ERROR_RESPONSE);
  return ok ? line : nullptr;
}

}  // namespace uwme::tlmv
