#pragma once
// The AB1 linear array (thesis fig. 5.3, fig. 6.6 a, eq. 5.4, table 5.2) adapted to
// MNCC: n PEs of the non-accumulating type (fig. 6.8 a: three multipliers and five
// adders), PE j holding pixel j of the current correlation-window row, and an Acc
// block of K = (2p+1) − 2α accumulators after the array. Two memory ports:
//   c  the correlation window: on slot t < n of a row, pixel (i, t) is latched by PE t
//      (it serves the whole row);
//   s  the search window, pixel (v + i, t), broadcast to every PE.
// A partial sum starts in PE 0 on slot t (candidate column u = t) and moves one PE per
// clock, PE j adding Ic(i, j)·Ir(v + i, u + j) and the other four terms, so the bits
// grow along the array; after PE n−1 (slot u + n − 1) the Acc block adds it to
// candidate u's sums of the earlier window rows. A row (v, i) lasts 2p+1 slots; its
// first n − 1 outputs are meaningless (the pipeline filling, "replacing one input data
// column", thesis 5.2.2), so
//
//   cycles per point = n · K · (2p+1) = n·(2p'+1)·(2p'+n),  p' = p − α (eq. 5.4).
//
// On the last window row the Acc block writes candidate (u, v) into the output
// register on slot u + n − 1: one result per clock in scan order, the last on the
// point's last slot.
#include <vector>

#include "systemc_modules/matcher/pe_array.h"

namespace uwme::rtl {

class Ab1Array final : public PeArray {
 public:
  Ab1Array(int corr_window, int search_window);

  ArrayKind kind() const override { return ArrayKind::AB1; }
  int pes() const override { return n_; }

 private:
  struct PartialSum {  // the register between PE j and PE j+1
    bool valid = false;
    std::uint8_t u = 0;  // candidate column
    PeSums sums;
  };

  void clear() override;
  void clock() override;

  RowScan scan_;     // address generator: candidate row, window row, slot in the row
  std::vector<std::uint8_t> c_;   // PE j's correlation pixel
  std::vector<PartialSum> psum_;  // PE j's output register
  std::vector<PeSums> acc_;       // Acc block: one accumulator per candidate column
};

}  // namespace uwme::rtl
