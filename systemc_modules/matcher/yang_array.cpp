#include "systemc_modules/matcher/yang_array.h"

#include <algorithm>

namespace uwme::rtl {

YangArray::YangArray(int corr_window, int search_window)
    : PeArray(corr_window, search_window), l_(std::max((search_window - 1) / 2 + 1, corr_window)) {
  // Last PE's last pixel is at slot (K−1)·n·L + (n−1)·L + (n−1) + (K−1).
  set_length(static_cast<std::int64_t>(k_ - 1) * n_ * l_ + static_cast<std::int64_t>(n_ - 1) * l_ + (n_ - 1) +
             (k_ - 1) + 1);
  r_.resize(static_cast<std::size_t>(k_));
  pe_.resize(static_cast<std::size_t>(k_));
}

void YangArray::clear() {
  v_ = i_ = c_ = 0;
  row_s2_ = -1;
  std::fill(r_.begin(), r_.end(), RReg{});
  std::fill(pe_.begin(), pe_.end(), PeSums{});
}

void YangArray::clock() {
  // Buses of this slot: r (correlation window), s1, s2 (search window). Reads outside
  // the windows are dummy data (0), never used by an enabled PE.
  RReg r_in;
  std::uint8_t s1 = 0, s2 = 0;
  if (v_ < k_) {
    if (c_ < n_) {
      r_in.pix = corr_[i_ * n_ + c_];
      r_in.valid = true;
      r_in.last = (i_ == n_ - 1 && c_ == n_ - 1);
      r_in.v = static_cast<std::uint8_t>(v_);
    }
    s1 = search_[(v_ + i_) * side_ + c_];  // c < L ≤ 2p+1
  }
  if (row_s2_ >= 0 && l_ + c_ < side_) s2 = search_[row_s2_ * side_ + l_ + c_];
  // r moves one PE per clock.
  for (int j = k_ - 1; j >= 1; --j) r_[static_cast<std::size_t>(j)] = r_[static_cast<std::size_t>(j - 1)];
  r_[0] = r_in;
  // Every PE: two accumulations, three multiply-accumulations (fig. 6.8 b).
  for (int j = 0; j < k_; ++j) {
    const RReg& r = r_[static_cast<std::size_t>(j)];
    if (!r.valid) continue;
    PeSums& acc = pe_[static_cast<std::size_t>(j)];
    acc.add(r.pix, (c_ < j) ? s2 : s1);  // the multiplexer of table 6.4
    if (r.last) {
      emit(j, r.v, acc);
      acc = PeSums{};
    }
  }
  // Address generator.
  if (++c_ == l_) {
    c_ = 0;
    row_s2_ = v_ + i_;
    if (++i_ == n_) {
      i_ = 0;
      ++v_;
    }
  }
}

}  // namespace uwme::rtl
