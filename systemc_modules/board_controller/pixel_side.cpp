// Board controller, pixel domain: see pixel_side.h.
#include "systemc_modules/board_controller/pixel_side.h"

#include <cmath>

#include "systemc_modules/board_protocol/board_protocol.h"
#include "systemc_modules/corner_detector/corner_detector.h"

namespace uwme::rtl {

BoardPixelSide::BoardPixelSide(const sc_core::sc_module_name& name, int max_points, CornerListRam& list_ram,
                               FrameMonitorLog& log)
    : sc_core::sc_module(name), max_points_(static_cast<std::uint32_t>(max_points)), list_ram_(list_ram), log_(log) {
  SC_METHOD(on_pixel);
  sensitive << pclk_i.pos();
  dont_initialize();
}

void BoardPixelSide::start_of_simulation() {
  pclk_period_us_ = clock_period(pclk_i).to_seconds() * 1e6;  // the monitors' cycle counts
  demand_.attach(pclk_i);
  for (const sc_core::sc_event* e : {&vsync_i.value_changed_event(), &corner_valid_i.value_changed_event(),
                                     &field_done_i.value_changed_event(), &active_i.value_changed_event(),
                                     &list_released_gray_i.value_changed_event()})
    wake_ |= *e;
}

void BoardPixelSide::on_pixel() {
  if (wake_only_) {  // woken by an input change: clocked again from the next edge
    demand_.set(true);
    wake_only_ = false;
    return;
  }
  const bool vs = vsync_i.read(), valid = corner_valid_i.read();
  // A late status word is for the field whose list has gone: no list of its own.
  const bool late = field_done_i.read() && field_late(corner_count_i.read());
  const bool done = field_done_i.read() && !late;
  if (late) {
    retract_frame_o.write(fields_ - 1);
    retract_status_o.write(corner_count_i.read());
    retract_toggle_o.write(!retract_toggle_o.read());
  }
  const bool active = active_i.read();
  if (vs) vsync_us_ = now_us();
  // Woken by active video falling: the previous edge took the last pixel of the line.
  if (active_seen_ && !active) last_pixel_us_ = now_us() - pclk_period_us_;
  active_seen_ = active;
  released_sync_.clock(list_released_gray_i.read());
  // A bank is free when the memory side has released the list it held: a list that
  // would overwrite one still waiting to be matched is lost (the frame is dropped).
  const std::uint32_t in_use = lists_written_ - from_gray(released_sync_.value());
  if ((valid || done) && !list_open_) {
    list_open_ = true;
    list_lost_ = in_use >= static_cast<std::uint32_t>(board::kCornerListBanks);
  }
  if (valid && !list_lost_) store_entry();
  if (done) close_list();
  // Pulses and level changes wake the process (and the next edge samples them); only a
  // run of corner entries, one per clock, keeps it clocked.
  if (!valid && released_sync_.settled(list_released_gray_i.read())) {
    wake_only_ = true;
    demand_.set(false);
    next_trigger(wake_);
  }
}

void BoardPixelSide::store_entry() {
  if (list_fill_ < max_points_)
    list_ram_.write(static_cast<std::size_t>(list_bank_) * max_points_ + list_fill_++,
                    corner_addr_i.read() | (corner_last_i.read() ? 0x80000000u : 0u));
  else
    SC_REPORT_ERROR("uwme/rtl/board", "corner list longer than the corner-list RAM (board max_points)");
}

void BoardPixelSide::close_list() {
  // A broken field (the detector's timing checks) comes as a status word, no list.
  const std::uint32_t count = corner_count_i.read();
  const std::uint32_t status = field_broken(count) ? count : 0;
  const bool lost = list_lost_ || status != 0;
  list_open_ = false;
  list_status_o.write(status);
  list_lost_o.write(lost);
  list_bank_o.write(list_bank_ != 0);
  list_count_o.write(status != 0 ? 0 : count);
  const std::uint32_t frame = fields_++;
  list_frame_o.write(frame);
  FrameMonitor& mon = log_.frames[static_cast<int>(frame)];
  mon.frame = static_cast<int>(frame);
  mon.corners = status != 0 ? 0 : count;
  mon.corner_latency = log_.latency_probe ? log_.latency_probe() : 0;
  if (mon.corner_latency != 0) log_.corner_latency = mon.corner_latency;
  mon.corner_end_us = now_us();
  mon.capture_start_us = vsync_us_;
  mon.capture_end_us = last_pixel_us_;
  // Pixel clocks from the edge that took the field's last pixel to the one that saw field_done.
  if (pclk_period_us_ > 0)
    mon.corner_cycles = static_cast<std::uint64_t>(std::llround((mon.corner_end_us - last_pixel_us_) / pclk_period_us_));
  list_toggle_o.write(!list_toggle_o.read());
  if (!lost) {  // (a broken field's partial list is discarded: no bank used)
    ++lists_written_;
    list_bank_ ^= 1;
  }
  list_fill_ = 0;
}

}  // namespace uwme::rtl
