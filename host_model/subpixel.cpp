#include "host_model/subpixel.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <memory>

#include <opencv2/core/hal/hal.hpp>
#include <opencv2/imgproc.hpp>

namespace uwme::host {

namespace {

// Vertex of the parabola through (−1, a), (0, b), (+1, c); nullopt unless b is its maximum.
std::optional<double> parabola_peak(double a, double b, double c) {
  const double curvature = a - 2.0 * b + c;
  if (!(b >= a && b >= c) || !(curvature < 0)) return std::nullopt;
  return std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
}

// cv::matchTemplate for 8-bit images is crossCorr (a DFT correlation in float, in blocks)
// followed by common_matchTemplate's normalisation. For a 3×3 result there is one block, and
// its DFT size, plans and buffers depend only on the template's size, so they are made
// once. The steps below are that code's for this case, in its order; the test
// (tests/host_model/test_subpixel.cpp) holds them to cv::matchTemplate bit for bit.
class Correlation3x3 {
 public:
  static constexpr int kMaxSide = 255;  // template side at most (cv::matchTemplate beyond)
  explicit Correlation3x3(cv::Size templ) : templ_(templ) {
    // crossCorr's block and DFT sizes (block scale 4.5, minimum block 256) for a 3×3 result.
    const cv::Size corr(3, 3);
    cv::Size block(std::min(std::max(cvRound(templ.width * 4.5), 256 - templ.width + 1), corr.width),
                   std::min(std::max(cvRound(templ.height * 4.5), 256 - templ.height + 1), corr.height));
    dft_.width = std::max(cv::getOptimalDFTSize(block.width + templ.width - 1), 2);
    dft_.height = cv::getOptimalDFTSize(block.height + templ.height - 1);
    block_rows_ = std::min(dft_.height - templ.height + 1, corr.height);
    dft_templ_.create(dft_, CV_32F);
    dft_img_.create(dft_, CV_32F);
    templ_plan_ = cv::hal::DFT2D::create(dft_.width, dft_.height, CV_32F, 1, 1, CV_HAL_DFT_IS_INPLACE, templ.height);
    forward_ = cv::hal::DFT2D::create(dft_.width, dft_.height, CV_32F, 1, 1, CV_HAL_DFT_IS_INPLACE,
                                      block_rows_ + templ.height - 1);
    inverse_ = cv::hal::DFT2D::create(dft_.width, dft_.height, CV_32F, 1, 1,
                                      CV_HAL_DFT_IS_INPLACE | CV_HAL_DFT_INVERSE | CV_HAL_DFT_SCALE, block_rows_);
  }
  cv::Size templ_size() const { return templ_; }

  void run(const cv::Mat& search, const cv::Mat& templ, float scores[3][3]) {
    const int tw = templ_.width, th = templ_.height;
    // The correlation: template and window zero-padded to the DFT size, the window's
    // spectrum times the template's conjugate, back.
    // (Zero floats are zero bytes; cv::Mat::setTo's dispatch cost more than the fill.)
    std::memset(dft_templ_.data, 0, dft_templ_.step * static_cast<std::size_t>(dft_templ_.rows));
    templ.convertTo(dft_templ_(cv::Rect(0, 0, tw, th)), CV_32F);
    templ_plan_->apply(dft_templ_.data, static_cast<int>(dft_templ_.step), dft_templ_.data,
                       static_cast<int>(dft_templ_.step));
    std::memset(dft_img_.data, 0, dft_img_.step * static_cast<std::size_t>(dft_img_.rows));
    search.convertTo(dft_img_(cv::Rect(0, 0, tw + 2, th + 2)), CV_32F);
    forward_->apply(dft_img_.data, static_cast<int>(dft_img_.step), dft_img_.data, static_cast<int>(dft_img_.step));
    cv::mulSpectrums(dft_img_, dft_templ_, dft_img_, 0, true);
    inverse_->apply(dft_img_.data, static_cast<int>(dft_img_.step), dft_img_.data, static_cast<int>(dft_img_.step));

    // The normalisation (common_matchTemplate, TM_CCOEFF_NORMED, one channel). Its
    // integral images and meanStdDev's sums of 8-bit pixels are exact integers in double,
    // so plain integer sums give the same values.
    long long ts = 0, tq = 0;
    for (int y = 0; y < th; ++y) {
      const unsigned char* r = templ.ptr<unsigned char>(y);
      for (int x = 0; x < tw; ++x) {
        ts += r[x];
        tq += r[x] * r[x];
      }
    }
    const double scale = 1. / (tw * th);  // meanStdDev: mean and standard deviation
    const double mean = double(ts) * scale;
    const double sdv = std::sqrt(std::max(double(tq) * scale - mean * mean, 0.));
    const double inv_area = 1. / (double(th) * tw);
    double templ_norm = sdv * sdv;
    if (templ_norm < DBL_EPSILON) {  // a flat template: OpenCV answers 1 everywhere
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) scores[i][j] = 1.f;
      return;
    }
    templ_norm = std::sqrt(templ_norm);
    templ_norm /= std::sqrt(inv_area);
    for (int i = 0; i < 3; ++i) {
      // The window sums of this row of candidates, from column sums over its th rows.
      long long col_s[kMaxSide + 2] = {}, col_q[kMaxSide + 2] = {};
      for (int y = 0; y < th; ++y) {
        const unsigned char* r = search.ptr<unsigned char>(i + y);
        for (int x = 0; x < tw + 2; ++x) {
          col_s[x] += r[x];
          col_q[x] += r[x] * r[x];
        }
      }
      for (int j = 0; j < 3; ++j) {
        long long s = 0, q = 0;
        for (int x = j; x < j + tw; ++x) {
          s += col_s[x];
          q += col_q[x];
        }
        const double t_sum = double(s);
        double num = dft_img_.at<float>(i, j);
        const double wnd_mean2 = (t_sum * t_sum) * inv_area;
        num -= t_sum * mean;
        // (Newer OpenCV sets t = 0 when the window variance is below min(0.5, 10 FLT_EPSILON
        // Σ²): for integer pixels it is either 0 there or at least (n − 1)/n, so the same.)
        const double t = std::sqrt(std::max(double(q) - wnd_mean2, 0.)) * templ_norm;
        if (std::fabs(num) < t) num /= t;
        else if (std::fabs(num) < t * 1.125) num = num > 0 ? 1 : -1;
        else num = 0;
        scores[i][j] = static_cast<float>(num);
      }
    }
  }

 private:
  cv::Size templ_, dft_;
  int block_rows_ = 0;
  cv::Mat dft_templ_, dft_img_;
  cv::Ptr<cv::hal::DFT2D> templ_plan_, forward_, inverse_;
};

}  // namespace

void correlation_3x3(const cv::Mat& search, const cv::Mat& templ, float scores[3][3]) {
  CV_Assert(search.cols == templ.cols + 2 && search.rows == templ.rows + 2);
  if (search.type() != CV_8UC1 || templ.type() != CV_8UC1 || templ.cols > Correlation3x3::kMaxSide) {
    cv::Mat s;
    cv::matchTemplate(search, templ, s, cv::TM_CCOEFF_NORMED);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) scores[i][j] = s.at<float>(i, j);
    return;
  }
  thread_local std::unique_ptr<Correlation3x3> plan;
  if (!plan || plan->templ_size() != templ.size()) plan = std::make_unique<Correlation3x3>(templ.size());
  plan->run(search, templ, scores);
}

std::optional<Eigen::Vector2d> subpixel_match(const cv::Mat& current, cv::Point point, const cv::Mat& reference,
                                              cv::Point match, int half) {
  const cv::Rect templ_box(point.x - half, point.y - half, 2 * half + 1, 2 * half + 1);
  const cv::Rect search_box(match.x - half - 1, match.y - half - 1, 2 * half + 3, 2 * half + 3);
  if ((templ_box & cv::Rect(0, 0, current.cols, current.rows)) != templ_box ||
      (search_box & cv::Rect(0, 0, reference.cols, reference.rows)) != search_box)
    return std::nullopt;
  float scores[3][3];  // the candidate at [1][1]; cv::matchTemplate's TM_CCOEFF_NORMED scores
  correlation_3x3(reference(search_box), current(templ_box), scores);
  const auto s = [&](int dy, int dx) { return static_cast<double>(scores[1 + dy][1 + dx]); };
  const std::optional<double> dx = parabola_peak(s(0, -1), s(0, 0), s(0, 1));
  const std::optional<double> dy = parabola_peak(s(-1, 0), s(0, 0), s(1, 0));
  if (!dx || !dy) return std::nullopt;
  return Eigen::Vector2d(match.x + *dx, match.y + *dy);
}

}  // namespace uwme::host
