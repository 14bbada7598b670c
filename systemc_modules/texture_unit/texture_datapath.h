#pragma once
// The texture unit's datapath (RTL view, systemc_modules/texture_unit/texture_unit.h):
// plain C++ register state that the unit's clocked process steps once per compute clock,
// as systemc_modules/matcher/ppe.h is for the PPE. It takes only types, constants and the
// geometry from the reference model (reference_model/texture_unit.h, whose definitions it
// implements; laws_masks.h's coefficient table): every value is computed here.
//
// Clocks, as the closed form (texture_patch_cycles, texture_pair_cycles,
// texture_frame_cycles) assigns them:
//   patch       clocks 0 … (2G+1)²−1: F at one position per clock (eq. 4.24's mask, a
//               correlation on the patch buffer, reflect-101 addressing) into the F grid;
//               then kTextureFillCycles = 3 pipeline clocks: the window sums of every
//               sample position (direct sums over the F grid), the statistic (StdDev:
//               Li's root, energy_bits stages unrolled), the sample register (the n
//               energies out; the reference patch's feed the five correlation sums and
//               num, Da, Db of eq. 4.23);
//   similarity  root_bits clocks: √Da and √Db one bit per clock (Li, li_sqrt_stage.h),
//               then kTextureDivideCycles clocks: C = trunc(num·2^16 / (√Da·√Db)) by a
//               sign-magnitude restoring divider, one quotient bit per clock, clamped to
//               ±2^16; Da or Db = 0: C = 0 (zero variance);
//   threshold   in_set² clocks: one comparison per clock, the stable rank of every C of
//               the set (fig. 4.10's sort), s(lo) and s(hi) taken by rank, ΣC; then
//               kTextureMeanCycles clocks: floor(ΣC / n) by a restoring divider, one
//               quotient bit per clock, the interpolation q and (mean + q) >> 1 at its last.
// The window check (outside) is a comparison of in_px/in_py with integer bounds derived
// once from the real bounds [α+margin, W−1−α−margin] (equal decisions for integers).
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "reference_model/texture_unit.h"
#include "systemc_modules/matcher/li_sqrt_stage.h"

namespace uwme::rtl {

// The largest magnitudes the datapath's registers held (texture_unit_geometry's widths
// bound them): |F|, an energy, Da/Db, a root of Da/Db.
struct TextureDatapathPeaks {
  std::uint64_t f_abs = 0, energy = 0, variance = 0, root = 0;
};

class TextureDatapath {
 public:
  TextureDatapath(const TextureUnitParams& params, const TextureUnitGeometry& geom, int width, int height);

  // The window check on the predicted position (texture_outside's definition).
  bool outside(std::int32_t px, std::int32_t py) const;

  // A patch around p (patch 0: the current point, 1: the reference point), then one call
  // per compute clock (texture_patch_cycles of them) reading the patch buffer `image`.
  void begin_patch(int patch, cv::Point p);
  void patch_clock(const cv::Mat& image);
  // The similarity of the pair, one call per clock (root_bits + kTextureDivideCycles).
  void similarity_clock();
  std::int32_t similarity() const { return similarity_; }
  bool zero_variance() const { return zero_; }
  // The threshold over the set's C (in input order), one call per clock (in_set² +
  // kTextureMeanCycles); threshold() valid after the last (INT32_MIN: empty set).
  void begin_threshold(const std::vector<std::int32_t>& set);
  void threshold_clock();
  std::int32_t threshold() const { return threshold_; }

  const TextureDatapathPeaks& peaks() const { return peaks_; }

 private:
  struct WindowSums {
    std::int64_t sum = 0, sum_abs = 0, sum_pos = 0, sum_sq = 0;
  };
  void f_stage(const cv::Mat& image, int position);
  void window_stage();
  void statistic_stage();
  void sample_stage();
  void correlate();
  void divide_begin();
  void divide_bit(int bit);
  void rank_clock(std::int64_t c);
  void mean_clock(int m);
  std::int64_t f_at(int x, int y) const;  // F at image position (x, y), reflected
  std::uint32_t li_root(std::uint64_t radicand, int bits) const;

  TextureUnitParams params_;
  TextureUnitGeometry geom_;
  int width_, height_;
  LawsKernel coeff_{};
  int side_ = 0;                      // 2G + 1
  std::int64_t x_lo_ = 0, x_hi_ = 0, y_lo_ = 0, y_hi_ = 0;  // integer window bounds
  bool never_inside_ = false;         // a NaN bound: every position outside

  // Patch pipeline.
  int patch_ = 0;
  cv::Point p_;
  std::int64_t clock_ = 0;
  std::vector<std::int64_t> f_;       // the F grid, (2G+1)², row-major (ey outer)
  std::vector<WindowSums> sums_;      // window-sum register per sample
  std::vector<std::uint64_t> stat_;   // statistic register per sample
  std::array<std::vector<std::uint64_t>, 2> energies_;  // sample register per patch

  // Similarity.
  __extension__ typedef __int128 i128;
  __extension__ typedef unsigned __int128 u128;
  i128 num_ = 0;
  std::uint64_t da_ = 0, db_ = 0;
  LiSqrtToken root_a_, root_b_;
  bool zero_ = false;
  bool negative_ = false, overflow_ = false;
  u128 dividend_ = 0, divisor_ = 0, rem_ = 0;
  std::uint64_t quotient_ = 0;
  std::int32_t similarity_ = 0;

  // Threshold.
  std::vector<std::int32_t> set_;
  std::int64_t rank_ = 0, sum_ = 0, lo_ = 0, hi_ = 0, frac_ = 0;
  std::int32_t s_lo_ = 0, s_hi_ = 0;
  std::uint64_t mean_rem_ = 0, mean_q_ = 0;
  std::int32_t threshold_ = INT32_MIN;

  TextureDatapathPeaks peaks_;
};

}  // namespace uwme::rtl
