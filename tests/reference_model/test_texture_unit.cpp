// The board's texture unit (reference_model/texture_unit.h) against the host's floating-
// point texture rejection (host_model/texture.h: OpenCV's filter2D and box filters), the
// definitions of thesis 4.4 and OpenCV's border rule: its energies are the host's times
// w², its similarity and threshold the host's to the fixed point's resolution, its
// widths and clocks the closed forms worked out here.
#include "reference_model/texture_unit.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "host_model/texture.h"

namespace {

using uwme::TextureMask;
using uwme::TextureStatistic;
using uwme::TextureUnitParams;

cv::Mat sample_image() {
  cv::Mat img = cv::imread(std::string(UWME_OPENCV_SAMPLES_DIR) + "/aero1.jpg", cv::IMREAD_GRAYSCALE);
  if (img.empty()) return img;
  cv::Mat small;
  cv::resize(img, small, {420, 288}, 0, 0, cv::INTER_AREA);
  return small;
}


TEST(TextureUnit, ReflectIsOpenCVsBorderReflect101) {
  for (int n : {1, 2, 5, 17})
    for (int x = -40; x < 60; ++x) EXPECT_EQ(uwme::reflect101(x, n), cv::borderInterpolate(x, n, cv::BORDER_REFLECT_101)) << x << " " << n;
}

// Eq. 4.24's 5×5 masks are outer products of the 1×5 vectors L5 = [1 4 6 4 1],
// E5 = [−1 −2 0 2 1], S5 = [−1 0 2 0 −1]: L5S5 = L5ᵀ·S5, E5L5 = E5ᵀ·L5, and the printed
// E5S5 = −E5ᵀ·S5; L3L3 and E3E3 are the printed rows.
TEST(TextureUnit, KernelsAreTheThesisMasks) {
  const int l5[5] = {1, 4, 6, 4, 1}, e5[5] = {-1, -2, 0, 2, 1}, s5[5] = {-1, 0, 2, 0, -1};
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      EXPECT_EQ(uwme::texture_kernel(TextureMask::L5S5)[i][j], l5[i] * s5[j]);
      EXPECT_EQ(uwme::texture_kernel(TextureMask::E5L5)[i][j], e5[i] * l5[j]);
      EXPECT_EQ(uwme::texture_kernel(TextureMask::E5S5)[i][j], -e5[i] * s5[j]);
      EXPECT_EQ(uwme::texture_kernel(TextureMask::L3L3)[i][j], i == 2 ? l5[j] : 0);
      EXPECT_EQ(uwme::texture_kernel(TextureMask::E3E3)[i][j], i == 2 ? (j == 2 ? -2 : (j % 2 == 0 ? 1 : 0)) : 0);
    }
  EXPECT_EQ(uwme::texture_kernel_gain(TextureMask::L5S5), 64);
  EXPECT_EQ(uwme::texture_kernel_gain(TextureMask::E5L5), 96);
}

// Every statistic of every mask, at points in the middle and at the borders and corners
// (where both reflections and the sample clamp act): the unit's energy is w² times the
// host's (to float's precision; StdDev's integer root to one unit).
TEST(TextureUnit, EnergiesAreTheHostsTimesTheWindowArea) {
  const cv::Mat img = sample_image();
  ASSERT_FALSE(img.empty());
  const std::vector<cv::Point> points = {{200, 140}, {0, 0}, {3, 5}, {419, 287}, {415, 2}, {1, 280}, {210, 0}};
  for (TextureMask m : {TextureMask::L3L3, TextureMask::E3E3, TextureMask::L5S5, TextureMask::E5S5, TextureMask::E5L5})
    for (TextureStatistic st : {TextureStatistic::AbsMean, TextureStatistic::StdDev, TextureStatistic::PosMean,
                                TextureStatistic::NegMean}) {
      TextureUnitParams p;
      p.mask = m;
      p.statistic = st;
      const cv::Mat e = uwme::host::texture_energy(img, {m, st}, p.energy_window);
      const double w2 = p.energy_window * p.energy_window;
      for (const cv::Point& pt : points) {
        const auto board = uwme::texture_energies_at(img, pt, p);
        const auto host = uwme::host::characterisation_vector(e, pt, p.neighbourhood, p.subsample);
        ASSERT_EQ(board.size(), host.size());
        for (std::size_t i = 0; i < board.size(); ++i) {
          const double want = host[i] * w2;
          EXPECT_NEAR(static_cast<double>(board[i]), want, 1e-5 * std::max(1.0, want) + (st == TextureStatistic::StdDev ? 1.0 : 0.0))
              << uwme::host::to_string(m) << " " << uwme::host::to_string(st) << " at "
              << pt << ", sample " << i;
        }
      }
    }
}

// Pairs of an image and a shifted copy: right pairs (the true shift) and wrong ones (a
// random displacement). The unit's similarity is the host's eq. 4.23 within 2·2^-16, its
// threshold the host's fig. 4.10 within that, and at least 99 % of the decisions agree.
TEST(TextureUnit, SimilarityThresholdAndDecisionsAreTheHosts) {
  const cv::Mat img = sample_image();
  ASSERT_FALSE(img.empty());
  cv::Mat ref;
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 4, 0, 1, -3);
  cv::warpAffine(img, ref, shift, img.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT_101);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> ux(20, 399), uy(20, 267), bad(-12, 12);
  std::vector<uwme::TextureUnitInput> in;
  std::vector<uwme::host::TexturePair> host_pairs;
  for (int i = 0; i < 400; ++i) {
    const int cx = ux(rng), cy = uy(rng);
    const bool right = i % 5 != 0;
    const int rx = right ? cx + 4 : std::clamp(cx + bad(rng), 0, 419), ry = right ? cy - 3 : std::clamp(cy + bad(rng), 0, 287);
    in.push_back({cx, cy, rx, ry, {rx, ry}});
    host_pairs.push_back({{cx, cy}, {rx, ry}});
  }
  TextureUnitParams p;
  p.window_check = false;  // the host's window check is not part of texture_reject
  const uwme::TextureUnitFrame board = uwme::run_texture_unit(img, ref, in, p);
  uwme::host::TextureParams hp;
  hp.epsilon = 0.1;
  const uwme::host::TextureDecision host = uwme::host::texture_reject(img, ref, host_pairs, hp);
  const double unit = 1.0 / uwme::kTextureSimilarityOne;
  int agree = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_NEAR(board.pairs[i].similarity * unit, host.similarity[i], 2 * unit) << "pair " << i;
    agree += board.pairs[i].kept == host.kept[i];
  }
  EXPECT_NEAR(board.threshold * unit, host.threshold, 2 * unit);
  EXPECT_GE(agree, 396) << "of 400";
  EXPECT_EQ(board.in_set, 400);
}

TEST(TextureUnit, ThresholdIsTheMidpointOfMeanAndQuantileInFixedPoint) {
  // 1, 0.5, 0, 0.25, 0.75: mean 0.5 = 32768; ε = 0.1 → t = 6554·4 = 26216, lo = 0,
  // hi = 1, q = 0 + (26216 · 16384) >> 16 = 6554; (32768 + 6554) >> 1 = 19661.
  EXPECT_EQ(uwme::texture_threshold({65536, 32768, 0, 16384, 49152}, 6554), 19661);
  EXPECT_EQ(uwme::texture_threshold({}, 6554), INT32_MIN);
  // A negative mean rounds down: (−3 −4) / 2 → −4; ε = 0: q = s(0) = −4; (−4 − 4) >> 1.
  EXPECT_EQ(uwme::texture_threshold({-3, -4}, 0), -4);
}

TEST(TextureUnit, WidthsFollowFromTheConfiguration) {
  const uwme::TextureUnitGeometry g = uwme::texture_unit_geometry({});
  EXPECT_EQ(g.h, 12);
  EXPECT_EQ(g.g, 3);
  EXPECT_EQ(g.patch_half, 17);
  EXPECT_EQ(g.samples, 169);       // 13 offsets per axis (−12, −10, …, 12)
  EXPECT_EQ(g.f_max, 64u * 255u);  // L5S5
  EXPECT_EQ(g.f_bits, 15);         // ±16320
  EXPECT_EQ(g.energy_max, 49u * 64u * 255u);
  EXPECT_EQ(g.energy_bits, 20);    // 799680 < 2^20
  // n²·e² = 169² · 799680² ≈ 1.826·10^16, above 2^54 ≈ 1.801·10^16.
  EXPECT_EQ(g.variance_bits, 55);
  EXPECT_EQ(g.root_bits, 28);
  EXPECT_TRUE(g.fits_64_bits);
  TextureUnitParams big;
  big.neighbourhood = 101;
  big.subsample = 1;
  big.energy_window = 51;
  big.mask = TextureMask::E5L5;
  EXPECT_FALSE(uwme::texture_unit_geometry(big).fits_64_bits);
  TextureUnitParams nine;
  nine.subsample = 0;
  EXPECT_EQ(uwme::texture_unit_geometry(nine).samples, 9);
}

TEST(TextureUnit, ClocksAndFetchWordsAreTheClosedForms) {
  const uwme::TextureUnitGeometry g = uwme::texture_unit_geometry({});
  EXPECT_EQ(uwme::texture_patch_cycles(g), 31 * 31 + 3);
  EXPECT_EQ(uwme::texture_pair_cycles(g), 2 * (31 * 31 + 3) + 28 + 18);
  EXPECT_EQ(uwme::texture_frame_cycles(g, 100, 90), 90 * (2 * 964 + 46) + 90 * 90 + 32 + 100);
  // 35 rows of columns 83 … 117: words 20 … 29.
  EXPECT_EQ(uwme::texture_patch_words({100, 100}, 420, 288, 17), 35 * 10);
  // At the corner: rows 0 … 22, columns 0 … 20 (words 0 … 5).
  EXPECT_EQ(uwme::texture_patch_words({3, 5}, 420, 288, 17), 23 * 6);
  // 210 pixels a line (table 6.7): row y starts at byte 210·y, two bytes off a word every
  // other row. Columns 83 … 117 of row 0 are bytes 83 … 117 (words 20 … 29, 10 words),
  // of row 1 bytes 293 … 327 (words 73 … 81, 9 words): 18 rows of 10, 17 of 9.
  EXPECT_EQ(uwme::texture_patch_words({100, 17}, 210, 144, 17), 18 * 10 + 17 * 9);
}

TEST(TextureUnit, TheWindowCheckIsTheHostsMargin) {
  TextureUnitParams p;  // α = 7, margin 2: inside [9, 410] × [9, 278]
  EXPECT_FALSE(uwme::texture_outside({9, 9}, 420, 288, p));
  EXPECT_FALSE(uwme::texture_outside({410, 278}, 420, 288, p));
  EXPECT_TRUE(uwme::texture_outside({8, 100}, 420, 288, p));
  EXPECT_TRUE(uwme::texture_outside({100, 279}, 420, 288, p));
  p.window_check = false;
  EXPECT_FALSE(uwme::texture_outside({-50, 100}, 420, 288, p));
}

}  // namespace
