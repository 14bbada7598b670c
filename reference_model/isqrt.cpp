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

}  // namespace uwme
