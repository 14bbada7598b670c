// PAL source fault injection (testbench.fault, definitions in testbench/pal_source.h): five
// sources side by side on one 8 MHz clock, 420x288, three images each, the fault
// (none, missing_hsync, short_line, vsync_glitch, extra_line) at image 1. Each faulty
// stream must show its signature in field 1 only and equal the clean stream in
// fields 0 and 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "testbench/pal_source.h"
#include "tests/systemc/testbench/pal_monitor.h"

namespace {

using uwme::tb::PalFault;
using uwme::tb::PalSource;
using uwme::tb::PalSourceParams;
using Rig = uwme::tb::test::PalRig<PalSource>;
using uwme::tb::test::PalMonitor;

constexpr int kW = 420, kH = 288, kN = 512, kHStart = 79, kFirstLine = 23;
constexpr int kFrames = 3, kFaultFrame = 1, kRow = kH / 2;

// What a monitor saw in edges [from, to).
struct Window {
  std::vector<std::uint64_t> hsync, vsync;  // relative to `from`
  std::vector<int> line_active;             // per hsync interval starting in the window
  std::vector<std::uint8_t> pixels;
};

Window window(const PalMonitor& m, std::uint64_t from, std::uint64_t to) {
  Window w;
  for (auto e : m.hsync_edges)
    if (e >= from && e < to) w.hsync.push_back(e - from);
  for (auto e : m.vsync_edges)
    if (e >= from && e < to) w.vsync.push_back(e - from);
  for (const auto& l : m.lines)
    if (l.start_edge >= from && l.start_edge < to) w.line_active.push_back(l.active);
  w.pixels = m.pixels_between(from, to);
  return w;
}

bool same(const Window& a, const Window& b) {
  return a.hsync == b.hsync && a.vsync == b.vsync && a.line_active == b.line_active && a.pixels == b.pixels;
}

std::vector<std::uint8_t> raster(const cv::Mat& img) { return {img.datastart, img.dataend}; }

TEST(PalSourceFaults, EachFaultShowsItsSignatureAtTheChosenFrameOnly) {
  const PalFault faults[] = {PalFault::none, PalFault::missing_hsync, PalFault::short_line, PalFault::vsync_glitch,
                             PalFault::extra_line};
  sc_core::sc_clock clk("clk", sc_core::sc_time(125, sc_core::SC_NS));
  std::vector<cv::Mat> images;
  for (int k = 0; k < kFrames; ++k) {
    cv::Mat m(kH, kW, CV_8UC1);
    cv::RNG rng(100 + k);
    rng.fill(m, cv::RNG::UNIFORM, 0, 256);
    images.push_back(m);
  }
  std::vector<std::unique_ptr<Rig>> rigs;
  for (PalFault f : faults) {
    PalSourceParams p;  // 420x288 @ 8 MHz
    p.fault = f;
    p.fault_frame = kFaultFrame;
    rigs.push_back(std::make_unique<Rig>(uwme::tb::to_string(f), clk, p));
    for (const auto& img : images) rigs.back()->source.push_frame(img);
  }
  sc_core::sc_start(60.1, sc_core::SC_MS);

  const PalMonitor& clean = rigs[0]->monitor;
  ASSERT_EQ(clean.vsync_edges.size(), 4u);
  const auto& fb = clean.vsync_edges;  // field boundaries of the clean stream
  for (int f = 0; f < kFrames; ++f) {  // the clean stream itself
    const Window w = window(clean, fb[f], fb[f + 1]);
    EXPECT_EQ(w.hsync.size(), f == 1 ? 312u : 313u);
    EXPECT_EQ(w.vsync.size(), 1u);
    EXPECT_EQ(w.pixels, raster(images[f]));
  }
  // The edge offset, in a field, of the hsync of the line carrying row R.
  const std::uint64_t row_line_start = static_cast<std::uint64_t>(kFirstLine + kRow) * kN;

  for (std::size_t s = 1; s < rigs.size(); ++s) {
    const PalMonitor& m = rigs[s]->monitor;
    const PalFault fault = faults[s];
    SCOPED_TRACE(uwme::tb::to_string(fault));
    EXPECT_EQ(rigs[s]->source.frames_sent(), kFrames);
    EXPECT_EQ(m.long_pulses, 0);
    for (int f = 0; f < kFrames; ++f) {
      if (f == kFaultFrame) continue;
      EXPECT_TRUE(same(window(m, fb[f], fb[f + 1]), window(clean, fb[f], fb[f + 1]))) << "field " << f << " differs";
    }
    const Window c = window(clean, fb[kFaultFrame], fb[kFaultFrame + 1]);
    const Window w = window(m, fb[kFaultFrame], fb[kFaultFrame + 1]);
    EXPECT_FALSE(same(w, c)) << "no fault visible";
    const auto img = raster(images[kFaultFrame]);
    switch (fault) {
      case PalFault::missing_hsync: {
        ASSERT_EQ(w.hsync.size(), c.hsync.size() - 1);
        EXPECT_EQ(std::count(w.hsync.begin(), w.hsync.end(), row_line_start), 0);
        int doubled = 0;
        for (std::size_t i = 1; i < w.hsync.size(); ++i) {
          const auto d = w.hsync[i] - w.hsync[i - 1];
          if (d == 2u * kN) ++doubled;
          else EXPECT_EQ(d, static_cast<std::uint64_t>(kN));
        }
        EXPECT_EQ(doubled, 1);
        EXPECT_EQ(std::count(w.line_active.begin(), w.line_active.end(), 2 * kW), 1);
        EXPECT_EQ(w.vsync, c.vsync);
        EXPECT_EQ(w.pixels, img);  // video sent as usual
        break;
      }
      case PalFault::short_line: {
        EXPECT_EQ(w.hsync, c.hsync);
        EXPECT_EQ(w.vsync, c.vsync);
        int short_lines = 0;
        for (std::size_t i = 0; i < w.line_active.size(); ++i) {
          if (w.line_active[i] != c.line_active[i]) {
            ++short_lines;
            EXPECT_EQ(i, static_cast<std::size_t>(kFirstLine + kRow));
            EXPECT_EQ(w.line_active[i], kW / 2);
          }
        }
        EXPECT_EQ(short_lines, 1);
        std::vector<std::uint8_t> expect = img;
        expect.erase(expect.begin() + kRow * kW + kW / 2, expect.begin() + (kRow + 1) * kW);
        EXPECT_EQ(w.pixels, expect);
        break;
      }
      case PalFault::vsync_glitch: {
        EXPECT_EQ(w.hsync, c.hsync);
        ASSERT_EQ(w.vsync.size(), 2u);
        EXPECT_EQ(w.vsync[0], 0u);
        EXPECT_EQ(w.vsync[1], row_line_start + kHStart + kW / 2);
        EXPECT_EQ(w.line_active, c.line_active);
        EXPECT_EQ(w.pixels, img);
        break;
      }
      case PalFault::extra_line: {
        EXPECT_EQ(w.hsync, c.hsync);
        EXPECT_EQ(w.vsync, c.vsync);
        EXPECT_EQ(std::count(w.line_active.begin(), w.line_active.end(), kW), kH + 1);
        EXPECT_EQ(w.line_active[kFirstLine + kH], kW);
        std::vector<std::uint8_t> expect = img;
        expect.insert(expect.end(), img.end() - kW, img.end());  // the last row again
        EXPECT_EQ(w.pixels, expect);
        break;
      }
      case PalFault::none: break;
    }
  }
}

}  // namespace
