#pragma once
// The AS1 linear array (thesis fig. 5.5, fig. 6.6 b, eq. 5.6, table 5.2) adapted to
// MNCC: K = (2p+1) − 2α PEs of the accumulating type (fig. 6.8 b, the same PE as
// Yang's), PE u computing candidate column u of candidate row v. Two memory ports:
//   c  the correlation window, pixel (i, t) for t < n on slot t of a row (dummy data for
//      t ≥ n), entering PE 0 and moving one PE per clock, so PE u sees (i, t − u);
//   s  the search window, pixel (v + i, t), broadcast to every PE.
// PE u therefore accumulates Ic(i, j)·Ir(v + i, u + j) for j = t − u in 0…n−1. A row
// (v, i) lasts 2p+1 slots (every search pixel of the row passes once), candidate rows
// take n of them, so
//
//   cycles per point = n · K · (2p+1) = n·(2p'+1)·(2p'+n),  p' = p − α (eq. 5.6).
//
// PE u completes candidate (u, v) on slot u + n − 1 of row (v, n−1): one result per
// clock in scan order, the last (u = K−1) on the point's last slot. Compared with Yang
// the second search bus is missing, so each row carries 2p+1−n slots of dummy data.
#include <vector>

#include "systemc_modules/matcher/pe_array.h"

namespace uwme::rtl {

class As1Array final : public PeArray {
 public:
  As1Array(int corr_window, int search_window);

  ArrayKind kind() const override { return ArrayKind::AS1; }
  int pes() const override { return k_; }

 private:
  struct CReg {  // c register of one PE
    std::uint8_t pix = 0;
    bool valid = false;  // a real pixel (t − u < n), not dummy data
    bool last = false;   // pixel (n−1, n−1): the PE's candidate completes
  };

  void clear() override;
  void clock() override;

  RowScan scan_;  // address generator: candidate row, window row, slot in the row
  std::vector<CReg> c_;
  std::vector<PeSums> pe_;
};

}  // namespace uwme::rtl
