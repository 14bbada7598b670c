#pragma once
// Board controller, matcher (fc) domain (board_controller.h): collects the matcher's
// results of a frame; kept pairs go into the pair RAM as 3-word PCI records
// (board_protocol/pair_record.h). After the last point's result (the address generator
// marks the last start) the pair count is written and the match toggle flips to the
// memory domain.
#include <cstdint>

#include <systemc>

#include "systemc_modules/board_controller/cdc.h"
#include "systemc_modules/board_controller/frame_monitor.h"
#include "systemc_modules/board_protocol/pair_record.h"
#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"

namespace uwme::rtl {

using PairRam = DualClockRam<PairRecord>;  // written in the fc domain, read by the PCI domain

class BoardMatcherSide : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> fclk_i{"fclk_i"};
  sc_core::sc_in<bool> ag_start_i{"ag_start_i"};            // observed: a point starts
  sc_core::sc_in<bool> ag_frame_done_i{"ag_frame_done_i"};  // observed: with the last start
  sc_core::sc_in<bool> result_valid_i{"result_valid_i"};
  sc_core::sc_out<bool> result_ready_o{"result_ready_o"};
  sc_core::sc_in<std::uint16_t> result_cx_i{"result_cx_i"}, result_cy_i{"result_cy_i"};
  sc_core::sc_in<std::uint16_t> result_rx_i{"result_rx_i"}, result_ry_i{"result_ry_i"};
  sc_core::sc_in<std::int32_t> result_score_i{"result_score_i"};
  sc_core::sc_in<bool> result_kept_i{"result_kept_i"};
  // To the memory domain: the frame's pairs are in the pair RAM.
  sc_core::sc_out<bool> match_toggle_o{"match_toggle_o"};
  sc_core::sc_out<std::uint32_t> match_pairs_o{"match_pairs_o"};  // quasi-static, with the toggle

  UWME_SC_HAS_PROCESS(BoardMatcherSide);
  BoardMatcherSide(const sc_core::sc_module_name& name, PairRam& pair_ram, FrameMonitorLog& log);

 private:
  static double now_us() { return sc_core::sc_time_stamp().to_seconds() * 1e6; }
  void start_of_simulation() override;
  void on_fc();

  PairRam& pair_ram_;
  FrameMonitorLog& log_;
  sc_core::sc_event_or_list wake_;
  ClockDemand demand_;
  bool wake_only_ = false;
  std::uint32_t starts_ = 0, results_ = 0, pairs_ = 0;
  bool last_seen_ = false;
};

}  // namespace uwme::rtl
