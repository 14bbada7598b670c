// Test rig of the frame grabber (systemc_modules/frame_grabber/frame_grabber.h):
// PAL source (pixel clock) -> FrameGrabber -> two Sdram frame memories (133.33 MHz),
// with a scoreboard that, at every frame_ready_o pulse, reads the memory named by
// current_buffer_o through the backdoor and compares it with the image the source sent
// for that field (and the other memory with the field before it). The rig owns its two
// clocks: sc_clocks (FgRig) or, for tests/systemc/clock, GatedClocks (BasicFgRig<GatedClock>).
// Its pixel line takes the source's posted rows (video_sample_signal.h) unless set
// otherwise; it records every change of the memory buses and the status outputs.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <systemc>

#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/common/video_sample_signal.h"
#include "systemc_modules/frame_buffer/sdram.h"
#include "systemc_modules/frame_grabber/frame_grabber.h"
#include "testbench/pal_source.h"

namespace uwme::rtl::test {

// Frames 0..count-1 of stimuli/default, resized to width x height when they differ.
inline std::vector<cv::Mat> default_frames(int count, int width, int height) {
  const std::filesystem::path dir = std::filesystem::path(UWME_SOURCE_DIR) / "stimuli" / "default";
  std::vector<cv::Mat> out;
  for (int i = 0; i < count; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", i);
    cv::Mat m = cv::imread((dir / name).string(), cv::IMREAD_GRAYSCALE);
    if (m.empty()) return {};
    if (m.cols != width || m.rows != height) {
      cv::Mat r;
      cv::resize(m, r, cv::Size(width, height), 0, 0, cv::INTER_LINEAR);
      m = r;
    }
    out.push_back(m);
  }
  return out;
}

inline int differing_pixels(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return -1;
  return cv::countNonZero(a != b);
}

// Every counter of a frame grabber equal to its twin's (a bench that differs only in
// how its clocks or its pixel line are simulated), but the pixel side's process runs,
// which such a twin changes on purpose.
inline void expect_same_grabber_counters(const FrameGrabber& g, const FrameGrabber& f) {
  SCOPED_TRACE(g.name());
  EXPECT_EQ(g.fields_started(), f.fields_started());
  EXPECT_EQ(g.short_fields(), f.short_fields());
  EXPECT_EQ(g.broken_fields(), f.broken_fields());
  EXPECT_EQ(g.incomplete_fields(), f.incomplete_fields());
  EXPECT_EQ(g.frames_ready(), f.frames_ready());
  EXPECT_EQ(g.dropped_pixels(), f.dropped_pixels());
  EXPECT_EQ(g.words_pushed(), f.words_pushed());
  EXPECT_EQ(g.overflows(), f.overflows());
  EXPECT_EQ(g.write_words(0), f.write_words(0));
  EXPECT_EQ(g.write_words(1), f.write_words(1));
  EXPECT_EQ(g.bursts(), f.bursts());
  EXPECT_EQ(g.stall_cycles(), f.stall_cycles());
  EXPECT_EQ(g.max_ack_wait(), f.max_ack_wait());
  EXPECT_EQ(g.max_fill(), f.max_fill());
  EXPECT_EQ(g.max_fill_seen(), f.max_fill_seen());
  EXPECT_EQ(g.memory_activations(), f.memory_activations());
}

struct ReadyEvent {
  sc_core::sc_time time;
  bool current = false, previous = false, valid = false, previous_valid = false, field = false, writing = false;
  cv::Mat current_image;   // backdoor read of the current memory at the pulse
  cv::Mat previous_image;  // and of the other one
};

template <class Clock>
class BasicFgRig : public sc_core::sc_module {
 public:
  Clock pclk, mclk;
  VideoSampleSignal pixel;  // takes the source's posted rows unless set_lazy(false) before the run
  sc_core::sc_signal<bool> hsync, vsync, field, active;
  SdramBuses bus{"", 2};  // grabber port m <-> memory m: req_<m> .. rdata_<m>
  sc_core::sc_signal<bool> frame_ready{"frame_ready"}, current{"current"}, previous{"previous"}, valid{"valid"}, previous_valid{"previous_valid"},
      writing{"writing"}, ready_field{"ready_field"};
  uwme::tb::PalSource source;
  FrameGrabber grabber;
  Sdram mem0, mem1;
  std::vector<cv::Mat> frames;
  std::vector<ReadyEvent> ready;

  UWME_SC_HAS_PROCESS(BasicFgRig);
  BasicFgRig(const sc_core::sc_module_name& name, const uwme::tb::PalSourceParams& pal, const FrameGrabberParams& fg,
             std::vector<cv::Mat> images)
      : sc_core::sc_module(name),
        pclk("pclk", sc_core::sc_time(1.0 / pal.clock_hz, sc_core::SC_SEC)),
        mclk("mclk", sc_core::sc_time(7.5, sc_core::SC_NS)),
        pixel("pixel"), hsync("hsync"), vsync("vsync"), field("field"), active("active"),
        source("source", pal), grabber("grabber", fg), mem0("mem0"), mem1("mem1"), frames(std::move(images)) {
    source.clk_i(pclk);
    source.pixel_o(pixel);
    source.hsync_o(hsync);
    source.vsync_o(vsync);
    source.field_o(field);
    source.active_o(active);
    grabber.pclk_i(pclk);
    grabber.pixel_i(pixel);
    grabber.hsync_i(hsync);
    grabber.vsync_i(vsync);
    grabber.field_i(field);
    grabber.active_i(active);
    grabber.mclk_i(mclk);
    Sdram* mems[2] = {&mem0, &mem1};
    for (int m = 0; m < 2; ++m) {
      grabber.mem.bind(m, bus[m]);
      mems[m]->clk_i(mclk);
      mems[m]->bus.bind(bus[m]);
    }
    grabber.frame_ready_o(frame_ready);
    grabber.current_buffer_o(current);
    grabber.previous_buffer_o(previous);
    grabber.current_valid_o(valid);
    grabber.previous_valid_o(previous_valid);
    grabber.writing_buffer_o(writing);
    grabber.ready_field_o(ready_field);
    for (const cv::Mat& f : frames) source.push_frame(f);
    // The scoreboard runs when frame_ready_o rises (no clocking).
    SC_METHOD(on_ready);
    sensitive << frame_ready.posedge_event();
    dont_initialize();
    SC_METHOD(on_change);
    for (int m = 0; m < 2; ++m)
      sensitive << bus[m].req << bus[m].we << bus[m].addr << bus[m].wdata << bus[m].burst << bus[m].ack;
    sensitive << frame_ready << current << previous << valid << previous_valid << writing << ready_field;
    dont_initialize();
  }

  // Every change of the grabber's memory ports and status outputs: time, delta, values.
  std::vector<std::vector<std::uint64_t>> changes;

  const Sdram& memory(bool which) const { return which ? mem1 : mem0; }

 private:
  void on_change() {
    std::vector<std::uint64_t> c = {sc_core::sc_time_stamp().value(), sc_core::sc_delta_count_at_current_time()};
    for (int m = 0; m < 2; ++m)
      for (std::uint64_t v : {std::uint64_t{bus[m].req.read()}, std::uint64_t{bus[m].we.read()}, std::uint64_t{bus[m].addr.read()},
                              std::uint64_t{bus[m].wdata.read()}, std::uint64_t{bus[m].burst.read()}, std::uint64_t{bus[m].ack.read()}})
        c.push_back(v);
    for (bool v : {frame_ready.read(), current.read(), previous.read(), valid.read(), previous_valid.read(), writing.read(),
                   ready_field.read()})
      c.push_back(v);
    changes.push_back(std::move(c));
  }
  void on_ready() {
    ReadyEvent e;
    e.time = sc_core::sc_time_stamp();
    e.current = current.read();
    e.previous = previous.read();
    e.valid = valid.read();
    e.previous_valid = previous_valid.read();
    e.field = ready_field.read();
    e.writing = writing.read();
    const FrameGrabberParams& p = grabber.params();
    e.current_image = memory(e.current).read_image(grabber.pixel_base(), p.width, p.height);
    e.previous_image = memory(e.previous).read_image(grabber.pixel_base(), p.width, p.height);
    ready.push_back(e);
  }
};

using FgRig = BasicFgRig<sc_core::sc_clock>;

// The checks shared by the capture tests, after the run: every field's image in the
// memory named at its frame_ready_o, the field before it intact in the other one,
// memories alternating from 0, parity as sent, FIFO never over its depth, traffic
// counted consistently by grabber and memories. Prints the measured figures.
template <class Clock>
void expect_captured(const BasicFgRig<Clock>& rig, const char* label) {
  const FrameGrabber& g = rig.grabber;
  const std::size_t n = rig.frames.size();
  EXPECT_EQ(rig.ready.size(), n) << label << ": frame_ready_o pulses";
  for (std::size_t k = 0; k < std::min(n, rig.ready.size()); ++k) {
    const ReadyEvent& e = rig.ready[k];
    EXPECT_EQ(differing_pixels(e.current_image, rig.frames[k]), 0)
        << label << ": field " << k << " in memory " << e.current;
    if (k > 0) {
      EXPECT_EQ(differing_pixels(e.previous_image, rig.frames[k - 1]), 0)
          << label << ": field " << k - 1 << " in memory " << e.previous;
    }
    EXPECT_EQ(e.current, k % 2 == 1) << label << ": memories alternate per field, starting with 0";
    EXPECT_NE(e.current, e.previous);
    EXPECT_EQ(e.writing, e.current);
    EXPECT_TRUE(e.valid);
    EXPECT_EQ(e.previous_valid, k > 0);
    EXPECT_EQ(e.field, k % 2 == 1) << label << ": parity (field 1, field 2, ...)";
  }
  // Each field is in its memory before the next one starts: frame_ready_o comes after
  // the field's last active pixel (line 310) and before the next vsync.
  const uwme::tb::PalTiming& tm = rig.source.timing();
  const double line_s = tm.samples_per_line * rig.pclk.period().to_seconds();
  double field_start = 0.0, worst_latency = 0.0;
  for (std::size_t k = 0; k < std::min(n, rig.ready.size()); ++k) {
    const int lines = k % 2 == 0 ? tm.lines_field1 : tm.lines_field2;
    const double last_pixel = field_start + (rig.source.params().first_active_line + g.params().height - 1) * line_s +
                              (tm.h_active_start + g.params().width) * rig.pclk.period().to_seconds();
    const double next_field = field_start + lines * line_s;
    const double t = rig.ready[k].time.to_seconds();
    EXPECT_GT(t, last_pixel) << label << ": field " << k;
    EXPECT_LT(t, next_field) << label << ": field " << k << " ready only after the next vsync";
    worst_latency = std::max(worst_latency, t - last_pixel);
    field_start = next_field;
  }
  std::printf("%s: frame_ready_o at most %.3f us after the field's last active pixel\n", label, worst_latency * 1e6);
  EXPECT_EQ(g.overflows(), 0u) << label;
  EXPECT_LE(g.max_fill_seen(), 10u) << label << ": the bound derived in frame_grabber.h";
  EXPECT_LE(g.max_fill(), 10u) << label << ": the bound derived in frame_grabber.h";
  EXPECT_EQ(g.short_fields(), 0u);
  EXPECT_EQ(g.incomplete_fields(), 0u);
  EXPECT_EQ(g.dropped_pixels(), 0u);
  EXPECT_EQ(g.frames_ready(), n);
  const std::uint64_t words = n * g.field_words();
  EXPECT_EQ(g.words_pushed(), words);
  EXPECT_EQ(g.write_words(), words);
  EXPECT_EQ(g.write_words(0), ((n + 1) / 2) * g.field_words());
  EXPECT_EQ(g.write_words(1), (n / 2) * g.field_words());
  EXPECT_EQ(rig.mem0.write_words(), g.write_words(0));
  EXPECT_EQ(rig.mem1.write_words(), g.write_words(1));
  EXPECT_EQ(rig.mem0.read_words() + rig.mem1.read_words(), 0u);
  EXPECT_EQ(rig.mem0.requests() + rig.mem1.requests(), g.bursts());
  const std::uint64_t pclk_edges = static_cast<std::uint64_t>(sc_core::sc_time_stamp() / rig.pclk.period());
  const std::uint64_t mclk_edges = static_cast<std::uint64_t>(sc_core::sc_time_stamp() / rig.mclk.period());
  EXPECT_LT(g.pixel_activations(), pclk_edges) << "blanking is slept through";
  EXPECT_LT(g.memory_activations(), mclk_edges / 4) << "the writer sleeps while it waits for words";
  std::printf(
      "%s: %zu fields, %u words each; FIFO depth %d: max fill %u (true), %u (seen by the pixel side), "
      "overflows %llu\n"
      "  writes: %llu words in %llu bursts (mem0 %llu, mem1 %llu); stall edges %llu, longest ack wait %u clocks\n"
      "  mem0: row hits %llu, misses %llu, empties %llu, refreshes %llu, refresh collisions %llu\n"
      "  mem1: row hits %llu, misses %llu, empties %llu, refreshes %llu, refresh collisions %llu\n"
      "  activations: pixel side %llu of %llu edges, writer %llu of %llu edges\n",
      label, n, g.field_words(), g.params().fifo_depth, g.max_fill(), g.max_fill_seen(),
      static_cast<unsigned long long>(g.overflows()), static_cast<unsigned long long>(g.write_words()),
      static_cast<unsigned long long>(g.bursts()), static_cast<unsigned long long>(g.write_words(0)),
      static_cast<unsigned long long>(g.write_words(1)), static_cast<unsigned long long>(g.stall_cycles()),
      g.max_ack_wait(), static_cast<unsigned long long>(rig.mem0.row_hits()),
      static_cast<unsigned long long>(rig.mem0.row_misses()), static_cast<unsigned long long>(rig.mem0.row_empties()),
      static_cast<unsigned long long>(rig.mem0.refreshes()),
      static_cast<unsigned long long>(rig.mem0.refresh_collisions()),
      static_cast<unsigned long long>(rig.mem1.row_hits()), static_cast<unsigned long long>(rig.mem1.row_misses()),
      static_cast<unsigned long long>(rig.mem1.row_empties()), static_cast<unsigned long long>(rig.mem1.refreshes()),
      static_cast<unsigned long long>(rig.mem1.refresh_collisions()),
      static_cast<unsigned long long>(g.pixel_activations()), static_cast<unsigned long long>(pclk_edges),
      static_cast<unsigned long long>(g.memory_activations()), static_cast<unsigned long long>(mclk_edges));
}

}  // namespace uwme::rtl::test
