// RTL corner detector: latency (eq. 6.13) measured in simulation for W = 420 (8 MHz)
// and W = 210 (4 MHz) side by side, and the internal taps (Prewitt, sums, P, NMS) of
// three fields compared with uwme::compute_cornerness_maps at every pixel. Built once
// per P format (cd_testbench.h, kTestPFormat): the latency is the same for both.
//
// Latency, measured twice, never computed from the formula:
//  - by the testbench: the number of active clock edges (clock enables) from the edge on
//    which the field's first pixel (0, 0) is sampled to the edge on which the COMPARE
//    register takes the NMS result of centre (3, 3), the first NMS result of the field
//    (its 7×7 support starts at (0, 0));
//  - by the DUT's sideband tag (latency_cycles/min/max): for every NMS result, enables
//    from the arrival of its support's first pixel, (x−3, y−3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "tests/systemc/corner_detector/cd_testbench.h"

namespace {

using namespace uwme;
using namespace uwme::rtl;
using namespace uwme::rtl::test;

struct Capture {
  int w = 0, h = 0;
  std::vector<std::int32_t> ix, iy, a, b, c;
  std::vector<std::uint64_t> p;
  std::vector<std::uint8_t> is_max;
  std::vector<std::uint8_t> n_prewitt, n_p, n_nms;  // writes per position
  std::uint32_t lat_min = ~0u, lat_max = 0;
  explicit Capture(int width = 0, int height = 0) : w(width), h(height) {
    const std::size_t n = static_cast<std::size_t>(w) * h;
    ix.assign(n, 0), iy.assign(n, 0), a.assign(n, 0), b.assign(n, 0), c.assign(n, 0);
    p.assign(n, 0), is_max.assign(n, 0), n_prewitt.assign(n, 0), n_p.assign(n, 0), n_nms.assign(n, 0);
  }
};

struct Probe {
  Lane* lane = nullptr;
  std::vector<Capture> fields;
  sc_core::sc_time t_first_nms;  // COMPARE write of centre (3, 3), field 0
  bool have_first = false;

  void attach(Lane* l) {
    lane = l;
    for (std::size_t k = 0; k < l->images.size(); ++k) fields.emplace_back(l->params.width, l->params.height);
    CornerDetectorProbes pr;
    auto cap = [this]() -> Capture* {
      const std::size_t f = static_cast<std::size_t>(lane->dut.fields_done());
      return f < fields.size() ? &fields[f] : nullptr;
    };
    pr.prewitt = [this, cap](int x, int y, std::int32_t ix, std::int32_t iy) {
      if (Capture* c = cap()) {
        const std::size_t i = static_cast<std::size_t>(y) * c->w + x;
        c->ix[i] = ix, c->iy[i] = iy, ++c->n_prewitt[i];
      }
    };
    pr.cornerness = [this, cap](int x, int y, std::int32_t a, std::int32_t b, std::int32_t cc, std::uint64_t p) {
      if (Capture* c = cap()) {
        const std::size_t i = static_cast<std::size_t>(y) * c->w + x;
        c->a[i] = a, c->b[i] = b, c->c[i] = cc, c->p[i] = p, ++c->n_p[i];
      }
    };
    pr.nms = [this, cap](int x, int y, std::uint64_t, bool is_max, std::uint32_t lat) {
      if (Capture* c = cap()) {
        const std::size_t i = static_cast<std::size_t>(y) * c->w + x;
        c->is_max[i] = is_max ? 1 : 0, ++c->n_nms[i];
        c->lat_min = std::min(c->lat_min, lat), c->lat_max = std::max(c->lat_max, lat);
        if (x == 3 && y == 3 && lane->dut.fields_done() == 0) {
          t_first_nms = sc_core::sc_time_stamp();
          have_first = true;
        }
      }
    };
    l->dut.set_probes(pr);
  }
};

// Differences between the captured taps and the reference maps (0 = bit exact, every
// in-region position written exactly once).
int compare_maps(const Capture& got, const CornernessMaps& want, const std::string& label) {
  int bad = 0;
  auto report = [&](const char* what, int x, int y, long long g, long long e) {
    if (++bad <= 5)
      ADD_FAILURE() << label << " " << what << " at (" << x << "," << y << "): got " << g << ", want " << e;
  };
  const int w = got.w, h = got.h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const bool pre = x >= 1 && x <= w - 2 && y >= 1 && y <= h - 2;
      const bool sum = x >= 2 && x <= w - 3 && y >= 2 && y <= h - 3;
      const bool nms = x >= 3 && x <= w - 4 && y >= 3 && y <= h - 4;
      if (got.n_prewitt[i] != (pre ? 1 : 0)) report("Prewitt writes", x, y, got.n_prewitt[i], pre);
      if (got.n_p[i] != (sum ? 1 : 0)) report("P writes", x, y, got.n_p[i], sum);
      if (got.n_nms[i] != (nms ? 1 : 0)) report("NMS writes", x, y, got.n_nms[i], nms);
      if (got.ix[i] != want.ix[i]) report("Ix", x, y, got.ix[i], want.ix[i]);
      if (got.iy[i] != want.iy[i]) report("Iy", x, y, got.iy[i], want.iy[i]);
      if (got.a[i] != want.a[i]) report("a", x, y, got.a[i], want.a[i]);
      if (got.b[i] != want.b[i]) report("b", x, y, got.b[i], want.b[i]);
      if (got.c[i] != want.c[i]) report("c", x, y, got.c[i], want.c[i]);
      if (got.p[i] != want.p[i]) report("P", x, y, static_cast<long long>(got.p[i]), static_cast<long long>(want.p[i]));
      if (got.is_max[i] != want.is_max[i]) report("is_max", x, y, got.is_max[i], want.is_max[i]);
    }
  return bad;
}

std::vector<cv::Mat> frames(int w, int h) {
  std::vector<cv::Mat> f;
  const cv::Mat seq0 = load_grey(source_dir() + "/stimuli/default/frame_0000.png");
  f.push_back(seq0.empty() ? random_blocks(w, h, 7) : (seq0.cols == w ? seq0 : shrink(seq0, w, h)));
  f.push_back(random_blocks(w, h, 8));
  const cv::Mat graf = load_grey("/usr/share/doc/opencv-doc/examples/data/graf1.png");
  f.push_back(graf.empty() ? random_noise(w, h, 9) : fit(graf, w, h));
  return f;
}

TEST(RtlCornerDetector, LatencyIsMeasuredAs3x2WPlus3Plus5AndTapsEqualTheMaps) {
  CornerDetectorParams p420;  // 420×288, N = 100, λ = 1000, margin 14
  p420.corner.p_format = kTestPFormat;
  CornerDetectorParams p210 = p420;
  p210.width = 210;
  p210.height = 144;
  p210.corner.n_points = 60;
  p210.corner.spe_mode = SpeMode::TimeShared;
  VideoTiming pal;
  VideoTiming small;
  small.samples_per_line = 256;
  small.lines_per_field = 156;
  small.h_start = 35;
  small.v_start = 8;

  const std::size_t rec420 = 6 * 420 + 200, rec210 = 6 * 210 + 200;
  Lane l420("cd420", p420, frames(420, 288), sc_core::sc_time(125, sc_core::SC_NS), pal, 1, rec420);
  Lane l210("cd210", p210, frames(210, 144), sc_core::sc_time(250, sc_core::SC_NS), small, 2, rec210);
  Probe pr420, pr210;
  pr420.attach(&l420);
  pr210.attach(&l210);

  sc_core::sc_trace_file* tf = nullptr;
  if (std::getenv("UWME_CD_VCD") != nullptr) {  // optional waveform
    tf = sc_core::sc_create_vcd_trace_file("rtl_corner_detector");
    l420.dut.trace(tf);
    l210.dut.trace(tf);
  }
  const double wall = run_lanes({&l420, &l210}, sc_core::sc_time(1, sc_core::SC_SEC));
  if (tf != nullptr) sc_core::sc_close_vcd_trace_file(tf);
  const std::uint64_t clocks = l420.source.clocks() + l210.source.clocks();
  std::cout << "simulated " << sc_core::sc_time_stamp() << ", " << clocks << " pixel clocks in " << wall
            << " s wall (" << static_cast<double>(clocks) / wall / 1e6 << " M pixel clocks/s, with probes)\n";

  for (auto* pr : {&pr420, &pr210}) {
    Lane& l = *pr->lane;
    const int w = l.params.width;
    const std::string name = l.dut.name();
    ASSERT_EQ(l.sink.fields.size(), l.images.size()) << name;

    // Testbench measurement: active edges from pixel (0, 0) to the first NMS result.
    ASSERT_TRUE(pr->have_first) << name;
    const auto& edges = l.sink.active_edges;
    const auto it = std::find(edges.begin(), edges.end(), pr->t_first_nms);
    ASSERT_NE(it, edges.end()) << name << ": first NMS result not on an active edge";
    const auto measured = static_cast<std::uint32_t>(it - edges.begin());
    const std::uint32_t eq613 = 3 * (2 * w + 3) + 5;  // the anchor the measurement must meet
    std::cout << name << ": W = " << w << ", measured latency " << measured << " enables (sideband "
              << l.dut.latency_cycles() << ", min " << l.dut.latency_min() << ", max " << l.dut.latency_max()
              << "), eq. 6.13: " << eq613 << "; " << measured * l.clk.period().to_seconds() * 1e6
              << " us; drain " << l.dut.drain_cycles() << " enables, SPE read-out " << l.dut.readout_cycles()
              << " clocks\n";
    EXPECT_EQ(measured, eq613) << name;
    EXPECT_EQ(l.dut.latency_cycles(), eq613) << name;
    EXPECT_EQ(l.dut.latency_min(), eq613) << name;
    EXPECT_EQ(l.dut.latency_max(), eq613) << name;

    for (std::size_t k = 0; k < l.images.size(); ++k) {
      const std::string label = name + " field " + std::to_string(k);
      const CornernessMaps maps = compute_cornerness_maps(l.images[k], l.params.corner);
      EXPECT_EQ(compare_maps(pr->fields[k], maps, label), 0) << label;
      EXPECT_EQ(pr->fields[k].lat_min, eq613) << label;
      EXPECT_EQ(pr->fields[k].lat_max, eq613) << label;
      const std::vector<Corner> want = detect_corners(l.images[k], l.params.corner);
      const FieldResult& got = l.sink.fields[k];
      ASSERT_EQ(got.corners.size(), want.size()) << label;
      EXPECT_EQ(got.count, want.size()) << label;
      EXPECT_TRUE(got.last_ok && got.consecutive) << label;
      for (std::size_t i = 0; i < want.size(); ++i) {
        EXPECT_EQ(got.corners[i].address, want[i].address) << label << " entry " << i;
        EXPECT_EQ(got.corners[i].p, want[i].p) << label << " entry " << i;
      }
    }
    // Read-out of a full list: the clock on which element 0 takes the last input, then
    // one entry per clock.
    EXPECT_EQ(l.dut.readout_cycles(), 1u + l.sink.fields.back().corners.size()) << name;
  }
}

}  // namespace
