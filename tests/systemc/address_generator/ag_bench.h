// The address generator frame bench (systemc_modules/address_generator/address_generator.h):
// two SDRAMs (current and reference frame) -> AddressGenerator -> Matcher, with a corner
// feeder in the memory clock domain and a result consumer / monitor in the fc domain.
// The clocks are ports (clk_i: fc, clk_mem_i: memory), so a bench runs on sc_clocks or on
// GatedClocks (tests/systemc/clock). Edge numbers are computed from time (edge 0 at 0).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <systemc>

#include "systemc_modules/address_generator/address_generator.h"
#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/frame_buffer/sdram.h"
#include "systemc_modules/matcher/matcher.h"
#include "tests/systemc/matcher/matcher_wires.h"

namespace uwme::test {

using MemWires = uwme::rtl::SdramBusSignals;

class AgBench : public sc_core::sc_module, public MatcherWires {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"}, clk_mem_i{"clk_mem_i"};
  MemWires curw, refw;
  sc_core::sc_signal<bool> corner_valid{"corner_valid"}, corner_last{"corner_last"}, corner_ready{"corner_ready"},
      frame_done{"frame_done"};
  sc_core::sc_signal<std::uint32_t> corner_addr{"corner_addr"};
  // The prediction registers as the board controller drives them (Q39.24, eq. 4.3).
  sc_core::sc_vector<sc_core::sc_signal<std::int64_t>> prediction{"prediction", 9};
  sc_core::sc_signal<bool> predict{"predict"};
  uwme::rtl::Sdram cur_mem, ref_mem;
  uwme::rtl::AddressGenerator ag;
  uwme::rtl::Matcher dut;

  std::vector<std::uint32_t> corners;
  std::vector<uwme::rtl::MatcherResult> results;
  std::vector<cv::Point> centres;  // search centre of each start, in order
  std::vector<std::uint64_t> start_edges, done_edges;
  std::uint64_t last_done_edge = 0, array_busy_clocks = 0, first_start_edge = 0;
  std::uint64_t fc_edges = 0;  // consumer runs (= fc edges on an sc_clock)
  bool started = false;

  // Drive the prediction registers for the frame (null: none, search centred on the point).
  void set_prediction(const uwme::FixedHomography* h) {
    predict.write(h != nullptr);
    if (h != nullptr)
      for (std::size_t i = 0; i < h->q.size(); ++i) prediction[i].write(h->q[i]);
  }

  UWME_SC_HAS_PROCESS(AgBench);
  AgBench(const sc_core::sc_module_name& name, const uwme::rtl::AddressGeneratorParams& ap,
          const uwme::rtl::MatcherParams& mp)
      : sc_core::sc_module(name), cur_mem("cur_mem"), ref_mem("ref_mem"), ag("ag", ap), dut("dut", mp) {
    cur_mem.bus.bind(curw);
    ref_mem.bus.bind(refw);
    cur_mem.clk_i(clk_mem_i);
    ref_mem.clk_i(clk_mem_i);
    ag.clk_mem_i(clk_mem_i);
    ag.clk_i(clk_i);
    ag.corner_valid_i(corner_valid);
    ag.corner_addr_i(corner_addr);
    ag.corner_last_i(corner_last);
    ag.corner_ready_o(corner_ready);
    ag.prediction_i(prediction);
    ag.predict_i(predict);
    ag.cur_mem.bind(curw);
    ag.ref_mem.bind(refw);
    ag.buf_we_o(we);
    ag.buf_sel_o(sel);
    ag.buf_addr_o(addr);
    ag.buf_data_o(data);
    ag.buf_count_o(count);
    ag.start_o(start);
    ag.point_cx_o(cx);
    ag.point_cy_o(cy);
    ag.search_cx_o(sx);
    ag.search_cy_o(sy);
    ag.ready_i(ready);
    ag.frame_done_o(frame_done);
    dut.clk_i(clk_i);
    bind(dut);
    SC_METHOD(feed);
    sensitive << clk_mem_i.pos();
    dont_initialize();
    SC_METHOD(consume);
    sensitive << clk_i.pos();
    dont_initialize();
    SC_METHOD(on_array_busy);
    sensitive << dut.array_busy;
    dont_initialize();
  }

  bool finished() const { return results.size() == corners.size(); }

 private:
  // Corner hand-over in the memory clock domain (one address per clock, valid/ready).
  void feed() {
    if (corner_valid.read() && corner_ready.read()) ++next_;
    if (next_ < corners.size()) {
      corner_valid.write(true);
      corner_addr.write(corners[next_]);
      corner_last.write(next_ + 1 == corners.size());
    } else {
      corner_valid.write(false);
      corner_last.write(false);
      feed_demand_.set(false);
      next_trigger(never_);  // done: no more clocking
    }
  }
  void start_of_simulation() override {
    fc_period_ = uwme::rtl::clock_period(clk_i);
    if (fc_period_ == sc_core::SC_ZERO_TIME) SC_REPORT_FATAL("ag_bench", "clk_i must be a clock");
    feed_demand_.attach(clk_mem_i);  // the hand-over needs memory clocks until the last corner
  }
  // Result consumer and monitor (fc domain). A passive monitor: it demands no clock and
  // numbers the edges by time, so it sees the same edges on a GatedClock, where the
  // clock stops while the blocks sleep (nothing to observe then).
  void consume() {
    ++fc_edges;
    const std::uint64_t e =
        static_cast<std::uint64_t>(std::llround(sc_core::sc_time_stamp() / fc_period_));
    rst.write(false);
    res_ready.write(true);
    if (res_valid.read() && res_ready.read()) results.push_back(result());
    if (done.read()) {
      last_done_edge = e;
      done_edges.push_back(e);
    }
    if (start.read()) {  // sampled by the matcher at this edge
      centres.emplace_back(sx.read(), sy.read());
      start_edges.push_back(e);
      if (!started) first_start_edge = e;
      started = true;
    }
  }
  // array_busy by time: the matcher sleeps while it computes (bulk steps), so the fc
  // clock may stop with array_busy high. Written at edge r (rise) and f (fall), it reads
  // high at the edges r + 1 … f: f − r clocks.
  void on_array_busy() {
    const std::uint64_t e = static_cast<std::uint64_t>(std::llround(sc_core::sc_time_stamp() / fc_period_));
    if (dut.array_busy.read())
      busy_rise_ = e;
    else
      array_busy_clocks += e - busy_rise_;
  }
  std::uint64_t busy_rise_ = 0;
  std::size_t next_ = 0;
  sc_core::sc_event never_;
  sc_core::sc_time fc_period_;
  uwme::rtl::ClockDemand feed_demand_;
};

struct AgConfig {
  int n, side;
  double fc_mhz = 15.0;
  // Stress settings (defaults = the block's defaults).
  int cdc_depth = 16, max_burst = 8, corner_fifo_depth = 256, project_latency = 40;
  std::uint32_t cur_base = 0, ref_base = 0;
  bool sleep = true;
  bool follow_rptr = true;  // AddressGeneratorParams::follow_rptr_asleep
};

// A bench and a twin that differs only in how it sleeps (or in its clocks): the same
// start and done edges and the same fetch and load cycle counters.
inline void expect_same_schedule(const AgBench& a, const AgBench& b) {
  SCOPED_TRACE(b.name());
  EXPECT_EQ(a.start_edges, b.start_edges);
  EXPECT_EQ(a.done_edges, b.done_edges);
  EXPECT_EQ(a.ag.frame_cycles(), b.ag.frame_cycles());
  EXPECT_EQ(a.ag.fetch_cycles(), b.ag.fetch_cycles());
  EXPECT_EQ(a.ag.stall_cycles(), b.ag.stall_cycles());
  EXPECT_EQ(a.ag.sdram_wait_cycles(), b.ag.sdram_wait_cycles());
  EXPECT_EQ(a.ag.requests(), b.ag.requests());
}

// The bench's block parameters for a configuration on a width x height frame.
inline uwme::rtl::AddressGeneratorParams ag_params(const AgConfig& cfg, const MatchParams& match, int width,
                                                   int height) {
  uwme::rtl::AddressGeneratorParams ap;
  ap.match = match;
  ap.width = width;
  ap.height = height;
  ap.cur_base = cfg.cur_base;
  ap.ref_base = cfg.ref_base;
  ap.cdc_depth = cfg.cdc_depth;
  ap.max_burst = cfg.max_burst;
  ap.corner_fifo_depth = cfg.corner_fifo_depth;
  ap.project_latency = cfg.project_latency;
  ap.sleep_when_idle = cfg.sleep;
  ap.follow_rptr_asleep = cfg.follow_rptr;
  return ap;
}

}  // namespace uwme::test
