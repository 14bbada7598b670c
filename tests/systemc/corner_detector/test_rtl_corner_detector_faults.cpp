// Video-timing faults (testbench.fault, pal_source.h) into the corner detector:
// six lanes side by side, the chip's PAL source at 420×288 @ 8 MHz, 3 fields each, no
// fault and each fault in field 1 (row R = H / 2 = 144). A faulted field gets exactly one
// field_done_o, with the broken-field status word naming the fault (corner_detector.h)
// instead of a list; the fields before and after it give the lists of the lane without
// fault (the abandoned field leaves nothing behind in the pipeline); no reports. An extra
// line after a short list is out gets a late status word after that list.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "testbench/pal_source.h"
#include "tests/systemc/corner_detector/cd_testbench.h"

namespace {

using namespace uwme;
using namespace uwme::rtl;
using namespace uwme::rtl::test;

// The frame-buffer addresses of a field's list.
std::vector<std::uint32_t> addrs(const FieldResult& f) {
  std::vector<std::uint32_t> a;
  for (const Corner& c : f.corners) a.push_back(c.address);
  return a;
}

// A PAL source into a detector; the fields' lists as the outputs give them (CornerSink).
class Lane : public sc_core::sc_module {
 public:
  sc_core::sc_clock clk;
  sc_core::sc_signal<std::uint8_t> pixel;
  sc_core::sc_signal<bool> active, hsync, vsync, field, valid, last, done;
  sc_core::sc_signal<std::uint32_t> addr, count;
  sc_core::sc_signal<std::uint64_t> pval;
  tb::PalSource source;
  CornerDetector dut;
  CornerSink sink;
  const std::vector<FieldResult>& fields;

  Lane(const sc_core::sc_module_name& name, const tb::PalSourceParams& sp, const CornerDetectorParams& p)
      : sc_core::sc_module(name),
        clk("clk", sc_core::sc_time(125, sc_core::SC_NS)),
        source("pal", sp),
        dut("dut", p),
        sink("sink", p.width, 0),
        fields(sink.fields) {
    source.clk_i(clk);
    source.pixel_o(pixel);
    source.hsync_o(hsync);
    source.vsync_o(vsync);
    source.field_o(field);
    source.active_o(active);
    dut.clk_i(clk);
    dut.pixel_i(pixel);
    dut.active_i(active);
    dut.hsync_i(hsync);
    dut.vsync_i(vsync);
    dut.corner_valid_o(valid);
    dut.corner_addr_o(addr);
    dut.corner_p_o(pval);
    dut.corner_last_o(last);
    dut.field_done_o(done);
    dut.corner_count_o(count);
    sink.clk_i(clk);
    sink.active_i(active);
    sink.corner_valid_i(valid);
    sink.corner_addr_i(addr);
    sink.corner_p_i(pval);
    sink.corner_last_i(last);
    sink.field_done_i(done);
    sink.corner_count_i(count);
  }
};

TEST(RtlCornerDetectorFaults, ABrokenFieldGetsOneStatusWordTheOthersTheirLists) {
  std::vector<cv::Mat> frames;
  const cv::Mat seq0 = load_grey(source_dir() + "/stimuli/default/frame_0000.png");
  ASSERT_FALSE(seq0.empty());
  frames.push_back(seq0);
  frames.push_back(random_blocks(420, 288, 7));
  frames.push_back(load_grey(source_dir() + "/stimuli/default/frame_0001.png"));
  const CornerDetectorParams p = detector_params(420, 288, 100, SpeMode::Full, 1000, 14);

  const tb::PalFault faults[] = {tb::PalFault::none, tb::PalFault::short_line, tb::PalFault::missing_hsync,
                                 tb::PalFault::vsync_glitch, tb::PalFault::extra_line};
  std::vector<std::unique_ptr<Lane>> lanes;
  for (tb::PalFault f : faults) {
    tb::PalSourceParams sp;  // 420×288 @ 8 MHz, one image per field
    sp.fault = f;
    sp.fault_frame = 1;
    lanes.push_back(std::make_unique<Lane>(tb::to_string(f), sp, p));
    for (const cv::Mat& m : frames) lanes.back()->source.push_frame(m);
  }
  // N = 40: the list (8 + 1 + 40 clocks) is out before the extra line (92 clocks after
  // the last pixel): a late status word follows the field's list.
  tb::PalSourceParams late_sp;
  late_sp.fault = tb::PalFault::extra_line;
  late_sp.fault_frame = 1;
  Lane late("extra_line_late", late_sp, detector_params(420, 288, 40, SpeMode::Full, 1000, 14));
  for (const cv::Mat& m : frames) late.source.push_frame(m);

  sc_core::sc_start(70, sc_core::SC_MS);  // 3 fields of 20 ms and the trailing vsync

  const Lane& ref = *lanes[0];
  ASSERT_EQ(ref.fields.size(), 3u);
  for (const FieldResult& f : ref.fields) {
    EXPECT_FALSE(field_broken(f.count));
    EXPECT_EQ(f.count, f.corners.size());
    EXPECT_GT(f.count, 10u);
  }
  const std::uint32_t row = 144, after_last = 288;
  const std::uint32_t want[] = {0, field_status(FieldFault::short_line, row),
                                field_status(FieldFault::missing_hsync, row),
                                field_status(FieldFault::vsync_glitch, row),
                                field_status(FieldFault::extra_line, after_last)};
  for (std::size_t i = 1; i < lanes.size(); ++i) {
    const Lane& l = *lanes[i];
    SCOPED_TRACE(tb::to_string(faults[i]));
    ASSERT_EQ(l.fields.size(), 3u);
    EXPECT_EQ(l.fields[1].count, want[i]) << describe_field_status(l.fields[1].count);
    EXPECT_EQ(l.dut.fields_broken(), 1u);
    EXPECT_EQ(l.dut.fields_done(), 2u);  // complete lists
    EXPECT_EQ(addrs(l.fields[0]), addrs(ref.fields[0]));
    EXPECT_EQ(addrs(l.fields[2]), addrs(ref.fields[2]));
    EXPECT_EQ(l.fields[2].count, ref.fields[2].count);
  }
  {
    SCOPED_TRACE("extra_line after the list");
    ASSERT_EQ(late.fields.size(), 4u);
    EXPECT_FALSE(field_broken(late.fields[1].count));
    EXPECT_EQ(late.fields[1].count, late.fields[1].corners.size());
    EXPECT_EQ(late.fields[2].count, field_status(FieldFault::extra_line, after_last) | kFieldLate);
    EXPECT_TRUE(field_late(late.fields[2].count));
    EXPECT_TRUE(late.fields[2].corners.empty());
    EXPECT_FALSE(field_broken(late.fields[3].count));
    EXPECT_EQ(late.dut.fields_broken(), 1u);
  }
  EXPECT_EQ(describe_field_status(want[1]), "short line at row 144");
  EXPECT_EQ(describe_field_status(want[4]), "extra line after row 287");
}

}  // namespace
