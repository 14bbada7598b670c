#pragma once
// Timing closure: the maximum clock of each clocked block of the accelerator on the
// thesis' device (Stratix EP1S25F672), and whether the configured clocks stay below it.
// Calibrated on the two figures of thesis §6.3.3: the corner detector's computations
// "can be clocked" up to 87.07 MHz (P = 34 bits), the PE array and PPE at most
// 19.47 MHz (15×15 correlation / 29×29 search window). docs/resources.md, "Timing
// closure": the derivation, the assumptions and the table.
//
// Model: a block's critical path is its longest single-cycle path, measured in carry-
// chain cells (one LE of an adder, subtracter or comparator bit); its delay is
// proportional to that length, with one constant per block fitted so that the thesis'
// figure is reproduced exactly at the thesis' design point.
//   - corner detector (video.pixel_clock_mhz): the Compute-P stage (eq. 6.4, one cycle,
//     eq. 6.13), whose widest operator is the (a−λ)(c−λ) − b² difference of
//     2·b_sum + 1 = 49 bits (table 6.1); the P-bit operators after it (saturation, NMS
//     and SPE comparators) are at most 48 bits, so the limit is the same for every P.
//   - matcher (match.clock_mhz): the PPE's divider, done "in one cycle" (§6.3.3): 21
//     quotient bits (kScoreFractionBits + 1), each a (b_SQRT + 1)-bit subtracter whose
//     carry selects the next row's operand, 21·(b_SQRT + 1) cells; it grows with the
//     correlation window (eq. 6.10, table 6.6). The other single-cycle operators (the
//     PEs' b_macc-bit multiply-accumulators, the PPE's subtracters, one root stage of
//     b_SQRT + 2 bits) are all shorter.
//   - match.arrays: each array has its own PPE, so K arrays have the same critical path
//     (assumption: the pixel streams broadcast to the arrays are registered at each
//     array, and no derating for fan-out or a fuller device is applied).
//   - texture unit (memory.clock_mhz; only when ResourceInputs::texture_on_board): its
//     longest single-cycle operator from TextureUnitGeometry — the divider's row, a
//     (2·root_bits + 1)-bit subtracter whose borrow selects the remainder (one quotient
//     bit per clock), 57 cells at the default — or a wider accumulator/subtracter of
//     another configuration; scaled with the matcher's constant (the same kind of path,
//     a divider row with no multiplier in the cycle: the multipliers' outputs are
//     registered in the DSP blocks).
// The SDRAM controller itself (memory.clock_mhz) and the PCI interface (pci.clock_mhz)
// are not checked: the thesis gives no maximum clock for them.

#include "reference_model/resources.h"

namespace uwme {

// Thesis §6.3.3, synthesised for the EP1S25F672.
constexpr double kThesisCornerDetectorMaxMhz = 87.07;  // at P = 34 bits
constexpr double kThesisMatcherMaxMhz = 19.47;         // at 15×15 / 29×29

struct BlockClockLimit {
  double max_mhz = 0;
  int path_cells = 0;          // the critical path's length in carry-chain cells
  const char* critical_path = "";  // which operator it is
};

struct ClockLimits {
  BlockClockLimit corner_detector;  // clocked at video.pixel_clock_mhz
  BlockClockLimit matcher;          // PE array(s) and PPE(s), clocked at match.clock_mhz
  bool texture_on_board = false;    // ResourceInputs::texture_on_board
  BlockClockLimit texture_unit;     // clocked at memory.clock_mhz; zero unless on the board
};

// Throws std::invalid_argument for inputs outside the modelled design (the same ones
// estimate_resources refuses, the texture unit's among them when it is on the board).
ClockLimits clock_limits(const ResourceInputs& in);

// The configured clocks of the checked blocks.
struct ConfiguredClocks {
  double pixel_clock_mhz = 8;   // video.pixel_clock_mhz
  double match_clock_mhz = 15;  // match.clock_mhz
  double memory_clock_mhz = 133.333333;  // memory.clock_mhz (the texture unit's clock)
};

struct BlockClosure {
  double clock_mhz = 0, max_mhz = 0;
  bool met = false;  // clock_mhz <= max_mhz
};

struct TimingClosure {
  BlockClosure corner_detector, matcher;
  bool texture_checked = false;  // the texture unit is on the board (limits.texture_on_board)
  BlockClosure texture_unit;     // checked only then
  bool met = false;  // every checked block met
};

TimingClosure check_timing_closure(const ClockLimits& limits, const ConfiguredClocks& clocks);

}  // namespace uwme
