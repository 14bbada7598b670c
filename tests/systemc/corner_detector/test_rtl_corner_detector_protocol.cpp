// RTL corner detector, field protocol: the end of a field is self-timed (drain + SPE
// read-out after the W·H-th active pixel), so the next vsync must not come before the
// list is out. Here one DUT gets fields whose vertical blanking is too short: the vsync
// of the next field lands inside the drain / read-out of the previous one. The DUT must
// report an error (SC_REPORT_ERROR, counted here instead of failing the test), drop that
// field, and still emit the last field (no vsync after it) exactly like the reference.
// A second DUT, same fields, with enough blanking, emits every field.
#include <gtest/gtest.h>

#include <cstring>
#include <iostream>

#include "tests/systemc/corner_detector/cd_testbench.h"

namespace {

using namespace uwme;
using namespace uwme::rtl;
using namespace uwme::rtl::test;

int g_dut_errors = 0;
sc_core::sc_report_handler_proc g_previous = nullptr;

void count_dut_errors(const sc_core::sc_report& r, const sc_core::sc_actions& a) {
  if (r.get_severity() == sc_core::SC_ERROR && std::strcmp(r.get_msg_type(), "/uwme/rtl/corner_detector") == 0) {
    ++g_dut_errors;
    return;
  }
  if (g_previous != nullptr)
    g_previous(r, a);
  else
    sc_core::sc_report_handler::default_handler(r, a);
}

TEST(RtlCornerDetector, VsyncDuringReadoutIsReportedAndDropsOnlyThatField) {
  CornerDetectorParams p;
  p.width = 210;
  p.height = 144;
  p.corner.n_points = 50;
  p.corner.margin = 3;
  std::vector<cv::Mat> frames = {random_blocks(210, 144, 11), random_blocks(210, 144, 12),
                                 random_blocks(210, 144, 13)};
  VideoTiming tight;  // the last active line ends 6 clocks before the next vsync
  tight.samples_per_line = 251;
  tight.h_start = 35;
  tight.v_start = 4;
  tight.lines_per_field = 4 + 144;
  VideoTiming ok = tight;
  ok.lines_per_field = 4 + 144 + 1;  // one more line of blanking: 251 clocks ≥ drain + read-out

  Lane bad("cd_tight", p, frames, sc_core::sc_time(250, sc_core::SC_NS), tight, 1);
  Lane good("cd_ok", p, frames, sc_core::sc_time(250, sc_core::SC_NS), ok, 2);

  g_previous = sc_core::sc_report_handler::get_handler();
  sc_core::sc_report_handler::set_handler(count_dut_errors);
  run_lanes({&good}, sc_core::sc_time(100, sc_core::SC_MS));
  sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_MS));  // let the tight lane finish too
  sc_core::sc_report_handler::set_handler(g_previous);

  EXPECT_EQ(g_dut_errors, 2) << "one error per field cut short";
  ASSERT_EQ(bad.sink.fields.size(), 1u);
  ASSERT_EQ(good.sink.fields.size(), 3u);
  const std::vector<Corner> last = detect_corners(frames[2], p.corner);
  ASSERT_EQ(bad.sink.fields[0].corners.size(), last.size());
  for (std::size_t i = 0; i < last.size(); ++i) EXPECT_EQ(bad.sink.fields[0].corners[i].address, last[i].address);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::vector<Corner> want = detect_corners(frames[k], p.corner);
    ASSERT_EQ(good.sink.fields[k].corners.size(), want.size()) << k;
    for (std::size_t i = 0; i < want.size(); ++i) {
      EXPECT_EQ(good.sink.fields[k].corners[i].address, want[i].address) << k << " " << i;
      EXPECT_EQ(good.sink.fields[k].corners[i].p, want[i].p) << k << " " << i;
    }
  }
  // Last pixel to field_done: drain (8 enables) + 1 + one clock per entry.
  std::cout << "drain " << good.dut.drain_cycles() << ", read-out " << good.dut.readout_cycles() << " clocks for "
            << good.sink.fields.back().corners.size() << " corners\n";
  EXPECT_EQ(good.dut.drain_cycles(), 8u);
}

}  // namespace
