#pragma once
// Pictures of one frame for `uwme-sim run --viz` (written to OUT/viz/):
//   match_NNNN.png     the current image with every pair's motion vector c -> r (thesis
//                      fig. 4.12): green kept, red rejected by texture or by the DLT's
//                      residual refinement, orange outside the reference's window area;
//   timeline_NNNN.png  the frame's stages one after the other — corner detector after the
//                      field, matching, PCI, fetch and waits, host (CPU model) — against
//                      the frame period (the accelerator's part must fit it; the host
//                      works while the next field is captured).
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "host_model/host_software.h"

namespace uwme::app {

enum class PairFate { Kept, Rejected, OutsideWindow };

cv::Mat draw_match_overlay(const cv::Mat& current, const std::vector<host::AcceleratorPair>& pairs,
                           const std::vector<PairFate>& fate, const std::string& caption);

struct TimelineBar {
  std::string stage;
  double us = 0;
};
// Bars drawn end to end from 0, a red line at period_us.
cv::Mat draw_frame_timeline(const std::vector<TimelineBar>& bars, double period_us, const std::string& caption);

}  // namespace uwme::app
