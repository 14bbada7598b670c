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

// Radicands wider than 64 bits: the software model's PPE for correlation windows above
// 15×15 (up to chapter 4's 25×25, whose D = var_c·var_r needs b_M3 = 70 bits, table 6.6
// extended by eq. 6.10; reference_model/bit_widths.h). The hardware views stop at 15.
__extension__ typedef unsigned __int128 uint128;

// Li's non-restoring root generalised to `stages` result bits (radicand < 4^stages,
// 1 ≤ stages ≤ 64): the same steps as li_sqrt, with the remainder in 128 bits. li_sqrt
// is li_sqrt_wide(x, 32).
std::uint64_t li_sqrt_wide(uint128 radicand, int stages);

// floor(sqrt(radicand)) for any 128-bit radicand, by floating point plus exact integer
// correction (bit-identical to li_sqrt_wide, tested); equals isqrt_floor below 2^64.
std::uint64_t isqrt_floor_wide(uint128 radicand);

}  // namespace uwme
