#pragma once
// The post-processing element (thesis 6.2.5, fig. 6.9) as plain C++ register state,
// advanced one clock at a time by the matcher's clocked process. Fully pipelined: one
// candidate per clock in, one score per clock out, latency B + 3 clocks (B = b_SQRT):
//
//   stage 1       M1, M2 (constant n² and the three products of each variance and of the
//                 numerator) and the three subtracters:
//                   var_c = n²·sum2 − sum1²,  var_r = n²·sum4 − sum5²  (b_M1 bits)
//                   num   = n²·sum3 − sum1·sum5                      (b_M2 + 1, signed)
//   stage 2       M3: D = var_c·var_r (b_M3 ≤ 64 bits); zero-variance flag z = (D == 0)
//   stages 3…B+2  SQRT: Li's non-restoring root, ONE result bit per stage (bit B−1 first)
//   stage B+3     DIV: C = (num·2^20) / Q truncated toward zero (sign-magnitude restoring
//                 divider, b_DIV = B + 20 quotient bits); C = 0 when z
//
// The output register (score, z, candidate tag) feeds the max block.
#include <cstdint>
#include <vector>

#include "systemc_modules/matcher/li_sqrt_stage.h"
#include "systemc_modules/matcher/pe_array.h"

namespace uwme::rtl {

struct PpeTag {
  std::uint8_t u = 0, v = 0;
  bool first = false, last = false;  // first / last candidate of the point (scan order)
  PointContext ctx;
};

struct PpeOutput {
  bool valid = false;
  std::int32_t score = 0;  // C in [−2^20, 2^20]
  bool zero_variance = false;
  PpeTag tag;
};

// The DIV stage: (a·2^20) / d for a ≤ d, truncated. The hardware is a sign-magnitude
// restoring divider, one quotient bit per row of a combinational single-cycle array,
// remainder dropped (b_DIV = B + 20 rows). With a < 2^B·d every dividend bit passes
// through the array, so its quotient is floor(a·2^20 / d), which this computes
// (test_matcher_sqrt checks it against the row-by-row restoring division).
std::uint32_t ppe_divide(std::uint64_t a, std::uint32_t d);

class Ppe {
 public:
  // sqrt_stages = 0: B = b_SQRT(n) of table 6.6 (what table 6.13's T_PPE grows with);
  // 32: a fixed 64-bit root unit for every window.
  explicit Ppe(int corr_window, int sqrt_stages = 0);

  int sqrt_bits() const { return b_; }
  int latency_cycles() const { return b_ + 3; }

  // One rising edge: `in_valid`/`sums`/`tag` are the array's output register.
  void step(bool in_valid, const PeSums& sums, const PpeTag& tag);
  void reset();
  const PpeOutput& out() const { return out_; }
  int tokens() const { return tokens_; }  // candidates inside (not counting out())
  // Steps until out() holds the first candidate tagged `last` that is inside now (0: it
  // is in out() already), −1 if there is none. With no input it is 1 from the last SQRT
  // stage, B + 2 from stage 1; an input entering with the next step needs B + 3 =
  // latency_cycles().
  int steps_to_last_out() const;

 private:
  struct S1 {
    bool valid = false;
    std::uint64_t var_c = 0, var_r = 0;
    std::int64_t num = 0;
    PpeTag tag;
  };
  struct SqrtStage {
    bool valid = false;
    bool zero = false;
    LiSqrtToken t;
    std::int64_t num = 0;
    PpeTag tag;
  };

  int n_, b_;
  std::uint64_t n2_;
  std::uint64_t m1_limit_, m2_limit_;
  S1 s1_;
  SqrtStage s2_;                  // after M3: D in t.radicand
  // The SQRT pipeline registers as a ring: the register after the stage producing bit
  // B−1−s is sq_[(head_ + s) mod B], so a clock moves every token by moving head_. A
  // stage's result is seen by the next stage only, so the B stages (li_sqrt_stage, bit
  // B−1 first) are evaluated on a token as it leaves the last register: the same
  // arithmetic in the same order, without copying every token through every register.
  std::vector<SqrtStage> sq_;
  int head_ = 0;
  const SqrtStage& stage(int s) const {
    const int e = head_ + s;
    return sq_[static_cast<std::size_t>(e >= b_ ? e - b_ : e)];
  }
  PpeOutput out_;
  int tokens_ = 0;
};

}  // namespace uwme::rtl
