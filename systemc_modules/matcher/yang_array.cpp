#include "systemc_modules/matcher/yang_array.h"

#include <algorithm>
#include <cstring>

#include "reference_model/simd.h"

namespace uwme::rtl {

YangArray::YangArray(int corr_window, int search_window)
    : PeArray(corr_window, search_window),
      l_(std::max((search_window - 1) / 2 + 1, corr_window)),
      padded_pes_((k_ + 15) / 16 * 16) {
  // Last PE's last pixel is at slot (K−1)·n·L + (n−1)·L + (n−1) + (K−1).
  set_length(static_cast<std::int64_t>(k_ - 1) * n_ * l_ + static_cast<std::int64_t>(n_ - 1) * l_ + (n_ - 1) +
             (k_ - 1) + 1);
  static_assert(kDelayLine >= 256, "the delay line holds K ≤ 255 PEs above its re-base point");
  r_pix_.resize(static_cast<std::size_t>(kDelayLine + padded_pes_));
  r_mask_.resize(r_pix_.size());
  s1_select_.resize(static_cast<std::size_t>(l_) * padded_pes_);
  for (int c = 0; c < l_; ++c)
    for (int j = 0; j < padded_pes_; ++j) s1_select_[static_cast<std::size_t>(c * padded_pes_ + j)] = c < j ? 0 : 0xFF;
  for (auto* sum : {&sum1_, &sum2_, &sum3_, &sum4_, &sum5_}) sum->resize(static_cast<std::size_t>(padded_pes_));
}

void YangArray::clear() {
  v_ = i_ = c_ = 0;
  row_s2_ = -1;
  std::fill(r_pix_.begin(), r_pix_.end(), 0);
  std::fill(r_mask_.begin(), r_mask_.end(), 0);
  r_base_ = kDelayLine;
  last_slot_ = -1;
  last_v_ = 0;
  for (auto* sum : {&sum1_, &sum2_, &sum3_, &sum4_, &sum5_}) std::fill(sum->begin(), sum->end(), 0);
}

PeSums YangArray::pe_sums(int j) const {
  const auto e = static_cast<std::size_t>(j);
  PeSums s;
  s.sum1 = sum1_[e];
  s.sum2 = sum2_[e];
  s.sum3 = sum3_[e];
  s.sum4 = sum4_[e];
  s.sum5 = sum5_[e];
  return s;
}

namespace {
// Every PE: the two accumulations and three MACs of fig. 6.8 b). PE j's search pixel is
// s1 where s1_sel[j] = 0xFF, s2 elsewhere (the multiplexer of table 6.4), masked by its r
// register's mask: a dummy r slot carries pixel 0 and adds nothing (the PE is disabled).
// `pes` is K rounded up to 16 and the loop works in blocks of 16 PEs, so it compiles to
// vector code without a scalar tail; the sums of the padding PEs are never read. The
// products of two 8-bit pixels fit 16 bits. (__restrict: sums never alias the bytes.)
UWME_MULTIVERSION
void accumulate(int pes, std::uint8_t s1, std::uint8_t s2, const std::uint8_t* __restrict s1_sel,
                const std::uint8_t* __restrict pix, const std::uint8_t* __restrict mask,
                std::uint32_t* __restrict sum1, std::uint32_t* __restrict sum2, std::uint32_t* __restrict sum3,
                std::uint32_t* __restrict sum4, std::uint32_t* __restrict sum5) {
  for (int b = 0; b < pes; b += 16) {
    for (int j = b; j < b + 16; ++j) {
      const std::uint16_t ic = pix[j];
      const std::uint16_t ir = static_cast<std::uint8_t>(((s1 & s1_sel[j]) | (s2 & ~s1_sel[j])) & mask[j]);
      sum1[j] += ic;
      sum2[j] += static_cast<std::uint16_t>(ic * ic);
      sum3[j] += static_cast<std::uint16_t>(ic * ir);
      sum4[j] += static_cast<std::uint16_t>(ir * ir);
      sum5[j] += ir;
    }
  }
}
}  // namespace

void YangArray::clock() {
  // Buses of this slot: r (correlation window), s1, s2 (search window). Reads outside
  // the windows are dummy data (0), never used by an enabled PE.
  std::uint8_t r_in = 0, r_valid = 0;
  std::uint8_t s1 = 0, s2 = 0;
  if (v_ < k_) {
    if (c_ < n_) {
      r_in = corr_[i_ * n_ + c_];
      r_valid = 0xFF;
      if (i_ == n_ - 1 && c_ == n_ - 1) {  // the last pixel of the window
        last_slot_ = slot();
        last_v_ = v_;
      }
    }
    s1 = search_[(v_ + i_) * side_ + c_];  // c < L ≤ 2p+1
  }
  if (row_s2_ >= 0 && l_ + c_ < side_) s2 = search_[row_s2_ * side_ + l_ + c_];
  // r moves one PE per clock.
  if (r_base_ == 0) {
    std::memcpy(r_pix_.data() + kDelayLine, r_pix_.data(), static_cast<std::size_t>(padded_pes_));
    std::memcpy(r_mask_.data() + kDelayLine, r_mask_.data(), static_cast<std::size_t>(padded_pes_));
    r_base_ = kDelayLine;
  }
  --r_base_;
  r_pix_[static_cast<std::size_t>(r_base_)] = r_in;
  r_mask_[static_cast<std::size_t>(r_base_)] = r_valid;
  // Every PE: PE j takes s2 while c < j (the multiplexer of table 6.4), s1 otherwise.
  const std::uint8_t* pix = r_pix_.data() + r_base_;
  const std::uint8_t* mask = r_mask_.data() + r_base_;
  accumulate(padded_pes_, s1, s2, s1_select_.data() + static_cast<std::size_t>(c_) * padded_pes_, pix, mask,
             sum1_.data(), sum2_.data(), sum3_.data(), sum4_.data(), sum5_.data());
  // The PE whose r register holds the last pixel of the window completes its candidate
  // (at most one per clock: rows of last pixels are n·L ≥ K clocks apart).
  if (last_slot_ >= 0 && slot() - last_slot_ < k_) {
    const int j = static_cast<int>(slot() - last_slot_);
    emit(j, last_v_, pe_sums(j));
    const auto e = static_cast<std::size_t>(j);
    sum1_[e] = sum2_[e] = sum3_[e] = sum4_[e] = sum5_[e] = 0;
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
