// The host protocol both board views and the host driver share (board_protocol.h).
#include "systemc_modules/board_protocol/board_protocol.h"

#include <gtest/gtest.h>

namespace uwme::board {
namespace {

TEST(BoardProtocol, HostMemoryMapOfTheDefaultBoard) {
  // 420x288, 256 points: the prediction in the header, then 64-byte aligned blocks.
  const HostMemoryMap m(420, 288, 256);
  EXPECT_EQ(m.frame_bytes, 120960u);
  EXPECT_EQ(m.prediction, 0u);
  EXPECT_EQ(m.reference, 128u);
  EXPECT_EQ(m.pairs, 121088u);                  // 128 + 120960, already aligned
  EXPECT_EQ(m.image, 124224u);                  // align(121088 + 4 + 12 * 256)
  EXPECT_EQ(m.total, 245184u);                  // align(124224 + 120960)
  EXPECT_EQ(m.pair_record(0), m.pairs + 4);
  EXPECT_EQ(m.pair_record(2), m.pairs + 28);
  EXPECT_EQ(pair_list_bytes(0), 4u);
  EXPECT_EQ(pair_list_bytes(10), 124u);
  for (std::uint32_t a : {m.pairs, m.image, m.total}) EXPECT_EQ(a % kAlignment, 0u);
}

TEST(BoardProtocol, PredictionRoundTrip) {
  FixedHomography h = FixedHomography::from_double({1.01, -0.02, -3.5, 0.015, 0.99, 7.25, -1e-5, 2e-5, 1.0});
  h.q[8] = -(std::int64_t{1} << 40);  // a negative word with both halves set
  const PredictionBytes bytes = encode_prediction(h);
  EXPECT_EQ(bytes[0], static_cast<std::uint8_t>(h.q[0]));  // little endian, h11 first
  EXPECT_EQ(decode_prediction(bytes.data()).q, h.q);
  PredictionWords words{};
  for (std::size_t j = 0; j < words.size(); ++j) words[j] = load_word(bytes.data() + 4 * j);
  EXPECT_EQ(words[16], 0u);             // h33's low word first
  EXPECT_EQ(words[17], 0xFFFFFF00u);
  EXPECT_EQ(decode_prediction(words).q, h.q);
}

TEST(BoardProtocol, Words) {
  std::uint8_t b[4] = {};
  store_word(b, 0x12345678u);
  EXPECT_EQ(b[0], 0x78);
  EXPECT_EQ(b[3], 0x12);
  EXPECT_EQ(load_word(b), 0x12345678u);
}

TEST(BoardProtocol, DropReasonTexts) {
  // The words frames.csv and report.json carry (docs/outputs.md): no comma.
  EXPECT_EQ(drop_reason_text(DropReason::none), "");
  EXPECT_EQ(drop_reason_text(DropReason::frame_memory_busy), "frame memory still in use (accelerator behind)");
  EXPECT_EQ(drop_reason_text(DropReason::corner_list_full), "corner-list RAM full (accelerator behind)");
  EXPECT_EQ(drop_reason_text(DropReason::field_incomplete), "field not completely stored (video timing)");
  EXPECT_EQ(drop_reason_text(DropReason::video_timing, "short line at row 144"), "video timing (short line at row 144)");
  for (auto r : {DropReason::frame_memory_busy, DropReason::corner_list_full, DropReason::field_incomplete,
                 DropReason::video_timing})
    EXPECT_EQ(drop_reason_text(r, "x").find(','), std::string::npos);
}

}  // namespace
}  // namespace uwme::board

namespace {

// Which reason a dropped field gets when several faults meet: the first the board
// learns of (broken timing, an incomplete field, a busy memory, a full list RAM).
TEST(BoardProtocol, DropReasonPrecedence) {
  using uwme::board::DropReason;
  using uwme::board::FieldFate;
  EXPECT_EQ(uwme::board::drop_reason(FieldFate{}), DropReason::none);
  FieldFate all{true, false, false, false};
  EXPECT_EQ(uwme::board::drop_reason(all), DropReason::video_timing);
  all.timing_broken = false;
  EXPECT_EQ(uwme::board::drop_reason(all), DropReason::field_incomplete);
  all.completed = true;
  EXPECT_EQ(uwme::board::drop_reason(all), DropReason::frame_memory_busy);
  all.memory_free = true;
  EXPECT_EQ(uwme::board::drop_reason(all), DropReason::corner_list_full);
}

TEST(BoardProtocol, FrameMemoryReservations) {
  uwme::board::FrameMemoryReservations r;
  EXPECT_FALSE(r.held(0));
  EXPECT_FALSE(r.held(1));
  r.hold(1);
  EXPECT_FALSE(r.held(0));
  EXPECT_TRUE(r.held(1));
  r.release(1);
  EXPECT_FALSE(r.held(1));
}

}  // namespace
