// Synthetic underwater image sequences with exact ground truth (docs/stimuli.md).
//
// A procedural seabed (rocks, sand ripples, seagrass, turf algae, gravel) is rendered as
// a world texture; a down-looking camera flies over it along a smooth trajectory and
// every frame is resampled from the world through the exact plane-to-image homography of
// the pose it was rendered with. Degradations typical of underwater imaging (thesis
// §4.2.1) are then applied in image space: a lamp fixed to the vehicle (non-uniform
// illumination that moves with the camera), animated caustics on the seabed, forward
// scattering (blur) and back-scattering (veiling light), low contrast, sensor noise and
// 8-bit quantisation. A few independently moving fish provide true outliers.
//
// Coordinates: pixels, x to the right, y down, (0,0) the centre of the top-left pixel
// (docs/design.md#coordinates-and-homographies). frame_to_frame0[k] maps pixel
// coordinates of frame k to frame 0.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace uwme::stimuli {

// Every field has the default of the "mixed" scene; scene_defaults() gives the others.
// For the degradations 0 disables (contrast: 0 or 1 means unchanged).
struct SequenceParams {
  std::string scene = "mixed";      // one of scene_names(): selects the seabed's content
  int width = 420, height = 288;    // frame size in pixels
  int frames = 30;                  // number of frames
  std::uint64_t seed = 1;           // everything random derives from it

  // Degradations (image space, after rendering the seabed).
  double blur_sigma = 0.6;          // optics / forward-scattering Gaussian blur (px)
  double scattering = 0.2;          // veiling light: blend with a heavily blurred copy + haze, 0..1
  double light_strength = 0.5;      // lamp fixed to the camera (off-centre elliptical spot), 0..1
  double caustics = 0.12;           // animated, world-attached caustic pattern, 0..1
  double contrast = 0.85;           // global contrast factor about grey 0.45 (< 1: low contrast)
  double noise_sigma = 2.0;         // additive Gaussian sensor noise (grey levels)
  int moving_objects = 2;           // independently moving fish (true outliers)

  // Trajectory: smooth vehicle motion.
  double speed_px = 4.0;            // mean translation per frame (image pixels of frame 0's scale)
  double yaw_deg_per_frame = 0.25;  // slow yaw (rotation about the optical axis)
  double scale_rate = 0.002;        // altitude change per frame (relative); > 0 climbs
  double path_bend_deg = 20.0;      // amplitude of the heading's slow meander (degrees)
  double tilt_deg = 0.3;            // amplitude of the pitch/roll wobble (degrees): perspective
  double focal_px = 0.0;            // focal length in pixels; 0: max(width, height)
  std::string trajectory = "meander";  // one of trajectory_names(): meander, travel, revisit
};

struct Sequence {
  std::vector<cv::Mat> frames;               // CV_8UC1, height x width
  std::vector<cv::Matx33d> frame_to_frame0;  // H_k: frame k pixel -> frame 0 pixel; H_0 = I, h33 = 1
  std::vector<cv::Mat> object_masks;         // CV_8UC1, 255 where a moving object covers the pixel
                                             // (all zero when moving_objects == 0)
  std::vector<cv::Matx33d> frame_to_world;   // G_k: frame k pixel -> world plane (world units =
                                             // frame 0 pixels, so G_0 = I); h33 = 1
};

// Scene names: rocks, sand, algae, mixed, turbid, ripples, structures.
std::vector<std::string> scene_names();

// Trajectory kinds: meander (gently meandering path), travel (long leg in one general
// direction at a bounded altitude), revisit (closed loop back over frame 0).
std::vector<std::string> trajectory_names();

// For trajectory "revisit": the frame whose pose equals frame 0's (round(0.75 * frames));
// -1 for the other trajectories.
int revisit_frame(const SequenceParams& params);

// The ground truth H_k (as Sequence::frame_to_frame0) without rendering any pixel.
// Validates the parameters first.
std::vector<cv::Matx33d> ground_truth(const SequenceParams& params);

// The documented defaults of a scene; throws std::invalid_argument naming the scene if
// it is unknown.
SequenceParams scene_defaults(const std::string& scene);

// Checks the parameters; throws std::invalid_argument naming the field and why.
void validate(const SequenceParams& params);

// Renders the sequence. Deterministic: the same parameters give the same bytes. The
// first n frames of a longer sequence equal the n frames of a shorter one (same seed),
// except for the revisit trajectory, whose loop length depends on frames.
Sequence generate_sequence(const SequenceParams& params);

// Writes into dir (created if needed): frame_0000.png ... (8-bit grey), gt.csv,
// sequence.yaml and, only if params.moving_objects > 0, the masks
// objects/objects_0000.png ... (in a subfolder, so that a reader taking every image of
// dir in name order gets the frames only). Numbered frame/mask PNGs left in dir by an
// earlier, longer sequence are removed first. Throws std::runtime_error naming the
// file on failure.
void write_sequence(const Sequence& seq, const SequenceParams& params,
                    const std::filesystem::path& dir);

// Reads a gt.csv written by write_sequence (frame,h11..h33 rows, in frame order).
// Throws std::runtime_error naming the file and line on a malformed file.
std::vector<cv::Matx33d> read_gt_csv(const std::filesystem::path& file);

// Reads a sequence.yaml written by write_sequence back into parameters (keys not in the
// file keep the scene's defaults). Throws std::runtime_error naming the file and key.
SequenceParams read_sequence_params(const std::filesystem::path& file);

// Sets one parameter by name from text (e.g. "noise_sigma", "3.5"), as in
// sequence.yaml; throws std::invalid_argument naming the key. Useful for --set.
void set_param(SequenceParams& params, const std::string& key, const std::string& value);

// Names of all parameters in the order sequence.yaml lists them.
std::vector<std::string> param_names();

}  // namespace uwme::stimuli
