#pragma once
// Mean-normalised cross-correlation as the accelerator computes it (thesis 6.2.2–6.2.5).
//
// A PE accumulates the five sums of eq. 6.6 over an n×n correlation window; the PPE
// turns them into the score of eq. 6.7 in fixed point:
//
//   num = n²·sum3 − sum1·sum5
//   D   = (n²·sum2 − sum1²) · (n²·sum4 − sum5²)      (b_M3 bits, table 6.6: 64 at n = 15)
//   Q   = floor(sqrt(D))                           (Li's non-restoring root, b_SQRT bits)
//   C   = (num << 20) / Q                          (integer division, remainder dropped)
//
// so C is an integer in [−2^20, 2^20]. The hardware's PPE is 64 bits wide (n ≤ 15);
// this model also takes n = 17…25 (chapter 4's 25×25), holding D in 128 bits (b_M3 = 70
// at 25×25, bit_widths.h); the result for n ≤ 15 is the same integer either way. D = 0 (a flat window) gives C = 0 and sets the
// zero-variance flag; flagged candidates never win. The max block keeps the best
// candidate, ties to the first in scan order (rows top to bottom, columns left to right).
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "reference_model/array_kind.h"

namespace uwme {

struct WindowSums {
  std::int64_t sum1 = 0;  // Σ Ic
  std::int64_t sum2 = 0;  // Σ Ic²
  std::int64_t sum3 = 0;  // Σ Ic·Ir
  std::int64_t sum4 = 0;  // Σ Ir²
  std::int64_t sum5 = 0;  // Σ Ir
};

struct PpeResult {
  std::int32_t score = 0;      // C, in units of 2^-20
  bool zero_variance = false;  // D == 0: C forced to 0, candidate not eligible
};

// The PPE arithmetic for an n×n window, n ≤ widths::kMaxSoftwareCorrWindow (25).
PpeResult ppe_score(const WindowSums& sums, int n);

// The five sums for the current window centred at (cx, cy) and the reference window
// centred at (rx, ry). Both windows must lie inside their images.
WindowSums window_sums(const cv::Mat& current, int cx, int cy, const cv::Mat& reference, int rx, int ry,
                       int n);

struct MatchParams {
  int corr_window = 15;     // n = 2α+1
  int search_window = 29;   // 2p+1
  std::int32_t min_score_fixed = -(1 << 20);  // pairs scoring below are dropped
  ArrayKind array = ArrayKind::Yang;  // the PE array (reference_model/array_kind.h)
  int arrays = 1;           // K PE arrays (with their PPEs) on different points in parallel
};

inline int corr_half(const MatchParams& m) { return (m.corr_window - 1) / 2; }    // α
inline int search_half(const MatchParams& m) { return (m.search_window - 1) / 2; }  // p
// Candidates per row/column of the search window: (2p+1) − 2α.
inline int candidates_per_line(const MatchParams& m) { return m.search_window - 2 * corr_half(m); }

struct MatchResult {
  int cx = 0, cy = 0;        // point in the current image
  int sx = 0, sy = 0;        // centre of the search window in the reference image
  int rx = 0, ry = 0;        // best candidate (valid only if found)
  std::int32_t score = 0;    // its PPE score
  bool found = false;        // some candidate had non-zero variance
  bool kept = false;         // found and score >= min_score_fixed
};

// Clamp a search-window centre so that the whole (2p+1)² window lies inside a
// width × height image.
cv::Point clamp_search_centre(cv::Point centre, int p, int width, int height);

// Full search of one point: every candidate of the search window centred at
// `search_centre` (already clamped), scored by the PPE, best kept by the max block.
MatchResult match_point(const cv::Mat& current, const cv::Mat& reference, cv::Point point,
                        cv::Point search_centre, const MatchParams& params);

// Every candidate's PPE result for one point, in scan order (for tests and scoreboards).
std::vector<PpeResult> candidate_scores(const cv::Mat& current, const cv::Mat& reference, cv::Point point,
                                        cv::Point search_centre, const MatchParams& params);

// MNCC of eq. 4.18 in double precision, for comparison with OpenCV and the fixed point.
double mncc_float(const cv::Mat& current, int cx, int cy, const cv::Mat& reference, int rx, int ry, int n);

}  // namespace uwme
