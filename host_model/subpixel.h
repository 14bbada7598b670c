#pragma once
// Sub-pixel match positions on the host. The accelerator reports each point's best
// candidate of the MNCC search at integer pixels (thesis 6.2.3): a quantisation error of
// up to half a pixel per coordinate, which an 8-unknown homography fitted to ~80 pairs
// turns into a scale and perspective error of a few tenths of a percent per reference
// link; chained over a long run that is the mosaic's drift (docs/quality.md, "Long runs").
// The host has both images, so it refines each kept pair's reference position by a
// parabola through the normalised correlation at the candidate and its four neighbours.
#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace uwme::host {

// The peak of the zero-mean normalised correlation between the (2·half+1)² window of
// `current` centred at `point` and that of `reference` around the integer candidate
// `match`: match + (dx, dy), each of dx, dy from a parabola through the scores at −1, 0, +1
// along its axis, limited to ±0.5 px. Both images 8-bit, one channel. nullopt when a
// window does not fit in its image or the candidate is not a peak along an axis (the
// accelerator's score and this one then disagree: the pair keeps its integer position).
// The 3×3 scores of cv::matchTemplate(search, templ, TM_CCOEFF_NORMED) for an 8-bit
// one-channel template and a search window two pixels wider and higher, bit for bit, without
// what that call costs on every pair (three DFT plans, integral images, allocations): the
// same single-block DFT correlation in float with the plans kept per thread, then the same
// normalisation from exact integer window sums. Other types go to cv::matchTemplate.
// scores[dy + 1][dx + 1] is the candidate shifted by (dx, dy).
void correlation_3x3(const cv::Mat& search, const cv::Mat& templ, float scores[3][3]);

std::optional<Eigen::Vector2d> subpixel_match(const cv::Mat& current, cv::Point point, const cv::Mat& reference,
                                              cv::Point match, int half);

}  // namespace uwme::host
