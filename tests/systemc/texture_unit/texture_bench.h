// The texture unit's RTL bench (systemc_modules/texture_unit/texture_unit.h): two SDRAMs
// (frame memory with the current image, reference memory), the unit, a pair feeder and a
// result sink, all on one memory clock. The feeder presents its items (pairs, empty-frame
// markers) one after the other, each after `gap` idle clocks; the sink takes results with
// out_ready_i following a fixed pseudo-random pattern (or always 1). Edge numbers come
// from time (edge k at k · period, an sc_clock starting high at 0).
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <systemc>

#include "reference_model/texture_unit.h"
#include "systemc_modules/frame_buffer/sdram.h"
#include "systemc_modules/texture_unit/texture_unit.h"

namespace uwme::test {

struct TextureItem {
  bool empty = false;         // an empty-frame marker
  TextureUnitInput pair;
  bool last = false;
  int gap = 0;                // idle clocks before it is presented
};

struct TextureOut {
  std::int32_t similarity = 0, threshold = 0;
  bool kept = false, outside = false, zero_variance = false, last = false, empty = false;
  std::uint64_t edge = 0;
};

// The feeder's items for frames of pairs (an empty vector: an empty frame), `gap` idle
// clocks before each frame's first item.
inline std::vector<TextureItem> texture_items(const std::vector<std::vector<TextureUnitInput>>& frames, int gap) {
  std::vector<TextureItem> items;
  for (const auto& f : frames) {
    if (f.empty()) {
      TextureItem e;
      e.empty = true;
      e.gap = gap;
      items.push_back(e);
    }
    for (std::size_t i = 0; i < f.size(); ++i) {
      TextureItem it;
      it.pair = f[i];
      it.last = i + 1 == f.size();
      it.gap = i == 0 ? gap : 0;
      items.push_back(it);
    }
  }
  return items;
}

class TextureBench : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  rtl::SdramBusSignals curw{"cur_"}, refw{"ref_"};
  sc_core::sc_signal<bool> in_valid{"in_valid"}, in_ready{"in_ready"}, in_last{"in_last"}, in_empty{"in_empty"};
  sc_core::sc_signal<std::uint32_t> in_cx{"in_cx"}, in_cy{"in_cy"}, in_rx{"in_rx"}, in_ry{"in_ry"};
  sc_core::sc_signal<std::int32_t> in_px{"in_px"}, in_py{"in_py"};
  sc_core::sc_signal<bool> out_valid{"out_valid"}, out_ready{"out_ready"}, out_kept{"out_kept"},
      out_outside{"out_outside"}, out_zero_variance{"out_zero_variance"}, out_last{"out_last"}, out_empty{"out_empty"};
  sc_core::sc_signal<std::int32_t> out_similarity{"out_similarity"}, threshold{"threshold"};
  rtl::Sdram cur_mem, ref_mem;
  rtl::TextureUnit dut;

  std::vector<TextureItem> items;
  bool backpressure = false;            // out_ready_i low on about a third of the clocks
  std::vector<TextureOut> results;
  std::vector<std::uint64_t> in_edges;  // the edge of each input transfer

  bool finished() const { return next_ == items.size() && last_seen_ == frames_in(); }

  UWME_SC_HAS_PROCESS(TextureBench);
  TextureBench(const sc_core::sc_module_name& name, const rtl::TextureUnitConfig& cfg, sc_core::sc_time period,
               const rtl::SdramParams& sp = {})
      : sc_core::sc_module(name), cur_mem("cur_mem", sp), ref_mem("ref_mem", sp), dut("dut", cfg), period_(period) {
    cur_mem.clk_i(clk_i);
    ref_mem.clk_i(clk_i);
    cur_mem.bus.bind(curw);
    ref_mem.bus.bind(refw);
    dut.clk_i(clk_i);
    dut.in_valid_i(in_valid);
    dut.in_ready_o(in_ready);
    dut.in_cx_i(in_cx);
    dut.in_cy_i(in_cy);
    dut.in_rx_i(in_rx);
    dut.in_ry_i(in_ry);
    dut.in_px_i(in_px);
    dut.in_py_i(in_py);
    dut.in_last_i(in_last);
    dut.in_empty_i(in_empty);
    dut.cur_mem.bind(curw);
    dut.ref_mem.bind(refw);
    dut.out_valid_o(out_valid);
    dut.out_ready_i(out_ready);
    dut.out_similarity_o(out_similarity);
    dut.out_kept_o(out_kept);
    dut.out_outside_o(out_outside);
    dut.out_zero_variance_o(out_zero_variance);
    dut.out_last_o(out_last);
    dut.out_empty_o(out_empty);
    dut.threshold_o(threshold);
    SC_METHOD(feed);
    sensitive << clk_i.pos();
    dont_initialize();
    SC_METHOD(sink);
    sensitive << clk_i.pos();
    dont_initialize();
  }

 private:
  std::size_t frames_in() const {
    std::size_t n = 0;
    for (const TextureItem& it : items) n += it.empty || it.last;
    return n;
  }

  void feed() {
    const std::uint64_t e = edge_now();
    if (valid_ && in_ready.read()) {  // a transfer at this edge
      in_edges.push_back(e);
      valid_ = false;
      ++next_;
      gap_loaded_ = false;
    }
    if (!valid_ && next_ < items.size()) {
      if (!gap_loaded_) {
        gap_ = items[next_].gap;
        gap_loaded_ = true;
      }
      if (gap_ > 0) {
        --gap_;
      } else {
        const TextureItem& it = items[next_];
        valid_ = true;
        in_empty.write(it.empty);
        in_last.write(it.last);
        in_cx.write(static_cast<std::uint32_t>(it.pair.cx));
        in_cy.write(static_cast<std::uint32_t>(it.pair.cy));
        in_rx.write(static_cast<std::uint32_t>(it.pair.rx));
        in_ry.write(static_cast<std::uint32_t>(it.pair.ry));
        in_px.write(it.pair.predicted.x);
        in_py.write(it.pair.predicted.y);
      }
    }
    in_valid.write(valid_);
  }

  void sink() {
    if (ready_ && out_valid.read()) {
      TextureOut o;
      o.similarity = out_similarity.read();
      o.threshold = threshold.read();
      o.kept = out_kept.read();
      o.outside = out_outside.read();
      o.zero_variance = out_zero_variance.read();
      o.last = out_last.read();
      o.empty = out_empty.read();
      o.edge = edge_now();
      results.push_back(o);
      last_seen_ += o.last;
    }
    lfsr_ = lfsr_ * 1103515245u + 12345u;
    ready_ = !backpressure || ((lfsr_ >> 16) % 3) != 0;
    out_ready.write(ready_);
  }

  std::uint64_t edge_now() const { return static_cast<std::uint64_t>(sc_core::sc_time_stamp() / period_ + 0.5); }

  sc_core::sc_time period_;
  std::size_t next_ = 0, last_seen_ = 0;
  bool valid_ = false, gap_loaded_ = false, ready_ = false;
  int gap_ = 0;
  std::uint32_t lfsr_ = 12345u;
};

}  // namespace uwme::test
