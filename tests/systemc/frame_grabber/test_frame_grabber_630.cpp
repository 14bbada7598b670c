// Frame grabber at 630x288 @ 12 MHz (table 6.7, its most demanding row): three
// consecutive frames of stimuli/default sent by the PAL source, one per field (resized to 630x288), are
// captured into the two SDRAM frame memories alternately (0, 1, 0); at each
// frame_ready_o the memory just written holds the field's image exactly and the other
// one the field before; the dual-clock FIFO stays within its depth.
#include <gtest/gtest.h>

#include "tests/systemc/frame_grabber/fg_testbench.h"

namespace {

TEST(FrameGrabber, ThreeFieldsAt630x288And12MHzAlternateBetweenTheMemories) {
  uwme::tb::PalSourceParams pal;
  pal.width = 630;
  pal.clock_hz = 12.0e6;
  uwme::rtl::FrameGrabberParams fg;
  fg.width = pal.width;
  fg.height = pal.height;
  auto frames = uwme::rtl::test::default_frames(3, pal.width, pal.height);
  ASSERT_EQ(frames.size(), 3u) << "stimuli/default/frame_000[0-2].png";
  uwme::rtl::test::FgRig rig("fg630", pal, fg, frames);
  sc_core::sc_start(61, sc_core::SC_MS);  // 3 fields = 60 ms (+ the trailing vsync)
  EXPECT_TRUE(rig.source.done());
  uwme::rtl::test::expect_captured(rig, "630x288 @ 12 MHz");
}

}  // namespace
