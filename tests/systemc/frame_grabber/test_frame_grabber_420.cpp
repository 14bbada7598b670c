// Frame grabber at 420x288 @ 8 MHz (table 6.7, the thesis' design point): three
// consecutive frames of stimuli/default sent by the PAL source, one per field, are
// captured into the two SDRAM frame memories alternately (0, 1, 0); at each
// frame_ready_o the memory just written holds the field's image exactly and the other
// one the field before; the dual-clock FIFO stays within its depth.
#include <gtest/gtest.h>

#include "tests/systemc/frame_grabber/fg_testbench.h"

namespace {

TEST(FrameGrabber, ThreeFieldsAt420x288And8MHzAlternateBetweenTheMemories) {
  uwme::tb::PalSourceParams pal;  // 420x288 @ 8 MHz
  uwme::rtl::FrameGrabberParams fg;
  fg.width = pal.width;
  fg.height = pal.height;
  auto frames = uwme::rtl::test::default_frames(3, pal.width, pal.height);
  ASSERT_EQ(frames.size(), 3u) << "stimuli/default/frame_000[0-2].png";
  uwme::rtl::test::FgRig rig("fg420", pal, fg, frames);
  sc_core::sc_start(61, sc_core::SC_MS);  // 3 fields = 60 ms (+ the trailing vsync)
  EXPECT_TRUE(rig.source.done());
  uwme::rtl::test::expect_captured(rig, "420x288 @ 8 MHz");
}

}  // namespace
