#pragma once
// The grey-level photo-mosaic of the host (thesis 4.2.2, eq. 4.1, "use first").
//
// The mosaic lives in frame-0 pixel coordinates
// (docs/design.md#coordinates-and-homographies). Its canvas grows as frames are added;
// mosaic pixel (u, v) holds frame-0 coordinates (u − offset.x, v − offset.y).
#include <cstdint>

#include <opencv2/core.hpp>

#include "host_model/homography.h"

namespace uwme::host {

// Which frame a mosaic pixel shows where frames overlap: the first that covered it (the
// thesis' "use first", eq. 4.1), or the last (each frame overwrites its footprint, so the
// mosaic, and a reference cut from it, shows the seabed as the camera saw it last: at its
// latest scale, light and turbidity).
enum class MosaicBlend { UseFirst, UseLast };

class Mosaic {
 public:
  // Largest canvas side accepted; a frame whose footprint would need more (a wild
  // homography) is not added. 0 = no limit.
  explicit Mosaic(int max_canvas_side = 16384, MosaicBlend blend = MosaicBlend::UseFirst)
      : max_side_(max_canvas_side), blend_(blend) {}

  // Warps `frame` (single channel; the first frame fixes the mosaic's type) with mHc
  // (frame → frame-0 coordinates), bilinearly, over the bounding box of its footprint
  // and writes the mosaic pixels inside the footprint that no earlier frame wrote
  // ("use first"), or all of them (MosaicBlend::UseLast). The footprint of a frame is the set of mosaic pixels whose
  // pre-image x = mHc⁻¹·X lies in [−0.5, w−0.5) × [−0.5, h−0.5) (the frame's pixel
  // area); samples outside [0, w−1] × [0, h−1] clamp to the edge pixels.
  // Returns false (mosaic unchanged) if the footprint is unbounded or non-finite (the
  // frame crosses the line at infinity of mHc), mHc is singular, or the canvas would
  // exceed max_canvas_side.
  bool add(const cv::Mat& frame, const Homography& mHc);

  // The image a camera at pose mHc would see: I(x) = M(mHc·x), bilinear over the
  // written mosaic pixels (weights renormalised over the written ones); a pixel whose
  // nearest mosaic pixel is not written is taken from `fill` (same size and type as the
  // result; empty = 0). The result has the mosaic's type (CV_8U if nothing was added).
  cv::Mat cut(const Homography& mHc, cv::Size size, const cv::Mat& fill) const;

  const cv::Mat& image() const { return image_; }      // the canvas
  const cv::Mat& written() const { return written_; }  // CV_8U, 255 where written
  cv::Point offset() const { return offset_; }
  std::int64_t pixels_written() const { return pixels_written_; }
  bool empty() const { return image_.empty(); }

 private:
  void grow_to(const cv::Rect& frame0_box);  // make the canvas cover the box (frame-0 coords)

  cv::Mat image_;
  cv::Mat written_;
  cv::Point offset_{0, 0};
  std::int64_t pixels_written_ = 0;
  int type_ = -1;  // CV_8U or CV_32F, fixed by the first frame
  int max_side_;
  MosaicBlend blend_;
};

// Overlap used by the mosaic controller (thesis 4.2.2: "below a given threshold, e.g.
// 40 % of the size of the image"): the area of the current image's footprint (its
// pixel rectangle [−0.5, w−0.5] × [−0.5, h−0.5] mapped by rHc) intersected with the
// reference's pixel rectangle (cv::intersectConvexConvex), divided by the current
// image's area w·h; clamped to [0, 1]. 0 if the footprint is unbounded (the current
// image crosses the line at infinity of rHc) or not finite.
double overlap_fraction(const Homography& rHc, cv::Size current, cv::Size reference);

// The same intersection divided by the footprint's own area instead of w·h: the
// fraction of the current image that lies inside the reference. Equal to
// overlap_fraction for any area-preserving motion (translation, rotation); differs
// under scale changes (see docs/host_model.md).
double footprint_fraction_in_reference(const Homography& rHc, cv::Size current, cv::Size reference);

}  // namespace uwme::host
