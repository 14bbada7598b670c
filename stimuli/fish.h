// Independently moving objects (fish): true outliers for the motion estimator (internal).
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "stimuli/generator.h"
#include "stimuli/noise.h"

namespace uwme::stimuli::detail {

struct Fish {
  double length = 30, width = 8;     // pixels
  double tone = 0.2;                 // body reflectance
  double stripe_amp = 0.05, stripe_period = 6;
  double cx = 0, cy = 0;             // centre of the path (image pixels)
  double ax = 50, ay = 30;           // path amplitudes
  double wx = 0.05, wy = 0.07;       // angular frequencies (rad / frame)
  double phx = 0, phy = 0;           // phases
  double tail_rate = 0.9, tail_phase = 0;  // tail beat (rad / frame)
  double tex_x = 0, tex_y = 0;       // offset into the skin texture noise
};

// Fish i of a sequence depends only on the seed, i and the frame size, so adding fish
// does not change the others.
std::vector<Fish> make_fish(const SequenceParams& params);

// Position (image pixels) and heading (rad) of a fish at frame k: a Lissajous path in
// image coordinates, independent of the seabed's motion.
cv::Point2d fish_position(const Fish& f, double k);
double fish_heading(const Fish& f, double k);

// Draws fish f at frame k over `radiance` (CV_32F) with anti-aliased outline and sets
// `mask` (CV_8U) to 255 where the fish covers at least half of a pixel. `skin` is a
// texture function sampled in the fish's own coordinates (moves with the fish).
void draw_fish(const Fish& f, int k, const Fbm& skin, cv::Mat& radiance, cv::Mat& mask);

}  // namespace uwme::stimuli::detail
