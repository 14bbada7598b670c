// The frame grabber rig (tests/systemc/frame_grabber/fg_testbench.h: PAL source ->
// FrameGrabber -> two SDRAM frame memories) twice in one elaboration, at 420x288 @ 8 MHz
// with three fields: once on free-running sc_clocks, once on GatedClocks (pixel 8 MHz,
// memory 133.33 MHz). Both must capture exactly (the rig's own scoreboard), and the gated
// twin must equal the free-running one in everything observable: frame_ready_o times
// and flags, both memories word for word, every counter of the grabber, the SDRAMs and
// the source, and even the process activations (sleeping is the same, only the idle
// edges are gone). Prints how many edges each gated clock produced.
#include <gtest/gtest.h>

#include <cstdio>

#include "systemc_modules/clock/gated_clock.h"
#include "tests/systemc/clock/twin_checks.h"
#include "tests/systemc/frame_grabber/fg_testbench.h"

namespace {

using uwme::rtl::GatedClock;
using uwme::rtl::test::BasicFgRig;
using uwme::rtl::test::FgRig;

TEST(GatedClocks, FrameGrabberAndSdramAsOnFreeRunningClocks) {
  uwme::tb::PalSourceParams pal;  // 420x288 @ 8 MHz
  uwme::rtl::FrameGrabberParams fg;
  fg.width = pal.width;
  fg.height = pal.height;
  const auto frames = uwme::rtl::test::default_frames(3, pal.width, pal.height);
  ASSERT_EQ(frames.size(), 3u);
  FgRig free("fg_free", pal, fg, frames);
  BasicFgRig<GatedClock> gated("fg_gated", pal, fg, frames);

  sc_core::sc_start(61, sc_core::SC_MS);

  EXPECT_TRUE(free.source.done());
  EXPECT_TRUE(gated.source.done());
  uwme::rtl::test::expect_captured(free, "free-running clocks");
  uwme::rtl::test::expect_captured(gated, "gated clocks");

  ASSERT_EQ(gated.ready.size(), free.ready.size());
  for (std::size_t k = 0; k < free.ready.size(); ++k) {
    const auto& g = gated.ready[k];
    const auto& f = free.ready[k];
    EXPECT_EQ(g.time, f.time) << "frame_ready_o " << k;
    EXPECT_EQ(g.current, f.current);
    EXPECT_EQ(g.previous, f.previous);
    EXPECT_EQ(g.valid, f.valid);
    EXPECT_EQ(g.previous_valid, f.previous_valid);
    EXPECT_EQ(g.field, f.field);
    EXPECT_EQ(g.writing, f.writing);
  }
  uwme::rtl::test::expect_same_grabber_counters(gated.grabber, free.grabber);
  EXPECT_EQ(gated.grabber.pixel_activations(), free.grabber.pixel_activations());
  EXPECT_EQ(gated.source.activations(), free.source.activations());
  EXPECT_EQ(gated.source.fields_sent(), free.source.fields_sent());
  uwme::test::expect_same_sdram(gated.mem0, free.mem0);
  uwme::test::expect_same_sdram(gated.mem1, free.mem1);

  // The gated clocks toggle only for the blocks: the memory clock for the bursts and the
  // refreshes, the pixel clock while the source or the grabber's pixel side is awake.
  const GatedClock& m = gated.mclk;
  const GatedClock& p = gated.pclk;
  EXPECT_LT(m.posedges() * 10, m.free_running_posedges()) << "the memory clock should idle most of the time";
  EXPECT_LT(p.posedges(), p.free_running_posedges());
  EXPECT_GT(m.restarts(), free.mem0.refreshes()) << "stops between the refreshes";
  std::printf("frame grabber, 3 fields of 420x288 @ 8 MHz:\n");
  uwme::test::print_posedges(m);
  uwme::test::print_posedges(p);
}

}  // namespace
