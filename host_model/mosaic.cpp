#include "host_model/mosaic.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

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

// The frame's bilinear sample at (x, y), coordinates clamped to the pixel centres. Inlined
// into the per-pixel loops (a call per mosaic pixel was a fifth of a run's instructions).
template <typename T>
[[gnu::always_inline]] inline double bilinear_clamped(const cv::Mat& img, double x, double y) {
  const double cx = std::clamp(x, 0.0, double(img.cols - 1));
  const double cy = std::clamp(y, 0.0, double(img.rows - 1));
  // cx, cy ≥ 0 (or −0): truncation is floor.
  const int x0 = static_cast<int>(cx), y0 = static_cast<int>(cy);
  const int x1 = std::min(x0 + 1, img.cols - 1);
  const double fx = cx - x0, fy = cy - y0;
  const T* r0 = reinterpret_cast<const T*>(img.data + img.step[0] * static_cast<std::size_t>(y0));
  const T* r1 = y0 + 1 < img.rows ? reinterpret_cast<const T*>(reinterpret_cast<const unsigned char*>(r0) + img.step[0]) : r0;
  const double top = (1 - fx) * double(r0[x0]) + fx * double(r0[x1]);
  const double bot = (1 - fx) * double(r1[x0]) + fx * double(r1[x1]);
  return (1 - fy) * top + fy * bot;
}

// h·(X, Y, 1) for the pixels of one row Y, written out the way Eigen evaluates
// `h * Eigen::Vector3d(X, Y, 1.0)` in this build (SSE2 packets for rows 0 and 1,
// (h_r0·X + h_r1·Y) + h_r2; a scalar reduction for row 2, h_20·X + (h_21·Y + h_22)), so the
// results are the same doubles while the terms in Y are computed once per row and the
// per-pixel loop vectorises. tests/host_model/test_mosaic.cpp checks it against the Eigen
// product bit for bit.
class RowProjection {
 public:
  explicit RowProjection(const Homography& h)
      : h00_(h(0, 0)), h02_(h(0, 2)), h10_(h(1, 0)), h12_(h(1, 2)), h20_(h(2, 0)),
        h01_(h(0, 1)), h11_(h(1, 1)), h21_(h(2, 1)), h22_(h(2, 2)) {}
  void set_row(int Y) {
    const double y = Y;
    y0_ = h01_ * y;
    y1_ = h11_ * y;
    z_ = h21_ * y + h22_;
  }
  // The point (x, y) = (q.x / q.z, q.y / q.z) of column X.
  void at(int X, double& x, double& y) const {
    const double u = X;
    const double qx = (h00_ * u + y0_) + h02_, qy = (h10_ * u + y1_) + h12_, qz = h20_ * u + z_;
    x = qx / qz;
    y = qy / qz;
  }
  // The same for columns X0 … X0 + n − 1 (a loop the compiler vectorises).
  void span(int X0, int n, double* xs, double* ys) const {
    for (int i = 0; i < n; ++i) {
      const double u = X0 + i;
      const double qx = (h00_ * u + y0_) + h02_, qy = (h10_ * u + y1_) + h12_, qz = h20_ * u + z_;
      xs[i] = qx / qz;
      ys[i] = qy / qz;
    }
  }

 private:
  double h00_, h02_, h10_, h12_, h20_, h01_, h11_, h21_, h22_;
  double y0_ = 0, y1_ = 0, z_ = 0;
};

// Is the pre-image (x, y) of a mosaic pixel in the frame's pixel area
// [−0.5, w−0.5) × [−0.5, h−0.5)? A pixel on the line at infinity (q.z = 0) gives ±inf or
// NaN here and fails the test as it should.
inline bool in_frame(double x, double y, double xmax, double ymax) {
  return x >= -0.5 && x < xmax && y >= -0.5 && y < ymax;
}

// The footprint, row by row: for row v of the box, the first and last column whose pixel
// centre's pre-image under inv lies in the frame (lo > hi: none). Scanning in from both
// ends finds them exactly without evaluating the pixels between (the rows are where the
// work is; the predicate is evaluated again there when writing).
struct RowSpan {
  int lo, hi;
};
std::vector<RowSpan> footprint_spans(const cv::Mat& frame, const Homography& inv, const cv::Rect& box) {
  const double xmax = frame.cols - 0.5, ymax = frame.rows - 0.5;
  RowProjection p(inv);
  std::vector<RowSpan> spans(static_cast<std::size_t>(box.height));
  double x = 0, y = 0;
  for (int v = 0; v < box.height; ++v) {
    p.set_row(box.y + v);
    int lo = 0;
    for (; lo < box.width; ++lo) {
      p.at(box.x + lo, x, y);
      if (in_frame(x, y, xmax, ymax)) break;
    }
    int hi = box.width - 1;
    for (; hi > lo; --hi) {
      p.at(box.x + hi, x, y);
      if (in_frame(x, y, xmax, ymax)) break;
    }
    spans[static_cast<std::size_t>(v)] = lo < box.width ? RowSpan{lo, hi} : RowSpan{1, 0};
  }
  return spans;
}

// Writes the footprint's mosaic pixels: use first, only those no earlier frame wrote
// (only those are sampled: most of a frame overlaps the last one); use last, all of them.
// The pre-image of each is computed once (the same doubles as the footprint test).
template <typename T>
std::int64_t write_footprint(const cv::Mat& frame, const Homography& inv, const cv::Rect& box,
                             const std::vector<RowSpan>& spans, cv::Point offset, bool overwrite, cv::Mat& image,
                             cv::Mat& written) {
  const double xmax = frame.cols - 0.5, ymax = frame.rows - 0.5;
  RowProjection p(inv);
  std::int64_t n = 0;
  std::vector<double> xs(static_cast<std::size_t>(box.width)), ys(static_cast<std::size_t>(box.width));
  double x = 0, y = 0;
  for (int v = 0; v < box.height; ++v) {
    const RowSpan s = spans[static_cast<std::size_t>(v)];
    if (s.lo > s.hi) continue;
    p.set_row(box.y + v);
    const int mv = box.y + v + offset.y;
    unsigned char* wrow = written.ptr<unsigned char>(mv) + box.x + offset.x;
    T* irow = image.ptr<T>(mv) + box.x + offset.x;
    if (overwrite) {
      p.span(box.x + s.lo, s.hi - s.lo + 1, xs.data(), ys.data());
      for (int u = s.lo; u <= s.hi; ++u) {
        x = xs[static_cast<std::size_t>(u - s.lo)];
        y = ys[static_cast<std::size_t>(u - s.lo)];
        if (!in_frame(x, y, xmax, ymax)) continue;
        irow[u] = round_to<T>(bilinear_clamped<T>(frame, x, y));
        n += wrow[u] == 0;  // pixels written for the first time
        wrow[u] = 255;
      }
    } else {
      for (int u = s.lo; u <= s.hi; ++u) {
        if (wrow[u]) continue;
        p.at(box.x + u, x, y);
        if (!in_frame(x, y, xmax, ymax)) continue;
        irow[u] = round_to<T>(bilinear_clamped<T>(frame, x, y));
        ++n;
        wrow[u] = 255;
      }
    }
  }
  return n;
}

template <typename T>
void cut_into(const cv::Mat& mosaic, const cv::Mat& written, cv::Point offset, const Homography& mHc,
              const cv::Mat& fill, cv::Mat& out) {
  RowProjection p(mHc);
  std::vector<double> xs(static_cast<std::size_t>(out.cols)), ys(static_cast<std::size_t>(out.cols));
  for (int y = 0; y < out.rows; ++y) {
    T* orow = out.ptr<T>(y);
    if (fill.empty()) std::fill(orow, orow + out.cols, T(0));
    else std::copy(fill.ptr<T>(y), fill.ptr<T>(y) + out.cols, orow);
    if (mosaic.empty()) continue;
    p.set_row(y);
    p.span(0, out.cols, xs.data(), ys.data());
    for (int x = 0; x < out.cols; ++x) {
      // A point on the line at infinity (q.z = 0, or NaN) gives a non-finite u or v.
      const double u = xs[static_cast<std::size_t>(x)] + offset.x, v = ys[static_cast<std::size_t>(x)] + offset.y;
      if (!std::isfinite(u) || !std::isfinite(v)) continue;
      const double nu = std::floor(u + 0.5), nv = std::floor(v + 0.5);
      if (nu < 0 || nv < 0 || nu >= mosaic.cols || nv >= mosaic.rows) continue;
      if (!written.ptr<unsigned char>(static_cast<int>(nv))[static_cast<int>(nu)]) continue;
      const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
      const double fu = u - u0, fv = v - v0;
      double acc = 0, wsum = 0;
      for (int dv = 0; dv <= 1; ++dv) {
        const int vv = v0 + dv;
        if (vv < 0 || vv >= mosaic.rows) continue;
        const unsigned char* wr = written.ptr<unsigned char>(vv);
        const T* mr = mosaic.ptr<T>(vv);
        for (int du = 0; du <= 1; ++du) {
          const int uu = u0 + du;
          if (uu < 0 || uu >= mosaic.cols || !wr[uu]) continue;
          const double w = (du ? fu : 1 - fu) * (dv ? fv : 1 - fv);
          acc += w * double(mr[uu]);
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

  const std::vector<RowSpan> spans = footprint_spans(frame, inv, box);
  int top = box.height, bottom = -1, left = box.width, right = -1;
  for (int v = 0; v < box.height; ++v) {
    const RowSpan sp = spans[static_cast<std::size_t>(v)];
    if (sp.lo > sp.hi) continue;
    top = std::min(top, v);
    bottom = v;
    left = std::min(left, sp.lo);
    right = std::max(right, sp.hi);
  }
  if (bottom < 0) return true;  // nothing of the frame falls on a pixel centre
  const cv::Rect tight0(box.x + left, box.y + top, right - left + 1, bottom - top + 1);

  if (max_side_ > 0) {
    const cv::Rect have = image_.empty() ? tight0
                                         : (cv::Rect(-offset_.x, -offset_.y, image_.cols, image_.rows) | tight0);
    if (have.width > max_side_ || have.height > max_side_) return false;
  }
  grow_to(tight0);
  const bool overwrite = blend_ == MosaicBlend::UseLast;
  pixels_written_ += type == CV_8U
                         ? write_footprint<unsigned char>(frame, inv, box, spans, offset_, overwrite, image_, written_)
                         : write_footprint<float>(frame, inv, box, spans, offset_, overwrite, image_, written_);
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
