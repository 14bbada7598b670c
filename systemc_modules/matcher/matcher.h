#pragma once
// Cycle-accurate RTL view of the matcher's compute part (thesis 6.2.2–6.2.5): on-chip
// window buffers (double-buffered), the linear PE array (Yang's, AB1 or AS1:
// match.array), the pipelined PPE, the max block and a result FIFO, all in ONE clocked
// SC_METHOD over member state. See docs/rtl_matcher.md for the schedule, the cycle
// counts and the port protocol.
//
// Lanes (match.arrays = K): K copies of window buffers, PE array, PPE and max block.
// Points go to the lanes in turn (point i to lane i mod K): the write port fills the
// load bank of the lane the next start_i goes to, so the address generator's one SDRAM
// port fetches for all lanes, one point after the other. All lanes run the same
// schedule and start in point order, so results complete, and leave, in point order.
//
// Ports (clock fc = match.clock_mhz):
//   rst_i            synchronous reset, active high (buffer contents are kept)
//   buf_we_i …       window-buffer write port, up to 4 consecutive pixels per clock (one
//                    SDRAM word's lanes of one window row, from the address generator):
//                    buf_sel_i = 0 correlation window (n×n, addr = y·n + x), 1 search
//                    window ((2p+1)², addr = y·(2p+1) + x); buf_data_i byte k is the pixel
//                    at buf_addr_i + k for k < buf_count_i (1..4; bytes above are ignored).
//                    Each window buffer is 4 byte-wide banks interleaved by address mod 4
//                    (pixel a: entry a / 4 of bank a mod 4), so a write of up to 4
//                    consecutive bytes at any alignment touches each bank at most once:
//                    one bank write port each, no second cycle for unaligned words.
//                    Writes go to the LOAD bank (of the double buffer), which the array
//                    never reads
//   start_i          one-clock pulse with point_cx/cy_i (point in the current image) and
//                    search_cx/cy_i (search-window centre, already clamped). Swaps the
//                    banks: the array takes the bank just loaded. Allowed only while
//                    ready_o is high (a write sampled at the same edge still belongs to
//                    the starting point).
//   ready_o          a start_i pulse driven in reaction to it is accepted: the next
//                    lane's array is free or in its last two steps (a point started in the clock of the
//                    previous point's last step follows it with no bubble), and the FIFO
//                    has room for one more point
//   busy_o           a point is in the array, PPE or max block
//   done_o           one-clock pulse: a point's result entered the FIFO
//   result_*_o       head of the result FIFO (valid/ready: popped at an edge where
//                    result_valid_o and result_ready_i are both high)
// Idle: with nothing in flight and no input asking for a clock the process sleeps until
// start_i, buf_we_i, result_ready_i or rst_i changes, then works from the next edge; while
// asleep it releases its demand on clk_i when that is a GatedClock
// (systemc_modules/clock/gated_clock.h).
// Bulk steps (params.bulk_steps): while a point is in flight and those inputs are quiet
// (no write, no start, no reset, no pop), nothing at the ports changes until a cycle known
// in advance: ready_o rising, array_busy falling, a result entering the FIFO. The process
// then sleeps until half a clock before that edge (or until one of the inputs changes),
// releasing the clock, and on waking steps the skipped edges' array / PPE / max block in
// one go (edges counted from time: clock_period(clk_i)), then resumes on the next edge.
// Ports change at exactly the edges they change at when clocked throughout. With bulk
// steps result_ready_i wakes the process only while the FIFO holds a result.
#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "reference_model/mncc.h"
#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/matcher/ppe.h"
#include "systemc_modules/matcher/pe_array.h"

namespace uwme::rtl {

struct MatcherParams {
  MatchParams match;      // corr_window n, search_window 2p+1, min_score_fixed
  int fifo_depth = 4;     // result FIFO entries (plus one per lane beyond the first)
  bool probes = false;    // drive the debug probe signals (array / PPE outputs)
  int sqrt_stages = 0;    // 0: b_SQRT(n) stages (table 6.6); 32: fixed 64-bit root unit
  // Advance in bulk between output changes (see above). Not with probes (their signals
  // change with every candidate). false: clocked on every edge while a point is in
  // flight (the reference of the twin test).
  bool bulk_steps = true;
};

// One entry of the result FIFO.
struct MatcherResult {
  std::uint16_t cx = 0, cy = 0, rx = 0, ry = 0;
  std::int32_t score = 0;
  bool found = false, kept = false;
};

class Matcher : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  sc_core::sc_in<bool> rst_i{"rst_i"};
  // Window-buffer write port.
  sc_core::sc_in<bool> buf_we_i{"buf_we_i"};
  sc_core::sc_in<bool> buf_sel_i{"buf_sel_i"};              // 0 correlation, 1 search
  sc_core::sc_in<std::uint16_t> buf_addr_i{"buf_addr_i"};   // < (2p+1)² ≤ 841: 10 bits
  sc_core::sc_in<std::uint32_t> buf_data_i{"buf_data_i"};   // byte k: 8-bit pixel at buf_addr_i + k
  sc_core::sc_in<std::uint8_t> buf_count_i{"buf_count_i"};  // valid bytes, 1..4 (3 bits used)
  // Point command.
  sc_core::sc_in<bool> start_i{"start_i"};
  sc_core::sc_in<std::uint16_t> point_cx_i{"point_cx_i"};   // image coordinates: 10 bits
  sc_core::sc_in<std::uint16_t> point_cy_i{"point_cy_i"};
  sc_core::sc_in<std::uint16_t> search_cx_i{"search_cx_i"};
  sc_core::sc_in<std::uint16_t> search_cy_i{"search_cy_i"};
  sc_core::sc_out<bool> ready_o{"ready_o"};
  sc_core::sc_out<bool> busy_o{"busy_o"};
  sc_core::sc_out<bool> done_o{"done_o"};
  // Result FIFO head.
  sc_core::sc_out<bool> result_valid_o{"result_valid_o"};
  sc_core::sc_in<bool> result_ready_i{"result_ready_i"};
  sc_core::sc_out<std::uint16_t> result_cx_o{"result_cx_o"};
  sc_core::sc_out<std::uint16_t> result_cy_o{"result_cy_o"};
  sc_core::sc_out<std::uint16_t> result_rx_o{"result_rx_o"};
  sc_core::sc_out<std::uint16_t> result_ry_o{"result_ry_o"};
  sc_core::sc_out<std::int32_t> result_score_o{"result_score_o"};  // C, 21 bits + sign
  sc_core::sc_out<bool> result_found_o{"result_found_o"};
  sc_core::sc_out<bool> result_kept_o{"result_kept_o"};            // found && C ≥ min_score_fixed

  // Internal signals (debug view; not ports). array_busy is high exactly during the
  // arrays' schedules: from the edge after start_i was sampled to the edge that writes
  // the last PE result into the array output register, inclusive (any lane).
  sc_core::sc_signal<bool> array_busy{"array_busy"};
  // Probes, driven only with params.probes: lane 0's array output register and PPE
  // output register.
  sc_core::sc_signal<bool> array_valid{"array_valid"};
  sc_core::sc_signal<std::uint8_t> array_u{"array_u"}, array_v{"array_v"};
  sc_core::sc_signal<std::uint32_t> array_sum1{"array_sum1"}, array_sum2{"array_sum2"}, array_sum3{"array_sum3"},
      array_sum4{"array_sum4"}, array_sum5{"array_sum5"};
  sc_core::sc_signal<bool> ppe_valid{"ppe_valid"};
  sc_core::sc_signal<std::uint8_t> ppe_u{"ppe_u"}, ppe_v{"ppe_v"};
  sc_core::sc_signal<std::int32_t> ppe_score{"ppe_score"};
  sc_core::sc_signal<bool> ppe_zero{"ppe_zero"};

  UWME_SC_HAS_PROCESS(Matcher);
  Matcher(const sc_core::sc_module_name& name, const MatcherParams& params);

  const MatcherParams& params() const { return params_; }
  int lanes() const { return static_cast<int>(lanes_.size()); }
  int pes() const { return lanes_.front()->array->pes(); }  // per lane
  ArrayKind array_kind() const { return lanes_.front()->array->kind(); }
  std::int64_t array_schedule_cycles() const { return lanes_.front()->array->schedule_cycles(); }
  int ppe_latency_cycles() const { return lanes_.front()->ppe.latency_cycles(); }
  // Back door for test drivers: writes a whole point's windows into the next lane's
  // load bank in zero time (same effect as port writes of all n² + (2p+1)² pixels).
  void backdoor_load(const std::uint8_t* corr, const std::uint8_t* search);
  // Edges the matcher processed: clocked, or stepped in bulk (while asleep in bulk: up to
  // now). Edges slept through with nothing in flight are not counted (speed metric).
  std::uint64_t active_cycles() const { return active_cycles_ + pending_steps(); }
  // Edges at which a point was in flight (array, PPE or max block busy): the same with
  // and without bulk steps.
  std::uint64_t busy_cycles() const { return busy_cycles_ + pending_steps(); }
  // Array steps of running points, summed over the lanes (stepped in bulk: up to the last
  // catch-up), and points started: their ratio is one array's measured cycles per point.
  std::uint64_t array_steps() const { return array_steps_; }
  std::uint64_t points_started() const { return points_started_; }
  // Process activations (simulation cost): clocked edges plus wake-ups.
  std::uint64_t activations() const { return activations_; }

  void trace(sc_core::sc_trace_file* tf) const;

 private:
  void start_of_simulation() override;
  void on_clock();
  void reset_state();
  struct Lane {
    explicit Lane(const MatcherParams& p);
    // Two banks (double buffer) of each window buffer, in raster order. The hardware's
    // four address-interleaved byte banks of each are this array split by address mod 4;
    // the port writes up to 4 consecutive entries per clock.
    std::vector<std::uint8_t> corr[2], search[2];
    int load_bank = 0;
    int k;  // candidates per line
    std::unique_ptr<PeArray> array;
    Ppe ppe;
    // Max block.
    bool best_found = false;
    std::int32_t best_score = 0;
    std::uint8_t best_u = 0, best_v = 0;
    void reset();
    // Max block, PPE, array: one edge; a point's result when it leaves the max block.
    bool advance(MatcherResult& result, int p, int a, std::int32_t min_score);
    std::int64_t steps_to_output_change() const;  // this lane's, see Matcher::steps_to_output_change
  };

  void write_outputs(bool done);
  bool advance();  // every lane, one edge with no input; true = a result entered the FIFO
  bool arrays_busy() const;
  bool compute_ready() const;
  std::int64_t steps_to_output_change() const;
  std::int64_t elapsed_edges() const;  // edges after last_edge_ up to now
  std::uint64_t pending_steps() const;  // asleep in bulk: edges passed, not yet stepped
  void catch_up();

  MatcherParams params_;
  int n_, p_, a_, k_, side_;
  std::vector<std::unique_ptr<Lane>> lanes_;
  int load_lane_ = 0;  // the lane the write port fills and the next start_i goes to
  // FIFO and flow control.
  int fifo_capacity_;
  std::deque<MatcherResult> fifo_;
  int in_flight_ = 0;  // points started, result not yet in the FIFO
  bool ready_ = true;
  bool clocked_ = true;  // false while asleep (waiting for an input to change)
  ClockDemand clk_demand_;  // on while awake (GatedClock only)
  // start_i | buf_we_i | rst_i (| result_ready_i), built once at the start of simulation (next_trigger(a | b) allocates a list per sleep)
  sc_core::sc_event_or_list wake_inputs_, wake_inputs_or_consumer_;
  bool done_pulse_ = false;
  std::uint64_t active_cycles_ = 0, busy_cycles_ = 0, activations_ = 0, array_steps_ = 0, points_started_ = 0;
  // Bulk steps.
  bool bulk_ = false;             // enabled (params, no probes, clk_i bound to a clock)
  sc_core::sc_time period_;       // of clk_i
  sc_core::sc_time last_edge_;    // time of the last edge stepped (clocked or in bulk)
  std::int64_t bulk_left_ = 0;    // asleep in bulk: edges that may be stepped before waking (0: idle sleep)
  // Traced copies of key state.
  std::int32_t trace_fifo_count_ = 0, trace_in_flight_ = 0;
};

}  // namespace uwme::rtl
