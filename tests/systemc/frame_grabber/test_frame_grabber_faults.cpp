// Frame grabber on faulty video (testbench.fault, docs/design.md#video-timing-faults),
// four rigs side by side at 420x288 @ 8 MHz:
//  - "short": frame 1 of 4 has a short line (row H/2 ends after W/2 samples). That
//    field is counted short (pixel side) and incomplete (writer), its words are written
//    but no frame_ready_o is given for it; it still takes its turn in the alternation,
//    so fields 0, 2, 3 are ready in memories 0, 0, 1 and hold their images exactly.
//  - "extra": frame 1 of 3 carries an extra active line: the W pixels beyond W*H are
//    dropped (counted), every field is ready and exact, memories 0, 1, 0 (the line comes
//    after the ready; the board drops that frame on the corner detector's verdict).
//  - "glitch" and "nohsync": frame 1 of 4 has a vsync without hsync in row H/2, or no
//    hsync before row H/2: the glitch starts no field, every pixel is written, but the
//    field is broken (timing checks): no ready, its turn taken, as for the short field.
// (The short line is broken too: its row's end meets an hsync mid-row.)
#include <gtest/gtest.h>

#include "tests/systemc/frame_grabber/fg_testbench.h"

namespace {

using uwme::rtl::test::differing_pixels;

TEST(FrameGrabberFaults, BrokenFieldsAreNotReadyAndExtraPixelsAreDropped) {
  uwme::rtl::FrameGrabberParams fg;  // 420x288
  auto frames = uwme::rtl::test::default_frames(4, fg.width, fg.height);
  ASSERT_EQ(frames.size(), 4u);

  uwme::tb::PalSourceParams pa;
  pa.fault = uwme::tb::PalFault::short_line;
  pa.fault_frame = 1;
  uwme::rtl::test::FgRig a("short", pa, fg, frames);

  uwme::tb::PalSourceParams pb;
  pb.fault = uwme::tb::PalFault::extra_line;
  pb.fault_frame = 1;
  uwme::rtl::test::FgRig b("extra", pb, fg, {frames[0], frames[1], frames[2]});

  uwme::tb::PalSourceParams pc;
  pc.fault = uwme::tb::PalFault::vsync_glitch;
  pc.fault_frame = 1;
  uwme::rtl::test::FgRig c("glitch", pc, fg, frames);
  uwme::tb::PalSourceParams pd;
  pd.fault = uwme::tb::PalFault::missing_hsync;
  pd.fault_frame = 1;
  uwme::rtl::test::FgRig d("nohsync", pd, fg, frames);

  sc_core::sc_start(81, sc_core::SC_MS);
  ASSERT_TRUE(a.source.done());
  ASSERT_TRUE(b.source.done());
  ASSERT_TRUE(c.source.done());
  ASSERT_TRUE(d.source.done());

  // Short field.
  const auto& ga = a.grabber;
  ASSERT_EQ(a.ready.size(), 3u);
  const int expected_frame[3] = {0, 2, 3};
  const bool expected_memory[3] = {false, false, true};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(differing_pixels(a.ready[i].current_image, frames[expected_frame[i]]), 0) << "pulse " << i;
    EXPECT_EQ(a.ready[i].current, expected_memory[i]) << "pulse " << i;
    EXPECT_NE(a.ready[i].previous, a.ready[i].current);
    EXPECT_TRUE(a.ready[i].valid);
    EXPECT_EQ(a.ready[i].previous_valid, i == 2) << "pulse " << i << ": no image before field 0 / after the short one";
  }
  EXPECT_NE(differing_pixels(a.ready[1].previous_image, frames[1]), 0) << "the short field is not a complete image";
  EXPECT_EQ(differing_pixels(a.ready[2].previous_image, frames[2]), 0);
  EXPECT_EQ(ga.short_fields(), 1u);
  EXPECT_EQ(ga.broken_fields(), 1u);
  EXPECT_EQ(ga.incomplete_fields(), 1u);
  EXPECT_EQ(ga.frames_ready(), 3u);
  EXPECT_EQ(ga.overflows(), 0u);
  const std::uint32_t w = ga.field_words();
  const std::uint32_t short_words = (w * 4 - static_cast<std::uint32_t>(fg.width / 2)) / 4;  // whole words only
  EXPECT_EQ(ga.words_pushed(), 3ull * w + short_words);
  EXPECT_EQ(ga.write_words(), ga.words_pushed()) << "the short field's words are written all the same";
  EXPECT_EQ(ga.write_words(1), static_cast<std::uint64_t>(w) + short_words);

  // Extra line.
  const auto& gb = b.grabber;
  ASSERT_EQ(b.ready.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(differing_pixels(b.ready[i].current_image, frames[i]), 0) << "pulse " << i;
    EXPECT_EQ(b.ready[i].current, i == 1);
    EXPECT_EQ(b.ready[i].previous_valid, i > 0);
  }
  EXPECT_EQ(gb.dropped_pixels(), static_cast<std::uint64_t>(fg.width));
  EXPECT_EQ(gb.short_fields(), 0u);
  EXPECT_EQ(gb.broken_fields(), 1u) << "broken, though it was ready before the extra line";
  EXPECT_EQ(gb.incomplete_fields(), 0u);
  EXPECT_EQ(gb.write_words(), 3ull * gb.field_words());
  EXPECT_EQ(gb.overflows(), 0u);

  // Vsync glitch and missing hsync: a whole field written, broken, not ready.
  for (const uwme::rtl::test::FgRig* r : {&c, &d}) {
    SCOPED_TRACE(r == &c ? "vsync_glitch" : "missing_hsync");
    const auto& g = r->grabber;
    ASSERT_EQ(r->ready.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(differing_pixels(r->ready[i].current_image, frames[expected_frame[i]]), 0) << "pulse " << i;
      EXPECT_EQ(r->ready[i].current, expected_memory[i]) << "pulse " << i;
      EXPECT_EQ(r->ready[i].previous_valid, i == 2) << "pulse " << i;
    }
    EXPECT_EQ(g.broken_fields(), 1u);
    EXPECT_EQ(g.short_fields(), 0u);
    EXPECT_EQ(g.incomplete_fields(), 1u);
    EXPECT_EQ(g.frames_ready(), 3u);
    EXPECT_EQ(g.words_pushed(), 4ull * g.field_words());
    EXPECT_EQ(g.write_words(), g.words_pushed());
    EXPECT_EQ(g.overflows(), 0u);
  }
}

}  // namespace
