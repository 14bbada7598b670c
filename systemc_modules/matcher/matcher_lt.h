#pragma once
// Loosely-timed view of the matcher (thesis 6.2.2–6.2.5; RTL view matcher.h):
//   frame    from the board controller, one message per frame (MatchFrameLt): the
//            corner list in, the results and the cycles out, returned at the time of
//            the last result;
//   windows  to the address generator (address_generator_lt.h), one message per point:
//            its search centre, the images and the cycles of loading its windows.
// Untimed computation on the reference model's kernel (match_point), with the RTL's
// cycle behaviour annotated in fc clocks:
//   fetch  before the first point: the address generator loads its windows;
//   match  points · T_PE (the array's schedule: eq. 6.14 for Yang, table 5.2 for AB1 /
//          AS1) + T_PPE + 2 (timing.h): later windows load while the PE array works on
//          the previous point, so the array never waits; with K lanes the starts follow
//          timing::lane_schedule (the one write port loads the lanes in turn).
// The local time advances point by point under a quantum keeper (temporal decoupling),
// synchronised at the quantum and at the last result.
#include <cstdint>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>

#include "reference_model/accelerator.h"
#include "systemc_modules/common/lt_transport.h"

namespace uwme::tlmv {

struct MatchFrameLt : Message<MatchFrameLt> {
  const std::vector<Corner>* corners = nullptr;  // in: the frame's corner list
  std::vector<MatchResult> results;    // one per corner, in corner order
  std::uint64_t fetch_cycles = 0;      // fc clocks, list release -> first point started
  std::uint64_t stall_cycles = 0;      // fc clocks the first point waited for its windows
  std::uint64_t match_cycles = 0;      // fc clocks, first point started -> last result
  std::uint64_t array_cycles = 0;      // fc clocks between the first and the last start
  std::uint64_t cycles_per_point = 0;  // T_PE of one array (with one lane the spacing of the starts)
  sc_core::sc_time first_start;        // when the first point started
};

class MatcherLt : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<MatcherLt> frame{"frame"};
  tlm_utils::simple_initiator_socket<MatcherLt> windows{"windows"};

  MatcherLt(const sc_core::sc_module_name& name, const MatchParams& params, double compute_hz);

  // Points whose matching has started in all frames, as the RTL matcher counts them (the
  // watchdog's message); advances point by point with the local time.
  std::uint64_t points_started() const { return points_started_; }
  std::uint64_t syncs() const { return syncs_; }  // quantum-keeper synchronisations (simulation effort)

 private:
  void match_frame(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  // The results and the cycles of `f`, untimed.
  void compute(MatchFrameLt& f);
  // The local time from the first fetch to the last result.
  void advance(MatchFrameLt& f, sc_core::sc_time& delay);

  MatchParams params_;
  sc_core::sc_time t_fc_;
  tlm_utils::tlm_quantumkeeper qk_;
  std::uint64_t points_started_ = 0, syncs_ = 0;
};

}  // namespace uwme::tlmv
