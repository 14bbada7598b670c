#pragma once
// The Laws masks and statistics of the texture operator (thesis 4.4, eq. 4.24), defined
// once for the host's texture rejection (host_model/texture.h) and the board's texture
// unit (reference_model/texture_unit.h). Header-only: the host does not link the board.
#include <array>
#include <cstdlib>

namespace uwme {

enum class LawsMask { L3L3, E3E3, L5S5, E5S5, E5L5 };
enum class TextureStatistic { AbsMean, StdDev, PosMean, NegMean };

// Integer coefficients, row-major 5×5, as printed in eq. 4.24: L3L3 = [1 4 6 4 1] and
// E3E3 = [1 0 −2 0 1] are 1×5 (horizontal; here the middle row), L5S5, E5S5 and E5L5 the
// printed 5×5 matrices (printed E5S5 is −E5ᵀ·S5; L5S5 = L5ᵀ·S5 and E5L5 = E5ᵀ·L5).
using LawsKernel = std::array<std::array<int, 5>, 5>;

constexpr bool laws_mask_is_row(LawsMask m) { return m == LawsMask::L3L3 || m == LawsMask::E3E3; }

constexpr LawsKernel laws_coefficients(LawsMask m) {
  switch (m) {
    case LawsMask::L3L3:
      return {{{0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}, {1, 4, 6, 4, 1}, {0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}}};
    case LawsMask::E3E3:
      return {{{0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}, {1, 0, -2, 0, 1}, {0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}}};
    case LawsMask::L5S5:
      return {{{-1, 0, 2, 0, -1}, {-4, 0, 8, 0, -4}, {-6, 0, 12, 0, -6}, {-4, 0, 8, 0, -4}, {-1, 0, 2, 0, -1}}};
    case LawsMask::E5S5:
      return {{{-1, 0, 2, 0, -1}, {-2, 0, 4, 0, -2}, {0, 0, 0, 0, 0}, {2, 0, -4, 0, 2}, {1, 0, -2, 0, 1}}};
    case LawsMask::E5L5:
      return {{{-1, -4, -6, -4, -1}, {-2, -8, -12, -8, -2}, {0, 0, 0, 0, 0}, {2, 8, 12, 8, 2}, {1, 4, 6, 4, 1}}};
  }
  return {};
}

}  // namespace uwme
