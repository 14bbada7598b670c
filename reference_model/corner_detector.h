#pragma once
// Modified Tomasi–Kanade corner detector of Benedetti et al., as the accelerator
// computes it while the pixels arrive (thesis 6.2.1, eq. 6.1–6.4, fig. 6.2–6.5).
//
//   Ix, Iy      Prewitt gradients (eq. 6.1) of the raw 8-bit pixels
//   a, b, c     3×3 sums of Ix², Ix·Iy, Iy² (eq. 6.2)
//   P           (a−λ)(c−λ) − b² (eq. 6.3), kept where P > 0 and a > λ (eq. 6.4),
//               held in `p_bits` bits, saturating (table 6.2: 34 bits)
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

namespace uwme {

// The two SPE arrays of thesis 6.2.1: N sort elements, or N/2 time-shared elements
// doing two compares per pixel. Both keep the same N points.
enum class SpeMode { Full, TimeShared };

struct CornerParams {
  int lambda = 1000;   // λt (eq. 6.3)
  int n_points = 100;  // N
  int margin = 14;     // minimum distance of a corner from each border (≥ 3 is enforced)
  int p_bits = 34;     // width of the P register, saturating
  SpeMode spe_mode = SpeMode::Full;
};

struct Corner {
  int x = 0;
  int y = 0;
  std::uint64_t p = 0;         // cornerness after threshold and saturation
  std::uint32_t address = 0;   // frame-buffer address y·W + x (eq. 6.11)
};

// Every intermediate of fig. 6.2 for a whole frame, row-major, width × height.
// Values outside the valid region are 0.
struct CornernessMaps {
  int width = 0;
  int height = 0;
  std::vector<std::int32_t> ix, iy;       // Prewitt outputs
  std::vector<std::int32_t> a, b, c;      // 3×3 sums of products
  std::vector<std::uint64_t> p;           // thresholded, saturated P
  std::vector<std::uint8_t> is_max;       // survives non-maximum suppression (and P > 0)
};

// The whole fig. 6.2 data flow; slow but transparent, for tests and scoreboards.
CornernessMaps compute_cornerness_maps(const cv::Mat& grey, const CornerParams& params);

// P of eq. 6.3/6.4 for one pixel's sums, saturated to p_bits (0 if not a candidate).
std::uint64_t cornerness(std::int64_t a, std::int64_t b, std::int64_t c, int lambda, int p_bits);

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
