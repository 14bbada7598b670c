// The frame grabber's loosely-timed view (systemc_modules/frame_grabber/frame_grabber_lt.h)
// against thesis 6.2.6's double buffering: field k goes into frame memory k mod 2 at byte
// row·W + x (eq. 6.11); a memory stays held until the board releases it, and a field that
// finds its memory held is not stored (the board drops it) while the corner detector still
// sees every line; the board hears of each field's first and last line.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "systemc_modules/common/video_line_lt.h"
#include "systemc_modules/frame_buffer/sdram_lt.h"
#include "systemc_modules/frame_grabber/frame_grabber_lt.h"
#include "tests/systemc/lt_rig.h"

namespace {

using namespace uwme::tlmv;
constexpr int kW = 16, kH = 4;

std::uint8_t pixel(int image, int row, int x) { return static_cast<std::uint8_t>(40 * image + kW * row + x); }

// Sends image k's field, line by line, its last pixel `last` after the kernel's time.
void send_field(test::Initiator& camera, int k, sc_core::sc_time last) {
  std::vector<std::uint8_t> line(kW);
  VideoLineExtension ext;
  ext.image = k;
  for (int r = 0; r < kH; ++r) {
    for (int x = 0; x < kW; ++x) line[static_cast<std::size_t>(x)] = pixel(k, r, x);
    ext.row = r;
    ext.last_row = r + 1 == kH;
    sc_core::sc_time delay = last;
    EXPECT_EQ(test::send_line(camera, ext, line.data(), kW, delay), tlm::TLM_OK_RESPONSE)
        << "image " << k << " row " << r;
    EXPECT_EQ(delay, last);  // the writes are hidden behind the FIFO
  }
}

bool holds(SdramLt& memory, int k) {
  for (int r = 0; r < kH; ++r)
    for (int x = 0; x < kW; ++x)
      if (memory.data()[r * kW + x] != pixel(k, r, x)) return false;
  return true;
}

TEST(FrameGrabberLt, FieldKIntoMemoryKMod2AHeldMemoryDropsTheFieldTheDetectorSeesAll) {
  FrameGrabberLt grabber("grabber", kW, kH);
  uwme::rtl::SdramParams sp;
  SdramLt m0("m0", sp, kW * kH), m1("m1", sp, kW * kH);
  test::Initiator camera("camera"), board("board");
  test::WriteSink detector("detector");
  test::Recorder<FieldLt> status("status");
  camera.socket.bind(grabber.video);
  board.socket.bind(grabber.control);
  grabber.mem0.bind(m0.socket);
  grabber.mem1.bind(m1.socket);
  grabber.detector.bind(detector.socket);
  grabber.status.bind(status.socket);
  sc_core::sc_start(sc_core::SC_ZERO_TIME);  // elaborate

  const sc_core::sc_time last(3, sc_core::SC_US);
  send_field(camera, 0, last);
  send_field(camera, 1, last);
  EXPECT_TRUE(holds(m0, 0));
  EXPECT_TRUE(holds(m1, 1));
  send_field(camera, 2, last);  // memory 0 still holds image 0
  EXPECT_TRUE(holds(m0, 0));
  EXPECT_TRUE(grabber.held(0) && grabber.held(1));
  sc_core::sc_time zero = sc_core::SC_ZERO_TIME;
  transport(board.socket, tlm::TLM_WRITE_COMMAND, 0, nullptr, 0, zero);  // the board releases memory 0
  EXPECT_FALSE(grabber.held(0));
  send_field(camera, 3, last);  // memory 1 still holds image 1
  send_field(camera, 4, last);
  EXPECT_TRUE(holds(m0, 4));
  EXPECT_TRUE(holds(m1, 1));

  // Two messages a field: its first line, its last line with the last pixel's time.
  ASSERT_EQ(status.got.size(), 10u);
  const bool stored[] = {true, true, false, false, true};
  for (int k = 0; k < 5; ++k) {
    const FieldLt& first = status.got[static_cast<std::size_t>(2 * k)];
    const FieldLt& end = status.got[static_cast<std::size_t>(2 * k + 1)];
    EXPECT_EQ(first.image, k);
    EXPECT_EQ(first.memory, k % 2);
    EXPECT_FALSE(first.complete);
    EXPECT_TRUE(end.complete);
    EXPECT_EQ(end.stored, stored[k]) << "image " << k;
    EXPECT_EQ(end.last_pixel, last);
  }
  // The corner detector saw every line of every field, stored or not, unchanged.
  ASSERT_EQ(detector.writes.size(), static_cast<std::size_t>(5 * kH));
  EXPECT_EQ(detector.writes[2 * kH + 1].bytes[3], pixel(2, 1, 3));
  EXPECT_EQ(detector.writes[2 * kH + 1].addr, static_cast<std::uint64_t>(kW));

  // A line whose field's first line never came, and a memory that is not there, are errors.
  std::vector<std::uint8_t> line(kW);
  VideoLineExtension ext;
  ext.image = 5;
  ext.row = 1;
  EXPECT_EQ(test::send_line(camera, ext, line.data(), kW, zero), tlm::TLM_GENERIC_ERROR_RESPONSE);
  tlm::tlm_generic_payload release;
  release.set_command(tlm::TLM_WRITE_COMMAND);
  release.set_address(2);
  board.socket->b_transport(release, zero);
  EXPECT_EQ(release.get_response_status(), tlm::TLM_ADDRESS_ERROR_RESPONSE);
}

}  // namespace
