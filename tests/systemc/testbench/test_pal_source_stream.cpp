// PAL source stream handling: frames from a callback, the 25 images/s mode (one image
// field per PAL frame), the end of the stream (trailing vsync, no activation while
// idle, sc_stop when asked), a restart by push_frame after the end, bad frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>

#include "testbench/pal_source.h"
#include "tests/systemc/testbench/pal_monitor.h"

namespace {

using uwme::tb::PalSource;
using uwme::tb::PalSourceParams;
using Rig = uwme::tb::test::PalRig<PalSource>;

constexpr std::uint64_t kN = 512;  // 420x288 @ 8 MHz
const sc_core::sc_time kPeriod(125, sc_core::SC_NS);

cv::Mat image(int seed) {
  cv::Mat m(288, 420, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

TEST(PalSourceStream, CallbackTwentyFiveImagesPerSecondEndOfStreamAndRestart) {
  sc_core::sc_clock clk("clk", kPeriod);

  // A: two images from a callback, then a third pushed after the stream ended.
  Rig a("a", clk, PalSourceParams{});
  std::vector<cv::Mat> a_images = {image(1), image(2), image(3)};
  int asked = 0;
  a.source.set_frame_callback([&](cv::Mat& out) {
    if (asked >= 2) return false;
    out = a_images[asked++];
    return true;
  });
  EXPECT_THROW(a.source.push_frame(cv::Mat(288, 421, CV_8UC1)), std::invalid_argument);
  EXPECT_THROW(a.source.push_frame(cv::Mat(288, 420, CV_8UC3)), std::invalid_argument);

  // B: 25 images/s (fields_per_image = 2), ends the simulation when done.
  PalSourceParams pb;
  pb.fields_per_image = 2;
  pb.stop_when_done = true;
  Rig b("b", clk, pb);
  std::vector<cv::Mat> b_images = {image(11), image(12)};
  for (const auto& m : b_images) b.source.push_frame(m);

  sc_core::sc_start(41, sc_core::SC_MS);
  // A: fields of 313 + 312 lines = 40 ms, trailing vsync at 40 ms, then idle.
  EXPECT_TRUE(a.source.done());
  EXPECT_EQ(a.source.frames_sent(), 2);
  ASSERT_EQ(a.monitor.vsync_edges.size(), 3u);
  EXPECT_EQ(a.monitor.vsync_edges[2] - a.monitor.vsync_edges[0], 625 * kN);
  EXPECT_EQ(a.monitor.vsync_times[2] - a.monitor.vsync_times[0], sc_core::sc_time(40, sc_core::SC_MS));
  const auto a_idle = a.source.activations();
  sc_core::sc_start(9, sc_core::SC_MS);  // to 50 ms
  EXPECT_EQ(a.source.activations(), a_idle) << "the ended source still ran";
  EXPECT_FALSE(b.source.done());

  a.source.push_frame(a_images[2]);  // restarts A at the next clock edge
  EXPECT_FALSE(a.source.done());
  sc_core::sc_start();  // until B's sc_stop
  // B: 4 fields (image, blank, image, blank) = 80 ms, trailing pulse at 80 ms, the
  // stop on the edge after it.
  EXPECT_EQ(sc_core::sc_time_stamp(), sc_core::sc_time(80, sc_core::SC_MS) + kPeriod);
  EXPECT_TRUE(b.source.done());
  EXPECT_EQ(b.source.frames_sent(), 2);
  EXPECT_EQ(b.source.fields_sent(), 4);
  const auto& mb = b.monitor;
  ASSERT_EQ(mb.vsync_edges.size(), 5u);
  EXPECT_EQ(mb.field_at_vsync, (std::vector<bool>{false, true, false, true, false}));
  for (int f = 0; f < 4; ++f) {
    const auto px = mb.pixels_between(mb.vsync_edges[f], mb.vsync_edges[f + 1]);
    if (f % 2 == 0) {
      EXPECT_TRUE(px.size() == b_images[f / 2].total() && std::equal(px.begin(), px.end(), b_images[f / 2].datastart))
          << "field " << f;
    } else {
      EXPECT_TRUE(px.empty()) << "field 2 of a PAL frame carries no image";
    }
  }
  EXPECT_EQ(mb.vsync_times[2] - mb.vsync_times[0], sc_core::sc_time(40, sc_core::SC_MS));  // 25 images/s

  // A's restart: a field 1 (parity continues) at the first edges after 50 ms.
  EXPECT_TRUE(a.source.done());
  EXPECT_EQ(a.source.frames_sent(), 3);
  const auto& ma = a.monitor;
  ASSERT_EQ(ma.vsync_edges.size(), 5u);
  EXPECT_GE(ma.vsync_times[3], sc_core::sc_time(50, sc_core::SC_MS));
  EXPECT_LE(ma.vsync_times[3], sc_core::sc_time(50, sc_core::SC_MS) + kPeriod * 2.0);
  EXPECT_EQ(ma.vsync_edges[4] - ma.vsync_edges[3], 313 * kN);
  EXPECT_FALSE(ma.field_at_vsync[3]);
  for (int f = 0; f < 2; ++f) {
    const auto px = ma.pixels_between(ma.vsync_edges[f], ma.vsync_edges[f + 1]);
    EXPECT_TRUE(std::equal(px.begin(), px.end(), a_images[f].datastart) && px.size() == a_images[f].total());
  }
  const auto px = ma.pixels_between(ma.vsync_edges[3], ma.vsync_edges[4]);
  EXPECT_TRUE(std::equal(px.begin(), px.end(), a_images[2].datastart) && px.size() == a_images[2].total());
  EXPECT_EQ(ma.long_pulses, 0);
}

}  // namespace
