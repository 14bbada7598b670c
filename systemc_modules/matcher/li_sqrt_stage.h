#pragma once
// One stage of Li's non-restoring square root (thesis 6.2.5), as the PPE's pipelined
// SQRT unit builds it: stage s of a B-stage pipeline brings down radicand bits
// D(2k+1) D(2k), k = B-1-s, adds or subtracts with the root so far and appends one
// result bit. B stages give floor(sqrt(D)) for every D < 2^(2B); the remainder is
// dropped (no final correction). Plain C++, shared by LiSqrtUnit and the PPE.
#include <cstdint>

namespace uwme::rtl {

struct LiSqrtToken {
  std::uint64_t radicand = 0;  // D, held through the pipeline
  std::int64_t remainder = 0;  // r_{k+1}: signed, B + 2 bits (34 for B = 32)
  std::uint32_t root = 0;      // q_{k+1}: the result bits produced so far
};

// The combinational logic of the stage producing result bit k (one adder/subtracter).
inline void li_sqrt_stage(LiSqrtToken& t, int k) {
  const auto two_bits = static_cast<std::int64_t>((t.radicand >> (2 * k)) & 3u);
  const std::int64_t q4 = static_cast<std::int64_t>(t.root) << 2;
  if (t.remainder >= 0)
    t.remainder = t.remainder * 4 + two_bits - (q4 | 1);  // r·4 + DD − q01 (·4: r may be negative)
  else
    t.remainder = t.remainder * 4 + two_bits + (q4 | 3);  // r·4 + DD + q11
  t.root = (t.root << 1) | (t.remainder >= 0 ? 1u : 0u);
}

}  // namespace uwme::rtl
