// The frame grabber's pixel side with the PAL source's posted rows (the pixel line a
// VideoSampleSignal, systemc_modules/common/video_sample_signal.h: the pixel side sleeps
// through a row up to each push that wakes the writer and is caught up then, or when the
// writer samples the write pointer) against the same rig with a materialised line (one
// pixel written per clock, the pixel side clocked on each), side by side on GatedClocks:
// every change of the memory buses and the status outputs at the same time, in the same
// delta, to the same value; the same counters; the captured fields exact. Lanes: the
// default grabber at 420x288 @ 8 MHz; a small FIFO (depth 4, bursts of 2, three
// synchroniser stages: the pixel side must stop before a push its view of the FIFO
// cannot take); 630x288 @ 12 MHz; and the video faults (short line, vsync glitch,
// missing hsync, extra line).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "systemc_modules/clock/gated_clock.h"
#include "tests/systemc/frame_grabber/fg_testbench.h"

namespace {

using Rig = uwme::rtl::test::BasicFgRig<uwme::rtl::GatedClock>;

struct Lane {
  std::string name;
  std::unique_ptr<Rig> posted, per_pixel;
  unsigned fewer_runs;  // at least this many times fewer pixel-side runs with posted rows
};

void expect_same(const Lane& l) {
  SCOPED_TRACE(l.name);
  const Rig& a = *l.posted;
  const Rig& b = *l.per_pixel;
  ASSERT_TRUE(a.source.done());
  ASSERT_TRUE(b.source.done());
  EXPECT_EQ(a.changes.size(), b.changes.size());
  const std::size_t n = std::min(a.changes.size(), b.changes.size());
  std::size_t first = 0;
  while (first < n && a.changes[first] == b.changes[first]) ++first;
  if (first < n)
    ADD_FAILURE() << "first difference at change " << first << ": posted at " << a.changes[first][0] << " ps delta "
                  << a.changes[first][1] << ", per pixel at " << b.changes[first][0] << " ps delta " << b.changes[first][1];
  const auto& g = a.grabber;
  const auto& h = b.grabber;
  uwme::rtl::test::expect_same_grabber_counters(g, h);
  EXPECT_EQ(a.mclk.posedges(), b.mclk.posedges());
  ASSERT_EQ(a.ready.size(), b.ready.size());
  for (std::size_t k = 0; k < a.ready.size(); ++k) {
    EXPECT_EQ(a.ready[k].time, b.ready[k].time) << "ready " << k;
    EXPECT_EQ(uwme::rtl::test::differing_pixels(a.ready[k].current_image, b.ready[k].current_image), 0) << "ready " << k;
  }
  std::printf("[ rows     ] %-14s %zu changes, %zu ready; pixel side %llu process runs (per pixel %llu), pixel clock "
              "%llu posedges (%llu)\n",
              l.name.c_str(), b.changes.size(), b.ready.size(), static_cast<unsigned long long>(g.pixel_activations()),
              static_cast<unsigned long long>(h.pixel_activations()), static_cast<unsigned long long>(a.pclk.posedges()),
              static_cast<unsigned long long>(b.pclk.posedges()));
  // A row is slept through between the pushes that wake the writer: every burst_words
  // words (8: 32 pixels; the small FIFO's 2: 8 pixels).
  EXPECT_LT(g.pixel_activations() * l.fewer_runs, h.pixel_activations()) << "the rows were slept through";
}

TEST(FrameGrabberPostedRows, SameMemoryTrafficAsOnePixelPerClock) {
  std::vector<Lane> lanes;
  auto add = [&](const std::string& name, const uwme::tb::PalSourceParams& pal, const uwme::rtl::FrameGrabberParams& fg,
                 int frames) {
    const auto images = uwme::rtl::test::default_frames(frames, fg.width, fg.height);
    ASSERT_EQ(images.size(), static_cast<std::size_t>(frames));
    Lane l{name, std::make_unique<Rig>((name + "_posted").c_str(), pal, fg, images),
           std::make_unique<Rig>((name + "_per_pixel").c_str(), pal, fg, images), fg.burst_words >= 8 ? 8u : 3u};
    l.per_pixel->pixel.set_lazy(false);
    lanes.push_back(std::move(l));
  };
  uwme::tb::PalSourceParams pal;
  uwme::rtl::FrameGrabberParams fg;
  add("default", pal, fg, 3);
  uwme::rtl::FrameGrabberParams small = fg;
  small.fifo_depth = 4;
  small.burst_words = 2;
  small.sync_stages = 3;
  add("small_fifo", pal, small, 2);
  uwme::tb::PalSourceParams pal630 = pal;
  pal630.width = 630;
  pal630.clock_hz = 12.0e6;
  uwme::rtl::FrameGrabberParams fg630 = fg;
  fg630.width = 630;
  add("w630", pal630, fg630, 2);
  for (uwme::tb::PalFault fault : {uwme::tb::PalFault::short_line, uwme::tb::PalFault::vsync_glitch,
                                   uwme::tb::PalFault::missing_hsync, uwme::tb::PalFault::extra_line}) {
    uwme::tb::PalSourceParams pf = pal;
    pf.fault = fault;
    pf.fault_frame = 1;
    add(uwme::tb::to_string(fault), pf, fg, 3);
  }
  sc_core::sc_start(70, sc_core::SC_MS);
  for (const Lane& l : lanes) expect_same(l);
  // The faults were seen (the same in both: compared above).
  for (std::size_t k = 3; k < lanes.size(); ++k) EXPECT_GE(lanes[k].per_pixel->grabber.broken_fields(), 1u) << lanes[k].name;
}

}  // namespace
