#pragma once
// Texture-based outlier rejection (thesis 4.4, eq. 4.19–4.24, tables 4.2/4.3;
// docs/design.md#texture-rejection).
//
// Every point pair (current point, reference point) is characterised by a vector of
// Laws texture energies sampled over an m×m neighbourhood of each point; the pair is
// kept when the normalised correlation of the two vectors (eq. 4.23) reaches a
// threshold derived from an assumed outlier fraction ε (thesis fig. 4.10).
// docs/host_model.md gives the definitions the thesis leaves open.
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "reference_model/laws_masks.h"

namespace uwme::host {

// The masks of eq. 4.24 and the statistics, as reference_model/laws_masks.h defines them
// for the host and the board's texture unit alike.
using uwme::LawsMask;
using uwme::TextureStatistic;

struct TextureOperator {
  LawsMask mask;
  TextureStatistic statistic;
};

enum class Combine { None, Sum, Min };

struct TextureParams {
  TextureOperator op{LawsMask::L5S5, TextureStatistic::AbsMean};
  std::optional<TextureOperator> op2;  // table 4.3 pairs; used only with Combine Sum/Min
  Combine combine = Combine::None;
  int neighbourhood = 25;  // m (odd, 11…25 in the thesis)
  int subsample = 2;       // s ≥ 1; 0 = the "nine points" mode
  int energy_window = 7;   // odd window over which the statistic is taken
  double epsilon = 0.1;    // assumed outlier fraction
};

// The mask as a CV_32F matrix (1×5 or 5×5).
cv::Mat laws_kernel(LawsMask mask);

// CV_32F energy map, same size as `grey` (CV_8U/16U/32F/64F; three channels are
// converted to grey): F = cv::filter2D(image, mask) (correlation, kernel as printed,
// anchor at its centre, BORDER_REFLECT_101), then at every pixel, over the
// energy_window × energy_window window (w² pixels, BORDER_REFLECT_101):
//   AbsMean = Σ|F|/w²,  StdDev = sqrt(max(0, ΣF²/w² − (ΣF/w²)²)),
//   PosMean = Σmax(F,0)/w²,  NegMean = Σmax(−F,0)/w²   (both ≥ 0).
cv::Mat texture_energy(const cv::Mat& grey, const TextureOperator& op, int energy_window);

// Sample offsets along one axis: −h, −h+s, …, −h+k·s (k = ⌊(m−1)/s⌋), h = (m−1)/2;
// s = 0 gives the nine-points offsets {−h, 0, h}.
std::vector<int> characterisation_offsets(int m, int s);
// Vector length for (m, s): (⌊(m−1)/s⌋ + 1)², or 9 for s = 0.
int characterisation_size(int m, int s);

// Samples energy(p + (dx, dy)) for dy, dx in characterisation_offsets(m, s) (row-major:
// dy outer, dx inner), coordinates clamped to the image.
std::vector<float> characterisation_vector(const cv::Mat& energy, cv::Point p, int m, int s);

// Eq. 4.23 (Pearson correlation, population variances), in [−1, 1]; 0 if the sizes
// differ, a vector is empty, or either vector has (numerically) zero variance.
double vector_similarity(const std::vector<float>& a, const std::vector<float>& b);

// Thesis fig. 4.10: with the similarities sorted ascending, s(0) ≤ … ≤ s(n−1),
//   q = s(⌊r⌋) + (r − ⌊r⌋)·(s(⌊r⌋+1) − s(⌊r⌋)),  r = ε·(n − 1)   (ε clamped to [0, 1])
//   threshold = (mean(s) + q) / 2.
// −infinity for an empty set (nothing to reject).
double rejection_threshold(std::vector<double> similarities, double epsilon);

struct TexturePair {
  cv::Point current, reference;
};

struct TextureDecision {
  std::vector<double> similarity;  // the value thresholded (combined if op2 is used)
  std::vector<bool> kept;          // similarity ≥ threshold
  double threshold = 0;
};

// The energy maps texture_reject needs of one image: params.op's, and op2's when two
// operators are combined (empty otherwise).
struct TextureEnergies {
  cv::Mat op1, op2;
};
TextureEnergies texture_energies(const cv::Mat& image, const TextureParams& params);

// Energy maps are computed once per image and operator. With op2 and Combine::Sum or
// Combine::Min the per-pair similarity is the sum / minimum of the two operators'.
// Throws std::invalid_argument on bad parameters (even m < 1, s < 0, even window, …).
TextureDecision texture_reject(const cv::Mat& current, const cv::Mat& reference,
                               const std::vector<TexturePair>& pairs, const TextureParams& params);
// The same with the images' energy maps already computed (a reference serves many
// frames: the host computes its maps once).
TextureDecision texture_reject(const TextureEnergies& current, const TextureEnergies& reference,
                               const std::vector<TexturePair>& pairs, const TextureParams& params);

// Names, for configuration and reports: "L5S5", "abs_mean", "sum", ...
std::string to_string(LawsMask m);
std::string to_string(TextureStatistic s);
std::string to_string(Combine c);
std::optional<LawsMask> parse_laws_mask(const std::string& s);
std::optional<TextureStatistic> parse_texture_statistic(const std::string& s);
std::optional<Combine> parse_combine(const std::string& s);

}  // namespace uwme::host
