#pragma once
// Square roots of the PPE (thesis 6.2.5).
#include <cstdint>

namespace uwme {

// Li's non-restoring square root of a 64-bit radicand, one result bit per iteration
// (32 iterations), remainder dropped: returns floor(sqrt(radicand)). This is the
// algorithm the PPE implements; it is the specification the fast path is tested against.
std::uint32_t li_sqrt(std::uint64_t radicand);

// One iteration of Li's algorithm, exposed so that cycle-level models can step it.
struct LiSqrtState {
  std::uint64_t radicand = 0;
  std::int64_t remainder = 0;  // r_{k+1}, signed (needs 34 bits)
  std::uint32_t root = 0;      // q_{k+1}
  int k = 31;                  // next bit to produce
};
LiSqrtState li_sqrt_begin(std::uint64_t radicand);
void li_sqrt_step(LiSqrtState& s);  // produces bit k, then k-1
inline bool li_sqrt_done(const LiSqrtState& s) { return s.k < 0; }

// floor(sqrt(radicand)) by floating point plus exact integer correction; bit-identical
// to li_sqrt for every 64-bit radicand, much faster in software.
std::uint32_t isqrt_floor(std::uint64_t radicand);

}  // namespace uwme
