// Laws texture characterisation and outlier rejection (thesis 4.4).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "host_model/texture.h"

namespace uwme::host {
namespace {

// Eq. 4.19 / 4.20 vectors.
const std::vector<double> kL3 = {1, 2, 1}, kE3 = {-1, 0, 1};
const std::vector<double> kL5 = {1, 4, 6, 4, 1}, kE5 = {-1, -2, 0, 2, 1}, kS5 = {-1, 0, 2, 0, -1};

std::vector<double> conv1d(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> r(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}

cv::Mat outer(const std::vector<double>& col, const std::vector<double>& row) {
  cv::Mat m(static_cast<int>(col.size()), static_cast<int>(row.size()), CV_32F);
  for (int i = 0; i < m.rows; ++i)
    for (int j = 0; j < m.cols; ++j) m.at<float>(i, j) = static_cast<float>(col[i] * row[j]);
  return m;
}

cv::Mat row_of(const std::vector<double>& v) { return outer({1.0}, v); }

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

TEST(HostTexture, LawsKernelsFollowEq420VectorsAndThePrintedMatrices) {
  // 1×5 masks: the printed L3L3 and E3E3 are the 1-D convolutions L3*L3, E3*E3.
  EXPECT_TRUE(same(laws_kernel(LawsMask::L3L3), row_of(conv1d(kL3, kL3))));
  EXPECT_TRUE(same(laws_kernel(LawsMask::E3E3), row_of(conv1d(kE3, kE3))));
  EXPECT_TRUE(same(laws_kernel(LawsMask::L3L3), row_of({1, 4, 6, 4, 1})));
  EXPECT_TRUE(same(laws_kernel(LawsMask::E3E3), row_of({1, 0, -2, 0, 1})));
  // 5×5 masks: outer products of the eq. 4.20 vectors.
  EXPECT_TRUE(same(laws_kernel(LawsMask::L5S5), outer(kL5, kS5)));
  EXPECT_TRUE(same(laws_kernel(LawsMask::E5L5), outer(kE5, kL5)));
  // The printed E5S5 has the opposite sign of E5ᵀ·S5 (its first row is +S5, while
  // E5[0] = −1); we keep the printed matrix.
  EXPECT_TRUE(same(laws_kernel(LawsMask::E5S5), -outer(kE5, kS5)));
  // Spot checks against the printed matrices of eq. 4.24.
  const cv::Mat l5s5 = laws_kernel(LawsMask::L5S5), e5s5 = laws_kernel(LawsMask::E5S5),
                e5l5 = laws_kernel(LawsMask::E5L5);
  EXPECT_FLOAT_EQ(l5s5.at<float>(2, 2), 12);
  EXPECT_FLOAT_EQ(l5s5.at<float>(1, 0), -4);
  EXPECT_FLOAT_EQ(e5s5.at<float>(0, 0), -1);
  EXPECT_FLOAT_EQ(e5s5.at<float>(3, 2), -4);
  EXPECT_FLOAT_EQ(e5l5.at<float>(1, 2), -12);
  EXPECT_FLOAT_EQ(e5l5.at<float>(4, 1), 4);
  for (LawsMask m : {LawsMask::L3L3, LawsMask::E3E3, LawsMask::L5S5, LawsMask::E5S5, LawsMask::E5L5})
    EXPECT_EQ(laws_kernel(m).type(), CV_32F);
}

int reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * n - 2 - i;
  return i;
}

// Per-pixel reference implementation of texture_energy, written from its definition.
cv::Mat direct_energy(const cv::Mat& img8, const TextureOperator& op, int w) {
  const cv::Mat k = laws_kernel(op.mask);
  const int ay = k.rows / 2, ax = k.cols / 2;
  cv::Mat f(img8.size(), CV_64F);
  for (int y = 0; y < img8.rows; ++y)
    for (int x = 0; x < img8.cols; ++x) {
      double s = 0;
      for (int i = 0; i < k.rows; ++i)
        for (int j = 0; j < k.cols; ++j)
          s += k.at<float>(i, j) *
               img8.at<unsigned char>(reflect101(y + i - ay, img8.rows), reflect101(x + j - ax, img8.cols));
      f.at<double>(y, x) = s;
    }
  cv::Mat e(img8.size(), CV_64F);
  const int h = w / 2;
  for (int y = 0; y < img8.rows; ++y)
    for (int x = 0; x < img8.cols; ++x) {
      double sa = 0, s1 = 0, s2 = 0, sp = 0, sn = 0;
      for (int i = -h; i <= h; ++i)
        for (int j = -h; j <= h; ++j) {
          const double v = f.at<double>(reflect101(y + i, img8.rows), reflect101(x + j, img8.cols));
          sa += std::abs(v);
          s1 += v;
          s2 += v * v;
          sp += std::max(v, 0.0);
          sn += std::max(-v, 0.0);
        }
      const double n = double(w) * w;
      double r = 0;
      switch (op.statistic) {
        case TextureStatistic::AbsMean: r = sa / n; break;
        case TextureStatistic::StdDev: r = std::sqrt(std::max(0.0, s2 / n - (s1 / n) * (s1 / n))); break;
        case TextureStatistic::PosMean: r = sp / n; break;
        case TextureStatistic::NegMean: r = sn / n; break;
      }
      e.at<double>(y, x) = r;
    }
  return e;
}

TEST(HostTexture, TextureEnergyMatchesDirectPerPixelComputation) {
  cv::Mat img(19, 23, CV_8U);
  cv::RNG rng(42);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  for (LawsMask m : {LawsMask::L3L3, LawsMask::E3E3, LawsMask::L5S5, LawsMask::E5S5, LawsMask::E5L5}) {
    for (TextureStatistic s : {TextureStatistic::AbsMean, TextureStatistic::StdDev,
                               TextureStatistic::PosMean, TextureStatistic::NegMean}) {
      for (int w : {1, 5, 7}) {
        const TextureOperator op{m, s};
        const cv::Mat got = texture_energy(img, op, w);
        ASSERT_EQ(got.type(), CV_32F);
        ASSERT_EQ(got.size(), img.size());
        const cv::Mat want = direct_energy(img, op, w);
        double worst = 0;
        for (int y = 0; y < img.rows; ++y)
          for (int x = 0; x < img.cols; ++x) {
            const double d = std::abs(got.at<float>(y, x) - want.at<double>(y, x));
            worst = std::max(worst, d / std::max(1.0, std::abs(want.at<double>(y, x))));
          }
        EXPECT_LT(worst, 1e-4) << to_string(m) << " " << to_string(s) << " w=" << w;
      }
    }
  }
  // PosMean − NegMean is the plain mean of F; PosMean + NegMean the absolute mean.
  const cv::Mat p = texture_energy(img, {LawsMask::L5S5, TextureStatistic::PosMean}, 7);
  const cv::Mat n = texture_energy(img, {LawsMask::L5S5, TextureStatistic::NegMean}, 7);
  const cv::Mat a = texture_energy(img, {LawsMask::L5S5, TextureStatistic::AbsMean}, 7);
  EXPECT_LT(cv::norm(p + n - a, cv::NORM_INF), 1e-2);
}

TEST(HostTexture, FilteringIsCorrelationSoPrintedE5S5EqualsConvolutionWithE5tS5) {
  // texture_energy filters with cv::filter2D, i.e. correlation with the printed mask.
  // The printed E5S5 is −E5ᵀ·S5 and antisymmetric under a 180° turn, so correlating with
  // it is exactly convolving with E5ᵀ·S5: the two readings of the thesis agree.
  cv::Mat img(16, 21, CV_8U);
  cv::RNG rng(3);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  const cv::Mat k = outer(kE5, kS5);
  const cv::Mat pos = texture_energy(img, {LawsMask::E5S5, TextureStatistic::PosMean}, 1);
  const cv::Mat neg = texture_energy(img, {LawsMask::E5S5, TextureStatistic::NegMean}, 1);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      double conv = 0;  // (I ∗ K)(y, x) = Σ K(i, j)·I(y − i + 2, x − j + 2)
      for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
          conv += k.at<float>(i, j) *
                  img.at<unsigned char>(reflect101(y - i + 2, img.rows), reflect101(x - j + 2, img.cols));
      ASSERT_NEAR(pos.at<float>(y, x), std::max(conv, 0.0), 1e-3) << x << "," << y;
      ASSERT_NEAR(neg.at<float>(y, x), std::max(-conv, 0.0), 1e-3) << x << "," << y;
    }
}

TEST(HostTexture, CharacterisationVectorSizesAgainstTable42) {
  // Table 4.2 as printed: rows s = 1, 2, "nine points"; columns m = 11, 15, 19, 25.
  const int ms[4] = {11, 15, 19, 25};
  const int printed[3][4] = {{121, 225, 361, 625}, {36, 64, 81, 169}, {9, 9, 9, 9}};
  const int subs[3] = {1, 2, 0};
  cv::Mat e(60, 60, CV_32F, cv::Scalar(1));
  int disagreements = 0;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      const int n = characterisation_size(ms[c], subs[r]);
      EXPECT_EQ(static_cast<int>(characterisation_vector(e, {30, 30}, ms[c], subs[r]).size()), n);
      if (subs[r] > 0) {
        EXPECT_EQ(n, ((ms[c] - 1) / subs[r] + 1) * ((ms[c] - 1) / subs[r] + 1));
      }
      if (n != printed[r][c]) {
        ++disagreements;
        // The only entry that does not follow N = ((m−1)/s + 1)² (eq. 4.21–4.22 text):
        // m = 19, s = 2 gives 10² = 100; the table prints 81 = 9².
        EXPECT_EQ(ms[c], 19);
        EXPECT_EQ(subs[r], 2);
        EXPECT_EQ(n, 100);
        EXPECT_EQ(printed[r][c], 81);
      }
    }
  }
  EXPECT_EQ(disagreements, 1);
}

TEST(HostTexture, CharacterisationVectorSamplesTheRightPixelsAndClamps) {
  cv::Mat e(40, 50, CV_32F);
  for (int y = 0; y < e.rows; ++y)
    for (int x = 0; x < e.cols; ++x) e.at<float>(y, x) = static_cast<float>(1000 * y + x);
  // m = 7, s = 2: offsets −3, −1, 1, 3 (row-major, dy outer).
  auto v = characterisation_vector(e, {20, 10}, 7, 2);
  ASSERT_EQ(v.size(), 16u);
  EXPECT_FLOAT_EQ(v[0], 1000 * 7 + 17);
  EXPECT_FLOAT_EQ(v[1], 1000 * 7 + 19);
  EXPECT_FLOAT_EQ(v[4], 1000 * 9 + 17);
  EXPECT_FLOAT_EQ(v[15], 1000 * 13 + 23);
  // Nine points over m = 11: offsets −5, 0, 5.
  v = characterisation_vector(e, {20, 10}, 11, 0);
  ASSERT_EQ(v.size(), 9u);
  EXPECT_FLOAT_EQ(v[0], 1000 * 5 + 15);
  EXPECT_FLOAT_EQ(v[4], 1000 * 10 + 20);
  EXPECT_FLOAT_EQ(v[8], 1000 * 15 + 25);
  // Border clamping at the top-left corner.
  v = characterisation_vector(e, {1, 0}, 5, 1);
  ASSERT_EQ(v.size(), 25u);
  EXPECT_FLOAT_EQ(v[0], 0);              // (−1, −2) → (0, 0)
  EXPECT_FLOAT_EQ(v[24], 1000 * 2 + 3);  // (3, 2)
}

TEST(HostTexture, SimilarityIsNormalisedCorrelation) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0, 50);
  std::vector<float> a(169), neg(169), gain(169), other(169);
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = u(rng);
    neg[i] = -a[i];
    gain[i] = 3.5f * a[i] + 120.0f;
    other[i] = u(rng);
  }
  EXPECT_NEAR(vector_similarity(a, a), 1.0, 1e-12);
  EXPECT_NEAR(vector_similarity(a, neg), -1.0, 1e-12);
  EXPECT_NEAR(vector_similarity(a, gain), 1.0, 1e-6);
  EXPECT_NEAR(vector_similarity(gain, a), 1.0, 1e-6);
  EXPECT_LT(std::abs(vector_similarity(a, other)), 0.3);
  // Hand example: a = (1, 2, 3), b = (1, 3, 2): cov = 0.5 (·1/N), var 2/3 each → 0.5.
  EXPECT_NEAR(vector_similarity({1, 2, 3}, {1, 3, 2}), 0.5, 1e-12);
  // Zero variance and size mismatch give 0.
  EXPECT_EQ(vector_similarity(std::vector<float>(9, 4.0f), std::vector<float>(9, 1.0f)), 0.0);
  std::vector<float> flat(169, 7.25f);
  EXPECT_EQ(vector_similarity(a, flat), 0.0);
  EXPECT_EQ(vector_similarity(flat, a), 0.0);
  EXPECT_EQ(vector_similarity(a, std::vector<float>(10, 1.0f)), 0.0);
  EXPECT_EQ(vector_similarity({}, {}), 0.0);
}

TEST(HostTexture, RejectionThresholdOnHandComputedExamples) {
  // Sorted: −0.2, 0.6, 0.8, 0.9, 1.0; mean 0.62.
  const std::vector<double> s = {0.9, 0.8, 1.0, -0.2, 0.6};
  // ε = 0.25: r = 0.25·4 = 1 → q = 0.6 → (0.62 + 0.6)/2 = 0.61.
  EXPECT_NEAR(rejection_threshold(s, 0.25), 0.61, 1e-12);
  // ε = 0.1: r = 0.4 → q = −0.2 + 0.4·(0.6 + 0.2) = 0.12 → (0.62 + 0.12)/2 = 0.37.
  EXPECT_NEAR(rejection_threshold(s, 0.1), 0.37, 1e-12);
  // ε = 0: the minimum; ε = 1: the maximum.
  EXPECT_NEAR(rejection_threshold(s, 0.0), (0.62 - 0.2) / 2, 1e-12);
  EXPECT_NEAR(rejection_threshold(s, 1.0), (0.62 + 1.0) / 2, 1e-12);
  // One value: the threshold is that value (the pair is kept).
  EXPECT_DOUBLE_EQ(rejection_threshold({0.3}, 0.1), 0.3);
  EXPECT_TRUE(std::isinf(rejection_threshold({}, 0.1)));
}

cv::Mat load_grey(const char* name) {
  const std::string path = std::string(UWME_OPENCV_SAMPLES_DIR) + "/" + name;
  cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
  return img;
}

struct PlantedPairs {
  cv::Mat current, reference;
  std::vector<TexturePair> pairs;
  std::vector<bool> outlier;
};

// Current and reference are crops of one real image, offset by `d` (a point c of the
// current image is at c + d in the reference), each with its own noise. About 15 % of
// the pairs get a wrong reference point: another corner of the reference image, far
// (> 40 px) from the true one.
PlantedPairs make_planted(const cv::Mat& big, cv::Point d) {
  PlantedPairs p;
  const cv::Size sz(420, 288);
  const cv::Point o(40, 40);
  cv::Mat ref = big(cv::Rect(o, sz)).clone(), cur = big(cv::Rect(o + d, sz)).clone();
  cv::Mat n1(sz, CV_16S), n2(sz, CV_16S);
  cv::RNG rng(11);
  rng.fill(n1, cv::RNG::NORMAL, 0, 3);
  rng.fill(n2, cv::RNG::NORMAL, 0, 3);
  cv::Mat r16, c16;
  ref.convertTo(r16, CV_16S);
  cur.convertTo(c16, CV_16S);
  cv::Mat(r16 + n1).convertTo(p.reference, CV_8U);
  cv::Mat(c16 + n2).convertTo(p.current, CV_8U);

  std::vector<cv::Point2f> corners, ref_corners;
  cv::Mat mask = cv::Mat::zeros(sz, CV_8U);
  mask(cv::Rect(30, 30, sz.width - 60, sz.height - 60)).setTo(255);
  cv::goodFeaturesToTrack(cur, corners, 150, 0.01, 10, mask);
  cv::goodFeaturesToTrack(ref, ref_corners, 300, 0.01, 8, mask);
  std::mt19937 g(99);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const cv::Point c(cvRound(corners[i].x), cvRound(corners[i].y));
    cv::Point r = c + d;
    const bool bad = (i % 7 == 3);  // 1 in 7 ≈ 14.3 %
    if (bad) {
      std::uniform_int_distribution<std::size_t> pick(0, ref_corners.size() - 1);
      cv::Point q;
      do {
        const auto& rc = ref_corners[pick(g)];
        q = cv::Point(cvRound(rc.x), cvRound(rc.y));
      } while (cv::norm(q - r) < 40);
      r = q;
    }
    p.pairs.push_back({c, r});
    p.outlier.push_back(bad);
  }
  return p;
}

void count(const PlantedPairs& p, const TextureDecision& d, int& in_kept, int& in_total, int& out_kept,
           int& out_total) {
  in_kept = in_total = out_kept = out_total = 0;
  for (std::size_t i = 0; i < p.pairs.size(); ++i) {
    if (p.outlier[i]) {
      ++out_total;
      out_kept += d.kept[i];
    } else {
      ++in_total;
      in_kept += d.kept[i];
    }
  }
}

TEST(HostTexture, TextureRejectRemovesPlantedOutliersOnARealImage) {
  const cv::Mat big = load_grey("aero1.jpg");
  ASSERT_FALSE(big.empty()) << "opencv-doc sample aero1.jpg not found";
  ASSERT_GE(big.cols, 520);
  ASSERT_GE(big.rows, 380);
  const PlantedPairs p = make_planted(big, {9, -6});
  ASSERT_GE(p.pairs.size(), 100u);
  const TextureParams params;  // L5S5 absolute mean, m = 25, s = 2, ε = 0.1
  const TextureDecision d = texture_reject(p.current, p.reference, p.pairs, params);
  ASSERT_EQ(d.similarity.size(), p.pairs.size());
  ASSERT_EQ(d.kept.size(), p.pairs.size());
  EXPECT_DOUBLE_EQ(d.threshold, rejection_threshold(d.similarity, params.epsilon));
  int ik, it, ok, ot;
  count(p, d, ik, it, ok, ot);
  RecordProperty("inliers_kept", ik);
  RecordProperty("inliers", it);
  RecordProperty("outliers_kept", ok);
  RecordProperty("outliers", ot);
  std::printf("L5S5/AbsMean: threshold %.3f, inliers kept %d/%d, outliers kept %d/%d\n", d.threshold, ik, it,
              ok, ot);
  EXPECT_GE(ik, static_cast<int>(std::ceil(0.9 * it)));
  // ε = 0.1 is below the planted fraction (≈ 14 %); one outlier whose texture happens
  // to correlate (0.62, inliers ≥ 0.94) survives with this seed: allow 10 %.
  EXPECT_LE(ok, ot / 10);
  double in_mean = 0, out_mean = 0;
  for (std::size_t i = 0; i < p.pairs.size(); ++i) (p.outlier[i] ? out_mean : in_mean) += d.similarity[i];
  EXPECT_GT(in_mean / it, 0.9);
  EXPECT_LT(out_mean / ot, 0.3);
  for (std::size_t i = 0; i < p.pairs.size(); ++i)
    EXPECT_EQ(d.kept[i], d.similarity[i] >= d.threshold);
}

TEST(HostTexture, TextureRejectWithTheOtherTable43OperatorsAndCombinations) {
  const cv::Mat big = load_grey("aero1.jpg");
  ASSERT_FALSE(big.empty());
  const PlantedPairs p = make_planted(big, {-7, 5});
  const TextureOperator ops[] = {{LawsMask::L5S5, TextureStatistic::AbsMean},
                                 {LawsMask::E3E3, TextureStatistic::AbsMean},
                                 {LawsMask::E3E3, TextureStatistic::PosMean},
                                 {LawsMask::L5S5, TextureStatistic::NegMean},
                                 {LawsMask::L5S5, TextureStatistic::PosMean},
                                 {LawsMask::E5S5, TextureStatistic::NegMean}};
  std::vector<TextureDecision> single;
  for (const auto& op : ops) {
    TextureParams tp;
    tp.op = op;
    single.push_back(texture_reject(p.current, p.reference, p.pairs, tp));
    int ik, it, ok, ot;
    count(p, single.back(), ik, it, ok, ot);
    std::printf("%s/%s: inliers kept %d/%d, outliers kept %d/%d\n", to_string(op.mask).c_str(),
                to_string(op.statistic).c_str(), ik, it, ok, ot);
    EXPECT_GE(ik, static_cast<int>(std::ceil(0.9 * it)));
    EXPECT_LE(ok, ot / 10);
  }
  // Sum and min of two operators are those of the single-operator similarities.
  for (Combine c : {Combine::Sum, Combine::Min}) {
    TextureParams tp;
    tp.op = ops[0];
    tp.op2 = ops[2];
    tp.combine = c;
    const TextureDecision d = texture_reject(p.current, p.reference, p.pairs, tp);
    for (std::size_t i = 0; i < p.pairs.size(); ++i) {
      const double a = single[0].similarity[i], b = single[2].similarity[i];
      EXPECT_DOUBLE_EQ(d.similarity[i], c == Combine::Sum ? a + b : std::min(a, b));
    }
    int ik, it, ok, ot;
    count(p, d, ik, it, ok, ot);
    std::printf("combined %s: inliers kept %d/%d, outliers kept %d/%d\n", to_string(c).c_str(), ik, it, ok, ot);
    EXPECT_GE(ik, static_cast<int>(std::ceil(0.9 * it)));
    EXPECT_LE(ok, ot / 10);
  }
  // op2 without a combination rule is ignored.
  TextureParams tp;
  tp.op2 = ops[2];
  EXPECT_EQ(texture_reject(p.current, p.reference, p.pairs, tp).similarity, single[0].similarity);
}

TEST(HostTexture, TextureRejectValidatesParametersAndHandlesNoPairs) {
  const cv::Mat img(50, 50, CV_8U, cv::Scalar(10));
  TextureParams tp;
  const TextureDecision none = texture_reject(img, img, {}, tp);
  EXPECT_TRUE(none.kept.empty());
  tp.neighbourhood = 24;
  EXPECT_THROW(texture_reject(img, img, {{{5, 5}, {5, 5}}}, tp), std::invalid_argument);
  tp = TextureParams{};
  tp.energy_window = 4;
  EXPECT_THROW(texture_reject(img, img, {{{5, 5}, {5, 5}}}, tp), std::invalid_argument);
  tp = TextureParams{};
  tp.subsample = -1;
  EXPECT_THROW(texture_reject(img, img, {{{5, 5}, {5, 5}}}, tp), std::invalid_argument);
  // A flat image has no texture: similarity 0 for every pair.
  const TextureDecision flat = texture_reject(img, img, {{{25, 25}, {25, 25}}}, TextureParams{});
  ASSERT_EQ(flat.similarity.size(), 1u);
  EXPECT_EQ(flat.similarity[0], 0.0);
  EXPECT_EQ(parse_laws_mask("E5L5"), LawsMask::E5L5);
  EXPECT_EQ(parse_texture_statistic("neg_mean"), TextureStatistic::NegMean);
  EXPECT_EQ(parse_combine("min"), Combine::Min);
  EXPECT_FALSE(parse_laws_mask("L5L5").has_value());
}

}  // namespace
}  // namespace uwme::host
