#pragma once
// Resource model of the accelerator on the thesis' device (Altera Stratix EP1S25F672):
// logic elements (LEs), DSP 9-bit multiplier elements and on-chip memory bits per block,
// from the bit widths (tables 6.1, 6.5, 6.6; eq. 6.9/6.10) and the counts (N, PEs,
// arrays) of the modelled design, calibrated on thesis tables 6.11, 6.12, 6.14, 6.15.
// docs/resources.md: the formulas, the calibration and the model beside every thesis row.
//
// Two views of the memory bits (the LE and DSP figures are the same for both):
//   - the thesis' datapath, the calibrated estimate (`blocks`, `total`): the corner
//     detector's pixel line FIFOs (fig. 6.3) scaled as table 6.11, no window RAM (the PE
//     array reads its three streams from the frame memories, table 6.15: 0 bits);
//   - what our RTL stores (`rtl_memory_bits`): three window generators of two line FIFOs
//     each (pixels, products, P) and the double-buffered window buffers of every array.
#include <cstdint>

#include "reference_model/array_kind.h"
#include "reference_model/corner_detector.h"
#include "reference_model/texture_unit.h"

namespace uwme {

struct ResourceInputs {
  int width = 420;            // W (video.width)
  int height = 288;           // H (video.height)
  int n_points = 100;         // N (corner.n_points)
  int p_bits = 34;            // P register width (corner.p_bits; table 6.12)
  SpeMode spe_mode = SpeMode::Full;  // corner.spe
  PFormat p_format = PFormat::Saturate;  // corner.p_format: the logic in front of the P register
  int corr_window = 15;       // n = 2α+1 (match.corr_window)
  int search_window = 29;     // 2p+1 (match.search_window)
  ArrayKind array = ArrayKind::Yang;  // match.array
  int arrays = 1;             // K PE arrays, each with its PPE and max block (match.arrays)
  // DSP 9-bit elements the fitter may use; multipliers beyond them go into LEs, the PE
  // array's first (the thesis' 15×15 fit, table 6.15: 42 of 45). 0 = unlimited.
  int dsp_elements_available = 80;
  // The board's texture unit (thesis 4.4 on the board, the future work of §7.3;
  // reference_model/texture_unit.h), counted only when it is on the board: its mask,
  // statistic, m, s and w give the widths (TextureUnitGeometry), W and H its patch
  // addresses, N (n_points) the pairs whose similarity and flags it keeps. Off by default:
  // every figure without it is the thesis' design's. docs/resources.md, "Texture unit".
  bool texture_on_board = false;
  TextureUnitParams texture{};
};

struct BlockResources {
  std::int64_t le = 0;
  std::int64_t dsp = 0;  // DSP 9-bit multiplier elements (8 per Stratix DSP block)
  std::int64_t memory_bits = 0;
};

// The texture unit's terms before the LE factors (docs/resources.md, "Texture unit (on
// the board)"): structural bits per kind, the shared multipliers, the memory per store.
struct TextureUnitTerms {
  // Structural bits (1 per adder/subtracter/comparator bit or register bit), by the
  // thesis block whose LE-per-bit factor they take:
  double window_filter_bits = 0;  // pixel window, F adder tree, statistic, running sums (× s_cd, table 6.11)
  double accumulator_bits = 0;    // Σa Σb Σa² Σb² Σab, (Σa)² (Σb)² Σa·Σb, a's register (× 1, table 6.14's PEs)
  double arithmetic_bits = 0;     // n·Σ, num/Da/Db, two roots, divisor, divider, threshold (× 0.655, the PPE)
  double control_bits = 0;        // counters, patch addresses, window check (× 1)
  int multiplier_bits = 0;        // the widest operand of the correlation's multipliers: max(energy, sum)
  int multipliers = 0;            // 4: x², a·b, x·Σx, Σa·b (+ 2 for std_dev: F², (ΣF)²)
  // Memory bits per store.
  std::int64_t patch_buffers = 0;     // 2 × (2H+1)² × 8
  std::int64_t line_storage = 0;      // w rows of the statistic term + the column-sum line, over 2G+1
  std::int64_t energy_vector = 0;     // n × energy_bits (the current point's vector)
  std::int64_t similarities = 0;      // N × 18 (C in [−2^16, 2^16], Q1.16 and sign)
  std::int64_t result_flags = 0;      // N × 3 (outside, zero_variance, kept)
  // What the board adds around the unit (docs/architecture.md, "The texture phase"):
  std::int64_t predicted_centres = 0; // N × (bits(W)+1 + bits(H)+1): the address generator's
                                      // unclamped search centres, saturated to [−1, W] × [−1, H]
  std::int64_t decision_words = 0;    // N × 21: the board's texture-word RAM (similarity and flags
                                      // per pair record, read by the PCI side)
};

struct ResourceEstimate {
  // The thesis' datapath (calibrated); pe_array and ppe are for all `arrays` arrays.
  BlockResources corner_detector;  // Prewitt, products, a/b/c, P, NMS, line FIFOs (table 6.11)
  BlockResources spe_array;        // N SPEs (table 6.12)
  BlockResources pe_array;         // PEs (+ the AB1 Acc block, + array control) (table 6.14)
  BlockResources ppe;              // PPE + max block (table 6.14)
  BlockResources buffers;          // on-chip window buffers: none in the thesis' datapath
  BlockResources texture_unit;     // the board's texture unit; zero unless texture_on_board
  BlockResources total;            // table 6.15 "Total" (+ the texture unit when on the board)
  int multipliers_in_le = 0;       // multipliers the DSP budget pushed into LEs (all blocks)
  int texture_multipliers_in_le = 0;  // of them, the texture unit's
  TextureUnitTerms texture_terms;  // the texture unit's terms (zero unless on the board)
  int pes_per_array = 0;           // n (AB1) or (2p+1)−2α (Yang, AS1)
  // What our RTL stores where it differs (systemc_modules/corner_detector, matcher.h).
  struct {
    std::int64_t corner_line_fifos = 0;  // 2 lines × W × (8 + 61 + P) bits
    std::int64_t window_buffers = 0;     // 2 banks × (n² + (2p+1)²) × 8 bits per array
    std::int64_t total = 0;              // memory bits of the RTL's datapath
  } rtl_memory_bits;
};

// The EP1S25F672 (table 6.11 / 6.15, "Total available").
struct DeviceCapacity {
  const char* name;
  std::int64_t le, dsp, memory_bits;
};
constexpr DeviceCapacity kEp1s25{"EP1S25F672", 25660, 80, 1944576};

// Structural bits of the logic between eq. 6.3's full-width difference (F = 48 bits,
// table 6.1) and the p_bits-bit P register (docs/resources.md, "P format"):
//   Saturate  the overflow OR of the F − P upper bits and P all-ones multiplexers: F
//   Float     a priority encoder over the full width (an OR scan from the top, one LE per
//             bit, F; then each exponent bit j the OR of the one-hot lines whose shift has
//             bit j set, ⌈(k_j − 1)/3⌉ 4-input LUTs for k_j lines) and a log-shifter of E
//             stages, largest shift first, stage k a row of 2:1 multiplexers as wide as
//             the bits the smaller shifts still need, min(F, M + 2^k − 1)
// (E, M from p_float_fields). They take the corner detector's LE per structural bit.
struct PFormatLogic {
  int saturation_bits = 0;  // Saturate
  int encoder_bits = 0;     // Float: leading-one scan + exponent encoder
  int shifter_bits = 0;     // Float: log-shifter
  int total() const { return saturation_bits + encoder_bits + shifter_bits; }
};
PFormatLogic p_format_logic(int p_bits, PFormat format);

// Throws std::invalid_argument for inputs outside the modelled design (e.g. a search
// window smaller than the correlation window; with the texture unit on the board, its
// parameters refused by texture_unit_geometry or a configuration beyond its 64-bit
// datapath, !fits_64_bits).
ResourceEstimate estimate_resources(const ResourceInputs& in);

// DSP 9-bit elements of one Stratix multiplier of `bits`-wide operands (signed widths):
// 9×9 mode 1, 18×18 mode 2, 36×36 mode 8 (tiled by 36×36 beyond).
int dsp_elements_for_multiplier(int bits);

}  // namespace uwme
