#pragma once
// The PAL camera of the testbench, loosely-timed view (pin view: pal_source.h). The same
// parameters and field timing (pal_timing()), the same frame callback: each image is
// sent to the board's frame grabber as one TLM transaction per active row
// (systemc_modules/common/video_line_lt.h), issued at the time of the row's last active
// sample — the edge at which the pin view's last pixel of that row would be sampled — as
// the initiator's local time under a quantum keeper.
// Images go into field 1 of each PAL frame (25 images/s, fields_per_image = 2) or into
// every field (50 images/s, fields_per_image = 1: fields of 313 and 312 lines alternate,
// with the active rows on the same lines from each field's vsync, as in the pin view);
// faults of the pin view are not modelled (a config error for the TLM view).
#include <functional>

#include <opencv2/core.hpp>
#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

#include "systemc_modules/common/sc_compat.h"
#include "testbench/pal_source.h"

namespace uwme::tb {

class PalSourceLt : public sc_core::sc_module {
 public:
  using FrameCallback = std::function<bool(cv::Mat& frame)>;  // false: no more frames

  tlm_utils::simple_initiator_socket<PalSourceLt> socket{"socket"};

  UWME_SC_HAS_PROCESS(PalSourceLt);
  PalSourceLt(const sc_core::sc_module_name& name, const PalSourceParams& params);

  void set_frame_callback(FrameCallback callback) { callback_ = std::move(callback); }
  const PalTiming& timing() const { return timing_; }
  int frames_sent() const { return frames_sent_; }
  std::uint64_t transactions() const { return transactions_; }

 private:
  void run();

  PalSourceParams params_;
  PalTiming timing_;
  FrameCallback callback_;
  int frames_sent_ = 0;
  std::uint64_t transactions_ = 0;
};

}  // namespace uwme::tb
