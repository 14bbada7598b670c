// RTL corner detector against the reference model, field by field: several DUTs of
// different configurations (N, SPE mode, λ, margin, p_bits, image size, gaps in the
// active video) run side by side in one simulation, each fed a sequence of real and
// synthetic fields; every emitted list (addresses, P, order) must equal
// uwme::detect_corners on the same image. Built once per P format (cd_testbench.h,
// kTestPFormat): saturating P, and the leading-one normalised one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "tests/systemc/corner_detector/cd_testbench.h"

namespace {

using namespace uwme;
using namespace uwme::rtl;
using namespace uwme::rtl::test;

cv::Mat real_or_synthetic(const std::string& path, int w, int h, unsigned seed) {
  const cv::Mat m = load_grey(path);
  if (m.empty()) {
    std::cerr << "note: " << path << " not readable, using a synthetic image\n";
    return random_blocks(w, h, seed);
  }
  return fit(m, w, h);
}

std::vector<cv::Mat> frames_420() {
  const std::string seq = source_dir() + "/stimuli/default/";
  const std::string data = "/usr/share/doc/opencv-doc/examples/data/";
  std::vector<cv::Mat> f;
  for (int k = 0; k < 3; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%04d.png", k);
    f.push_back(real_or_synthetic(seq + name, 420, 288, 10 + k));
  }
  f.push_back(real_or_synthetic(data + "graf1.png", 420, 288, 20));
  f.push_back(real_or_synthetic(data + "aero1.jpg", 420, 288, 21));
  f.push_back(random_blocks(420, 288, 1));
  f.push_back(random_noise(420, 288, 2));  // saturated P everywhere: ties by address
  f.push_back(checkerboard(420, 288, 9));  // periodic: equal P at many corners
  f.push_back(contrast_bands(420, 288, 8, 24));  // many bands: only the last survive
  f.push_back(contrast_bands(420, 288, 32, 96));  // few corners: equal P displaced by larger P
  f.push_back(tie_then_larger(420, 288));  // displaced entries meet equal ones
  f.push_back(single_square(420, 288));    // fewer than N corners
  f.push_back(cv::Mat(288, 420, CV_8UC1, cv::Scalar(77)));  // no corner at all
  return f;
}

std::vector<cv::Mat> frames_210() {
  const std::string seq = source_dir() + "/stimuli/default/";
  const std::string data = "/usr/share/doc/opencv-doc/examples/data/";
  std::vector<cv::Mat> f;
  for (int k = 3; k < 6; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%04d.png", k);
    const cv::Mat m = load_grey(seq + name);
    f.push_back(m.empty() ? random_blocks(210, 144, 30 + k) : shrink(m, 210, 144));
  }
  f.push_back(real_or_synthetic(data + "basketball1.png", 210, 144, 40));
  f.push_back(real_or_synthetic(data + "building.jpg", 210, 144, 41));
  f.push_back(random_blocks(210, 144, 3));
  f.push_back(random_noise(210, 144, 4));
  f.push_back(checkerboard(210, 144, 6));
  f.push_back(contrast_bands(210, 144, 6, 12));
  f.push_back(contrast_bands(210, 144, 16, 48));
  f.push_back(tie_then_larger(210, 144));
  f.push_back(cv::Mat(144, 210, CV_8UC1, cv::Scalar(200)));
  return f;
}


// Number of fields whose list differs; prints the first difference of each.
int compare_lane(const Lane& lane, const std::string& label) {
  int bad = 0;
  EXPECT_EQ(lane.sink.fields.size(), lane.images.size()) << label;
  const std::size_t n = std::min(lane.sink.fields.size(), lane.images.size());
  for (std::size_t k = 0; k < n; ++k) {
    const std::vector<Corner> want = detect_corners(lane.images[k], lane.params.corner);
    const FieldResult& got = lane.sink.fields[k];
    bool ok = got.corners.size() == want.size() && got.count == want.size() && got.last_ok && got.consecutive;
    std::size_t first = 0;  // first differing entry
    while (first < want.size() && first < got.corners.size() && got.corners[first].address == want[first].address &&
           got.corners[first].p == want[first].p)
      ++first;
    if (first < want.size()) ok = false;
    if (!ok) {
      ++bad;
      ADD_FAILURE() << label << " field " << k << ": got " << got.corners.size() << " corners (count " << got.count
                    << ", last_ok " << got.last_ok << ", consecutive " << got.consecutive << "), want "
                    << want.size() << "; first difference at entry " << first;
      if (first < got.corners.size() && first < want.size())
        ADD_FAILURE() << "  got (" << got.corners[first].x << "," << got.corners[first].y << ") p "
                      << got.corners[first].p << ", want (" << want[first].x << "," << want[first].y << ") p "
                      << want[first].p;
    }
  }
  return bad;
}

TEST(RtlCornerDetector, CornerListsOfConsecutiveFieldsEqualTheReference) {
  const sc_core::sc_time p8(125, sc_core::SC_NS), p4(250, sc_core::SC_NS);
  VideoTiming pal;  // 512 samples / line, 312 lines / field at 8 MHz
  VideoTiming pal_gaps = pal;
  pal_gaps.gap_probability = 0.03;
  VideoTiming small;  // 210×144 at 4 MHz: 256 samples, 156 lines
  small.samples_per_line = 256;
  small.lines_per_field = 156;
  small.h_start = 35;
  small.v_start = 8;
  VideoTiming small_gaps = small;
  small_gaps.gap_probability = 0.05;

  const auto f420 = frames_420();
  const auto f210 = frames_210();

  struct Cfg {
    std::string name;
    CornerDetectorParams p;
    bool big;
    bool gaps;
  };
  const std::vector<Cfg> cfgs = {
      {"cd420_n100_full", detector_params(420, 288, 100, SpeMode::Full, 1000, 14), true, false},
      {"cd420_n100_ts", detector_params(420, 288, 100, SpeMode::TimeShared, 1000, 14), true, false},
      {"cd420_n37_ts_l500_m3_gaps", detector_params(420, 288, 37, SpeMode::TimeShared, 500, 3), true, true},
      {"cd420_n250_full_l20000_p24", detector_params(420, 288, 250, SpeMode::Full, 20000, 5, 24), true, false},
      {"cd210_n50_full_m7", detector_params(210, 144, 50, SpeMode::Full, 1000, 7), false, false},
      {"cd210_n33_ts_l0_m3_gaps", detector_params(210, 144, 33, SpeMode::TimeShared, 0, 3), false, true},
      {"cd210_n100_full_lneg_p30_gaps", detector_params(210, 144, 100, SpeMode::Full, -300, 4, 30), false, true},
      {"cd210_n1_full", detector_params(210, 144, 1, SpeMode::Full, 1000, 3), false, false},
      {"cd210_n1_ts", detector_params(210, 144, 1, SpeMode::TimeShared, 1000, 3), false, false},
      {"cd210_n2_ts_gaps", detector_params(210, 144, 2, SpeMode::TimeShared, 1000, 3), false, true},
  };
  std::vector<std::unique_ptr<Lane>> lanes;
  std::vector<Lane*> ptrs;
  unsigned seed = 100;
  for (const Cfg& c : cfgs) {
    const VideoTiming t = c.big ? (c.gaps ? pal_gaps : pal) : (c.gaps ? small_gaps : small);
    lanes.push_back(std::make_unique<Lane>(c.name, c.p, c.big ? f420 : f210, c.big ? p8 : p4, t, seed++));
    ptrs.push_back(lanes.back().get());
  }

  const double wall = run_lanes(ptrs, sc_core::sc_time(2, sc_core::SC_SEC));
  std::uint64_t clocks = 0;
  for (const Lane* l : ptrs) clocks += l->source.clocks();
  std::cout << "simulated " << sc_core::sc_time_stamp() << ", " << clocks << " pixel clocks over " << ptrs.size()
            << " lanes in " << wall << " s wall: " << static_cast<double>(clocks) / wall / 1e6
            << " M pixel clocks/s\n";

  for (std::size_t i = 0; i < cfgs.size(); ++i) {
    const Lane& l = *ptrs[i];
    const int bad = compare_lane(l, cfgs[i].name);
    std::size_t total = 0;
    for (const auto& f : l.sink.fields) total += f.corners.size();
    std::cout << cfgs[i].name << ": " << l.sink.fields.size() << " fields, " << total << " corners, " << bad
              << " fields differ; drain " << l.dut.drain_cycles() << ", read-out " << l.dut.readout_cycles()
              << " clocks, latency " << l.dut.latency_cycles() << "\n";
    EXPECT_EQ(l.dut.fields_done(), l.images.size()) << cfgs[i].name;
  }
  // The lists are not trivial: real fields give N corners, the checkerboard ties.
  EXPECT_EQ(ptrs[0]->sink.fields.at(0).corners.size(), 100u);
  EXPECT_EQ(ptrs[0]->sink.fields.back().corners.size(), 0u);
  // The format is exercised: saturated entries, or float entries with a shift (e > 0).
  int beyond = 0;
  for (const Lane* l : ptrs)
    for (const auto& f : l->sink.fields)
      for (const Corner& c : f.corners) {
        const int bits = l->params.corner.p_bits;
        beyond += kTestPFormat == PFormat::Saturate ? c.p == (std::uint64_t{1} << bits) - 1
                                                    : (c.p >> p_float_fields(bits).mantissa_bits) > 0;
      }
  std::cout << beyond << " entries " << (kTestPFormat == PFormat::Saturate ? "saturated" : "shifted") << "\n";
  EXPECT_GT(beyond, 100);
}

}  // namespace
