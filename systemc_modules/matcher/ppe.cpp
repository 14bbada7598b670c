#include "systemc_modules/matcher/ppe.h"

#include <stdexcept>

#include "reference_model/bit_widths.h"

namespace uwme::rtl {

std::uint32_t ppe_divide(std::uint64_t a, std::uint32_t d) {
  return static_cast<std::uint32_t>((a << widths::kScoreFractionBits) / d);
}

Ppe::Ppe(int corr_window, int sqrt_stages)
    : n_(corr_window),
      b_(sqrt_stages > 0 ? sqrt_stages : widths::sqrt_bits(corr_window)),
      n2_(static_cast<std::uint64_t>(corr_window) * static_cast<std::uint64_t>(corr_window)),
      m1_limit_(std::uint64_t{1} << widths::m1_bits(corr_window)),
      m2_limit_(std::uint64_t{1} << widths::m2_bits(corr_window)),
      sq_(static_cast<std::size_t>(b_)) {
  if (widths::m3_bits(corr_window) > 64 || b_ > 32) throw std::invalid_argument("Ppe: D must fit 64 bits (n ≤ 15)");
  if (2 * b_ < widths::m3_bits(corr_window)) throw std::invalid_argument("Ppe: fewer SQRT stages than b_M3 / 2");
}

void Ppe::reset() {
  s1_ = S1{};
  s2_ = SqrtStage{};
  for (auto& s : sq_) s = SqrtStage{};
  head_ = 0;
  out_ = PpeOutput{};
  tokens_ = 0;
}

int Ppe::steps_to_last_out() const {
  if (out_.valid && out_.tag.last) return 0;
  if (tokens_ == 0) return -1;
  for (int s = b_ - 1; s >= 0; --s) {  // oldest first
    const SqrtStage& q = stage(s);
    if (q.valid && q.tag.last) return b_ - s;
  }
  if (s2_.valid && s2_.tag.last) return b_ + 1;
  if (s1_.valid && s1_.tag.last) return b_ + 2;
  return -1;
}

void Ppe::step(bool in_valid, const PeSums& sums, const PpeTag& tag) {
  if (tokens_ == 0 && !in_valid) {  // empty pipeline: only the output register changes
    out_.valid = false;
    return;
  }
  // DIV (stage B+3), from the last SQRT register; the SQRT stages' arithmetic on it first.
  const SqrtStage& q = stage(b_ - 1);
  out_.valid = q.valid;
  if (q.valid) {
    --tokens_;
    out_.tag = q.tag;
    out_.zero_variance = q.zero;
    if (q.zero) {
      out_.score = 0;
    } else {
      LiSqrtToken t = q.t;  // remainder 0, root 0 (step 1 of the algorithm)
      for (int k = b_ - 1; k >= 0; --k) li_sqrt_stage(t, k);
      const bool neg = q.num < 0;
      const std::uint64_t mag = static_cast<std::uint64_t>(neg ? -q.num : q.num);
      if (mag > t.root) throw std::logic_error("Ppe: |num| > Q (Cauchy–Schwarz violated)");
      const std::int64_t c = ppe_divide(mag, t.root);
      out_.score = static_cast<std::int32_t>(neg ? -c : c);
    }
  }
  // SQRT registers: every token one stage on; the register freed by the DIV takes M3's.
  head_ = head_ == 0 ? b_ - 1 : head_ - 1;
  SqrtStage& first = sq_[static_cast<std::size_t>(head_)];
  first.valid = s2_.valid;
  if (s2_.valid) first = s2_;
  // M3.
  s2_.valid = s1_.valid;
  if (s1_.valid) {
    const std::uint64_t d = s1_.var_c * s1_.var_r;
    if (b_ < 32 && (d >> (2 * b_)) != 0) throw std::logic_error("Ppe: D exceeds b_M3 bits");
    s2_.t = LiSqrtToken{d, 0, 0};
    s2_.zero = (d == 0);
    s2_.num = s1_.num;
    s2_.tag = s1_.tag;
  }
  // M1, M2 and the subtracters.
  s1_.valid = in_valid;
  if (in_valid) {
    ++tokens_;
    const std::int64_t s1 = sums.sum1, s2 = sums.sum2, s3 = sums.sum3, s4 = sums.sum4, s5 = sums.sum5;
    const auto n2 = static_cast<std::int64_t>(n2_);
    const std::int64_t var_c = n2 * s2 - s1 * s1;
    const std::int64_t var_r = n2 * s4 - s5 * s5;
    const std::int64_t num = n2 * s3 - s1 * s5;
    if (var_c < 0 || var_r < 0 || static_cast<std::uint64_t>(var_c) >= m1_limit_ ||
        static_cast<std::uint64_t>(var_r) >= m1_limit_ || static_cast<std::uint64_t>(num < 0 ? -num : num) >= m2_limit_)
      throw std::logic_error("Ppe: M1/M2 result outside table 6.6 widths");
    s1_.var_c = static_cast<std::uint64_t>(var_c);
    s1_.var_r = static_cast<std::uint64_t>(var_r);
    s1_.num = num;
    s1_.tag = tag;
  }
}

}  // namespace uwme::rtl
