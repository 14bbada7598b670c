#pragma once
// Stand-alone pipelined square-root unit (Li's non-restoring algorithm, thesis 6.2.5):
// `result_bits` stages (32 for a 64-bit radicand), each producing ONE result bit per
// clock, throughput one radicand per clock.
//
// Timing: the unit samples (in_valid_i, radicand_i) at rising edge E0 and runs the
// stage for result bit B-1 at that edge; the stage for bit 0 runs at edge E(B-1) and
// writes out_valid_o/root_o. A consumer clocked by the same clock sees the root at edge
// E(B): latency = B cycles, no register besides the B stage registers (the stage-B
// register drives the outputs). Idle: the method does no work while no token is inside.
#include <cstdint>
#include <vector>

#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/matcher/li_sqrt_stage.h"

namespace uwme::rtl {

struct LiSqrtParams {
  int result_bits = 32;  // B: radicands < 2^(2B), root of B bits
};

class LiSqrtUnit : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  sc_core::sc_in<bool> in_valid_i{"in_valid_i"};
  sc_core::sc_in<std::uint64_t> radicand_i{"radicand_i"};  // 2B bits
  sc_core::sc_out<bool> out_valid_o{"out_valid_o"};
  sc_core::sc_out<std::uint32_t> root_o{"root_o"};          // B bits

  UWME_SC_HAS_PROCESS(LiSqrtUnit);
  LiSqrtUnit(const sc_core::sc_module_name& name, const LiSqrtParams& params);

  int latency_cycles() const { return bits_; }
  void trace(sc_core::sc_trace_file* tf) const;

 private:
  void on_clock();

  int bits_;
  struct Stage {
    bool valid = false;
    LiSqrtToken token;
  };
  std::vector<Stage> stage_;  // stage_[s]: register after the stage producing bit B-1-s
  int tokens_ = 0;            // valid stage registers (idle when 0)
};

}  // namespace uwme::rtl
