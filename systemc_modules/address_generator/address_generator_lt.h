#pragma once
// Loosely-timed view of the address generator (thesis 6.2.6, eq. 4.3, eq. 6.11; RTL view
// address_generator.h): the block between the frame memories and the matcher.
//   control  from the board controller: which frame memory is the current image (the
//            memory switch's selection, address kSelectAddr, one word) and the
//            prediction registers (address kPredictionAddr, the host's nine Q39.24
//            words as board_protocol.h lays them out);
//   windows  from the matcher, one message per point (WindowFetchLt): the search centre
//            r̃c = rHc(k−1)·c̃ projected and clamped so the whole search window lies in
//            the image, the two images the windows are read from (DMI to the current
//            frame memory and the reference memory), and the RTL's cycles for loading
//            them: ⌈(x mod 4 + w) / 4⌉ words per row of width w starting at column x,
//            one word per fc clock through the 4-byte window-buffer port
//            (timing::point_load_words), the first point timing::kFirstFetchOverheadCycles more.
#include <cstdint>

#include <opencv2/core.hpp>
#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include "reference_model/accelerator.h"
#include "reference_model/prediction.h"
#include "systemc_modules/common/lt_transport.h"
#include "systemc_modules/frame_grabber/frame_grabber_lt.h"

namespace uwme::tlmv {

// The windows of one point, as the matcher asks for them.
struct WindowFetchLt : Message<WindowFetchLt> {
  cv::Point point;                      // in: the corner in the current image
  cv::Point search_centre;              // out: eq. 4.3, clamped
  const cv::Mat* current = nullptr;     // out: W x H views of the frame memories (DMI)
  const cv::Mat* reference = nullptr;
  std::uint64_t load_words = 0;         // out: window-buffer words of its two windows
};

class AddressGeneratorLt : public sc_core::sc_module {
 public:
  static constexpr std::uint64_t kSelectAddr = 0, kPredictionAddr = 64;

  tlm_utils::simple_target_socket<AddressGeneratorLt> control{"control"}, windows{"windows"};
  tlm_utils::simple_initiator_socket<AddressGeneratorLt> cur_mem0{"cur_mem0"}, cur_mem1{"cur_mem1"},
      ref_mem{"ref_mem"};

  AddressGeneratorLt(const sc_core::sc_module_name& name, const MatchParams& match, int width, int height);

  const FixedHomography& prediction() const { return prediction_; }
  int current_memory() const { return current_; }

 private:
  void end_of_elaboration() override;
  void write_register(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  void fetch(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);

  MatchParams match_;
  int width_ = 0, height_ = 0;
  static constexpr int kReference = FrameGrabberLt::kMemories;
  cv::Mat memory_[kReference + 1];  // frame memories 0, 1, the reference memory (DMI)
  int current_ = 0;     // the frame memory holding the current image
  FixedHomography prediction_ = FixedHomography::identity();
};

}  // namespace uwme::tlmv
