// PAL source, every row of thesis table 6.7 side by side (one simulation): line and
// field timing measured from the signals by a monitor, and the pixels received in
// raster order against the images sent. Expected values from the PAL standard and
// thesis 6.3.2 / docs/design.md#video-input-and-timing: 64 us lines, W active samples,
// 288 (144) active lines, fields of 313 and 312 lines, two fields = 40 ms.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>

#include "testbench/pal_source.h"
#include "tests/systemc/testbench/pal_monitor.h"

namespace {

using uwme::tb::PalSource;
using uwme::tb::PalSourceParams;
using Rig = uwme::tb::test::PalRig<PalSource>;

struct Row {
  int width, height;
  double mhz;
  int samples_per_line, front_porch, h_start, line_step;
};
// Table 6.7; N = 64 us * f, F = round(1.65 us * f), h_start = N - W - F.
const Row kRows[] = {
    {630, 288, 12.0, 768, 20, 118, 1},
    {524, 288, 10.0, 640, 17, 99, 1},
    {420, 288, 8.0, 512, 13, 79, 1},
    {210, 144, 4.0, 256, 7, 39, 2},
};

PalSourceParams params_of(const Row& r) {
  PalSourceParams p;
  p.width = r.width;
  p.height = r.height;
  p.clock_hz = r.mhz * 1e6;
  return p;
}

cv::Mat test_image(int w, int h, int seed) {
  cv::Mat m(h, w, CV_8UC1);
  cv::RNG rng(static_cast<std::uint64_t>(seed) * 7919u + 1u);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

TEST(PalTiming, Table67RowsGiveTheDocumentedBlanking) {
  for (const Row& r : kRows) {
    SCOPED_TRACE(r.mhz);
    const auto t = uwme::tb::pal_timing(params_of(r));
    EXPECT_EQ(t.samples_per_line, r.samples_per_line);
    EXPECT_EQ(t.front_porch, r.front_porch);
    EXPECT_EQ(t.h_active_start, r.h_start);
    EXPECT_EQ(t.line_step, r.line_step);
    EXPECT_EQ(t.lines_field1 + t.lines_field2, 625);
    EXPECT_NEAR(t.active_us, 52.48, 0.1);  // thesis: 82 % of the line, 52.48 us
  }
}

TEST(PalTiming, RejectsImpossibleParameters) {
  PalSourceParams p;
  p.width = 500;  // 500 + 13 > 512 at 8 MHz
  EXPECT_THROW(uwme::tb::pal_timing(p), std::invalid_argument);
  p = {};
  p.height = 289;
  EXPECT_THROW(uwme::tb::pal_timing(p), std::invalid_argument);
  p = {};
  p.fields_per_image = 3;
  EXPECT_THROW(uwme::tb::pal_timing(p), std::invalid_argument);
  p = {};
  p.fault_row = 288;
  EXPECT_THROW(uwme::tb::pal_timing(p), std::invalid_argument);
  EXPECT_EQ(uwme::tb::pal_fault_from_string("vsync_glitch"), uwme::tb::PalFault::vsync_glitch);
  EXPECT_THROW(uwme::tb::pal_fault_from_string("glitch"), std::invalid_argument);
}

TEST(PalSource, AllRowsOfTable67HaveRealPalTimingAndRasterPixels) {
  constexpr int kFrames = 3;
  std::vector<std::unique_ptr<sc_core::sc_clock>> clocks;
  std::vector<std::unique_ptr<Rig>> rigs;
  std::vector<std::vector<cv::Mat>> images;
  for (const Row& r : kRows) {
    const std::string n = "pal" + std::to_string(static_cast<int>(r.mhz)) + "mhz";
    clocks.push_back(std::make_unique<sc_core::sc_clock>((n + "_clk").c_str(), sc_core::sc_time(1.0 / (r.mhz * 1e6), sc_core::SC_SEC)));
    rigs.push_back(std::make_unique<Rig>(n.c_str(), *clocks.back(), params_of(r)));
    images.emplace_back();
    for (int k = 0; k < kFrames; ++k) {
      images.back().push_back(test_image(r.width, r.height, k + 10 * static_cast<int>(r.mhz)));
      rigs.back()->source.push_frame(images.back().back());
    }
  }
  // 3 fields = 313 + 312 + 313 lines = 60.032 ms, then the trailing vsync.
  sc_core::sc_start(60.1, sc_core::SC_MS);

  for (std::size_t s = 0; s < rigs.size(); ++s) {
    const Row& r = kRows[s];
    const Rig& rig = *rigs[s];
    const auto& m = rig.monitor;
    const std::uint64_t n = static_cast<std::uint64_t>(r.samples_per_line);
    const double period_s = clocks[s]->period().to_seconds();
    SCOPED_TRACE(std::to_string(r.width) + "x" + std::to_string(r.height) + " @ " + std::to_string(r.mhz) + " MHz");

    EXPECT_EQ(rig.source.frames_sent(), kFrames);
    EXPECT_TRUE(rig.source.done());
    EXPECT_EQ(m.long_pulses, 0);
    EXPECT_EQ(m.orphan_active, 0);

    // Fields: vsyncs at 0, 313 N, 625 N, 938 N (the last is the trailing one).
    ASSERT_EQ(m.vsync_edges.size(), 4u);
    EXPECT_EQ(m.vsync_edges[1] - m.vsync_edges[0], 313 * n);
    EXPECT_EQ(m.vsync_edges[2] - m.vsync_edges[1], 312 * n);
    EXPECT_EQ(m.vsync_edges[3] - m.vsync_edges[2], 313 * n);
    EXPECT_EQ(m.vsync_edges[2] - m.vsync_edges[0], 625 * n);  // mean 312.5 lines per field
    // Two fields = 40 ms: exact at 8/10/4 MHz; at 12 MHz the clock period 83.333.. ns
    // is rounded to 83333 ps by the kernel's 1 ps resolution, 160 ns short over 40 ms.
    const double two_fields = (m.vsync_times[2] - m.vsync_times[0]).to_seconds();
    EXPECT_NEAR(two_fields, 40e-3, r.mhz == 12.0 ? 2e-7 : 1e-12);
    EXPECT_NEAR((m.vsync_edges[2] - m.vsync_edges[0]) / (r.mhz * 1e6), 40e-3, 1e-12);
    EXPECT_EQ(m.field_at_vsync, (std::vector<bool>{false, true, false, true}));

    // Lines: an hsync every N clocks (64 us), vsync together with the line-0 hsync.
    ASSERT_EQ(m.hsync_edges.size(), 938u + 1u);
    for (std::size_t i = 1; i < m.hsync_edges.size(); ++i) {
      ASSERT_EQ(m.hsync_edges[i] - m.hsync_edges[i - 1], n) << "line " << i;
    }
    EXPECT_NEAR(n * period_s, 64e-6, 1e-9);
    EXPECT_NEAR(n / (r.mhz * 1e6), 64e-6, 1e-15);
    EXPECT_EQ(m.hsync_edges[0], m.vsync_edges[0]);

    // Per field: active lines, their place, their length, and the pixels.
    const int field_lines[3] = {313, 312, 313};
    std::size_t line_index = 0;
    for (int f = 0; f < kFrames; ++f) {
      SCOPED_TRACE("field " + std::to_string(f));
      int active_lines = 0, first = -1, last = -1;
      for (int l = 0; l < field_lines[f]; ++l, ++line_index) {
        const auto& line = m.lines[line_index];
        if (line.active == 0) continue;
        ++active_lines;
        if (first < 0) first = l;
        last = l;
        EXPECT_EQ(line.active, r.width) << "line " << l;
        EXPECT_EQ(line.first_active, r.h_start) << "line " << l;
        EXPECT_TRUE(line.contiguous);
        EXPECT_EQ((l - 23) % r.line_step, 0) << "line " << l;
      }
      EXPECT_EQ(active_lines, r.height);
      EXPECT_EQ(first, 23);
      EXPECT_EQ(last, 23 + (r.height - 1) * r.line_step);
      const int blank_lines = field_lines[f] - 288;  // 25 / 24: mean 24.5 (see pal_source.h)
      EXPECT_EQ(blank_lines, f == 1 ? 24 : 25);
      const auto px = m.pixels_between(m.vsync_edges[f], m.vsync_edges[f + 1]);
      const cv::Mat& img = images[s][f];
      ASSERT_EQ(px.size(), img.total());
      EXPECT_TRUE(std::equal(px.begin(), px.end(), img.datastart)) << "pixels differ from the image";
    }
  }

  // Idle after the last frame: no activation of a source after its stream ended, and
  // blanking skipped (fewer activations than clock edges).
  std::vector<std::uint64_t> before;
  for (auto& rig : rigs) before.push_back(rig->source.activations());
  sc_core::sc_start(1, sc_core::SC_MS);
  for (std::size_t s = 0; s < rigs.size(); ++s) {
    EXPECT_EQ(rigs[s]->source.activations(), before[s]) << kRows[s].mhz << " MHz: activated while idle";
    EXPECT_LT(static_cast<double>(before[s]), 0.85 * static_cast<double>(rigs[s]->monitor.vsync_edges[3]))
        << kRows[s].mhz << " MHz: blanking not skipped";
  }
}

}  // namespace
