#pragma once
// Board controller, pixel domain (board_controller.h): at the end of each field the
// corner detector reads its N corners out; they are written into the corner-list RAM
// (two banks, frame k mod 2) and handed to the memory domain: the list registers (bank,
// frame, count, status) are written, then the list toggle flips. A bank is free again
// when the memory domain has counted it released (Gray-coded count). A list that finds
// both banks in use is lost (its frame is dropped); a broken field (the detector's
// status word instead of a list) uses no bank; a late status word (an extra line after
// the list was out) goes to the PCI domain with the retract toggle.
#include <cstdint>

#include <systemc>

#include "systemc_modules/board_controller/cdc.h"
#include "systemc_modules/board_controller/frame_monitor.h"
#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"

namespace uwme::rtl {

using CornerListRam = DualClockRam<std::uint32_t>;  // bank b, entry i at b·max_points + i; bit 31: last

class BoardPixelSide : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> pclk_i{"pclk_i"};
  sc_core::sc_in<bool> vsync_i{"vsync_i"};    // selected field's vsync (schedule monitor)
  sc_core::sc_in<bool> active_i{"active_i"};  // selected field's active video (corner-cycle monitor)
  sc_core::sc_in<bool> corner_valid_i{"corner_valid_i"};
  sc_core::sc_in<std::uint32_t> corner_addr_i{"corner_addr_i"};
  sc_core::sc_in<bool> corner_last_i{"corner_last_i"};
  sc_core::sc_in<bool> field_done_i{"field_done_i"};
  sc_core::sc_in<std::uint32_t> corner_count_i{"corner_count_i"};
  // To the memory domain: the list toggle and the quasi-static list registers.
  sc_core::sc_out<bool> list_toggle_o{"list_toggle_o"};
  sc_core::sc_out<bool> list_bank_o{"list_bank_o"};
  sc_core::sc_out<std::uint32_t> list_frame_o{"list_frame_o"}, list_count_o{"list_count_o"};
  sc_core::sc_out<bool> list_lost_o{"list_lost_o"};
  sc_core::sc_out<std::uint32_t> list_status_o{"list_status_o"};  // broken-field status word, 0: a list
  sc_core::sc_in<std::uint32_t> list_released_gray_i{"list_released_gray_i"};  // banks freed (Gray)
  // To the PCI domain: a late broken-field status word, for the frame before.
  sc_core::sc_out<bool> retract_toggle_o{"retract_toggle_o"};
  sc_core::sc_out<std::uint32_t> retract_frame_o{"retract_frame_o"}, retract_status_o{"retract_status_o"};

  UWME_SC_HAS_PROCESS(BoardPixelSide);
  BoardPixelSide(const sc_core::sc_module_name& name, int max_points, CornerListRam& list_ram, FrameMonitorLog& log);

 private:
  static double now_us() { return sc_core::sc_time_stamp().to_seconds() * 1e6; }
  void start_of_simulation() override;
  void on_pixel();
  void store_entry();
  void close_list();

  const std::uint32_t max_points_;
  CornerListRam& list_ram_;
  FrameMonitorLog& log_;
  sc_core::sc_event_or_list wake_;  // built once (next_trigger(a | b) allocates a list per sleep)
  ClockDemand demand_;              // on while awake (docs/clocks.md)
  bool wake_only_ = false;

  int list_bank_ = 0;
  std::uint32_t list_fill_ = 0;
  std::uint32_t fields_ = 0;             // image fields seen (frame index of the next one)
  std::uint32_t lists_written_ = 0;      // lists stored in a bank
  Synchroniser<std::uint32_t> released_sync_;
  bool list_open_ = false, list_lost_ = false;
  double vsync_us_ = 0, last_pixel_us_ = 0, pclk_period_us_ = 0;
  bool active_seen_ = false;
};

}  // namespace uwme::rtl
