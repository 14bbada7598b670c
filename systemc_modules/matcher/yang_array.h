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
  // Per-PE debug view.
  const PeSums& pe_acc(int j) const { return pe_[static_cast<std::size_t>(j)]; }

 private:
  struct RReg {  // r register of one PE: the correlation pixel and its control bits
    std::uint8_t pix = 0;
    bool valid = false;  // a real pixel (not a dummy slot)
    bool last = false;   // the last pixel of the window: the PE's candidate completes
    std::uint8_t v = 0;  // candidate row the pixel belongs to
  };

  void clear() override;
  void clock() override;

  const int l_;
  int v_ = 0, i_ = 0, c_ = 0;    // address generator of buses r / s1
  int row_s2_ = -1;              // row read by s2 (the previous r-row's s1 row)
  std::vector<RReg> r_;
  std::vector<PeSums> pe_;
};

}  // namespace uwme::rtl
