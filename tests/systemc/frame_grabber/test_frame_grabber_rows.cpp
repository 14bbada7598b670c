// Frame grabber at one row of table 6.7, chosen at build time (UWME_FG_WIDTH,
// UWME_FG_CLOCK_HZ; one simulating test per executable): three consecutive frames of
// stimuli/default (resized to the row's width) sent by the PAL source, one per field, are
// captured into the two SDRAM frame memories alternately (0, 1, 0); at each
// frame_ready_o the memory just written holds the field's image exactly and the other
// one the field before; the dual-clock FIFO stays within its depth.
#include <string>

#include <gtest/gtest.h>

#include "tests/systemc/frame_grabber/fg_testbench.h"

namespace {

TEST(FrameGrabber, ThreeFieldsAlternateBetweenTheMemories) {
  uwme::tb::PalSourceParams pal;
  pal.width = UWME_FG_WIDTH;
  pal.clock_hz = UWME_FG_CLOCK_HZ;
  uwme::rtl::FrameGrabberParams fg;
  fg.width = pal.width;
  fg.height = pal.height;
  auto frames = uwme::rtl::test::default_frames(3, pal.width, pal.height);
  ASSERT_EQ(frames.size(), 3u) << "stimuli/default/frame_000[0-2].png";
  const std::string row = std::to_string(pal.width) + "x" + std::to_string(pal.height) + " @ " +
                          std::to_string(static_cast<int>(pal.clock_hz / 1e6)) + " MHz";
  uwme::rtl::test::FgRig rig("fg", pal, fg, frames);
  sc_core::sc_start(61, sc_core::SC_MS);  // 3 fields = 60 ms (+ the trailing vsync)
  EXPECT_TRUE(rig.source.done());
  uwme::rtl::test::expect_captured(rig, row.c_str());
}

}  // namespace
