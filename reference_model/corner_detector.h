#pragma once
// Modified Tomasi–Kanade corner detector of Benedetti et al., as the accelerator
// computes it while the pixels arrive (thesis 6.2.1, eq. 6.1–6.4, fig. 6.2–6.5).
//
//   Ix, Iy      Prewitt gradients (eq. 6.1) of the raw 8-bit pixels
//   a, b, c     3×3 sums of Ix², Ix·Iy, Iy² (eq. 6.2)
//   P           (a−λ)(c−λ) − b² (eq. 6.3), kept where P > 0 and a > λ (eq. 6.4),
//               held in `p_bits` bits (table 6.2: 34 bits), saturating or as a
//               leading-one normalised (exponent, mantissa) pair (PFormat below)
//   NMS         a pixel survives if its P is ≥ each of its 8 neighbours
//   SPE array   the N largest P in raster order, ties to the earlier pixel (fig. 6.4)
//
// P is defined (non-zero) only where every window fits inside the image: the 3×3
// Prewitt window and the 3×3 sum window leave a 2-pixel frame with P = 0, and the
// non-maximum suppression needs one more. Corners must also keep `margin` pixels from
// each border so that their search window fits
// (docs/design.md#corner-detector-and-spe-array).
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "reference_model/bit_widths.h"

namespace uwme {

// The two SPE arrays of thesis 6.2.1: N sort elements, or N/2 time-shared elements
// doing two compares per pixel. Both keep the same N points.
enum class SpeMode { Full, TimeShared };

// How the p_bits-bit P register holds the full-width P of eq. 6.3 (table 6.1: 48 bits).
//   Saturate  min(P, 2^p_bits − 1): the thesis' register (table 6.2/6.12). Every strong
//             corner of a high-contrast frame saturates to the same value.
//   Float     leading-one normalised: an exponent field e over a mantissa field m,
//             packed (e << M) | m, so that the SPE array's and the NMS' unsigned compare
//             of the packed value orders as P does (below, PFloatFields).
enum class PFormat { Saturate, Float };

// Field widths of PFormat::Float for a p_bits-bit register, F = the full width of P
// (table 6.1: 2·b_sum = 48 bits for 8-bit pixels), derived as tables 6.1/6.5/6.6 derive
// widths, from the largest value each field must hold:
//   M = p_bits − E                 mantissa bits (the top bits of P kept)
//   max_shift = max(0, F − M)      P < 2^F has its leading one at bit F−1 at most, and
//                                  keeping M bits from there shifts right by F − M
//   E = the smallest E ≥ 0 with 2^E − 1 ≥ F − (p_bits − E), i.e. e ∈ [0, max_shift] fits E
// (the shift depends on E through M, hence the fixed point). p_bits = 34: E = 5 (4 bits
// hold at most 15 < 48 − 30 = 18), M = 29, max_shift = 19. p_bits ≥ F: E = 0, the packed
// value is P itself. p_bits must leave M ≥ 1 (p_bits ≥ 7 for F = 48).
struct PFloatFields {
  int exponent_bits = 0;  // E
  int mantissa_bits = 0;  // M
  int max_shift = 0;      // largest e: F − M, or 0
};
constexpr PFloatFields p_float_fields(int p_bits, int full_bits = widths::cornerness_full_bits()) {
  int e = 0;
  while (e < 63 && (std::int64_t{1} << e) - 1 < full_bits - (p_bits - e)) ++e;
  const int m = p_bits - e;
  return {e, m, full_bits > m ? full_bits - m : 0};
}
static_assert(p_float_fields(34).exponent_bits == 5 && p_float_fields(34).mantissa_bits == 29 &&
                  p_float_fields(34).max_shift == 19,
              "PFormat::Float at the thesis' 34 bits");
static_assert(p_float_fields(48).exponent_bits == 0 && p_float_fields(48).mantissa_bits == 48,
              "PFormat::Float at the full width is P itself");

// The P register's content for a full-width P (< 2^F, 0 = not a candidate), one
// definition for every view. Float: P < 2^M is held exactly with e = 0; a larger P as
// its M leading bits (truncated), e = the right shift = bits(P) − M. Monotonic: P ≤ P'
// ⇒ pack(P) ≤ pack(P'), equal only if P and P' agree in their M leading bits.
std::uint64_t pack_cornerness(std::uint64_t p_full, int p_bits, PFormat format);
// The P a packed value stands for (its lower bound: the truncated bits as 0).
std::uint64_t unpack_cornerness(std::uint64_t packed, int p_bits, PFormat format);

struct CornerParams {
  int lambda = 1000;   // λt (eq. 6.3)
  int n_points = 100;  // N
  int margin = 14;     // minimum distance of a corner from each border (≥ 3 is enforced)
  int p_bits = 34;     // width of the P register
  SpeMode spe_mode = SpeMode::Full;
  PFormat p_format = PFormat::Saturate;  // how P is held in p_bits (saturating: the thesis)
};

struct Corner {
  int x = 0;
  int y = 0;
  std::uint64_t p = 0;         // cornerness after threshold, as the P register holds it (p_format)
  std::uint32_t address = 0;   // frame-buffer address y·W + x (eq. 6.11)
};

// Every intermediate of fig. 6.2 for a whole frame, row-major, width × height.
// Values outside the valid region are 0.
struct CornernessMaps {
  int width = 0;
  int height = 0;
  std::vector<std::int32_t> ix, iy;       // Prewitt outputs
  std::vector<std::int32_t> a, b, c;      // 3×3 sums of products
  std::vector<std::uint64_t> p;           // thresholded P as the P register holds it (p_format)
  std::vector<std::uint8_t> is_max;       // survives non-maximum suppression (and P > 0)
};

// The whole fig. 6.2 data flow; slow but transparent, for tests and scoreboards.
CornernessMaps compute_cornerness_maps(const cv::Mat& grey, const CornerParams& params);

// P of eq. 6.3/6.4 for one pixel's sums at the full width (0 if not a candidate).
std::uint64_t cornerness_full(std::int64_t a, std::int64_t b, std::int64_t c, int lambda);
// ... as the p_bits-bit P register holds it (pack_cornerness). The NMS and the SPE
// array compare this value.
std::uint64_t cornerness(std::int64_t a, std::int64_t b, std::int64_t c, int lambda, int p_bits,
                         PFormat format = PFormat::Saturate);

// The N best corners, best first (ties to the earlier raster position). This is the
// fast path the program uses; it is bit-identical to the maps + SPE array above.
std::vector<Corner> detect_corners(const cv::Mat& grey, const CornerParams& params);

// Effective border margin the detector applies (max(margin, 3)).
int effective_corner_margin(const CornerParams& params);

// The SPE pipeline of fig. 6.4 fed in raster order with the NMS survivors. Each element
// keeps the better of its stored entry and the incoming one and passes the other down
// the pipeline. "Better" is the larger P and, on equal P, the earlier address: a new
// pixel always has the latest address, so for it this is "strictly larger wins", but
// an entry pushed down by a larger P carries an earlier address than the equal entries
// it meets further down, and must keep its place ahead of them.
class SpeArray {
 public:
  explicit SpeArray(int n_points);
  void clear();  // vsync
  void push(std::uint64_t p, std::uint32_t address);
  // Contents from the first element down, empty elements omitted.
  std::vector<Corner> contents(int width) const;
  int size() const { return static_cast<int>(p_.size()); }

 private:
  std::vector<std::uint64_t> p_;
  std::vector<std::uint32_t> address_;
  std::vector<std::uint8_t> full_;
};

// The time-shared variant: N/2 elements, each holding two (value, address) registers
// and doing two compares per incoming pixel (thesis 6.2.1, "time-sharing procedure").
class TimeSharedSpeArray {
 public:
  explicit TimeSharedSpeArray(int n_points);
  void clear();
  void push(std::uint64_t p, std::uint32_t address);
  std::vector<Corner> contents(int width) const;
  int elements() const { return static_cast<int>(hi_p_.size()); }

 private:
  int n_points_;
  std::vector<std::uint64_t> hi_p_, lo_p_;
  std::vector<std::uint32_t> hi_addr_, lo_addr_;
  std::vector<std::uint8_t> hi_full_, lo_full_;
};

}  // namespace uwme
