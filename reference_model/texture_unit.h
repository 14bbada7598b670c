#pragma once
// The board's texture unit (thesis 7.3, future work: "the realisation in hardware of the
// proposed texture based algorithm"): the texture rejection of thesis 4.4 (eq. 4.19–4.24,
// fig. 4.10) on the matched pairs, in the integer and fixed-point arithmetic a datapath
// has, bit-accurate. It is the specification the RTL and TLM views of
// systemc_modules/texture_unit/ are checked against; docs/texture_unit.md derives it.
//
// Per pair, once the frame is matched, for the current point c in the current image and
// its match r in the reference image:
//   patch   the (2H+1)² pixels around the point, H = h + g + 2 (h = (m−1)/2, g = (w−1)/2),
//           read from the frame or reference memory; outside the image the pixel of
//           reflect-101 (OpenCV's BORDER_REFLECT_101, the host's border);
//   F       the Laws response of the mask (integer coefficients as printed in eq. 4.24),
//           a correlation, at the (2G+1)² positions around the point, G = h + g; outside
//           the image F of the reflected position (as the host's box filter reads F);
//   energy  at each sample position (the host's characterisation offsets, clamped to the
//           image), over the w×w window of F: AbsMean Σ|F|, PosMean Σmax(F,0), NegMean
//           Σmax(−F,0), StdDev floor(sqrt(w²·ΣF² − (ΣF)²)) — w² times the host's energy,
//           a scale the similarity does not see;
//   similarity (eq. 4.23, the PPE's form, thesis 6.2.5): with the n energies a of c and b
//           of r, num = n·Σab − Σa·Σb, Da = n·Σa² − (Σa)², Db = n·Σb² − (Σb)²,
//           C = trunc(num·2^16 / (floor(√Da)·floor(√Db))), clamped to [−2^16, 2^16];
//           C = 0 when Da or Db is 0 (a flat neighbourhood, as the host's 0).
// The window check (the host's host.window_margin): a pair whose predicted position (the
// address generator's search-window centre before clamping, FixedHomography::project)
// lies less than the margin inside [α, W−1−α] × [α, H−1−α] is `outside`: rejected, not
// in the threshold's set. The threshold (fig. 4.10) over the others' C, sorted ascending
// s(0) ≤ … ≤ s(n−1): mean = floor(ΣC / n); with ε in Q0.16 (ε_q = round(ε·2^16)),
// t = ε_q·(n−1), lo = t >> 16, hi = min(lo + 1, n − 1),
// q = s(lo) + ((t & 0xFFFF)·(s(hi) − s(lo)) >> 16); threshold = (mean + q) >> 1 (floor).
// A pair is kept when it is not outside and C ≥ threshold.
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "reference_model/laws_masks.h"
#include "reference_model/prediction.h"

namespace uwme {

// The masks and statistics are the host's (reference_model/laws_masks.h).
using TextureMask = LawsMask;
using TextureKernel = LawsKernel;
const TextureKernel& texture_kernel(TextureMask mask);
// Σ|coefficient|: |F| ≤ this · 255.
int texture_kernel_gain(TextureMask mask);

constexpr int kTextureSimilarityFractionBits = 16;
constexpr std::int32_t kTextureSimilarityOne = std::int32_t{1} << kTextureSimilarityFractionBits;
constexpr int kTextureEpsilonFractionBits = 16;

struct TextureUnitParams {
  TextureMask mask = TextureMask::L5S5;
  TextureStatistic statistic = TextureStatistic::AbsMean;
  int neighbourhood = 25;  // m, odd
  int subsample = 2;       // s ≥ 1; 0: the nine-points mode ({−h, 0, h})
  int energy_window = 7;   // w, odd
  std::int32_t epsilon_q16 = 6554;  // ε · 2^16, rounded (ε = 0.1)
  // The window check: bounds on the predicted position, in pixels from the image's
  // border: a pair is outside unless lo ≤ x ≤ W−1−lo and lo ≤ y ≤ H−1−lo, lo = α + margin;
  // check = false: no pair is outside (the host's negative margin).
  bool window_check = true;
  int corr_half = 7;           // α
  double window_margin = 2.0;  // px (the host's host.window_margin)
};

// Derived sizes and bounds (docs/texture_unit.md): the half-sizes, the vector length and
// the widths the datapath needs, from the configuration alone.
struct TextureUnitGeometry {
  int h = 0, g = 0;     // (m−1)/2, (w−1)/2
  int patch_half = 0;   // H = h + g + 2
  int f_half = 0;       // G = h + g
  int samples = 0;      // n, the vector length
  std::vector<int> offsets;  // the sample offsets along one axis
  std::uint64_t f_max = 0;       // |F| ≤ gain · 255
  std::uint64_t energy_max = 0;  // every statistic ≤ w² · |F|max
  int f_bits = 0;             // signed F
  int energy_bits = 0;        // unsigned energy
  int sum_bits = 0;           // Σa, Σb (unsigned)
  int square_sum_bits = 0;    // Σa², Σb², Σab (unsigned bound)
  int variance_bits = 0;      // n·Σa² (Da ≤ this)
  int root_bits = 0;          // floor(√Da)
  bool fits_64_bits = true;   // every intermediate within 64 bits (the datapath's limit)
};
TextureUnitGeometry texture_unit_geometry(const TextureUnitParams& p);
// The geometry of a unit that is to be built (its RTL and TLM views): throws
// std::invalid_argument when the configuration exceeds the 64-bit datapath or a
// width × height image is no larger than the patch's half size.
TextureUnitGeometry buildable_texture_unit_geometry(const TextureUnitParams& p, int width, int height);

// The unit's decision on one pair.
struct TexturePairResult {
  bool outside = false;       // dropped by the window check
  bool zero_variance = false; // Da or Db was 0: C = 0
  std::int32_t similarity = 0;  // C, units of 2^-16 (0 when outside)
  bool kept = false;
};

struct TextureUnitInput {
  int cx = 0, cy = 0;  // the point in the current image
  int rx = 0, ry = 0;  // its match in the reference image
  cv::Point predicted;  // the search window's centre before clamping (project(cx, cy))
};

struct TextureUnitFrame {
  std::vector<TexturePairResult> pairs;  // in input order
  std::int32_t threshold = 0;            // units of 2^-16; INT32_MIN when no pair is in the set
  int in_set = 0;                        // pairs not outside
};

// The n energies of the point p of `image` (CV_8UC1), row-major over the offsets (dy
// outer), as the unit computes them from its patch.
std::vector<std::uint64_t> texture_energies_at(const cv::Mat& image, cv::Point p, const TextureUnitParams& params);
// C of two energy vectors of the same length; zero_variance set when Da or Db is 0.
std::int32_t texture_similarity(const std::vector<std::uint64_t>& a, const std::vector<std::uint64_t>& b,
                                bool* zero_variance = nullptr);
// The threshold over the similarities of the set (any order); INT32_MIN for an empty set.
std::int32_t texture_threshold(std::vector<std::int32_t> set, std::int32_t epsilon_q16);
// Is the predicted position outside the window check's bounds in a width × height image?
bool texture_outside(cv::Point predicted, int width, int height, const TextureUnitParams& params);

// The whole frame: every pair's energies, similarity and decision.
TextureUnitFrame run_texture_unit(const cv::Mat& current, const cv::Mat& reference,
                                  const std::vector<TextureUnitInput>& pairs, const TextureUnitParams& params);

// The unit's compute clocks (memory clock), its fetches aside (texture_stage_clocks adds
// the one fetch that is not hidden):
//   a patch       (2G+1)² F positions, one per clock, + kTextureFillCycles of pipeline
//                 (F, its statistic term, the window sum, the sample);
//   a pair        the current patch, the reference patch, then the similarity: both
//                 roots one bit per clock in parallel (root_bits) and the divider, one
//                 quotient bit per clock (kTextureDivideCycles);
//   the frame     every pair of the set (an outside pair is neither fetched nor
//                 computed), then the threshold: the rank of each similarity of the set
//                 by one comparator (in_set² clocks), the mean's divider
//                 (kTextureMeanCycles) and the decision pass (one clock per pair).
constexpr int kTextureFillCycles = 3;
constexpr int kTextureDivideCycles = kTextureSimilarityFractionBits + 2;
constexpr int kTextureMeanCycles = 32;
std::int64_t texture_patch_cycles(const TextureUnitGeometry& g);
std::int64_t texture_pair_cycles(const TextureUnitGeometry& g);
std::int64_t texture_frame_cycles(const TextureUnitGeometry& g, int pairs, int in_set);
// 32-bit words (four pixels) of one patch fetch: every image row of the patch, clamped
// to the image, from the word of its first pixel to the word of its last (pixel (x, y)
// at byte y·W + x of its memory).
std::int64_t texture_patch_words(cv::Point p, int width, int height, int patch_half);

// The stage on a frame, the fetch double-buffered (as the matcher's window buffers): a
// fetch engine fills one of two patch buffers while the compute engine works on
// the other, in the order cur_0, ref_0, cur_1, ref_1, … over the pairs of the set, and
// takes the next pair from the input stream when it needs one. When every fetch after the
// frame's first patch (and every input transfer after the first pair of the set) is done
// before the compute engine needs it, results are taken at once and the pairs come one
// per clock, the stage is
//   other         the input transfers up to the first pair of the set, its own included
//                 (no pair in the set: every pair's; an empty frame: its input and output
//                 markers, kTextureEmptyMarkerCycles),
//   first_fetch   the first patch of the set, which nothing hides,
//   compute       texture_frame_cycles, back to back.
// Otherwise the RTL is the truth (its fetch_wait_cycles() shows the stall).
struct TextureStageClocks {
  std::int64_t compute = 0;      // texture_frame_cycles
  std::int64_t first_fetch = 0;  // texture_first_fetch_cycles(words of the first in-set pair's current patch); 0 if none in the set
  std::int64_t other = 0;        // input transfers before the first fetch, markers, hand-overs
  std::int64_t total() const { return compute + first_fetch + other; }
};
constexpr int kTextureEmptyMarkerCycles = 2;
// The first patch's fetch, in memory clocks from the clock after its pair's input transfer
// to its last word: its words (one per clock) + the request, CAS latency and the SDRAM's
// row openings (a 420-pixel image row is 105 words: a new SDRAM row every 2–3 patch rows,
// tRCD, or tRP + tRCD in a bank's other row) on the default SDRAM
// (systemc_modules/frame_buffer/sdram.h), measured on the RTL: 81 clocks for a whole
// 35×35 patch (the default) of a 420×288 image on an idle memory, and for the most
// positions; 75–96 over positions and refreshes, fewer for a patch clamped at the border
// (fewer rows: 33 for 18×18 at a corner), more for a larger patch (165 for 67×67);
// docs/texture_unit.md.
constexpr std::int64_t kTextureFirstFetchOverheadCycles = 81;
std::int64_t texture_first_fetch_cycles(std::int64_t words);
// `out` the frame's decisions (run_texture_unit on `in`); width × height the image size
// (the current image at a word-aligned pixel base: texture_patch_words).
TextureStageClocks texture_stage_clocks(const TextureUnitGeometry& g, const std::vector<TextureUnitInput>& in,
                                        const TextureUnitFrame& out, int width, int height);

// reflect-101 of a coordinate into [0, n) (OpenCV's BORDER_REFLECT_101; n = 1: 0).
int reflect101(int x, int n);

}  // namespace uwme
