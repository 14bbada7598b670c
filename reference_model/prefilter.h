#pragma once
// Optional smoothing of both matching images (thesis 4.2.2, docs/design.md#prefilter):
// [1 2 1; 2 4 2; 1 2 1] / 16, rounded to nearest ((sum + 8) >> 4), borders replicated.
// Corners are always detected on the raw pixels.
#include <opencv2/core.hpp>

namespace uwme {

cv::Mat gaussian_prefilter(const cv::Mat& grey);

}  // namespace uwme
