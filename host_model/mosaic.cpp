#include "host_model/mosaic.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace uwme::host {

namespace {

// The pixel rectangle of a w×h image: pixel centres at integers, edges at ±0.5.
std::array<Eigen::Vector2d, 4> pixel_rectangle(cv::Size s) {
  const double x0 = -0.5, y0 = -0.5, x1 = s.width - 0.5, y1 = s.height - 0.5;
  return {Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y0), Eigen::Vector2d(x1, y1),
          Eigen::Vector2d(x0, y1)};
}

// Maps the four corners; false if they do not all lie on the same side of the line at
// infinity (the image would map to an unbounded region) or a result is not finite.
bool map_quad(const Homography& h, const std::array<Eigen::Vector2d, 4>& in,
              std::array<Eigen::Vector2d, 4>& out) {
  int pos = 0, neg = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d q = h * in[i].homogeneous();
    if (!q.allFinite()) return false;
    if (q.z() > 0) ++pos;
    else if (q.z() < 0) ++neg;
    else return false;
    out[i] = q.hnormalized();
    if (!out[i].allFinite()) return false;
  }
  return pos == 4 || neg == 4;
}

double signed_area(const std::vector<cv::Point2f>& poly) {
  double a = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& p = poly[i];
    const auto& q = poly[(i + 1) % poly.size()];
    a += double(p.x) * q.y - double(q.x) * p.y;
  }
  return 0.5 * a;
}

// Intersection area of the current image's footprint with the reference rectangle,
// and the footprint's area; false for an unbounded / degenerate footprint.
bool footprint_intersection(const Homography& rHc, cv::Size current, cv::Size reference,
                            double& inter, double& footprint) {
  std::array<Eigen::Vector2d, 4> q;
  if (current.area() <= 0 || reference.area() <= 0) return false;
  if (!map_quad(rHc, pixel_rectangle(current), q)) return false;
  std::vector<cv::Point2f> fp, rr;
  for (const auto& p : q) fp.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  for (const auto& p : pixel_rectangle(reference))
    rr.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  footprint = std::abs(signed_area(fp));
  if (!(footprint > 0)) return false;
  // Same orientation for both polygons.
  if ((signed_area(fp) > 0) != (signed_area(rr) > 0)) std::reverse(fp.begin(), fp.end());
  std::vector<cv::Point2f> out;
  inter = std::max(0.0, static_cast<double>(cv::intersectConvexConvex(fp, rr, out, true)));
  return true;
}

template <typename T>
T round_to(double v) {
  return cv::saturate_cast<T>(v);
}

template <typename T>
double bilinear_clamped(const cv::Mat& img, double x, double y) {
  const double cx = std::clamp(x, 0.0, double(img.cols - 1));
  const double cy = std::clamp(y, 0.0, double(img.rows - 1));
  const int x0 = static_cast<int>(std::floor(cx)), y0 = static_cast<int>(std::floor(cy));
  const int x1 = std::min(x0 + 1, img.cols - 1), y1 = std::min(y0 + 1, img.rows - 1);
  const double fx = cx - x0, fy = cy - y0;
  const T* r0 = img.ptr<T>(y0);
  const T* r1 = img.ptr<T>(y1);
  const double top = (1 - fx) * double(r0[x0]) + fx * double(r0[x1]);
  const double bot = (1 - fx) * double(r1[x0]) + fx * double(r1[x1]);
  return (1 - fy) * top + fy * bot;
}

// The pre-image of mosaic pixel X under mHc (inv = mHc⁻¹) if it lies in the frame's
// pixel area [−0.5, w−0.5) × [−0.5, h−0.5).
inline bool pre_image(const Homography& inv, int X, int Y, double xmax, double ymax, double& x, double& y) {
  const Eigen::Vector3d q = inv * Eigen::Vector3d(X, Y, 1.0);
  if (!(q.z() != 0)) return false;
  x = q.x() / q.z();
  y = q.y() / q.z();
  return x >= -0.5 && x < xmax && y >= -0.5 && y < ymax;
}

// hit (box-sized) = 1 where X = box.tl + (u, v) lies in the frame's footprint.
void footprint(const cv::Mat& frame, const Homography& inv, const cv::Rect& box, cv::Mat& hit) {
  hit = cv::Mat::zeros(box.size(), CV_8U);
  const double xmax = frame.cols - 0.5, ymax = frame.rows - 0.5;
  double x = 0, y = 0;
  for (int v = 0; v < box.height; ++v) {
    unsigned char* hrow = hit.ptr<unsigned char>(v);
    for (int u = 0; u < box.width; ++u) hrow[u] = pre_image(inv, box.x + u, box.y + v, xmax, ymax, x, y) ? 1 : 0;
  }
}

// Use first: the footprint's mosaic pixels that no earlier frame wrote get the frame's
// bilinear sample (only those are sampled: most of a frame overlaps the last one).
template <typename T>
std::int64_t write_footprint(const cv::Mat& frame, const Homography& inv, const cv::Rect& box, const cv::Rect& tight,
                             const cv::Mat& hit, cv::Point offset, bool overwrite, cv::Mat& image, cv::Mat& written) {
  const double xmax = frame.cols - 0.5, ymax = frame.rows - 0.5;
  std::int64_t n = 0;
  double x = 0, y = 0;
  for (int v = tight.y; v < tight.y + tight.height; ++v) {
    const unsigned char* hrow = hit.ptr<unsigned char>(v);
    const int mv = box.y + v + offset.y;
    unsigned char* wrow = written.ptr<unsigned char>(mv);
    T* irow = image.ptr<T>(mv);
    for (int u = tight.x; u < tight.x + tight.width; ++u) {
      const int mu = box.x + u + offset.x;
      if (!hrow[u] || (wrow[mu] && !overwrite)) continue;
      pre_image(inv, box.x + u, box.y + v, xmax, ymax, x, y);
      irow[mu] = round_to<T>(bilinear_clamped<T>(frame, x, y));
      n += wrow[mu] == 0;  // pixels written for the first time
      wrow[mu] = 255;
    }
  }
  return n;
}

template <typename T>
void cut_into(const cv::Mat& mosaic, const cv::Mat& written, cv::Point offset, const Homography& mHc,
              const cv::Mat& fill, cv::Mat& out) {
  for (int y = 0; y < out.rows; ++y) {
    T* orow = out.ptr<T>(y);
    const T* frow = fill.empty() ? nullptr : fill.ptr<T>(y);
    for (int x = 0; x < out.cols; ++x) {
      orow[x] = frow ? frow[x] : T(0);
      if (mosaic.empty()) continue;
      const Eigen::Vector3d q = mHc * Eigen::Vector3d(x, y, 1.0);
      if (!(q.z() > 0) && !(q.z() < 0)) continue;
      const double u = q.x() / q.z() + offset.x, v = q.y() / q.z() + offset.y;
      if (!std::isfinite(u) || !std::isfinite(v)) continue;
      const double nu = std::floor(u + 0.5), nv = std::floor(v + 0.5);
      if (nu < 0 || nv < 0 || nu >= mosaic.cols || nv >= mosaic.rows) continue;
      if (!written.at<unsigned char>(static_cast<int>(nv), static_cast<int>(nu))) continue;
      const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
      const double fu = u - u0, fv = v - v0;
      double acc = 0, wsum = 0;
      for (int dv = 0; dv <= 1; ++dv) {
        for (int du = 0; du <= 1; ++du) {
          const int uu = u0 + du, vv = v0 + dv;
          if (uu < 0 || vv < 0 || uu >= mosaic.cols || vv >= mosaic.rows) continue;
          if (!written.at<unsigned char>(vv, uu)) continue;
          const double w = (du ? fu : 1 - fu) * (dv ? fv : 1 - fv);
          acc += w * double(mosaic.at<T>(vv, uu));
          wsum += w;
        }
      }
      if (wsum > 0) orow[x] = round_to<T>(acc / wsum);
    }
  }
}

cv::Mat to_single_channel(const cv::Mat& frame) {
  if (frame.channels() == 1) return frame;
  cv::Mat g;
  if (frame.channels() == 3) cv::cvtColor(frame, g, cv::COLOR_BGR2GRAY);
  else if (frame.channels() == 4) cv::cvtColor(frame, g, cv::COLOR_BGRA2GRAY);
  else throw std::invalid_argument("Mosaic: unsupported channel count");
  return g;
}

}  // namespace

void Mosaic::grow_to(const cv::Rect& box) {
  if (image_.empty()) {
    offset_ = -box.tl();
    image_ = cv::Mat::zeros(box.size(), type_);
    written_ = cv::Mat::zeros(box.size(), CV_8U);
    return;
  }
  const cv::Rect have(-offset_.x, -offset_.y, image_.cols, image_.rows);
  const cv::Rect u = have | box;
  if (u == have) return;
  cv::Mat img = cv::Mat::zeros(u.size(), image_.type());
  cv::Mat wr = cv::Mat::zeros(u.size(), CV_8U);
  const cv::Rect dst(have.x - u.x, have.y - u.y, have.width, have.height);
  image_.copyTo(img(dst));
  written_.copyTo(wr(dst));
  image_ = img;
  written_ = wr;
  offset_ = -u.tl();
}

bool Mosaic::add(const cv::Mat& frame_in, const Homography& mHc) {
  if (frame_in.empty()) throw std::invalid_argument("Mosaic::add: empty frame");
  cv::Mat frame = to_single_channel(frame_in);
  if (type_ < 0) type_ = frame.depth() == CV_8U ? CV_8U : CV_32F;
  const int type = type_;
  if (frame.type() != type) frame.convertTo(frame, type);

  if (!mHc.allFinite()) return false;
  const Homography inv = mHc.inverse();
  if (!inv.allFinite() || std::abs(mHc.determinant()) < 1e-300) return false;

  std::array<Eigen::Vector2d, 4> q;
  if (!map_quad(mHc, pixel_rectangle(frame.size()), q)) return false;
  double x0 = q[0].x(), x1 = x0, y0 = q[0].y(), y1 = y0;
  for (const auto& p : q) {
    x0 = std::min(x0, p.x()); x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y()); y1 = std::max(y1, p.y());
  }
  // A generous integer box (one pixel of margin for rounding); the canvas then grows
  // only to the pixels actually hit.
  const double lim = 1e8;  // keeps the integer box arithmetic far from overflow
  if (x0 < -lim || y0 < -lim || x1 > lim || y1 > lim) return false;
  const cv::Rect box(static_cast<int>(std::floor(x0)) - 1, static_cast<int>(std::floor(y0)) - 1,
                     static_cast<int>(std::ceil(x1) - std::floor(x0)) + 3,
                     static_cast<int>(std::ceil(y1) - std::floor(y0)) + 3);
  if (max_side_ > 0) {
    if (box.width > max_side_ + 3 || box.height > max_side_ + 3) return false;
  }

  cv::Mat hit;
  footprint(frame, inv, box, hit);
  const cv::Rect tight = cv::boundingRect(hit);
  if (tight.area() == 0) return true;  // nothing of the frame falls on a pixel centre
  const cv::Rect tight0(box.x + tight.x, box.y + tight.y, tight.width, tight.height);

  if (max_side_ > 0) {
    const cv::Rect have = image_.empty() ? tight0
                                         : (cv::Rect(-offset_.x, -offset_.y, image_.cols, image_.rows) | tight0);
    if (have.width > max_side_ || have.height > max_side_) return false;
  }
  grow_to(tight0);
  const bool overwrite = blend_ == MosaicBlend::UseLast;
  pixels_written_ += type == CV_8U
                         ? write_footprint<unsigned char>(frame, inv, box, tight, hit, offset_, overwrite, image_, written_)
                         : write_footprint<float>(frame, inv, box, tight, hit, offset_, overwrite, image_, written_);
  return true;
}

cv::Mat Mosaic::cut(const Homography& mHc, cv::Size size, const cv::Mat& fill_in) const {
  const int type = type_ < 0 ? CV_8U : type_;
  cv::Mat fill;
  if (!fill_in.empty()) {
    if (fill_in.size() != size) throw std::invalid_argument("Mosaic::cut: fill has the wrong size");
    fill = to_single_channel(fill_in);
    if (fill.type() != type) fill.convertTo(fill, type);
  }
  cv::Mat out(size, type);
  if (type == CV_8U) cut_into<unsigned char>(image_, written_, offset_, mHc, fill, out);
  else cut_into<float>(image_, written_, offset_, mHc, fill, out);
  return out;
}

double overlap_fraction(const Homography& rHc, cv::Size current, cv::Size reference) {
  double inter = 0, footprint = 0;
  if (!footprint_intersection(rHc, current, reference, inter, footprint)) return 0.0;
  return std::clamp(inter / double(current.area()), 0.0, 1.0);
}

double footprint_fraction_in_reference(const Homography& rHc, cv::Size current, cv::Size reference) {
  double inter = 0, footprint = 0;
  if (!footprint_intersection(rHc, current, reference, inter, footprint)) return 0.0;
  return std::clamp(inter / footprint, 0.0, 1.0);
}

}  // namespace uwme::host
