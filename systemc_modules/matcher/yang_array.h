#pragma once
// The Yang linear array of PEs (thesis 6.2.3, fig. 6.7, table 6.4, appendix A), the
// thesis' choice: PeArray (pe_array.h) with three memory ports (r, s1, s2).
//
// K = (2p+1) − 2α PEs, PE j computing candidate column u = j of the current candidate
// row v. The correlation window (bus r, one pixel per clock, raster order) enters PE 0
// and moves one PE per clock through the r registers, so PE j sees r delayed by j
// clocks. Two search-window buses are broadcast to every PE: s1 reads row v+i, column c
// of the search window while r carries pixel (i, c); s2 reads the row s1 read one
// r-row (L clocks) earlier, column L + c. PE j takes s2 while c < j (the multiplexer of
// table 6.4 "switched to r2"), s1 otherwise. An r-row lasts L = max(p+1, n) clocks (for
// p = 2α: L = n = p+1, the (p+1) factor of eq. 6.14); column 2L−1 of s2 does not exist
// in the window: that slot is the "dummy data" of table 6.4, as are the L−n idle r
// slots when p > 2α and the bus slots of the drain. After the K·n·L slots of the last
// candidate row the array drains for K−1 clocks (the r delay of the last PE), so
//
//   cycles per point = K·n·L − (L − n) + (K − 1)
//                    = (2α+1)(p+1)(2p+1−2α) + 2α        for p = 2α (eq. 6.14).
//
// A PE finishes candidate (j, v) at slot v·n·L + (n−1)·L + (n−1) + j: one result per
// clock in scan order (u = 0…K−1 of row v), rows n·L ≥ K clocks apart, so the PPE takes
// one candidate per clock with no further control.
#include <vector>

#include "systemc_modules/matcher/pe_array.h"

namespace uwme::rtl {

class YangArray final : public PeArray {
 public:
  YangArray(int corr_window, int search_window);

  ArrayKind kind() const override { return ArrayKind::Yang; }
  int pes() const override { return k_; }
  int row_slots() const { return l_; }
  // Per-PE debug view: PE j's five accumulators.
  PeSums pe_acc(int j) const { return pe_sums(j); }

 private:
  void clear() override;
  void clock() override;

  const int l_;
  const int padded_pes_;         // K rounded up to 16 (the PE loop's width)
  int v_ = 0, i_ = 0, c_ = 0;    // address generator of buses r / s1
  int row_s2_ = -1;              // row read by s2 (the previous r-row's s1 row)
  // The r registers of the PEs as one delay line: PE j holds r_pix_[r_base_ + j] (the
  // pixel that entered PE 0 j clocks ago) and r_mask_ (0xFF: a real pixel, 0: a dummy
  // slot). Moving r one PE per clock is moving r_base_ one entry down; the line is
  // re-based when r_base_ reaches 0 (once per kDelayLine clocks), so that the PEs' inputs
  // stay contiguous and the PE loop below compiles to vector code.
  static constexpr int kDelayLine = 1024;  // ≥ the padded K (≤ 256)
  std::vector<std::uint8_t> r_pix_, r_mask_;
  int r_base_ = 0;
  // The multiplexer of table 6.4 per column slot c: entry c·padded + j is 0xFF where PE j
  // takes s1 (c ≥ j), 0 where it takes s2.
  std::vector<std::uint8_t> s1_select_;
  // The pixel that makes a candidate complete ("last" of the window, table 6.4) entered PE
  // 0 at slot last_slot_, for candidate row last_v_: PE j completes it j clocks later.
  std::int64_t last_slot_ = -1;
  int last_v_ = 0;
  // The five accumulators of every PE (structure of arrays: PE j's PeSums is entry j).
  std::vector<std::uint32_t> sum1_, sum2_, sum3_, sum4_, sum5_;
  PeSums pe_sums(int j) const;
};

}  // namespace uwme::rtl
