#include "testbench/pal_source_lt.h"

#include <stdexcept>
#include <vector>

#include <tlm_utils/tlm_quantumkeeper.h>

#include "systemc_modules/common/video_line_lt.h"

namespace uwme::tb {

PalSourceLt::PalSourceLt(const sc_core::sc_module_name& name, const PalSourceParams& params)
    : sc_core::sc_module(name), params_(params), timing_(pal_timing(params)) {
  if (params.fault != PalFault::none) throw std::invalid_argument("PalSourceLt: video-timing faults are pin-level");
  SC_THREAD(run);
}

void PalSourceLt::run() {
  const sc_core::sc_time t = sc_core::sc_time(1.0 / params_.clock_hz, sc_core::SC_SEC);
  const double n = timing_.samples_per_line;
  const double frame_samples = n * (timing_.lines_field1 + timing_.lines_field2);
  // Image k's field start in pixel clocks, as the pin view sends it: field 1 of frame k
  // (fields_per_image = 2), or field k mod 2 + 1 of frame k / 2 (1: every field; field 2
  // starts lines_field1 lines after field 1, the fields alternate 313 and 312 lines).
  auto field_start_samples = [&](int k) {
    if (params_.fields_per_image == 2) return frame_samples * k;
    return frame_samples * (k / 2) + (k % 2 == 1 ? n * timing_.lines_field1 : 0.0);
  };
  tlm_utils::tlm_quantumkeeper qk;
  std::vector<std::uint8_t> line(static_cast<std::size_t>(params_.width));
  tlm::tlm_generic_payload trans;
  tlmv::VideoLineExtension ext;
  trans.set_extension(&ext);
  for (int k = 0;; ++k) {
    // The image is taken at the start of its field, as the pin view takes it.
    const sc_core::sc_time field_start = t * field_start_samples(k);
    if (field_start > sc_core::sc_time_stamp()) wait(field_start - sc_core::sc_time_stamp());
    qk.reset();
    cv::Mat frame;
    if (!callback_ || !callback_(frame)) break;
    if (frame.type() != CV_8UC1 || frame.cols != params_.width || frame.rows != params_.height)
      SC_REPORT_FATAL("uwme/tb/pal_source_lt", "frame of the wrong size or type");
    ext.image = k;
    ext.vsync = field_start + t;  // sample 0 of line 0, sampled at the first edge
    // The grabber takes a frame memory for the field at its first pixel (as the pin view
    // does): the kernel is there when the first line goes, so that a memory freed before
    // that pixel is free for it.
    const sc_core::sc_time first_pixel =
        field_start + t * (n * params_.first_active_line + timing_.h_active_start + 1);
    if (first_pixel > sc_core::sc_time_stamp()) wait(first_pixel - sc_core::sc_time_stamp());
    qk.reset();
    for (int r = 0; r < params_.height; ++r) {
      const int field_line = params_.first_active_line + r * timing_.line_step;
      const double last_sample = n * field_line + timing_.h_active_start + params_.width - 1;
      const sc_core::sc_time at = field_start + t * (last_sample + 1);
      const sc_core::sc_time now = sc_core::sc_time_stamp();
      sc_core::sc_time delay = at > now ? at - now : sc_core::SC_ZERO_TIME;
      std::copy(frame.ptr(r), frame.ptr(r) + params_.width, line.begin());
      ext.row = r;
      ext.last_row = r + 1 == params_.height;
      trans.set_command(tlm::TLM_WRITE_COMMAND);
      trans.set_address(static_cast<std::uint64_t>(r) * static_cast<std::uint64_t>(params_.width));
      trans.set_data_ptr(line.data());
      trans.set_data_length(static_cast<unsigned int>(line.size()));
      trans.set_streaming_width(static_cast<unsigned int>(line.size()));
      trans.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
      socket->b_transport(trans, delay);
      ++transactions_;
      if (trans.is_response_error()) SC_REPORT_ERROR("uwme/tb/pal_source_lt", "the board refused a video line");
      qk.set(delay);
      if (qk.need_sync()) qk.sync();
    }
    qk.sync();
    ++frames_sent_;
  }
  trans.clear_extension(&ext);
}

}  // namespace uwme::tb
