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
  v_ = i_ = t_ = 0;
  std::fill(c_.begin(), c_.end(), std::uint8_t{0});
  std::fill(psum_.begin(), psum_.end(), PartialSum{});
  std::fill(acc_.begin(), acc_.end(), PeSums{});
}

void Ab1Array::clock() {
  if (t_ < n_) c_[static_cast<std::size_t>(t_)] = corr_[i_ * n_ + t_];  // PE t latches its pixel of row i
  const std::uint32_t s = search_[(v_ + i_) * side_ + t_];
  // The partial sums move one PE to the right; PE j adds its terms (fig. 6.8 a).
  for (int j = n_ - 1; j >= 0; --j) {
    PartialSum& out = psum_[static_cast<std::size_t>(j)];
    if (j > 0) {
      out = psum_[static_cast<std::size_t>(j - 1)];
    } else {
      out.valid = t_ < k_;  // a new candidate column enters PE 0
      out.u = static_cast<std::uint8_t>(t_);
      out.sums = PeSums{};
    }
    if (out.valid) out.sums.add(c_[static_cast<std::size_t>(j)], s);
  }
  // Acc block, fed by PE n−1's adders.
  const PartialSum& last = psum_[static_cast<std::size_t>(n_ - 1)];
  if (last.valid) {
    PeSums& acc = acc_[last.u];
    if (i_ == 0) acc = PeSums{};
    acc.add(last.sums);
    if (i_ == n_ - 1) emit(last.u, v_, acc);
  }
  if (++t_ == side_) {
    t_ = 0;
    if (++i_ == n_) {
      i_ = 0;
      ++v_;
    }
  }
}

}  // namespace uwme::rtl
