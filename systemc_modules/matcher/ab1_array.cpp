#include "systemc_modules/matcher/ab1_array.h"

#include <algorithm>

namespace uwme::rtl {

Ab1Array::Ab1Array(int corr_window, int search_window) : PeArray(corr_window, search_window) {
  set_length(static_cast<std::int64_t>(n_) * k_ * side_);
  c_.resize(static_cast<std::size_t>(n_));
  psum_.resize(static_cast<std::size_t>(n_));
  acc_.resize(static_cast<std::size_t>(k_));
}

void Ab1Array::clear() {
  scan_ = RowScan{};
  std::fill(c_.begin(), c_.end(), std::uint8_t{0});
  std::fill(psum_.begin(), psum_.end(), PartialSum{});
  std::fill(acc_.begin(), acc_.end(), PeSums{});
}

void Ab1Array::clock() {
  if (scan_.t < n_) c_[static_cast<std::size_t>(scan_.t)] = corr_[scan_.i * n_ + scan_.t];  // PE t latches its pixel of row i
  const std::uint32_t s = search_[(scan_.v + scan_.i) * side_ + scan_.t];
  // The partial sums move one PE to the right; PE j adds its terms (fig. 6.8 a).
  for (int j = n_ - 1; j >= 0; --j) {
    PartialSum& out = psum_[static_cast<std::size_t>(j)];
    if (j > 0) {
      out = psum_[static_cast<std::size_t>(j - 1)];
    } else {
      out.valid = scan_.t < k_;  // a new candidate column enters PE 0
      out.u = static_cast<std::uint8_t>(scan_.t);
      out.sums = PeSums{};
    }
    if (out.valid) out.sums.add(c_[static_cast<std::size_t>(j)], s);
  }
  // Acc block, fed by PE n−1's adders.
  const PartialSum& last = psum_[static_cast<std::size_t>(n_ - 1)];
  if (last.valid) {
    PeSums& acc = acc_[last.u];
    if (scan_.i == 0) acc = PeSums{};
    acc.add(last.sums);
    if (scan_.i == n_ - 1) emit(last.u, scan_.v, acc);
  }
  scan_.next(side_, n_);
}

}  // namespace uwme::rtl
