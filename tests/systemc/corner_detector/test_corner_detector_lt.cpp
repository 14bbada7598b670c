// The corner detector's loosely-timed view (systemc_modules/corner_detector/
// corner_detector_lt.h) fed a field line by line: its list is the reference model's
// (detect_corners with the margin of the search window's half size p), sent at the
// field's last line with that line's time, complete 8 + N + 2 pixel clocks after the last
// pixel (drain, read-out, hand-over) and with eq. 6.13's latency 3·(2W + 3) + 5.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <opencv2/core.hpp>

#include "systemc_modules/common/video_line_lt.h"
#include "systemc_modules/corner_detector/corner_detector_lt.h"
#include "tests/systemc/lt_rig.h"

namespace {

using namespace uwme::tlmv;
constexpr int kW = 420, kH = 64;

// Bright squares on a noisy background: many corners, some near the borders.
cv::Mat field_image() {
  cv::Mat img(kH, kW, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(img, cv::RNG::UNIFORM, 0, 40);
  for (int i = 0; i < 60; ++i) {
    const int x = rng.uniform(0, kW - 8), y = rng.uniform(0, kH - 8);
    img(cv::Rect(x, y, 8, 8)).setTo(rng.uniform(120, 255));
  }
  return img;
}

TEST(CornerDetectorLt, TheReferenceListAtTheLastLineWithTheRtlsCycles) {
  uwme::AcceleratorParams params;
  params.corner.n_points = 20;
  params.corner.margin = 3;  // the detector widens it to p = 14 (29×29 search windows)
  CornerDetectorLt detector("detector", params, kW, kH);
  test::Initiator grabber("grabber");
  test::Recorder<CornerListLt> board("board");
  grabber.socket.bind(detector.video);
  detector.list.bind(board.socket);
  // The same detector with the float P format (corner.p_format): it passes it on.
  uwme::AcceleratorParams params_float = params;
  params_float.corner.p_format = uwme::PFormat::Float;
  CornerDetectorLt detector_float("detector_float", params_float, kW, kH);
  test::Initiator grabber_float("grabber_float");
  test::Recorder<CornerListLt> board_float("board_float");
  grabber_float.socket.bind(detector_float.video);
  detector_float.list.bind(board_float.socket);
  sc_core::sc_start(sc_core::SC_ZERO_TIME);

  const cv::Mat img = field_image();
  VideoLineExtension ext;
  ext.image = 3;
  const sc_core::sc_time last(7, sc_core::SC_US);
  for (int r = 0; r < kH; ++r) {
    ext.row = r;
    ext.last_row = r + 1 == kH;
    sc_core::sc_time delay = last;
    ASSERT_EQ(test::send_line(grabber, ext, const_cast<std::uint8_t*>(img.ptr(r)), kW, delay), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(board.got.size(), r + 1 == kH ? 1u : 0u);
  }
  ASSERT_EQ(board.got.size(), 1u);
  const CornerListLt& list = board.got[0];
  uwme::CornerParams ref = params.corner;
  ref.margin = 14;
  const std::vector<uwme::Corner> expected = uwme::detect_corners(img, ref);
  ASSERT_EQ(list.corners.size(), expected.size());
  EXPECT_EQ(list.corners.size(), 20u);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(list.corners[i].x, expected[i].x) << i;
    EXPECT_EQ(list.corners[i].y, expected[i].y) << i;
    EXPECT_EQ(list.corners[i].p, expected[i].p) << i;
  }
  uwme::CornerParams ref_float = ref;
  ref_float.p_format = uwme::PFormat::Float;
  const std::vector<uwme::Corner> expected_float = uwme::detect_corners(img, ref_float);
  const std::vector<uwme::Corner> got_float = detector_float.detect(img);
  ASSERT_EQ(got_float.size(), expected_float.size());
  bool differs = false;
  for (std::size_t i = 0; i < expected_float.size(); ++i) {
    EXPECT_EQ(got_float[i].address, expected_float[i].address) << i;
    EXPECT_EQ(got_float[i].p, expected_float[i].p) << i;
    differs = differs || got_float[i].p != expected[i].p;
  }
  EXPECT_TRUE(differs) << "the float format gives other P than the saturating one";
  EXPECT_EQ(list.image, 3);
  EXPECT_EQ(list.last_pixel, last);
  EXPECT_EQ(board.at[0], last);
  EXPECT_EQ(list.end_of_field_cycles, 8u + 20u + 2u);
  EXPECT_EQ(list.latency_cycles, 2534u);  // eq. 6.13 for W = 420
  EXPECT_EQ(detector.latency_cycles(), 2534u);
}

}  // namespace
