// Procedural seabed texture (internal): the "world" the camera flies over.
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace uwme::stimuli::detail {

// How much of each ingredient a scene has. Lengths are world pixels (= frame-0 pixels).
struct SceneStyle {
  // Sand: albedo level, fine grain, large-scale patchiness.
  double sand_albedo = 0.50;
  double sand_grain = 0.055;
  double sand_patches = 0.06;
  // Ripples: height amplitude (0: none), wavelength, meander.
  double ripple_amp = 1.3;
  double ripple_wavelength = 20.0;
  double ripple_meander = 0.45;
  // Amplitude modulation: amp * max(0, base + mod * noise); a small mod keeps it periodic.
  double ripple_amp_base = 0.7, ripple_amp_mod = 0.3;
  // Rocks: one candidate per cell, probability, radius range.
  double rock_cell = 60.0;
  double rock_prob = 0.55;
  double rock_rmin = 7.0, rock_rmax = 30.0;
  // Gravel / shells: small pebbles.
  double gravel_cell = 13.0;
  double gravel_prob = 0.25;
  // Seagrass patches (dark curvy blades).
  double grass_cell = 110.0;
  double grass_prob = 0.35;
  double grass_blades = 60.0;  // mean blades per patch
  // Turf algae: dark bumpy patches (fraction of area, roughly).
  double turf = 0.12;
  // Man-made structures (pipe_radius 0: none). A family of parallel pipelines
  // (pipe_spacing apart, one passing near the default frame 0's centre) with concrete
  // mattresses laid across them every mattress_step along the pipe; and per structure
  // cell one candidate: a free-standing mattress or a wreck's deck of planks.
  double pipe_radius = 0.0;
  double pipe_spacing = 700.0;
  double mattress_step = 230.0, mattress_on_pipe = 0.0;
  double structure_cell = 260.0;
  double mattress_prob = 0.0, deck_prob = 0.0;
};

SceneStyle scene_style(const std::string& scene);  // scene must be valid

// Margin (world pixels) the seabed needs around a region so features near its edge are
// complete (shadows, blur); render_seabed already includes it internally.
constexpr int kSeabedMargin = 40;

// Radiance of the seabed under the ambient (sun / down-welling) light over the world
// region [x0, x0 + width) x [y0, y0 + height): CV_32FC1, values about 0..1, pixel (i, j)
// at world point (x0 + j, y0 + i). The value at a world point does not depend on the
// region (apart from float rounding in the final smoothing).
cv::Mat render_seabed(const SceneStyle& style, std::uint64_t seed, int x0, int y0, int width,
                      int height);

}  // namespace uwme::stimuli::detail
