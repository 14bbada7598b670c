#include "systemc_modules/matcher/matcher_lt.h"

#include "reference_model/timing.h"
#include "systemc_modules/address_generator/address_generator_lt.h"

namespace uwme::tlmv {

MatcherLt::MatcherLt(const sc_core::sc_module_name& name, const MatchParams& params, double compute_hz)
    : sc_core::sc_module(name), params_(params), t_fc_(period_of(compute_hz)) {
  frame.register_b_transport(this, &MatcherLt::match_frame);
}

void MatcherLt::match_frame(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  MatchFrameLt* f = message<MatchFrameLt>(trans);
  if (f == nullptr) return;
  if (f->corners == nullptr || f->corners->empty()) {
    trans.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  compute(*f);
  advance(*f, delay);
}

void MatcherLt::compute(MatchFrameLt& f) {
  const MatchParams& m = params_;
  f.results.clear();
  f.results.reserve(f.corners->size());
  std::vector<std::int64_t> words;
  words.reserve(f.corners->size());
  WindowFetchLt w;
  for (const Corner& c : *f.corners) {
    w.point = {c.x, c.y};
    sc_core::sc_time zero = sc_core::SC_ZERO_TIME;  // the windows' time is the schedule's below
    send(windows, w, zero);
    f.results.push_back(match_point(*w.current, *w.reference, w.point, w.search_centre, m));
    words.push_back(static_cast<std::int64_t>(w.load_words));
  }
  // The matcher waits for the first point's windows; later ones load behind the array.
  f.stall_cycles = static_cast<std::uint64_t>(words.front());
  f.fetch_cycles = static_cast<std::uint64_t>(timing::first_fetch_cycles(words.front()));
  const auto t_pe = static_cast<std::uint64_t>(timing::array_cycles_per_point(m.array, m.corr_window, m.search_window));
  const auto points = static_cast<std::uint64_t>(f.corners->size());
  f.cycles_per_point = t_pe;
  if (m.arrays > 1) {
    const timing::LaneSchedule ls = timing::lane_schedule(words, static_cast<std::int64_t>(t_pe), m.arrays, m.corr_window);
    f.array_cycles = static_cast<std::uint64_t>(ls.array_cycles);
    f.match_cycles = static_cast<std::uint64_t>(ls.match_cycles);
  } else {
    f.array_cycles = (points - 1) * t_pe;
    f.match_cycles = points * t_pe + static_cast<std::uint64_t>(timing::ppe_latency_cycles(m.corr_window)) +
                     static_cast<std::uint64_t>(timing::kPairHandOverCycles);
  }
}

void MatcherLt::advance(MatchFrameLt& f, sc_core::sc_time& delay) {
  // The local time runs ahead of the kernel's by whole points and is synchronised at the
  // quantum (temporal decoupling).
  qk_.reset();
  qk_.inc(delay);
  qk_.inc(t_fc_ * static_cast<double>(f.fetch_cycles));
  f.first_start = qk_.get_current_time();
  // Point by point (the starts' mean spacing: T_PE with one lane), then the last point's
  // array, PPE and hand-over.
  const std::size_t points = f.results.size();
  ++points_started_;
  for (std::size_t i = 1; i < points; ++i) {
    qk_.inc(t_fc_ * static_cast<double>(f.array_cycles) / static_cast<double>(points - 1));
    ++points_started_;
    if (qk_.need_sync()) {
      qk_.sync();
      ++syncs_;
    }
  }
  qk_.inc(t_fc_ * static_cast<double>(f.match_cycles - f.array_cycles));
  qk_.sync();
  ++syncs_;
  delay = sc_core::SC_ZERO_TIME;
}

}  // namespace uwme::tlmv
