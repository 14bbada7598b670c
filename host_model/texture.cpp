#include "host_model/texture.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace uwme::host {

namespace {

constexpr int kBorder = cv::BORDER_REFLECT_101;

// Single channel, depth kept: filter2D reads 8U/16U directly.
cv::Mat to_grey(const cv::Mat& img) {
  if (img.empty()) throw std::invalid_argument("texture: empty image");
  cv::Mat grey;
  if (img.channels() == 3) {
    cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  } else if (img.channels() == 4) {
    cv::cvtColor(img, grey, cv::COLOR_BGRA2GRAY);
  } else if (img.channels() == 1) {
    grey = img;
  } else {
    throw std::invalid_argument("texture: unsupported channel count");
  }
  return grey;
}

void check_params(const TextureParams& p) {
  if (p.neighbourhood < 1 || p.neighbourhood % 2 == 0)
    throw std::invalid_argument("texture: neighbourhood must be odd and >= 1");
  if (p.subsample < 0) throw std::invalid_argument("texture: subsample must be >= 0");
  if (p.energy_window < 1 || p.energy_window % 2 == 0)
    throw std::invalid_argument("texture: energy_window must be odd and >= 1");
  if (!(p.epsilon >= 0 && p.epsilon <= 1))
    throw std::invalid_argument("texture: epsilon must be in [0, 1]");
}

}  // namespace

cv::Mat laws_kernel(LawsMask mask) {
  const LawsKernel k = laws_coefficients(mask);
  if (laws_mask_is_row(mask)) return (cv::Mat_<float>(1, 5) << k[2][0], k[2][1], k[2][2], k[2][3], k[2][4]);
  cv::Mat m(5, 5, CV_32F);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) m.at<float>(i, j) = static_cast<float>(k[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]);
  return m;
}

cv::Mat texture_energy(const cv::Mat& grey, const TextureOperator& op, int energy_window) {
  if (energy_window < 1 || energy_window % 2 == 0)
    throw std::invalid_argument("texture_energy: energy_window must be odd and >= 1");
  const cv::Mat img = to_grey(grey);
  // The Laws response in float: for 8- and 16-bit pixels every product and partial sum
  // is an integer below 2^24 (|response| <= 65535 * 64), so it is exact, as in double;
  // the box sums below accumulate in double either way (OpenCV's sum type for float
  // input), so the energies are the same as with double images, at half the memory.
  cv::Mat f;
  cv::filter2D(img, f, CV_32F, laws_kernel(op.mask), cv::Point(-1, -1), 0, kBorder);

  const cv::Size win(energy_window, energy_window);
  cv::Mat e;
  switch (op.statistic) {
    case TextureStatistic::AbsMean: {
      cv::boxFilter(cv::abs(f), e, CV_32F, win, cv::Point(-1, -1), true, kBorder);
      break;
    }
    case TextureStatistic::StdDev: {
      cv::Mat mean, mean_sq;
      cv::boxFilter(f, mean, CV_64F, win, cv::Point(-1, -1), true, kBorder);
      cv::sqrBoxFilter(f, mean_sq, CV_64F, win, cv::Point(-1, -1), true, kBorder);
      cv::Mat var = mean_sq - mean.mul(mean);
      var = cv::max(var, 0.0);
      cv::sqrt(var, e);
      break;
    }
    case TextureStatistic::PosMean: {
      cv::Mat pos = cv::max(f, 0.0);
      cv::boxFilter(pos, e, CV_32F, win, cv::Point(-1, -1), true, kBorder);
      break;
    }
    case TextureStatistic::NegMean: {
      cv::Mat neg = cv::max(-f, 0.0);
      cv::boxFilter(neg, e, CV_32F, win, cv::Point(-1, -1), true, kBorder);
      break;
    }
  }
  if (e.type() == CV_32F) return e;
  cv::Mat out;
  e.convertTo(out, CV_32F);
  return out;
}

std::vector<int> characterisation_offsets(int m, int s) {
  if (m < 1 || m % 2 == 0) throw std::invalid_argument("characterisation: m must be odd and >= 1");
  if (s < 0) throw std::invalid_argument("characterisation: s must be >= 0");
  const int h = (m - 1) / 2;
  if (s == 0) return {-h, 0, h};
  std::vector<int> off;
  for (int d = -h; d <= h; d += s) off.push_back(d);
  return off;
}

int characterisation_size(int m, int s) {
  const auto n = static_cast<int>(characterisation_offsets(m, s).size());
  return n * n;
}

std::vector<float> characterisation_vector(const cv::Mat& energy, cv::Point p, int m, int s) {
  CV_Assert(!energy.empty() && energy.type() == CV_32F);
  const std::vector<int> off = characterisation_offsets(m, s);
  std::vector<float> v;
  v.reserve(off.size() * off.size());
  for (int dy : off) {
    const int y = std::clamp(p.y + dy, 0, energy.rows - 1);
    const float* row = energy.ptr<float>(y);
    for (int dx : off) {
      const int x = std::clamp(p.x + dx, 0, energy.cols - 1);
      v.push_back(row[x]);
    }
  }
  return v;
}

double vector_similarity(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.empty() || a.size() != b.size()) return 0.0;
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double saa = 0, sbb = 0, sab = 0, qa = 0, qb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double da = a[i] - ma, db = b[i] - mb;
    saa += da * da;
    sbb += db * db;
    sab += da * db;
    qa += double(a[i]) * a[i];
    qb += double(b[i]) * b[i];
  }
  // Numerically zero variance: below 1e-12 of the mean square (float data carries ~7
  // digits, so anything smaller is rounding noise of a constant vector).
  if (!(saa > 1e-12 * qa) || !(sbb > 1e-12 * qb)) return 0.0;
  const double c = sab / std::sqrt(saa * sbb);  // = Σ(a−ā)(b−b̄) / (N·sqrt(σ²a·σ²b))
  return std::clamp(c, -1.0, 1.0);
}

double rejection_threshold(std::vector<double> similarities, double epsilon) {
  if (similarities.empty()) return -std::numeric_limits<double>::infinity();
  std::sort(similarities.begin(), similarities.end());
  const std::size_t n = similarities.size();
  double mean = 0;
  for (double s : similarities) mean += s;
  mean /= static_cast<double>(n);
  const double eps = std::clamp(epsilon, 0.0, 1.0);
  const double r = eps * static_cast<double>(n - 1);
  const auto lo = static_cast<std::size_t>(std::floor(r));
  const std::size_t hi = std::min(lo + 1, n - 1);
  const double q = similarities[lo] + (r - static_cast<double>(lo)) * (similarities[hi] - similarities[lo]);
  return 0.5 * (mean + q);
}

TextureEnergies texture_energies(const cv::Mat& image, const TextureParams& params) {
  check_params(params);
  TextureEnergies e;
  e.op1 = texture_energy(image, params.op, params.energy_window);
  if (params.op2.has_value() && params.combine != Combine::None)
    e.op2 = texture_energy(image, *params.op2, params.energy_window);
  return e;
}

TextureDecision texture_reject(const cv::Mat& current, const cv::Mat& reference,
                               const std::vector<TexturePair>& pairs, const TextureParams& params) {
  check_params(params);
  if (pairs.empty()) return {};
  return texture_reject(texture_energies(current, params), texture_energies(reference, params), pairs, params);
}

TextureDecision texture_reject(const TextureEnergies& current, const TextureEnergies& reference,
                               const std::vector<TexturePair>& pairs, const TextureParams& params) {
  check_params(params);
  TextureDecision d;
  if (pairs.empty()) return d;
  const bool two = params.op2.has_value() && params.combine != Combine::None;
  if (current.op1.empty() || reference.op1.empty() || (two && (current.op2.empty() || reference.op2.empty())))
    throw std::invalid_argument("texture_reject: energy maps missing for the operators asked for");
  const int m = params.neighbourhood, s = params.subsample;
  d.similarity.reserve(pairs.size());
  for (const auto& p : pairs) {
    double sim = vector_similarity(characterisation_vector(current.op1, p.current, m, s),
                                   characterisation_vector(reference.op1, p.reference, m, s));
    if (two) {
      const double sim2 = vector_similarity(characterisation_vector(current.op2, p.current, m, s),
                                            characterisation_vector(reference.op2, p.reference, m, s));
      sim = params.combine == Combine::Sum ? sim + sim2 : std::min(sim, sim2);
    }
    d.similarity.push_back(sim);
  }
  d.threshold = rejection_threshold(d.similarity, params.epsilon);
  d.kept.reserve(pairs.size());
  for (double sim : d.similarity) d.kept.push_back(sim >= d.threshold);
  return d;
}

std::string to_string(LawsMask m) {
  switch (m) {
    case LawsMask::L3L3: return "L3L3";
    case LawsMask::E3E3: return "E3E3";
    case LawsMask::L5S5: return "L5S5";
    case LawsMask::E5S5: return "E5S5";
    case LawsMask::E5L5: return "E5L5";
  }
  return "?";
}

std::string to_string(TextureStatistic s) {
  switch (s) {
    case TextureStatistic::AbsMean: return "abs_mean";
    case TextureStatistic::StdDev: return "std_dev";
    case TextureStatistic::PosMean: return "pos_mean";
    case TextureStatistic::NegMean: return "neg_mean";
  }
  return "?";
}

std::string to_string(Combine c) {
  switch (c) {
    case Combine::None: return "none";
    case Combine::Sum: return "sum";
    case Combine::Min: return "min";
  }
  return "?";
}

std::optional<LawsMask> parse_laws_mask(const std::string& s) {
  for (LawsMask m : {LawsMask::L3L3, LawsMask::E3E3, LawsMask::L5S5, LawsMask::E5S5, LawsMask::E5L5})
    if (to_string(m) == s) return m;
  return std::nullopt;
}

std::optional<TextureStatistic> parse_texture_statistic(const std::string& s) {
  for (TextureStatistic t : {TextureStatistic::AbsMean, TextureStatistic::StdDev,
                             TextureStatistic::PosMean, TextureStatistic::NegMean})
    if (to_string(t) == s) return t;
  return std::nullopt;
}

std::optional<Combine> parse_combine(const std::string& s) {
  for (Combine c : {Combine::None, Combine::Sum, Combine::Min})
    if (to_string(c) == s) return c;
  return std::nullopt;
}

}  // namespace uwme::host
