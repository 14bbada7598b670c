// Board controller, matcher (fc) domain: see matcher_side.h.
#include "systemc_modules/board_controller/matcher_side.h"

namespace uwme::rtl {

BoardMatcherSide::BoardMatcherSide(const sc_core::sc_module_name& name, PairRam& pair_ram, FrameMonitorLog& log)
    : sc_core::sc_module(name), pair_ram_(pair_ram), log_(log) {
  SC_METHOD(on_fc);
  sensitive << fclk_i.pos();
  dont_initialize();
}

void BoardMatcherSide::start_of_simulation() {
  log_.fclk_period_us = clock_period(fclk_i).to_seconds() * 1e6;
  demand_.attach(fclk_i);
  for (const sc_core::sc_event* e : {&ag_start_i.value_changed_event(), &ag_frame_done_i.value_changed_event(),
                                     &result_valid_i.value_changed_event()})
    wake_ |= *e;
}

void BoardMatcherSide::on_fc() {
  if (wake_only_) {  // woken by an input change: clocked again from the next edge
    demand_.set(true);
    wake_only_ = false;
    return;
  }
  const bool start = ag_start_i.read(), last = ag_frame_done_i.read(), valid = result_valid_i.read();
  if (start) {
    if (starts_ == 0) log_.first_start_us = now_us();
    log_.last_start_us = now_us();
    ++starts_;
  }
  if (last) last_seen_ = true;
  if (valid) {  // result_ready_o is always 1: a result moves at every edge it is valid
    const std::uint32_t point = results_++;
    if (result_kept_i.read() && pairs_ < pair_ram_.size())
      pair_ram_.write(pairs_++, PairRecord::encode(result_cx_i.read(), result_cy_i.read(), result_rx_i.read(),
                                                   result_ry_i.read(), result_score_i.read(), point));
    log_.last_result_us = now_us();
  }
  if (last_seen_ && results_ == starts_) {
    match_pairs_o.write(pairs_);
    match_toggle_o.write(!match_toggle_o.read());
    starts_ = results_ = pairs_ = 0;
    last_seen_ = false;
  }
  result_ready_o.write(true);
  if (!start && !last && !valid) {
    wake_only_ = true;
    demand_.set(false);
    next_trigger(wake_);
  }
}

}  // namespace uwme::rtl
