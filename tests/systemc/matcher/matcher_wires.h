#pragma once
// The signals around one uwme::rtl::Matcher and their binding, shared by the matcher's
// test benches. A bench derives from sc_module first and from this second, so the
// signals are created inside the bench's hierarchy.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include <systemc>

#include "systemc_modules/matcher/matcher.h"

namespace uwme::test {

struct MatcherWires {
  sc_core::sc_signal<bool> rst{"rst"}, we{"we"}, sel{"sel"}, start{"start"}, ready{"ready"}, busy{"busy"},
      done{"done"}, res_valid{"res_valid"}, res_ready{"res_ready"}, found{"found"}, kept{"kept"};
  sc_core::sc_signal<std::uint16_t> addr{"addr"}, cx{"cx"}, cy{"cy"}, sx{"sx"}, sy{"sy"}, rcx{"rcx"}, rcy{"rcy"},
      rrx{"rrx"}, rry{"rry"};
  sc_core::sc_signal<std::uint32_t> data{"data"};  // window-buffer write: byte k at addr + k
  sc_core::sc_signal<std::uint8_t> count{"count"};  // … for k < count (1..4)
  sc_core::sc_signal<std::int32_t> score{"score"};

  // The head of the result FIFO as the signals show it.
  uwme::rtl::MatcherResult result() const {
    uwme::rtl::MatcherResult r;
    r.cx = rcx.read();
    r.cy = rcy.read();
    r.rx = rrx.read();
    r.ry = rry.read();
    r.score = score.read();
    r.found = found.read();
    r.kept = kept.read();
    return r;
  }

  // Every port of the matcher except its clock.
  void bind(uwme::rtl::Matcher& dut) {
    dut.rst_i(rst);
    dut.buf_we_i(we);
    dut.buf_sel_i(sel);
    dut.buf_addr_i(addr);
    dut.buf_data_i(data);
    dut.buf_count_i(count);
    dut.start_i(start);
    dut.point_cx_i(cx);
    dut.point_cy_i(cy);
    dut.search_cx_i(sx);
    dut.search_cy_i(sy);
    dut.ready_o(ready);
    dut.busy_o(busy);
    dut.done_o(done);
    dut.result_valid_o(res_valid);
    dut.result_ready_i(res_ready);
    dut.result_cx_o(rcx);
    dut.result_cy_o(rcy);
    dut.result_rx_o(rrx);
    dut.result_ry_o(rry);
    dut.result_score_o(score);
    dut.result_found_o(found);
    dut.result_kept_o(kept);
  }
};

// One write of the matcher's window-buffer port: count (1..4) consecutive pixels.
struct BufWrite {
  bool sel = false;        // 0 correlation, 1 search window
  std::uint16_t addr = 0;  // buffer address of byte 0
  std::uint32_t data = 0;  // byte k: pixel at addr + k (bytes ≥ count are 0)
  std::uint8_t count = 0;
};

// The writes that load the side × side window with top-left pixel (x0, y0) of img into
// buffer sel, cut as the address generator cuts them: each window row is split at the
// 4-pixel word boundaries of its pixel address y·cols + x in the raster image, one
// write per word (the rows of an image whose width is not a multiple of 4 start at
// every word phase). Appended to out; returns the number of writes.
inline std::size_t append_window_writes(std::vector<BufWrite>& out, const cv::Mat& img, int x0, int y0, int side,
                                        bool sel) {
  const std::size_t before = out.size();
  for (int i = 0; i < side; ++i) {
    const long row = static_cast<long>(y0 + i) * img.cols + x0;  // pixel address of the row's first pixel
    int x = 0;
    while (x < side) {
      const int room = 4 - static_cast<int>((row + x) % 4);  // pixels left in this word
      const int count = std::min(room, side - x);
      BufWrite w;
      w.sel = sel;
      w.addr = static_cast<std::uint16_t>(i * side + x);
      for (int k = 0; k < count; ++k)
        w.data |= static_cast<std::uint32_t>(img.at<std::uint8_t>(y0 + i, x0 + x + k)) << (8 * k);
      w.count = static_cast<std::uint8_t>(count);
      out.push_back(w);
      x += count;
    }
  }
  return out.size() - before;
}

// A size × size window of uniform random pixels in [lo, hi] (the benches' synthetic
// correlation and search windows).
inline std::shared_ptr<cv::Mat> random_image(std::mt19937& rng, int size, int lo, int hi) {
  auto m = std::make_shared<cv::Mat>(size, size, CV_8UC1);
  std::uniform_int_distribution<int> d(lo, hi);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) m->at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(d(rng));
  return m;
}

}  // namespace uwme::test
