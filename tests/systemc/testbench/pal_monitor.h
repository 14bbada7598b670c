// Test-side monitor of a PAL video interface: samples pixel/hsync/vsync/field/active
// on every rising edge of the pixel clock (the source's outputs are registered, so
// the monitor sees each value one clock after it was driven, the same offset for all
// of them) and records what it saw, for the tests to measure the timing from.
#pragma once

#include <cstdint>
#include <vector>

#include <systemc>

#include "systemc_modules/common/sc_compat.h"

namespace uwme::tb::test {

struct PalLine {              // one hsync-to-hsync interval
  std::uint64_t start_edge;   // edge index of its hsync pulse
  int active = 0;             // active samples in it
  int first_active = -1;      // edge offset of the first active sample from start_edge
  bool contiguous = true;     // the active samples form one run
  std::size_t pixel_offset;   // index of its first pixel in PalMonitor::pixels
};

class PalMonitor : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  sc_core::sc_in<std::uint8_t> pixel_i{"pixel_i"};
  sc_core::sc_in<bool> hsync_i{"hsync_i"};
  sc_core::sc_in<bool> vsync_i{"vsync_i"};
  sc_core::sc_in<bool> field_i{"field_i"};
  sc_core::sc_in<bool> active_i{"active_i"};

  UWME_SC_HAS_PROCESS(PalMonitor);
  explicit PalMonitor(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
    SC_METHOD(on_edge);
    sensitive << clk_i.pos();
    dont_initialize();
  }

  std::uint64_t edges = 0;                 // rising edges seen
  std::vector<std::uint64_t> hsync_edges;  // edge index of each hsync pulse
  std::vector<std::uint64_t> vsync_edges;
  std::vector<sc_core::sc_time> vsync_times;
  std::vector<bool> field_at_vsync;        // field_i sampled with each vsync
  std::vector<PalLine> lines;
  std::vector<std::uint8_t> pixels;        // every active sample, in order
  std::vector<std::uint64_t> pixel_edges;  // and the edge it was seen at
  int long_pulses = 0;                     // hsync/vsync high for more than one clock
  int orphan_active = 0;                   // active samples before the first hsync

  // Pixels seen in edges [from, to).
  std::vector<std::uint8_t> pixels_between(std::uint64_t from, std::uint64_t to) const {
    std::vector<std::uint8_t> out;
    for (std::size_t i = 0; i < pixels.size(); ++i)
      if (pixel_edges[i] >= from && pixel_edges[i] < to) out.push_back(pixels[i]);
    return out;
  }

 private:
  void on_edge() {
    const std::uint64_t e = edges++;
    const bool h = hsync_i.read(), v = vsync_i.read();
    if ((h && last_h_) || (v && last_v_)) ++long_pulses;
    last_h_ = h;
    last_v_ = v;
    if (v) {
      vsync_edges.push_back(e);
      vsync_times.push_back(sc_core::sc_time_stamp());
      field_at_vsync.push_back(field_i.read());
    }
    if (h) {
      hsync_edges.push_back(e);
      lines.push_back(PalLine{e, 0, -1, true, pixels.size()});
      last_active_edge_ = 0;
    }
    if (active_i.read()) {
      if (lines.empty()) {
        ++orphan_active;
      } else {
        PalLine& l = lines.back();
        if (l.active == 0) l.first_active = static_cast<int>(e - l.start_edge);
        else if (last_active_edge_ + 1 != e) l.contiguous = false;
        ++l.active;
        last_active_edge_ = e;
      }
      pixels.push_back(pixel_i.read());
      pixel_edges.push_back(e);
    }
  }
  bool last_h_ = false, last_v_ = false;
  std::uint64_t last_active_edge_ = 0;
};

// A source, its signals and a monitor, wired.
template <class Source>
struct PalRig {
  sc_core::sc_signal<std::uint8_t> pixel;
  sc_core::sc_signal<bool> hsync, vsync, field, active;
  Source source;
  PalMonitor monitor;
  template <class Params>
  PalRig(const char* name, sc_core::sc_signal_in_if<bool>& clk, const Params& params)
      : pixel((std::string(name) + "_pixel").c_str()),
        hsync((std::string(name) + "_hsync").c_str()),
        vsync((std::string(name) + "_vsync").c_str()),
        field((std::string(name) + "_field").c_str()),
        active((std::string(name) + "_active").c_str()),
        source(name, params),
        monitor((std::string(name) + "_mon").c_str()) {
    source.clk_i(clk);
    source.pixel_o(pixel);
    source.hsync_o(hsync);
    source.vsync_o(vsync);
    source.field_o(field);
    source.active_o(active);
    monitor.clk_i(clk);
    monitor.pixel_i(pixel);
    monitor.hsync_i(hsync);
    monitor.vsync_i(vsync);
    monitor.field_i(field);
    monitor.active_i(active);
  }
};

}  // namespace uwme::tb::test
