#include "reference_model/accelerator.h"

#include <algorithm>

#include "reference_model/prefilter.h"

namespace uwme {

AcceleratorFrame run_accelerator(const cv::Mat& current, const cv::Mat& reference,
                                 const FixedHomography* prediction, const AcceleratorParams& params) {
  AcceleratorFrame out;
  CornerParams corner = params.corner;
  corner.margin = std::max(corner.margin, required_corner_margin(params.match));
  out.corners = detect_corners(current, corner);  // always on the raw pixels
  if (reference.empty()) return out;

  const cv::Mat cur = params.prefilter ? gaussian_prefilter(current) : current;
  const cv::Mat ref = params.prefilter ? gaussian_prefilter(reference) : reference;
  const int p = search_half(params.match);
  out.matches.reserve(out.corners.size());
  for (const Corner& c : out.corners) {
    const cv::Point centre = prediction ? prediction->project(c.x, c.y) : cv::Point(c.x, c.y);
    out.matches.push_back(match_point(cur, ref, {c.x, c.y}, clamp_search_centre(centre, p, ref.cols, ref.rows),
                                      params.match));
  }
  return out;
}

}  // namespace uwme
