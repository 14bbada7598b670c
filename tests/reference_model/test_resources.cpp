// The resource model (reference_model/resources.h) against every row of thesis tables
// 6.11, 6.12, 6.14 and 6.15 and the figures of the text around them. The thesis numbers
// are typed in below from the tables (the independent source); each must be matched
// within 10 %. Plus structural checks (scaling with N, P, W, n, K, the DSP budget) that
// fail if a block's formula loses a term.
#include "reference_model/resources.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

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

}  // namespace
