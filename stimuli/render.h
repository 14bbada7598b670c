// Image formation of one frame (internal): the seabed resampled through the frame's exact
// homography, then the underwater degradations in image space.
#pragma once

#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "stimuli/fish.h"
#include "stimuli/generator.h"
#include "stimuli/noise.h"
#include "stimuli/seabed.h"

namespace uwme::stimuli::detail {

class SequenceRenderer {
 public:
  // G[k]: frame k pixel -> world point, for every frame to render.
  SequenceRenderer(const SequenceParams& params, std::vector<cv::Matx33d> G);

  // Renders frame k (0 first: it fixes the exposure). out: CV_8UC1; mask: CV_8UC1.
  void render(int k, cv::Mat& out, cv::Mat& mask);

  const cv::Mat& world() const { return world_; }
  cv::Point world_origin() const { return origin_; }

 private:
  void sample_world(int k, cv::Mat& radiance) const;
  void apply_caustics(int k, cv::Mat& radiance) const;

  SequenceParams p_;
  std::vector<cv::Matx33d> G_;
  cv::Mat world_;          // CV_32F seabed radiance, pixel (i, j) at world (origin + (j, i))
  cv::Point origin_;
  cv::Mat lamp_;           // CV_32F illumination factor of the lamp (fixed to the camera)
  cv::Mat backscatter_;    // CV_32F veiling-light pattern (the lamp's beam in the water)
  std::vector<Fish> fish_;
  std::unique_ptr<Fbm> skin_;
  std::unique_ptr<GradientNoise> caustic_a_, caustic_b_;
  double caustic_mean_ = 0.0;
  double gain_ = 0.0;      // exposure, fixed at frame 0
};

}  // namespace uwme::stimuli::detail
