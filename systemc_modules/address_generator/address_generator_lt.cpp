#include "systemc_modules/address_generator/address_generator_lt.h"

#include <iterator>

#include "reference_model/mncc.h"
#include "reference_model/timing.h"
#include "systemc_modules/board_protocol/board_protocol.h"

namespace uwme::tlmv {

AddressGeneratorLt::AddressGeneratorLt(const sc_core::sc_module_name& name, const MatchParams& match, int width,
                                       int height)
    : sc_core::sc_module(name), match_(match), width_(width), height_(height) {
  control.register_b_transport(this, &AddressGeneratorLt::write_register);
  windows.register_b_transport(this, &AddressGeneratorLt::fetch);
}

void AddressGeneratorLt::end_of_elaboration() {
  tlm_utils::simple_initiator_socket<AddressGeneratorLt>* sockets[] = {&cur_mem0, &cur_mem1, &ref_mem};
  static_assert(std::size(sockets) == kReference + 1, "a socket per memory");
  for (int m = 0; m <= kReference; ++m) memory_[m] = cv::Mat(height_, width_, CV_8UC1, dmi_pointer(*sockets[m]));
}

void AddressGeneratorLt::write_register(tlm::tlm_generic_payload& trans, sc_core::sc_time& /*delay*/) {
  const std::uint64_t addr = trans.get_address();
  const unsigned int len = trans.get_data_length();
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
  if (!trans.is_write()) {
    trans.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
  } else if (addr == kSelectAddr && len == 4) {
    const std::uint32_t m = board::load_word(trans.get_data_ptr());
    if (m < static_cast<std::uint32_t>(FrameGrabberLt::kMemories)) current_ = static_cast<int>(m);
    else trans.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
  } else if (addr == kPredictionAddr && len == board::kPredictionBytes) {
    prediction_ = board::decode_prediction(trans.get_data_ptr());
  } else {
    trans.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
  }
}

void AddressGeneratorLt::fetch(tlm::tlm_generic_payload& trans, sc_core::sc_time& /*delay*/) {
  WindowFetchLt* w = message<WindowFetchLt>(trans);
  if (w == nullptr) return;
  const cv::Point c = w->point;
  w->search_centre = clamp_search_centre(prediction_.project(c.x, c.y), search_half(match_), width_, height_);
  w->current = &memory_[current_];
  w->reference = &memory_[kReference];
  w->load_words = static_cast<std::uint64_t>(
      timing::point_load_words(c.x, w->search_centre.x, match_.corr_window, match_.search_window));
}

}  // namespace uwme::tlmv
