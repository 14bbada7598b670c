#include "systemc_modules/matcher/yang_array.h"

#include <algorithm>
#include <stdexcept>

namespace uwme::rtl {

YangArray::YangArray(int corr_window, int search_window)
    : n_(corr_window),
      p_((search_window - 1) / 2),
      a_((corr_window - 1) / 2),
      k_(search_window - (corr_window - 1)),
      l_(std::max((search_window - 1) / 2 + 1, corr_window)),
      side_(search_window) {
  if (n_ < 3 || n_ % 2 == 0 || n_ > 15) throw std::invalid_argument("YangArray: correlation window must be odd, 3…15");
  if (side_ <= n_ || side_ % 2 == 0) throw std::invalid_argument("YangArray: search window must be odd and > n");
  if (k_ > 255 || side_ > 255) throw std::invalid_argument("YangArray: window too large for 8-bit indices");
  // Last PE's last pixel is at slot (K−1)·n·L + (n−1)·L + (n−1) + (K−1).
  length_ = static_cast<std::int64_t>(k_ - 1) * n_ * l_ + static_cast<std::int64_t>(n_ - 1) * l_ + (n_ - 1) +
            (k_ - 1) + 1;
  r_.resize(static_cast<std::size_t>(k_));
  pe_.resize(static_cast<std::size_t>(k_));
}

void YangArray::reset() {
  busy_ = false;
  g_ = 0;
  v_ = i_ = c_ = 0;
  row_s2_ = -1;
  std::fill(r_.begin(), r_.end(), RReg{});
  std::fill(pe_.begin(), pe_.end(), PeSums{});
  out_ = ArrayResult{};
}

void YangArray::start(const std::uint8_t* corr, const std::uint8_t* search, const PointContext& ctx) {
  const ArrayResult keep = out_;  // the previous point's last result, written this clock
  reset();
  out_ = keep;
  corr_ = corr;
  search_ = search;
  ctx_ = ctx;
  busy_ = true;
}

void YangArray::step() {
  out_.valid = false;
  if (!busy_) return;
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
    const std::uint32_t ic = r.pix;
    const std::uint32_t ir = (c_ < j) ? s2 : s1;  // the multiplexer of table 6.4
    PeSums& acc = pe_[static_cast<std::size_t>(j)];
    acc.sum1 += ic;
    acc.sum2 += ic * ic;
    acc.sum3 += ic * ir;
    acc.sum4 += ir * ir;
    acc.sum5 += ir;
    if (r.last) {
      out_.valid = true;
      out_.u = static_cast<std::uint8_t>(j);
      out_.v = r.v;
      out_.sums = acc;
      out_.ctx = ctx_;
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
  if (++g_ == length_) busy_ = false;
}

}  // namespace uwme::rtl
