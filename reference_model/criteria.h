#pragma once
// The other similarity criteria the thesis compares MNCC with (eq. 4.11–4.15), and a
// generic full search with any of them, in double precision.
#include <string>

#include <opencv2/core.hpp>

namespace uwme {

enum class Criterion { SAD, SSD, CC, NCC, MNCC };

const char* criterion_name(Criterion c);
// Lower is better for SAD and SSD, higher for the correlations.
bool criterion_minimises(Criterion c);

// Criterion value between the n×n windows centred at (cx, cy) and (rx, ry).
double criterion_value(Criterion c, const cv::Mat& current, int cx, int cy, const cv::Mat& reference, int rx,
                       int ry, int n);

struct CriterionMatch {
  int rx = 0, ry = 0;
  double value = 0;
  bool found = false;
};

// Best candidate in the (2p+1)² search window centred at `search_centre` (clamped by
// the caller); ties to the first in scan order. MNCC candidates with a flat window are
// skipped, as in the PPE.
CriterionMatch criterion_search(Criterion c, const cv::Mat& current, cv::Point point, const cv::Mat& reference,
                                cv::Point search_centre, int corr_window, int search_window);

}  // namespace uwme
