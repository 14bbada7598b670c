// The resource model (reference_model/resources.h) against every row of thesis tables
// 6.11, 6.12, 6.14 and 6.15 and the figures of the text around them. The thesis numbers
// are typed in below from the tables (the independent source); each must be matched
// within 10 %. Plus structural checks (scaling with N, P, W, n, K, the DSP budget) that
// fail if a block's formula loses a term.
#include "reference_model/resources.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using uwme::ArrayKind;
using uwme::BlockResources;
using uwme::estimate_resources;
using uwme::ResourceEstimate;
using uwme::ResourceInputs;
using uwme::SpeMode;

// The thesis' design point (table 6.15): 420×288, N = 100, P = 34 bits, 15×15 / 29×29,
// Yang's array, one array, on the EP1S25 (80 DSP elements).
ResourceInputs thesis_point() { return ResourceInputs{}; }

ResourceInputs with_windows(int n) {
  ResourceInputs in = thesis_point();
  in.corr_window = n;
  in.search_window = 2 * n - 1;  // p = 2α, the pairs of tables 6.13/6.14
  return in;
}

double rel_error(double model, double thesis) { return thesis == 0 ? std::abs(model) : (model - thesis) / thesis; }

void expect_within_10(const char* what, double model, double thesis) {
  const double e = rel_error(model, thesis);
  std::printf("  %-34s model %8.0f  thesis %8.0f  %+6.1f %%\n", what, model, thesis, 100.0 * e);
  EXPECT_LE(std::abs(e), 0.10) << what << ": model " << model << ", thesis " << thesis;
}

TEST(Resources, Table611CornernessComputation) {
  const ResourceEstimate r = estimate_resources(thesis_point());
  expect_within_10("6.11 cornerness LE", r.corner_detector.le, 1658);
  expect_within_10("6.11 cornerness DSP", r.corner_detector.dsp, 22);
  expect_within_10("6.11 cornerness memory bits", r.corner_detector.memory_bits, 9352);
  // The device row of table 6.11.
  EXPECT_EQ(uwme::kEp1s25.le, 25660);
  EXPECT_EQ(uwme::kEp1s25.dsp, 80);
  EXPECT_EQ(uwme::kEp1s25.memory_bits, 1944576);
}

TEST(Resources, Table612SpeArrayVsPWidth) {
  const struct { int p_bits, le; } rows[] = {{48, 9700}, {45, 9100}, {34, 6900}, {30, 6100}};
  for (const auto& row : rows) {
    ResourceInputs in = thesis_point();
    in.p_bits = row.p_bits;
    const ResourceEstimate r = estimate_resources(in);
    char what[64];
    std::snprintf(what, sizeof what, "6.12 SPE LE, P = %d bits", row.p_bits);
    expect_within_10(what, r.spe_array.le, row.le);
    EXPECT_EQ(r.spe_array.dsp, 0);
    EXPECT_EQ(r.spe_array.memory_bits, 0);
  }
}

TEST(Resources, TextFiguresOfSection633) {
  // "sorting 200 corners requires approximately 18000 LEs" (at the 45 bits of table 6.12's
  // 9100-LE row, i.e. twice it); "reducing the number of bits from 48 to 34 saves ... about
  // 3000 LEs" (table 6.1 / 6.2 text).
  ResourceInputs in = thesis_point();
  in.n_points = 200;
  in.p_bits = 45;
  expect_within_10("text: 200 corners, 45 bits", estimate_resources(in).spe_array.le, 18000);
  ResourceInputs p48 = thesis_point(), p34 = thesis_point();
  p48.p_bits = 48;
  const ResourceEstimate a = estimate_resources(p48), b = estimate_resources(p34);
  expect_within_10("text: 48 -> 34 bits saves",
                   (a.spe_array.le + a.corner_detector.le) - (b.spe_array.le + b.corner_detector.le), 3000);
}

TEST(Resources, Table614PeArrayAndPpe) {
  const struct { int n, pe_le, pe_dsp, ppe_le, ppe_dsp; } rows[] = {
      {7, 1032, 21, 1735, 14}, {9, 1243, 27, 1896, 14}, {11, 1461, 33, 1947, 14},
      {13, 1815, 36, 2068, 14}, {15, 2454, 42, 2125, 14}};
  for (const auto& row : rows) {
    const ResourceEstimate r = estimate_resources(with_windows(row.n));
    char what[64];
    std::snprintf(what, sizeof what, "6.14 %dx%d PE LE", row.n, row.n);
    expect_within_10(what, r.pe_array.le, row.pe_le);
    std::snprintf(what, sizeof what, "6.14 %dx%d PE DSP", row.n, row.n);
    expect_within_10(what, r.pe_array.dsp, row.pe_dsp);
    std::snprintf(what, sizeof what, "6.14 %dx%d PPE LE", row.n, row.n);
    expect_within_10(what, r.ppe.le, row.ppe_le);
    std::snprintf(what, sizeof what, "6.14 %dx%d PPE DSP", row.n, row.n);
    expect_within_10(what, r.ppe.dsp, row.ppe_dsp);
  }
}

TEST(Resources, Table615ProposedDesign) {
  const ResourceEstimate r = estimate_resources(thesis_point());
  const struct { const char* stage; const BlockResources* b; int le, dsp, mem; } rows[] = {
      {"6.15 corner detection", &r.corner_detector, 1658, 22, 9352},
      {"6.15 array of SPE", &r.spe_array, 6900, 0, 0},
      {"6.15 array of PE", &r.pe_array, 2454, 42, 0},
      {"6.15 PPE", &r.ppe, 2125, 14, 0},
      {"6.15 total 100 points", &r.total, 13138, 78, 9352}};
  for (const auto& row : rows) {
    std::string w = std::string(row.stage) + " LE";
    expect_within_10(w.c_str(), row.b->le, row.le);
    w = std::string(row.stage) + " DSP";
    expect_within_10(w.c_str(), row.b->dsp, row.dsp);
    w = std::string(row.stage) + " memory bits";
    expect_within_10(w.c_str(), row.b->memory_bits, row.mem);
  }
  // The percentages of the device in the total row: 51.2 % LE, 0.48 % memory. (The row
  // also prints 87.5 % DSP, which is not 78/80 = 97.5 %: a slip in the thesis; the 78 is
  // the sum of the stage rows and is checked above.)
  EXPECT_NEAR(100.0 * r.total.le / uwme::kEp1s25.le, 51.2, 5.12);
  EXPECT_NEAR(100.0 * r.total.memory_bits / uwme::kEp1s25.memory_bits, 0.48, 0.048);
  // No window RAM in the thesis' datapath (table 6.15: 0 bits for the PE array).
  EXPECT_EQ(r.buffers.memory_bits, 0);
}

TEST(Resources, TotalIsTheSumOfTheBlocks) {
  for (int k : {1, 3}) {
    ResourceInputs in = thesis_point();
    in.arrays = k;
    in.array = k == 1 ? ArrayKind::AB1 : ArrayKind::AS1;
    const ResourceEstimate r = estimate_resources(in);
    EXPECT_EQ(r.total.le, r.corner_detector.le + r.spe_array.le + r.pe_array.le + r.ppe.le + r.buffers.le);
    EXPECT_EQ(r.total.dsp, r.corner_detector.dsp + r.spe_array.dsp + r.pe_array.dsp + r.ppe.dsp + r.buffers.dsp);
    EXPECT_EQ(r.total.memory_bits, r.corner_detector.memory_bits + r.buffers.memory_bits);
  }
}

TEST(Resources, DspModesOfTheStratixBlock) {
  // 8 9×9, 4 18×18 or 1 36×36 multipliers per DSP block of 8 elements.
  EXPECT_EQ(uwme::dsp_elements_for_multiplier(8), 1);
  EXPECT_EQ(uwme::dsp_elements_for_multiplier(9), 1);
  EXPECT_EQ(uwme::dsp_elements_for_multiplier(10), 2);
  EXPECT_EQ(uwme::dsp_elements_for_multiplier(18), 2);
  EXPECT_EQ(uwme::dsp_elements_for_multiplier(19), 8);
  EXPECT_EQ(uwme::dsp_elements_for_multiplier(36), 8);
  EXPECT_EQ(uwme::dsp_elements_for_multiplier(37), 32);
}

TEST(Resources, DspBudgetPushesWholePesIntoLogic) {
  // Unlimited: three 9×9 elements per PE; corner detector 3·2 + 2·8; PPE 3·2 + 8.
  ResourceInputs free = thesis_point();
  free.dsp_elements_available = 0;
  const ResourceEstimate u = estimate_resources(free);
  EXPECT_EQ(u.pe_array.dsp, 3 * 15);
  EXPECT_EQ(u.corner_detector.dsp, 22);
  EXPECT_EQ(u.ppe.dsp, 14);
  EXPECT_EQ(u.multipliers_in_le, 0);
  // On the EP1S25: 80 − 22 − 14 = 44 elements for 15 PEs of 3 → one PE in LEs.
  const ResourceEstimate d = estimate_resources(thesis_point());
  EXPECT_EQ(d.pe_array.dsp, 42);
  EXPECT_EQ(d.multipliers_in_le, 3);
  EXPECT_LE(d.total.dsp, 80);
  EXPECT_GT(d.pe_array.le, u.pe_array.le + 3 * 100);  // three 8×8 multipliers in logic
  EXPECT_EQ(d.ppe.le, u.ppe.le);
  // 13×13: 22 + 14 + 39 fits, nothing moves.
  EXPECT_EQ(estimate_resources(with_windows(13)).multipliers_in_le, 0);
}

TEST(Resources, SpeArrayScalesWithNAndP) {
  ResourceInputs in = thesis_point();
  std::int64_t prev = 0;
  for (int n : {1, 10, 100, 200, 1000}) {
    in.n_points = n;
    const std::int64_t le = estimate_resources(in).spe_array.le;
    EXPECT_EQ(le, n * (2 * 34 + 1));  // table 6.12: LE/N = 2P + 1 (9700/100 = 2·48 + 1)
    EXPECT_GT(le, prev);
    prev = le;
  }
  // Time-shared: (N+1)/2 elements of two registers, two comparators and a multiplexer.
  in.n_points = 100;
  in.spe_mode = SpeMode::TimeShared;
  EXPECT_EQ(estimate_resources(in).spe_array.le, 50 * (5 * 34 + 2));
  in.n_points = 101;
  EXPECT_EQ(estimate_resources(in).spe_array.le, 51 * (5 * 34 + 2));
}

TEST(Resources, CornerDetectorScalesWithWidthAndP) {
  ResourceInputs in = thesis_point();
  in.width = 210;
  const ResourceEstimate half = estimate_resources(in);
  EXPECT_EQ(half.corner_detector.memory_bits, 9352 / 2);  // line FIFOs ∝ W
  EXPECT_EQ(half.corner_detector.dsp, 22);                 // widths do not depend on W
  EXPECT_LT(half.corner_detector.le, 1658);                // shorter counters
  EXPECT_GT(half.corner_detector.le, 1600);
  in = thesis_point();
  in.p_bits = 48;
  EXPECT_GT(estimate_resources(in).corner_detector.le, 1658 + 14 * 10);  // window over P, NMS comparators
}

// corner.p_format = float (docs/resources.md, "P format"): the saturation's 48 structural
// bits give way to a priority encoder over the full width and a log-shifter, worked by
// hand for 34 bits (E = 5, M = 29, shifts 1..19): encoder 48 + the exponent bits' ORs of
// 10, 10, 8, 8, 4 one-hot lines (3 + 3 + 3 + 3 + 1 LUTs); shifter stages of 29, 30, 32,
// 36, 44 multiplexers.
TEST(Resources, FloatPFormatAddsTheEncoderAndShifterOnly) {
  const uwme::PFormatLogic sat = uwme::p_format_logic(34, uwme::PFormat::Saturate);
  EXPECT_EQ(sat.saturation_bits, 48);
  EXPECT_EQ(sat.total(), 48);
  const uwme::PFormatLogic flt = uwme::p_format_logic(34, uwme::PFormat::Float);
  EXPECT_EQ(flt.saturation_bits, 0);
  EXPECT_EQ(flt.encoder_bits, 48 + 13);
  EXPECT_EQ(flt.shifter_bits, 29 + 30 + 32 + 36 + 44);
  EXPECT_EQ(flt.total(), 232);
  // 24 bits (E = 5, M = 19, shifts 1..29): ORs of 15, 14, 14, 14, 14 lines; stages
  // 19, 20, 22, 26, 34.
  const uwme::PFormatLogic f24 = uwme::p_format_logic(24, uwme::PFormat::Float);
  EXPECT_EQ(f24.encoder_bits, 48 + 5 + 5 + 5 + 5 + 5);
  EXPECT_EQ(f24.shifter_bits, 19 + 20 + 22 + 26 + 34);
  // 48 bits: no shift, no shifter.
  EXPECT_EQ(uwme::p_format_logic(48, uwme::PFormat::Float).shifter_bits, 0);

  ResourceInputs in = thesis_point();
  const ResourceEstimate s34 = estimate_resources(in);
  in.p_format = uwme::PFormat::Float;
  const ResourceEstimate f34 = estimate_resources(in);
  // The detector's LE per structural bit: 1658 LEs for its 2080 bits (table 6.11).
  EXPECT_EQ(f34.corner_detector.le, std::llround(1658.0 * (2080 - 48 + 232) / 2080));
  EXPECT_EQ(f34.corner_detector.dsp, s34.corner_detector.dsp);
  EXPECT_EQ(f34.corner_detector.memory_bits, s34.corner_detector.memory_bits);
  EXPECT_EQ(f34.spe_array.le, s34.spe_array.le);  // the SPEs compare the same 34 bits
  EXPECT_EQ(f34.total.le - s34.total.le, f34.corner_detector.le - s34.corner_detector.le);
  EXPECT_EQ(f34.rtl_memory_bits.total, s34.rtl_memory_bits.total);
  // Far below what 48-bit P costs (table 6.12: 9700 − 6900 LEs in the SPE array alone).
  in = thesis_point();
  in.p_bits = 48;
  const ResourceEstimate s48 = estimate_resources(in);
  std::printf("  total LE: saturate-34 %lld, float-34 %lld, saturate-48 %lld\n", static_cast<long long>(s34.total.le),
              static_cast<long long>(f34.total.le), static_cast<long long>(s48.total.le));
  EXPECT_LT(f34.total.le - s34.total.le, (s48.total.le - s34.total.le) / 10);
  // Too narrow for an exponent and a mantissa: refused.
  in.p_bits = 6;
  in.p_format = uwme::PFormat::Float;
  EXPECT_THROW(estimate_resources(in), std::invalid_argument);
}

TEST(Resources, PeArraysAndWindows) {
  ResourceInputs in = thesis_point();
  in.dsp_elements_available = 0;
  std::int64_t prev_pe = 0, prev_ppe = 0;
  for (int n : {3, 5, 7, 9, 11, 13, 15}) {
    in.corr_window = n;
    in.search_window = 2 * n - 1;
    const ResourceEstimate r = estimate_resources(in);
    EXPECT_EQ(r.pes_per_array, n);
    EXPECT_EQ(r.pe_array.dsp, 3 * n);
    EXPECT_GT(r.pe_array.le, prev_pe);
    EXPECT_GT(r.ppe.le, prev_ppe);
    EXPECT_EQ(r.ppe.dsp, 14);
    prev_pe = r.pe_array.le;
    prev_ppe = r.ppe.le;
  }
  // A larger search window: Yang and AS1 get more PEs, AB1 does not (n PEs) but its Acc
  // block grows by two candidates' five accumulators (2·16 + 3·24 bits each for 15×15).
  in.corr_window = 15;
  in.search_window = 31;
  in.array = ArrayKind::Yang;
  EXPECT_EQ(estimate_resources(in).pes_per_array, 17);
  in.array = ArrayKind::AS1;
  EXPECT_EQ(estimate_resources(in).pes_per_array, 17);
  in.array = ArrayKind::AB1;
  const ResourceEstimate ab31 = estimate_resources(in);
  EXPECT_EQ(ab31.pes_per_array, 15);
  EXPECT_EQ(ab31.pe_array.dsp, 45);
  in.search_window = 29;
  const ResourceEstimate ab29 = estimate_resources(in);
  EXPECT_EQ(ab31.pe_array.le - ab29.pe_array.le, 2 * 2 * 16 + 2 * 3 * 24);
  // AS1 has no s1/s2 multiplexer: 8 LEs less per PE than Yang's (fig. 6.7 vs 6.6 b).
  in.array = ArrayKind::AS1;
  const std::int64_t as1 = estimate_resources(in).pe_array.le;
  in.array = ArrayKind::Yang;
  EXPECT_EQ(estimate_resources(in).pe_array.le - as1, 15 * 8);
  // K arrays: K PE arrays and K PPEs; corner detector and SPE array once.
  const ResourceEstimate one = estimate_resources(in);
  in.arrays = 3;
  const ResourceEstimate three = estimate_resources(in);
  EXPECT_EQ(three.pe_array.le, 3 * one.pe_array.le);
  EXPECT_EQ(three.ppe.le, 3 * one.ppe.le);
  EXPECT_EQ(three.pe_array.dsp, 3 * 45);
  EXPECT_EQ(three.corner_detector.le, one.corner_detector.le);
  EXPECT_EQ(three.spe_array.le, one.spe_array.le);
  // On the EP1S25, three arrays cannot have their PEs in DSP blocks: 80 − 22 − 3·14 = 16
  // elements, 5 PEs; the other 40 PEs' 120 multipliers go into LEs.
  in.dsp_elements_available = 80;
  const ResourceEstimate dev = estimate_resources(in);
  EXPECT_EQ(dev.pe_array.dsp, 15);
  EXPECT_EQ(dev.multipliers_in_le, 120);
  EXPECT_GT(dev.total.le, uwme::kEp1s25.le);
}

TEST(Resources, WhatOurRtlStores) {
  // WG1/WG2/WG3: two lines of W = 420 of 8 + (20 + 21 + 20) + 34 bits; window buffers:
  // two banks of 15² + 29² bytes.
  const ResourceEstimate r = estimate_resources(thesis_point());
  EXPECT_EQ(r.rtl_memory_bits.corner_line_fifos, 2 * 420 * (8 + 61 + 34));
  EXPECT_EQ(r.rtl_memory_bits.window_buffers, 2 * (225 + 841) * 8);
  EXPECT_EQ(r.rtl_memory_bits.total, 86520 + 17056);
  ResourceInputs in = thesis_point();
  in.arrays = 2;
  EXPECT_EQ(estimate_resources(in).rtl_memory_bits.window_buffers, 2 * 17056);
}

TEST(Resources, RejectsWhatIsNotTheDesign) {
  ResourceInputs in = thesis_point();
  in.corr_window = 14;
  EXPECT_THROW(estimate_resources(in), std::invalid_argument);
  in = thesis_point();
  in.corr_window = 15;
  in.search_window = 13;  // fewer than one candidate
  EXPECT_THROW(estimate_resources(in), std::invalid_argument);
  in = thesis_point();
  in.arrays = 0;
  EXPECT_THROW(estimate_resources(in), std::invalid_argument);
}


// ---- The board's texture unit (docs/resources.md "Texture unit (on the board)") -------
// Every expected value below is worked out by hand from the formulas of that section and
// the widths of docs/texture_unit.md, not copied from a run.

ResourceInputs with_texture() {
  ResourceInputs in = thesis_point();
  in.texture_on_board = true;  // L5S5, abs_mean, m = 25, s = 2, w = 7 (TextureUnitParams{})
  return in;
}

// The default's widths by hand: f_max = 64·255 = 16320 < 2^14 → f = 15 (signed);
// energy_max = 49·16320 = 799680, 2^19 < it < 2^20 → e = 20; n = 13² = 169;
// Σ: 169·799680 = 135145920, 2^27 < it < 2^28 → 28; Q: 169·799680² = 108073489305600,
// 2^46 < it < 2^47 → 47; V: 169²·799680² = 18264419692646400, 2^54 < it < 2^55 → 55;
// B = ⌈55/2⌉ = 28.
constexpr int kF = 15, kE = 20, kSum = 28, kQ = 47, kV = 55, kB = 28, kN = 169;

TEST(ResourcesTextureUnit, OffByDefaultTheOldFiguresExactly) {
  // docs/resources.md's tables, typed in: without the unit nothing moves.
  struct Row { ResourceInputs in; std::int64_t le, dsp, mem; int in_le; };
  std::vector<Row> rows;
  rows.push_back({thesis_point(), 13156, 78, 9352, 3});
  ResourceInputs free = thesis_point();
  free.dsp_elements_available = 0;
  rows.push_back({free, 12734, 81, 9352, 0});
  ResourceInputs ab1 = thesis_point();
  ab1.array = ArrayKind::AB1;
  rows.push_back({ab1, 14341, 78, 9352, 3});
  ResourceInputs n200 = thesis_point();
  n200.n_points = 200;
  rows.push_back({n200, 20056, 78, 9352, 3});
  ResourceInputs two = thesis_point();
  two.arrays = 2;
  rows.push_back({two, 25358, 80, 9352, 60});
  rows.push_back({with_windows(7), 11324, 57, 9352, 0});
  for (Row& row : rows) {
    EXPECT_FALSE(row.in.texture_on_board);  // the default
    row.in.texture.statistic = uwme::TextureStatistic::StdDev;  // its parameters do not matter when off
    row.in.texture.neighbourhood = 101;
    row.in.texture.subsample = 1;  // would not even fit the 64-bit datapath
    const ResourceEstimate r = estimate_resources(row.in);
    EXPECT_EQ(r.total.le, row.le);
    EXPECT_EQ(r.total.dsp, row.dsp);
    EXPECT_EQ(r.total.memory_bits, row.mem);
    EXPECT_EQ(r.multipliers_in_le, row.in_le);
    EXPECT_EQ(r.texture_unit.le, 0);
    EXPECT_EQ(r.texture_unit.dsp, 0);
    EXPECT_EQ(r.texture_unit.memory_bits, 0);
    EXPECT_EQ(r.texture_multipliers_in_le, 0);
    EXPECT_EQ(r.texture_terms.multipliers, 0);
  }
}

TEST(ResourcesTextureUnit, DefaultTermsByHand) {
  const ResourceEstimate r = estimate_resources(with_texture());
  const uwme::TextureUnitTerms& t = r.texture_terms;
  // Window filter: 5 rows × 5 pixels × 8; L5S5's |c| popcounts: rows ±1 0 2 0 ±1 (3
  // terms), 4 0 8 0 4 (3), 6 0 12 0 6 (2+1+2), twice each outer pair → T = 18, 17 adders
  // of 15; |F| 15; running sums: c_s = bits(7·16320 = 114240) = 17.
  const double filter = 5 * 5 * 8 + 17 * kF + kF + (2 * 17 + 7 * 17 + 3 * kE);
  EXPECT_DOUBLE_EQ(t.window_filter_bits, filter);
  EXPECT_DOUBLE_EQ(filter, 683);
  // Accumulators: e + 2Σ + 3Q + 2·(2·2Σ) + 2Σ.
  EXPECT_DOUBLE_EQ(t.accumulator_bits, kE + 2 * kSum + 3 * kQ + 2 * (2 * 2 * kSum) + 2 * kSum);
  // Arithmetic: 169 = 10101001b (popcount 4) → 3 adders of V per constant product, three
  // of them; num/Da/Db; two roots 5B + 4 + bits(28) = 5; divisor 2·2B; divider
  // V + 2(2B+1) + 36 + bits(18) = 5; threshold 335 + 11·bits(100) = 7.
  const double arithmetic = 3 * 3 * kV + (3 * kV + 1) + 2 * (5 * kB + 4 + 5) + 2 * (2 * kB) +
                            (kV + 2 * (2 * kB + 1) + 36 + 5) + (335 + 11 * 7);
  EXPECT_DOUBLE_EQ(t.arithmetic_bits, arithmetic);
  EXPECT_DOUBLE_EQ(arithmetic, 1693);
  // Control: bits(35) = 6, bits(420) = 9, bits(288) = 9, bits(105·288 = 30240) = 15,
  // bits(31) = 5, bits(13) = 4, bits(2) = 2, bits(100) = 7, bits(169) = 8.
  EXPECT_DOUBLE_EQ(t.control_bits, 2 * 6 + 5 * (9 + 1) + 5 * (9 + 1) + 15 + 2 * 5 + 2 * 4 + 2 + 2 * 7 + 8);
  EXPECT_EQ(t.multipliers, 4);
  EXPECT_EQ(t.multiplier_bits, kSum);
  // Memory: 2·35²·8; 7·31·14 + 31·17; 169·20; 100·18; 100·3.
  EXPECT_EQ(t.patch_buffers, 2 * 35 * 35 * 8);
  EXPECT_EQ(t.line_storage, 7 * 31 * 14 + 31 * 17);
  EXPECT_EQ(t.energy_vector, kN * kE);
  EXPECT_EQ(t.similarities, 100 * 18);
  EXPECT_EQ(t.result_flags, 100 * 3);
  // The board around it: the predicted centres, (bits(420)+1) + (bits(288)+1) = 20 bits
  // per point (saturated to [−1, W] × [−1, H]); the texture-word RAM, 18 + 3 per pair.
  EXPECT_EQ(t.predicted_centres, 100 * 20);
  EXPECT_EQ(t.decision_words, 100 * 21);
  EXPECT_EQ(r.texture_unit.memory_bits, 19600 + 3565 + 3380 + 1800 + 300 + 2000 + 2100);
  // LEs: s_cd = 1658 / 2080 (S_cd at 420×288, P = 34: docs/resources.md); at the design
  // point 80 − 78 = 2 DSP elements are left, each multiplier needs 8 (36×36 mode): all four
  // in LEs, 2.2·(20·20 + 20·20 + 28·20 + 28·20).
  const double logic = 1658.0 / 2080.0 * 683 + 497 + 0.655 * 1693 + 169;
  const double le = logic + 2.2 * (2 * kE * kE + 2 * kSum * kE);
  std::printf("  texture unit: %.1f LE (logic %.1f), 0 DSP, 32745 bits\n", le, logic);
  EXPECT_EQ(r.texture_unit.le, std::llround(le));
  EXPECT_EQ(r.texture_unit.le, 6543);
  EXPECT_EQ(r.texture_unit.dsp, 0);
  EXPECT_EQ(r.texture_multipliers_in_le, 4);
  EXPECT_EQ(r.multipliers_in_le, 3 + 4);
  // The thesis' blocks keep their fit; the totals add the unit; the EP1S25 holds it.
  EXPECT_EQ(r.pe_array.le, 2452);
  EXPECT_EQ(r.pe_array.dsp, 42);
  EXPECT_EQ(r.total.le, 13156 + 6543);
  EXPECT_EQ(r.total.dsp, 78);
  EXPECT_EQ(r.total.memory_bits, 9352 + 32745);
  EXPECT_LE(r.total.le, uwme::kEp1s25.le);
  EXPECT_EQ(r.total.le, r.corner_detector.le + r.spe_array.le + r.pe_array.le + r.ppe.le + r.buffers.le +
                            r.texture_unit.le);
}

TEST(ResourcesTextureUnit, DspBudget) {
  // Unlimited: the four multipliers in DSP, 8 elements each; the PE array back to 45.
  ResourceInputs in = with_texture();
  in.dsp_elements_available = 0;
  const ResourceEstimate u = estimate_resources(in);
  EXPECT_EQ(u.texture_unit.dsp, 4 * 8);
  EXPECT_EQ(u.texture_multipliers_in_le, 0);
  EXPECT_EQ(u.texture_unit.le, std::llround(1658.0 / 2080.0 * 683 + 497 + 0.655 * 1693 + 169));  // 2319
  EXPECT_EQ(u.total.dsp, 22 + 14 + 45 + 32);
  // 7×7 / 13×13: 80 − 22 − 14 − 21 = 23 left: x² and a·b (8 each) in DSP, 16; the two
  // 28×20 ones in LEs.
  in = with_windows(7);
  in.texture_on_board = true;
  const ResourceEstimate s = estimate_resources(in);
  EXPECT_EQ(s.texture_unit.dsp, 16);
  EXPECT_EQ(s.texture_multipliers_in_le, 2);
  EXPECT_EQ(s.texture_unit.le, std::llround(1658.0 / 2080.0 * 683 + 497 + 0.655 * 1693 + 169 + 2.2 * 2 * kSum * kE));
  EXPECT_EQ(s.total.dsp, 57 + 16);
}

TEST(ResourcesTextureUnit, TermsMoveWithTheirInputs) {
  const ResourceEstimate base = estimate_resources(with_texture());
  // N: per pair 21 bits of the unit's results, 20 of the predicted centre, 21 of the
  // board's texture word; b_N = bits(N) enters control (2) and threshold (11).
  ResourceInputs in = with_texture();
  in.n_points = 200;  // bits(200) = 8, one more than bits(100)
  const ResourceEstimate n200 = estimate_resources(in);
  EXPECT_EQ(n200.texture_unit.memory_bits - base.texture_unit.memory_bits, 100 * ((18 + 3) + 20 + 21));
  EXPECT_DOUBLE_EQ(n200.texture_terms.control_bits - base.texture_terms.control_bits, 2);
  EXPECT_DOUBLE_EQ(n200.texture_terms.arithmetic_bits - base.texture_terms.arithmetic_bits, 11);
  // W: the control (bits(640) = 10: five coordinate widths; ⌈640/4⌉·288 = 46080: 16) and
  // one bit more of every predicted centre's x.
  in = with_texture();
  in.width = 640;
  const ResourceEstimate w640 = estimate_resources(in);
  EXPECT_DOUBLE_EQ(w640.texture_terms.control_bits - base.texture_terms.control_bits, 5 + 1);
  EXPECT_EQ(w640.texture_unit.memory_bits, base.texture_unit.memory_bits + 100);
  // std_dev: two more multipliers (F²: 15 bits, 2 elements; (ΣF)²: 21 bits, 8), two running
  // sums, the radicand's arithmetic; its line storage: 7·31·15 + 31·18 (ΣF) and
  // 7·31·bits(16320² = 266342400) = 28 + 31·bits(7·266342400) = 31 (ΣF²).
  in = with_texture();
  in.texture.statistic = uwme::TextureStatistic::StdDev;
  in.dsp_elements_available = 0;
  const ResourceEstimate sd = estimate_resources(in);
  EXPECT_EQ(sd.texture_terms.multipliers, 6);
  EXPECT_EQ(sd.texture_unit.dsp, 32 + 2 + 8);
  EXPECT_EQ(sd.texture_terms.line_storage, 7 * 31 * 15 + 31 * 18 + 7 * 31 * 28 + 31 * 31);
  EXPECT_GT(sd.texture_terms.window_filter_bits, base.texture_terms.window_filter_bits);
  EXPECT_GT(sd.texture_terms.arithmetic_bits, base.texture_terms.arithmetic_bits);
  // A mask with zero rows: E3E3 is one row of 1 0 −2 0 1 (T = 3: 2 adders of f = 11).
  in = with_texture();
  in.texture.mask = uwme::LawsMask::E3E3;
  const ResourceEstimate e3 = estimate_resources(in);
  // f_max = 1020 → 11; c_s = bits(7140) = 13; e = bits(49980) = 16.
  EXPECT_DOUBLE_EQ(e3.texture_terms.window_filter_bits, 1 * 5 * 8 + 2 * 11 + 11 + (2 * 13 + 7 * 13 + 3 * 16));
}

TEST(ResourcesTextureUnit, RefusesWhatCannotGoOnTheBoard) {
  // m = 75, s = 1: n = 75² = 5625, 5625·799680 ≥ 2^32 → 65 variance bits.
  ResourceInputs in = with_texture();
  in.texture.neighbourhood = 75;
  in.texture.subsample = 1;
  EXPECT_THROW(estimate_resources(in), std::invalid_argument);
  in.texture.neighbourhood = 73;  // 5329·799680 < 2^32: fits
  EXPECT_NO_THROW(estimate_resources(in));
  in = with_texture();
  in.texture.energy_window = 8;  // even
  EXPECT_THROW(estimate_resources(in), std::invalid_argument);
}

// ---- docs/texture_unit.md against the model ------------------------------------------

std::string read_page(const std::string& rel) {
  std::ifstream f(std::string(UWME_SOURCE_DIR) + "/" + rel);
  EXPECT_TRUE(f.good()) << rel;
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string c;
  std::getline(ss, c, '|');  // before the first bar
  while (std::getline(ss, c, '|')) {
    const auto b = c.find_first_not_of(' '), e = c.find_last_not_of(' ');
    out.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
  }
  if (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

TEST(TextureUnitDoc, WidthsTableMatchesTheGeometry) {
  const std::string page = read_page("docs/texture_unit.md");
  std::stringstream ss(page);
  std::string line;
  std::vector<std::string> header;
  int rows = 0;
  bool in_table = false;
  const std::map<std::string, uwme::LawsMask> masks = {{"L3L3", uwme::LawsMask::L3L3}, {"E3E3", uwme::LawsMask::E3E3},
                                                       {"L5S5", uwme::LawsMask::L5S5}, {"E5S5", uwme::LawsMask::E5S5},
                                                       {"E5L5", uwme::LawsMask::E5L5}};
  const std::map<std::string, uwme::TextureStatistic> stats = {{"abs_mean", uwme::TextureStatistic::AbsMean},
                                                               {"std_dev", uwme::TextureStatistic::StdDev},
                                                               {"pos_mean", uwme::TextureStatistic::PosMean},
                                                               {"neg_mean", uwme::TextureStatistic::NegMean}};
  while (std::getline(ss, line)) {
    if (line.rfind("| configuration |", 0) == 0) {
      header = cells(line);
      in_table = true;
      continue;
    }
    if (!in_table) continue;
    if (line.rfind("|---", 0) == 0) continue;
    if (line.rfind("|", 0) != 0) break;
    const std::vector<std::string> c = cells(line);
    ASSERT_EQ(c.size(), header.size()) << line;
    std::stringstream cfg(c[0]);
    std::string mask, stat, m, s, w;
    cfg >> mask >> stat >> m >> s >> w;
    uwme::TextureUnitParams p;
    ASSERT_TRUE(masks.count(mask) && stats.count(stat)) << line;
    p.mask = masks.at(mask);
    p.statistic = stats.at(stat);
    p.neighbourhood = std::stoi(m.substr(2));
    p.subsample = std::stoi(s.substr(2));
    p.energy_window = std::stoi(w.substr(2));
    const uwme::TextureUnitGeometry g = uwme::texture_unit_geometry(p);
    const std::map<std::string, std::string> expected = {
        {"γ", std::to_string(uwme::texture_kernel_gain(p.mask))},
        {"n", std::to_string(g.samples)},
        {"f_max", std::to_string(g.f_max)},
        {"f_bits", std::to_string(g.f_bits)},
        {"energy_max", std::to_string(g.energy_max)},
        {"energy_bits", std::to_string(g.energy_bits)},
        {"sum_bits", std::to_string(g.sum_bits)},
        {"square_sum_bits", std::to_string(g.square_sum_bits)},
        {"variance_bits", std::to_string(g.variance_bits)},
        {"root_bits", std::to_string(g.root_bits)},
        {"fits_64_bits", g.fits_64_bits ? "yes" : "no"}};
    for (std::size_t i = 1; i < header.size(); ++i) {
      ASSERT_TRUE(expected.count(header[i])) << "unknown column " << header[i];
      EXPECT_EQ(c[i], expected.at(header[i])) << c[0] << ": " << header[i];
    }
    ++rows;
  }
  EXPECT_GE(rows, 5) << "docs/texture_unit.md: no configurations table";
}

TEST(TextureUnitDoc, FiguresMatchTheModel) {
  std::string page = read_page("docs/texture_unit.md");
  for (char& ch : page)
    if (ch == '\n') ch = ' ';
  const uwme::TextureUnitGeometry g = uwme::texture_unit_geometry(uwme::TextureUnitParams{});
  const ResourceEstimate r = estimate_resources(with_texture());
  ResourceInputs free = with_texture();
  free.dsp_elements_available = 0;
  const ResourceEstimate u = estimate_resources(free);
  const std::vector<std::string> figures = {
      "**n = 169**",
      std::to_string(uwme::texture_patch_cycles(g)) + " clocks",
      std::to_string(uwme::texture_pair_cycles(g)) + " clocks",
      std::to_string(uwme::texture_frame_cycles(g, 100, 100)) + " clocks",
      "| " + std::to_string(r.texture_unit.le) + " LEs | " + std::to_string(r.texture_unit.dsp) + " | " +
          std::to_string(r.texture_unit.memory_bits) + " bits |",
      "| " + std::to_string(u.texture_unit.le) + " LEs | " + std::to_string(u.texture_unit.dsp) + " |",
      "| " + std::to_string(r.total.le) + " LEs",
      std::to_string(r.total.memory_bits) + " bits",
      "**" + std::to_string(g.f_bits) + " bits**",
      "**" + std::to_string(g.energy_bits) + " bits**",
      "**" + std::to_string(g.sum_bits) + " bits**",
      "**" + std::to_string(g.square_sum_bits) + " bits**",
      "**" + std::to_string(g.variance_bits) + " bits**",
      "**" + std::to_string(g.root_bits) + " bits**",
  };
  for (const std::string& f : figures) EXPECT_NE(page.find(f), std::string::npos) << "docs/texture_unit.md lacks '" << f << "'";
}

}  // namespace
