#pragma once
// Search-window prediction (eq. 4.3): the host sends its a-priori estimate rHc(k−1)
// with the reference image; the accelerator's address generator projects each corner
// with it, in fixed point, to centre that corner's search window. The homography is
// sent as nine signed Q39.24 words (h33 normalised to 1), so every model computes the
// same integer centre.
#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

namespace uwme {

// The prediction as the host sends it down with each reference image: nine int64 words
// (two's complement, little endian). The one definition of its size, for the board's
// host-memory map (systemc_modules/board_protocol/board_protocol.h) and the PCI time
// of the closed forms (reference_model/timing.cpp).
constexpr std::uint32_t kPredictionWords = 9;
constexpr std::uint32_t kPredictionBytes = 8 * kPredictionWords;

struct FixedHomography {
  static constexpr int kFractionBits = 24;
  std::array<std::int64_t, kPredictionWords> q{};  // row-major h11..h33, value · 2^24, rounded

  static FixedHomography identity();
  // From a row-major double homography; it is normalised so that h33 = 1.
  static FixedHomography from_double(const std::array<double, 9>& h);
  bool is_identity() const;
  // round(H·(x, y)) in integer arithmetic (round half away from zero). A point that
  // maps to or behind infinity (w ≤ 0) is returned unchanged.
  cv::Point project(int x, int y) const;
};
static_assert(sizeof(FixedHomography::q) == kPredictionBytes, "the words sent are q's");

}  // namespace uwme
