#include "systemc_modules/matcher/as1_array.h"

#include <algorithm>

namespace uwme::rtl {

As1Array::As1Array(int corr_window, int search_window) : PeArray(corr_window, search_window) {
  set_length(static_cast<std::int64_t>(n_) * k_ * side_);
  c_.resize(static_cast<std::size_t>(k_));
  pe_.resize(static_cast<std::size_t>(k_));
}

void As1Array::clear() {
  scan_ = RowScan{};
  std::fill(c_.begin(), c_.end(), CReg{});
  std::fill(pe_.begin(), pe_.end(), PeSums{});
}

void As1Array::clock() {
  CReg c_in;
  if (scan_.t < n_) {
    c_in.pix = corr_[scan_.i * n_ + scan_.t];
    c_in.valid = true;
    c_in.last = (scan_.i == n_ - 1 && scan_.t == n_ - 1);
  }
  const std::uint32_t s = search_[(scan_.v + scan_.i) * side_ + scan_.t];
  for (int u = k_ - 1; u >= 1; --u) c_[static_cast<std::size_t>(u)] = c_[static_cast<std::size_t>(u - 1)];
  c_[0] = c_in;
  for (int u = 0; u < k_; ++u) {
    const CReg& c = c_[static_cast<std::size_t>(u)];
    if (!c.valid) continue;
    PeSums& acc = pe_[static_cast<std::size_t>(u)];
    acc.add(c.pix, s);
    if (c.last) {
      emit(u, scan_.v, acc);
      acc = PeSums{};
    }
  }
  scan_.next(side_, n_);
}

}  // namespace uwme::rtl
