// The corner detector's sleep (CornerDetectorParams::sleep_when_idle) against the
// detector clocked on every pixel clock (sleep_when_idle = false), side by side in one
// elaboration, on the same stimuli. Required: every output port changes at the same
// time, in the same delta cycle, to the same value in both; the same counters (fields,
// latency = eq. 6.13, drain, read-out, pipeline enables); the same warnings and errors.
// The sleeping one must run its process less often.
//
// Lanes: the harness' video source (cd_testbench.h) on an sc_clock shared by both DUTs —
// 420×288 time-shared with gaps in the active video, 210×144 (N = 1, and time-shared
// with gaps), the vsync-inside-the-read-out error case, and a source whose lines are
// shorter than W (hsync in the middle of a line: each field broken, reported at the next
// vsync with a status word) — and the chip's PAL source (testbench/pal_source.h)
// on GatedClocks, one source and clock per DUT: the PAL source sleeps in blanking, so the
// sleeping DUT's pixel clock stops, the clocked one's runs (420×288 @ 8 MHz, and 210×144
// @ 4 MHz with one image per frame and a short-line fault; 420×288 with a vsync glitch, a
// missing hsync and an extra line). In the PAL lanes the sleeping DUT's pixel line takes
// the source's posted rows (systemc_modules/common/video_sample_signal.h): it sleeps
// through each row and clocks its edges when active_i (or a sync) changes.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "systemc_modules/clock/gated_clock.h"
#include "testbench/pal_source.h"
#include "tests/systemc/corner_detector/cd_testbench.h"

namespace {

using namespace uwme;
using namespace uwme::rtl;
using namespace uwme::rtl::test;

// Warnings / errors of the detectors, per process (the DUT's name is its prefix).
std::map<std::string, int> g_warnings, g_errors;
sc_core::sc_report_handler_proc g_previous = nullptr;

void count_reports(const sc_core::sc_report& r, const sc_core::sc_actions& a) {
  if (std::strcmp(r.get_msg_type(), "/uwme/rtl/corner_detector") == 0 && r.get_process_name() != nullptr) {
    if (r.get_severity() == sc_core::SC_WARNING) {
      ++g_warnings[r.get_process_name()];
      return;
    }
    if (r.get_severity() == sc_core::SC_ERROR) {
      ++g_errors[r.get_process_name()];
      return;
    }
  }
  if (g_previous != nullptr)
    g_previous(r, a);
  else
    sc_core::sc_report_handler::default_handler(r, a);
}

struct Change {
  std::uint64_t ps;     // time
  std::uint64_t delta;  // delta cycle within the time step
  bool valid, last, done;
  std::uint32_t addr, count;
  std::uint64_t p;
  bool operator==(const Change& o) const {
    return ps == o.ps && delta == o.delta && valid == o.valid && last == o.last && done == o.done &&
           addr == o.addr && count == o.count && p == o.p;
  }
};

// A DUT with its output signals and a recorder of every output change.
class Copy : public sc_core::sc_module {
 public:
  sc_core::sc_signal<bool> valid{"valid"}, last{"last"}, done{"done"};
  sc_core::sc_signal<std::uint32_t> addr{"addr"}, count{"count"};
  sc_core::sc_signal<std::uint64_t> pval{"p"};
  CornerDetector dut;
  std::vector<Change> changes;

  UWME_SC_HAS_PROCESS(Copy);
  Copy(const sc_core::sc_module_name& name, const CornerDetectorParams& p) : sc_core::sc_module(name), dut("dut", p) {
    dut.corner_valid_o(valid);
    dut.corner_addr_o(addr);
    dut.corner_p_o(pval);
    dut.corner_last_o(last);
    dut.field_done_o(done);
    dut.corner_count_o(count);
    SC_METHOD(record);
    sensitive << valid << last << done << addr << count << pval;
    dont_initialize();
  }
  template <class Clk, class Pixel>
  void bind_inputs(Clk& clk, Pixel& pixel, sc_core::sc_signal<bool>& active,
                   sc_core::sc_signal<bool>& hsync, sc_core::sc_signal<bool>& vsync) {
    dut.clk_i(clk);
    dut.pixel_i(pixel);
    dut.active_i(active);
    dut.hsync_i(hsync);
    dut.vsync_i(vsync);
  }
  std::string process() const { return std::string(dut.name()) + ".on_clock"; }

 private:
  void record() {
    changes.push_back({sc_core::sc_time_stamp().value(), sc_core::sc_delta_count_at_current_time(), valid.read(),
                       last.read(), done.read(), addr.read(), count.read(), pval.read()});
  }
};

CornerDetectorParams with_sleep(CornerDetectorParams p, bool sleep) {
  p.sleep_when_idle = sleep;
  return p;
}

// Both DUTs on the harness' video source and one sc_clock.
struct SharedLane {
  sc_core::sc_clock clk;
  sc_core::sc_signal<std::uint8_t> pixel;
  sc_core::sc_signal<bool> active, hsync, vsync;
  VideoSource source;
  Copy sleeping, clocked;
  std::size_t fields;

  SharedLane(const std::string& n, const CornerDetectorParams& p, const std::vector<cv::Mat>& frames,
             const sc_core::sc_time& period, const VideoTiming& timing, unsigned seed)
      : clk((n + "_clk").c_str(), period),
        pixel((n + "_pixel").c_str()),
        active((n + "_active").c_str()),
        hsync((n + "_hsync").c_str()),
        vsync((n + "_vsync").c_str()),
        source((n + "_src").c_str(), frames, timing, seed),
        sleeping((n + "_sleeping").c_str(), with_sleep(p, true)),
        clocked((n + "_clocked").c_str(), with_sleep(p, false)),
        fields(frames.size()) {
    source.clk_i(clk);
    source.pixel_o(pixel);
    source.active_o(active);
    source.hsync_o(hsync);
    source.vsync_o(vsync);
    sleeping.bind_inputs(clk, pixel, active, hsync, vsync);
    clocked.bind_inputs(clk, pixel, active, hsync, vsync);
  }
  bool finished() const { return source.done() && sc_core::sc_time_stamp() > sc_core::SC_ZERO_TIME; }
};

// One PAL source and GatedClock per DUT (the chip's arrangement). The sleeping DUT's
// pixel line takes the source's posted rows (video_sample_signal.h: the detector sleeps
// through each row and catches it up), the clocked DUT's is materialised (one write per
// pixel, the previous model).
struct PalHalf {
  GatedClock clk;
  VideoSampleSignal pixel;
  sc_core::sc_signal<bool> active, hsync, vsync, field;
  tb::PalSource source;
  Copy copy;
  PalHalf(const std::string& n, const tb::PalSourceParams& sp, const CornerDetectorParams& p, bool sleep)
      : clk((n + "_clk").c_str(), sc_core::sc_time(1.0 / sp.clock_hz, sc_core::SC_SEC)),
        pixel((n + "_pixel").c_str()),
        active((n + "_active").c_str()),
        hsync((n + "_hsync").c_str()),
        vsync((n + "_vsync").c_str()),
        field((n + "_field").c_str()),
        source((n + "_pal").c_str(), sp),
        copy(n.c_str(), with_sleep(p, sleep)) {
    if (!sleep) pixel.set_lazy(false);
    source.clk_i(clk);
    source.pixel_o(pixel);
    source.hsync_o(hsync);
    source.vsync_o(vsync);
    source.field_o(field);
    source.active_o(active);
    copy.bind_inputs(clk, pixel, active, hsync, vsync);
  }
};
struct PalLane {
  PalHalf sleeping, clocked;
  PalLane(const std::string& n, const tb::PalSourceParams& sp, const CornerDetectorParams& p,
          const std::vector<cv::Mat>& frames)
      : sleeping(n + "_sleeping", sp, p, true), clocked(n + "_clocked", sp, p, false) {
    for (const cv::Mat& f : frames) {
      sleeping.source.push_frame(f);
      clocked.source.push_frame(f);
    }
  }
};

void expect_same(const Copy& s, const Copy& c, std::size_t want_fields, const std::string& label) {
  SCOPED_TRACE(label);
  const CornerDetector& a = s.dut;
  const CornerDetector& b = c.dut;
  EXPECT_EQ(a.fields_done(), b.fields_done());
  EXPECT_EQ(a.fields_broken(), b.fields_broken());
  if (want_fields > 0) {
    EXPECT_EQ(b.fields_done(), want_fields);
  }
  EXPECT_EQ(a.latency_cycles(), b.latency_cycles());
  EXPECT_EQ(a.latency_min(), b.latency_min());
  EXPECT_EQ(a.latency_max(), b.latency_max());
  EXPECT_EQ(a.drain_cycles(), b.drain_cycles());
  EXPECT_EQ(a.readout_cycles(), b.readout_cycles());
  EXPECT_EQ(a.pipeline_enables(), b.pipeline_enables());
  EXPECT_EQ(g_warnings[s.process()], g_warnings[c.process()]);
  EXPECT_EQ(g_errors[s.process()], g_errors[c.process()]);
  // The sleeping DUT is on another clock in the PAL lanes: times compare as they are
  // (both clocks start at 0 with the same period).
  EXPECT_EQ(s.changes.size(), c.changes.size());
  const std::size_t n = std::min(s.changes.size(), c.changes.size());
  std::size_t first = 0;
  while (first < n && s.changes[first] == c.changes[first]) ++first;
  if (first < n) {
    const Change& x = s.changes[first];
    const Change& y = c.changes[first];
    ADD_FAILURE() << "first difference at output change " << first << ": sleeping " << x.ps << " ps delta "
                  << x.delta << " valid " << x.valid << " addr " << x.addr << " done " << x.done << "; clocked "
                  << y.ps << " ps delta " << y.delta << " valid " << y.valid << " addr " << y.addr << " done "
                  << y.done;
  }
  EXPECT_LT(a.activations(), b.activations());
  std::printf("[ sleep    ] %-22s %2llu fields, %6zu output changes, latency %u, drain %u, read-out %u, "
              "warnings %d, errors %d; activations sleeping %8llu, clocked %8llu (%.1f %%)\n",
              label.c_str(), static_cast<unsigned long long>(b.fields_done()), c.changes.size(), b.latency_cycles(),
              b.drain_cycles(), b.readout_cycles(), g_warnings[c.process()], g_errors[c.process()],
              static_cast<unsigned long long>(a.activations()), static_cast<unsigned long long>(b.activations()),
              100.0 * static_cast<double>(a.activations()) / static_cast<double>(b.activations()));
}


std::vector<cv::Mat> frames(int w, int h, unsigned seed) {
  std::vector<cv::Mat> f;
  const cv::Mat seq0 = load_grey(source_dir() + "/stimuli/default/frame_0000.png");
  f.push_back(seq0.empty() ? random_blocks(w, h, seed) : (seq0.cols == w && seq0.rows == h ? seq0 : shrink(seq0, w, h)));
  f.push_back(random_blocks(w, h, seed + 1));
  f.push_back(random_noise(w, h, seed + 2));
  f.push_back(single_square(w, h));
  f.push_back(cv::Mat(h, w, CV_8UC1, cv::Scalar(60)));  // empty list
  return f;
}

TEST(RtlCornerDetectorSleep, SameOutputsAtTheSameEdgesAsClockedOnEveryEdge) {
  g_previous = sc_core::sc_report_handler::get_handler();
  sc_core::sc_report_handler::set_handler(count_reports);

  const sc_core::sc_time p8(125, sc_core::SC_NS), p4(250, sc_core::SC_NS);
  VideoTiming pal;
  VideoTiming pal_gaps = pal;
  pal_gaps.gap_probability = 0.03;
  VideoTiming small;
  small.samples_per_line = 256;
  small.lines_per_field = 156;
  small.h_start = 35;
  small.v_start = 8;
  VideoTiming small_gaps = small;
  small_gaps.gap_probability = 0.05;
  VideoTiming tight;  // the next vsync lands in the read-out (test_rtl_corner_detector_protocol)
  tight.samples_per_line = 251;
  tight.h_start = 35;
  tight.v_start = 4;
  tight.lines_per_field = 4 + 144;

  std::vector<std::unique_ptr<SharedLane>> shared;
  shared.push_back(std::make_unique<SharedLane>("cd420_ts_gaps", detector_params(420, 288, 37, SpeMode::TimeShared, 500, 3),
                                                frames(420, 288, 1), p8, pal_gaps, 1));
  shared.push_back(std::make_unique<SharedLane>("cd420_full", detector_params(420, 288, 100, SpeMode::Full, 1000, 14),
                                                frames(420, 288, 5), p8, pal, 2));
  shared.push_back(std::make_unique<SharedLane>("cd210_n1", detector_params(210, 144, 1, SpeMode::Full, 1000, 3),
                                                frames(210, 144, 10), p4, small, 3));
  shared.push_back(std::make_unique<SharedLane>("cd210_ts_gaps", detector_params(210, 144, 33, SpeMode::TimeShared, 0, 3),
                                                frames(210, 144, 20), p4, small_gaps, 4));
  shared.push_back(std::make_unique<SharedLane>("cd210_tight", detector_params(210, 144, 50, SpeMode::Full, 1000, 3),
                                                frames(210, 144, 30), p4, tight, 5));
  {  // lines of 200 pixels into a W = 210 detector: hsync mid-line, fields never complete
    std::vector<cv::Mat> narrow;
    for (unsigned k = 0; k < 3; ++k) narrow.push_back(random_blocks(200, 144, 40 + k));
    shared.push_back(std::make_unique<SharedLane>("cd210_short_lines", detector_params(210, 144, 20, SpeMode::Full, 1000, 3),
                                                  narrow, p4, small_gaps, 6));
  }

  std::vector<std::unique_ptr<PalLane>> pal_lanes;
  {
    tb::PalSourceParams sp;  // 420×288 @ 8 MHz, one image per field
    pal_lanes.push_back(std::make_unique<PalLane>("pal420", sp, detector_params(420, 288, 100, SpeMode::Full, 1000, 14),
                                                  frames(420, 288, 50)));
    tb::PalSourceParams sp2;  // 210×144 @ 4 MHz, images in field 1 only, a short line in image 1
    sp2.width = 210;
    sp2.height = 144;
    sp2.clock_hz = 4.0e6;
    sp2.fields_per_image = 2;
    sp2.fault = tb::PalFault::short_line;
    sp2.fault_frame = 1;
    pal_lanes.push_back(std::make_unique<PalLane>("pal210_short_line", sp2, detector_params(210, 144, 60, SpeMode::TimeShared, 1000, 5),
                                                  frames(210, 144, 60)));
    // The faults that break a field inside a posted row (vsync glitch, missing hsync) or
    // after it (extra line): the sleeping DUT finds them when it catches the row up.
    for (tb::PalFault fault : {tb::PalFault::vsync_glitch, tb::PalFault::missing_hsync, tb::PalFault::extra_line}) {
      tb::PalSourceParams sf = sp;
      sf.fault = fault;
      sf.fault_frame = 1;
      pal_lanes.push_back(std::make_unique<PalLane>(std::string("pal420_") + tb::to_string(fault), sf,
                                                    detector_params(420, 288, 100, SpeMode::Full, 1000, 14),
                                                    frames(420, 288, 70)));
    }
  }

  const sc_core::sc_time limit(1, sc_core::SC_SEC);
  auto all_done = [&] {
    for (const auto& l : shared)
      if (!l->source.done()) return false;
    for (const auto& l : pal_lanes)
      if (!l->sleeping.source.done() || !l->clocked.source.done()) return false;
    return true;
  };
  while (!all_done() && sc_core::sc_time_stamp() < limit) sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_MS));
  sc_core::sc_start(sc_core::sc_time(2, sc_core::SC_MS));  // the last lists come out (self-timed end)
  sc_core::sc_report_handler::set_handler(g_previous);
  ASSERT_TRUE(all_done());

  for (const auto& l : shared) {
    const std::string name = l->clk.basename();
    const bool complete = name.find("short_lines") == std::string::npos && name.find("tight") == std::string::npos;
    expect_same(l->sleeping, l->clocked, complete ? l->fields : 0, name.substr(0, name.size() - 4));
  }
  for (const auto& l : pal_lanes) {
    const std::string name = l->sleeping.copy.basename();
    expect_same(l->sleeping.copy, l->clocked.copy, 0, name);
    std::printf("[ clock    ] %s: pixel clock %llu posedges (sleeping DUT), %llu (clocked DUT), %llu free-running\n",
                name.c_str(), static_cast<unsigned long long>(l->sleeping.clk.posedges()),
                static_cast<unsigned long long>(l->clocked.clk.posedges()),
                static_cast<unsigned long long>(l->clocked.clk.free_running_posedges()));
    EXPECT_LT(l->sleeping.clk.posedges(), l->clocked.clk.posedges());
  }
  // The error and warning paths were exercised (in both DUTs: compared above).
  EXPECT_EQ(g_errors[shared[4]->clocked.process()], 4) << "tight: one error per field cut short";
  // Short lines: 3 broken fields, the harness sends no vsync after the last one.
  EXPECT_EQ(shared[5]->clocked.dut.fields_broken(), 2u) << "short lines: broken fields";
  EXPECT_EQ(pal_lanes[1]->clocked.copy.dut.fields_broken(), 1u) << "PAL short_line fault: one broken field";
  for (std::size_t k = 2; k < pal_lanes.size(); ++k)
    EXPECT_EQ(pal_lanes[k]->clocked.copy.dut.fields_broken(), 1u) << pal_lanes[k]->clocked.copy.basename();
  // The posted rows were taken: the sleeping DUTs ran on a small part of the active
  // pixels (the lane at 8 MHz sends 5 images of 420 x 288 pixels).
  EXPECT_LT(pal_lanes[0]->sleeping.copy.dut.activations(), 5u * 288u * 20u);
  // The lists of complete lanes are the reference model's (first lane's first field).
  EXPECT_EQ(shared[1]->clocked.dut.latency_cycles(), 3u * (2 * 420 + 3) + 5);
}

}  // namespace
