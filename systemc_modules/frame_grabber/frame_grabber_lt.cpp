#include "systemc_modules/frame_grabber/frame_grabber_lt.h"

#include "systemc_modules/common/video_line_lt.h"

namespace uwme::tlmv {

FrameGrabberLt::FrameGrabberLt(const sc_core::sc_module_name& name, int width, int height)
    : sc_core::sc_module(name), width_(width), height_(height) {
  video.register_b_transport(this, &FrameGrabberLt::video_line);
  control.register_b_transport(this, &FrameGrabberLt::release);
}

void FrameGrabberLt::video_line(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  const VideoLineExtension* line = video_line_of(trans, width_);
  if (line == nullptr || line->row >= height_) {
    trans.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  const int k = line->image, m = k % kMemories;
  if (line->row == 0) {
    capturing_ = k;
    field_ = FieldLt();
    field_.image = k;
    field_.memory = m;
    field_.stored = !memories_.held(m);  // else frame k − 2's image is not up yet
    if (field_.stored) memories_.hold(m);
    field_.vsync = line->vsync;
    send(status, field_, delay);
  }
  if (k != capturing_) {  // a line without its field's first line
    trans.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  if (field_.stored) {
    sc_core::sc_time write_delay = sc_core::SC_ZERO_TIME;  // hidden behind the grabber's FIFO
    transport(m == 0 ? mem0 : mem1, tlm::TLM_WRITE_COMMAND, static_cast<std::uint64_t>(line->row) * width_,
              trans.get_data_ptr(), trans.get_data_length(), write_delay);
  }
  const bool last = line->last_row;
  if (last) {
    field_.complete = true;
    field_.last_pixel = sc_core::sc_time_stamp() + delay;
    send(status, field_, delay);
  }
  transport(detector, trans, delay);
  if (last) capturing_ = -1;
}

void FrameGrabberLt::release(tlm::tlm_generic_payload& trans, sc_core::sc_time& /*delay*/) {
  const std::uint64_t m = trans.get_address();
  if (!trans.is_write() || m >= static_cast<std::uint64_t>(kMemories)) {
    trans.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  memories_.release(static_cast<int>(m));
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace uwme::tlmv
