// The address generator's loosely-timed view (systemc_modules/address_generator/
// address_generator_lt.h): the prediction registers written with the host's bytes
// (board_protocol.h), each corner's search centre by eq. 4.3 rounded half away from zero
// and clamped so the (2p+1)² window lies in the image, the current image from the frame
// memory the board selected, and the window-buffer words ⌈(x mod 4 + w) / 4⌉ per row —
// the figures typed in from those rules.
#include <gtest/gtest.h>

#include <cstring>

#include "systemc_modules/address_generator/address_generator_lt.h"
#include "systemc_modules/board_protocol/board_protocol.h"
#include "systemc_modules/frame_buffer/sdram_lt.h"
#include "tests/systemc/lt_rig.h"

namespace {

using namespace uwme::tlmv;
constexpr int kW = 64, kH = 48;

WindowFetchLt fetch(test::Initiator& matcher, int x, int y) {
  WindowFetchLt w;
  w.point = {x, y};
  sc_core::sc_time zero = sc_core::SC_ZERO_TIME;
  send(matcher.socket, w, zero);
  return w;
}

TEST(AddressGeneratorLt, PredictedClampedCentresSelectedMemoryAndWindowWords) {
  uwme::MatchParams mp;
  mp.corr_window = 15;    // α = 7
  mp.search_window = 29;  // p = 14: centres in [14, 49] x [14, 33]
  AddressGeneratorLt ag("ag", mp, kW, kH);
  uwme::rtl::SdramParams sp;
  SdramLt m0("m0", sp, kW * kH), m1("m1", sp, kW * kH), ref("ref", sp, kW * kH);
  test::Initiator board("board"), matcher("matcher");
  board.socket.bind(ag.control);
  matcher.socket.bind(ag.windows);
  ag.cur_mem0.bind(m0.socket);
  ag.cur_mem1.bind(m1.socket);
  ag.ref_mem.bind(ref.socket);
  sc_core::sc_start(sc_core::SC_ZERO_TIME);  // elaborate (DMI)

  // Without a prediction the search window is centred on the point (clamped).
  WindowFetchLt w = fetch(matcher, 30, 20);
  EXPECT_EQ(w.search_centre, cv::Point(30, 20));
  EXPECT_EQ(w.current->data, m0.data());
  EXPECT_EQ(w.reference->data, ref.data());
  EXPECT_EQ(fetch(matcher, 5, 40).search_centre, cv::Point(14, 33));

  // Frame memory 1, and a translation by (+2.5, −3.5) px in the prediction registers.
  sc_core::sc_time zero = sc_core::SC_ZERO_TIME;
  std::uint8_t select[4];
  uwme::board::store_word(select, 1);
  transport(board.socket, tlm::TLM_WRITE_COMMAND, AddressGeneratorLt::kSelectAddr, select, 4, zero);
  uwme::board::PredictionBytes h =
      uwme::board::encode_prediction(uwme::FixedHomography::from_double({1, 0, 2.5, 0, 1, -3.5, 0, 0, 1}));
  transport(board.socket, tlm::TLM_WRITE_COMMAND, AddressGeneratorLt::kPredictionAddr, h.data(), h.size(), zero);
  w = fetch(matcher, 30, 20);
  EXPECT_EQ(w.search_centre, cv::Point(33, 17));  // 32.5 -> 33, 16.5 -> 17
  EXPECT_EQ(w.current->data, m1.data());
  // Correlation window from column 23: (3 + 15) / 4 -> 5 words a row, 15 rows; search
  // window from column 19: (3 + 29) / 4 -> 8 words a row, 29 rows.
  EXPECT_EQ(w.load_words, 15u * 5u + 29u * 8u);
  EXPECT_EQ(fetch(matcher, 46, 40).search_centre, cv::Point(49, 33));  // (48.5, 36.5), clamped

  // Registers that are not there.
  tlm::tlm_generic_payload bad;
  bad.set_command(tlm::TLM_WRITE_COMMAND);
  bad.set_address(8);
  bad.set_data_ptr(select);
  bad.set_data_length(4);
  board.socket->b_transport(bad, zero);
  EXPECT_EQ(bad.get_response_status(), tlm::TLM_ADDRESS_ERROR_RESPONSE);
}

}  // namespace
