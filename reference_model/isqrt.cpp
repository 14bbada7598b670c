#include "reference_model/isqrt.h"

#include <cmath>

namespace uwme {

LiSqrtState li_sqrt_begin(std::uint64_t radicand) {
  LiSqrtState s;
  s.radicand = radicand;
  return s;  // Q = 0, R = 0, k = 31 (step 1 of the algorithm in thesis 6.2.5)
}

void li_sqrt_step(LiSqrtState& s) {
  // Bring down the next two radicand bits D(2k+1) D(2k); subtract q·4 + 1 while the
  // remainder is non-negative, add q·4 + 3 while it is negative (non-restoring), and
  // the new remainder's sign gives the root bit q_k.
  const auto two_bits = static_cast<std::int64_t>((s.radicand >> (2 * s.k)) & 3u);
  const auto q4 = static_cast<std::int64_t>(s.root) * 4;
  if (s.remainder >= 0)
    s.remainder = s.remainder * 4 + two_bits - (q4 + 1);
  else
    s.remainder = s.remainder * 4 + two_bits + (q4 + 3);
  s.root = (s.root << 1) | (s.remainder >= 0 ? 1u : 0u);
  --s.k;
}

std::uint32_t li_sqrt(std::uint64_t radicand) {
  LiSqrtState s = li_sqrt_begin(radicand);
  while (!li_sqrt_done(s)) li_sqrt_step(s);
  return s.root;  // the final remainder correction only matters for R, which is dropped
}

std::uint32_t isqrt_floor(std::uint64_t radicand) {
  __extension__ typedef unsigned __int128 u128;  // exact squares up to (2^32)^2
  auto q = static_cast<std::uint64_t>(std::sqrt(static_cast<double>(radicand)));
  if (q > 0xFFFFFFFFull) q = 0xFFFFFFFFull;
  // The double root is within one of the true one; correct it exactly.
  while (static_cast<u128>(q) * q > radicand) --q;
  while (q < 0xFFFFFFFFull && static_cast<u128>(q + 1) * (q + 1) <= radicand) ++q;
  return static_cast<std::uint32_t>(q);
}

std::uint64_t li_sqrt_wide(uint128 radicand, int stages) {
  // The steps of li_sqrt_step, for bits k = stages−1 … 0. The remainder needs stages + 2
  // bits and q·4 + 3 needs stages + 2, so 128-bit signed arithmetic holds both for any
  // stages ≤ 64.
  __extension__ typedef __int128 s128;
  s128 remainder = 0;
  std::uint64_t root = 0;
  for (int k = stages - 1; k >= 0; --k) {
    const auto two_bits = static_cast<s128>((radicand >> (2 * k)) & 3u);
    const s128 q4 = static_cast<s128>(root) * 4;
    remainder = remainder >= 0 ? remainder * 4 + two_bits - (q4 + 1) : remainder * 4 + two_bits + (q4 + 3);
    root = (root << 1) | (remainder >= 0 ? 1u : 0u);
  }
  return root;
}

std::uint64_t isqrt_floor_wide(uint128 radicand) {
  if ((radicand >> 64) == 0) return isqrt_floor(static_cast<std::uint64_t>(radicand));
  // long double's 64-bit mantissa puts the estimate within a few units of the root;
  // the loops make it exact (the root of a 128-bit radicand is below 2^64).
  constexpr std::uint64_t kMax = ~std::uint64_t{0};
  const long double est = std::sqrt(static_cast<long double>(radicand));
  std::uint64_t q = est >= 18446744073709551615.0L ? kMax : static_cast<std::uint64_t>(est);
  while (static_cast<uint128>(q) * q > radicand) --q;
  while (q < kMax && static_cast<uint128>(q + 1) * (q + 1) <= radicand) ++q;
  return q;
}

}  // namespace uwme
