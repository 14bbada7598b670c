#pragma once
// Address generator / window prefetch (thesis 6.2.6, eq. 6.11, fig. 6.10), RTL view.
//
// For each of the N corners (frame-buffer address y·W + x, best first) it computes the
// search centre exactly as reference_model/accelerator.cpp does (FixedHomography
// projection in Q39.24, round half away from zero, then clamp_search_centre), fetches
// the n×n correlation window from the CURRENT frame's SDRAM and the (2p+1)² search
// window from the REFERENCE frame's SDRAM (one word = 4 pixels, eq. 6.11 addressing,
// words straddling the window edge are masked lane by lane, one burst per window row
// of at most max_burst words), writes the pixels into the matcher's load bank through
// its write port and pulses start_i. Fetch and compute overlap: the next point is
// fetched and loaded while the matcher works on the current one (matcher double
// buffer); the fetch engine runs ahead as far as the crossing FIFO allows.
//
// ---- Two clock domains, one crossing ------------------------------------------------
//   clk_mem_i  (SDRAM clock, 133.33 MHz): corner input FIFO, projection, clamp, the two
//              SDRAM masters (one SC_METHOD: the fetch pipeline).
//   clk_i      (fc, the matcher clock, e.g. 15 MHz): the matcher write port and the
//              start/ready handshake (one SC_METHOD: the load pipeline).
//   Between them a dual-clock FIFO of `cdc_depth` entries: each entry is one SDRAM word
//   with its lane range and window-buffer address, or a "start point" command (point,
//   search centre). Write and read pointers cross through two-flop synchronisers (the
//   pointers are Gray-coded in hardware; modelled as counters with the two-register
//   delay of each synchroniser, signals `cdc_wptr`, `cdc_rptr`). The write side issues a
//   burst only when the FIFO (as its synchronised read pointer shows it) has room for
//   every word in flight plus the burst plus one command entry.
//   The load side drains one FIFO entry per fc clock into the matcher: the lanes lo..hi
//   of one SDRAM word (1 to 4 pixels of one window row, consecutive buffer addresses)
//   in ONE write of the matcher's 4-byte window-buffer port (buf_data_o byte k = the
//   pixel at buf_addr_o + k, buf_count_o = hi − lo + 1). A point costs one fc clock per
//   SDRAM word of its windows: a row of w pixels starting at pixel address a spans
//   ceil((a mod 4 + w) / 4) words, i.e. 4–5 per 15-pixel row and 8 per 29-pixel row,
//   292–307 clocks for 15×15 / 29×29 (66–73 for 7×7 / 13×13), far less than T_PE
//   (eq. 6.14).
//
// ---- Ports ---------------------------------------------------------------------------
//   memory domain: corner_valid_i / corner_addr_i / corner_last_i / corner_ready_o
//     (transfer at an edge where valid and ready are both 1; ready registered);
//     cur_* and ref_*: SDRAM masters (sdram.h protocol: transfer where req and ack are
//     1, read data rvalid one word per clock in order). Reads only (we_o = 0).
//   fc domain: buf_we_o, buf_sel_o, buf_addr_o, buf_data_o (32 bits, byte 0 at
//     buf_addr_o), buf_count_o (3 bits used: 1..4 valid bytes; bytes ≥ count are 0),
//     start_o, point_cx/cy_o, search_cx/cy_o to the matcher (its window buffers are 4
//     byte-wide banks interleaved by address mod 4, so such a write touches each bank at
//     most once); ready_i from its ready_o (ignored the clock after
//     a start, as the matcher requires). frame_done_o: one-clock pulse with the start of
//     the point that came with corner_last_i.
//   Prediction (memory domain): prediction_i, the nine Q39.24 entries of rHc(k−1)
//   (eq. 4.3, row-major), and predict_i; the board controller drives them from its
//   prediction registers (which the host sends over PCI with the reference image)
//   before the frame's first corner and holds them for the frame. predict_i = 0: no
//   prediction, each search window is centred on its point.
//
// Predicted centres (keep_predicted, with the texture unit on the board, thesis 4.4 in
// hardware): each point's search-window centre BEFORE clamp_search_centre is kept in a
// point-indexed register file (corner_fifo_depth entries, point = its index in the
// frame's corner list), written at the point's projection; the board's memory side reads
// it by a pair record's point index after the frame's last result (the texture unit's
// window check takes the unclamped centre). Each coordinate is stored saturated to
// [−1, W] (x) and [−1, H] (y): the window check compares against bounds inside
// [0, W−1] × [0, H−1], so saturation never changes its outcome and an entry takes
// bits(W)+1 + bits(H)+1 bits (20 at 420×288) instead of the projection's 26 + 26.
// Read port: pred_point_i (an index), pred_px_o / pred_py_o, asynchronous (the register
// file's multiplexer; stable while the fetch pipeline is idle). Without keep_predicted
// the ports and the file do not exist.
//
// Idle: the fetch pipeline sleeps while it has nothing to do or waits for FIFO room
// (until corner_valid_i / the read pointer changes); the load pipeline sleeps outside
// a frame (until the write pointer changes) and while a start command waits for the
// matcher's ready (until ready_i or the write pointer changes), only with its pointer
// synchroniser settled so that sleeping never shifts a clock. The load pipeline sleeps
// only on a clock whose period it knows (sc_clock or GatedClock: frame_cycles() is
// measured in its periods). Each pipeline releases its demand on its clock while asleep
// and demands it again when woken (GatedClock only, systemc_modules/clock/gated_clock.h).
// Waiting for FIFO room (follow_rptr_asleep), the fetch pipeline wakes at every change
// of the read pointer but stays asleep unless the new pointer gives the room it waits
// for: clocked, it would only move the pointer through its synchroniser on those edges
// (nothing else changes while it is blocked), so when it wakes for good the
// synchroniser is set to what those edges would have left in it, from the times of the
// pointer's changes (a change at t is sampled by the edges after t). Not while a
// waveform shows the memory clock, which then keeps the edges it had.
// Counters: the accessors.
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "reference_model/mncc.h"
#include "reference_model/prediction.h"
#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/frame_buffer/sdram_bus.h"

namespace uwme::rtl {

struct AddressGeneratorParams {
  MatchParams match;                // corr_window n, search_window 2p+1
  int width = 420, height = 288;    // image size W × H (line size W, eq. 6.11)
  std::uint32_t cur_base = 0;       // pixel base of the current frame in its SDRAM
  std::uint32_t ref_base = 0;       // pixel base of the reference frame in its SDRAM
  int max_burst = 8;                // words per SDRAM request (≤ the SDRAM's max_burst)
  int corner_fifo_depth = 256;      // input FIFO (N ≤ 256 addresses per frame)
  int cdc_depth = 16;               // dual-clock FIFO entries
  int project_latency = 40;         // memory clocks for address split + projection
                                    // (3 MACs, sequential 64/32 divider, clamp)
  bool sleep_when_idle = true;      // see "Idle" (false: both processes run on every edge)
  bool follow_rptr_asleep = true;   // see "Idle": waiting for FIFO room, follow the read
                                    // pointer without the clock (false: clocked per change)
  bool keep_predicted = false;      // the predicted-centre register file and its read port
};

// The predicted-centre register file's read port (see "Predicted centres").
struct PredictedCentrePorts {
  sc_core::sc_in<std::uint32_t> point_i{"pred_point_i"};
  sc_core::sc_out<std::int32_t> px_o{"pred_px_o"}, py_o{"pred_py_o"};
};

class AddressGenerator : public sc_core::sc_module {
 public:
  // Memory-clock domain.
  sc_core::sc_in<bool> clk_mem_i{"clk_mem_i"};
  sc_core::sc_in<bool> corner_valid_i{"corner_valid_i"};
  sc_core::sc_in<std::uint32_t> corner_addr_i{"corner_addr_i"};
  sc_core::sc_in<bool> corner_last_i{"corner_last_i"};
  sc_core::sc_out<bool> corner_ready_o{"corner_ready_o"};
  sc_core::sc_vector<sc_core::sc_in<std::int64_t>> prediction_i{"prediction_i", 9};
  sc_core::sc_in<bool> predict_i{"predict_i"};
  // Read-only SDRAM ports cur_req_o .. cur_rdata_i, ref_req_o .. ref_rdata_i (sdram_bus.h).
  SdramReadPorts cur_mem{"cur_"};
  SdramReadPorts ref_mem{"ref_"};
  // fc domain (matcher).
  sc_core::sc_in<bool> clk_i{"clk_i"};
  sc_core::sc_out<bool> buf_we_o{"buf_we_o"}, buf_sel_o{"buf_sel_o"};
  sc_core::sc_out<std::uint16_t> buf_addr_o{"buf_addr_o"};
  sc_core::sc_out<std::uint32_t> buf_data_o{"buf_data_o"};   // byte k: pixel at buf_addr_o + k
  sc_core::sc_out<std::uint8_t> buf_count_o{"buf_count_o"};   // 1..4 valid bytes (3 bits used)
  sc_core::sc_out<bool> start_o{"start_o"};
  sc_core::sc_out<std::uint16_t> point_cx_o{"point_cx_o"}, point_cy_o{"point_cy_o"};
  sc_core::sc_out<std::uint16_t> search_cx_o{"search_cx_o"}, search_cy_o{"search_cy_o"};
  sc_core::sc_in<bool> ready_i{"ready_i"};
  sc_core::sc_out<bool> frame_done_o{"frame_done_o"};

  // The predicted-centre read port; null without params.keep_predicted.
  std::unique_ptr<PredictedCentrePorts> predicted;

  // Clock-domain crossing: the FIFO pointers (binary here, Gray in hardware).
  sc_core::sc_signal<std::uint32_t> cdc_wptr{"cdc_wptr"}, cdc_rptr{"cdc_rptr"};

  UWME_SC_HAS_PROCESS(AddressGenerator);
  AddressGenerator(const sc_core::sc_module_name& name, const AddressGeneratorParams& params);

  const AddressGeneratorParams& params() const { return params_; }

  // Counters. Memory clocks:
  std::uint64_t fetch_cycles() const { return fetch_cycles_; }        // projecting, requesting or awaiting words
  std::uint64_t sdram_wait_cycles() const { return sdram_wait_; }     // req high, ack low
  std::uint64_t words_read() const { return words_read_; }
  std::uint64_t requests() const { return requests_; }
  std::uint64_t mem_activations() const { return mem_activations_; }  // fetch process runs
  // fc clocks:
  std::uint64_t load_cycles() const { return load_cycles_; }          // clocks with buf_we_o = 1 (= FIFO word entries)
  std::uint64_t stall_cycles() const { return stall_cycles_; }        // matcher ready, its next point not loaded
  std::uint64_t frame_cycles() const { return frame_cycles_; }        // first entry seen → last start
  std::uint64_t points_started() const { return points_started_; }
  std::uint64_t fc_activations() const { return fc_activations_; }

  void trace(sc_core::sc_trace_file* tf) const;

 private:
  struct Entry {
    bool command = false;        // false: a word; true: start a point
    bool sel = false;            // word: 0 correlation, 1 search window
    std::uint32_t data = 0;      // word: 4 pixels, lane 0 first
    std::uint8_t lo = 0, hi = 0; // word: lanes lo..hi belong to the window
    std::uint16_t addr = 0;      // word: buffer address of lane lo
    std::uint16_t cx = 0, cy = 0, sx = 0, sy = 0;  // command
    bool last = false;           // command: last point of the frame
  };
  struct Burst {
    bool ref = false;
    std::uint32_t word = 0, len = 0;
  };
  struct Pending {               // one word requested, not yet returned
    bool sel;
    std::uint8_t lo, hi;
    std::uint16_t addr;
  };
  enum class FetchState { Idle, Project, Fetch, Command };

  void start_of_simulation() override;
  void on_mem_clock();
  void on_fc_clock();
  void plan_point();             // split into bursts and word descriptors
  void take_request();           // the SDRAM took the request at this edge (or made it wait)
  void take_word(std::deque<Pending>& pend, std::uint32_t& outstanding, std::uint32_t data);
  bool sequence_point();         // the point sequencer; true: blocked on FIFO room
  bool issue_burst();
  void read_predicted();         // the register file's read port (combinational)
  void add_window(bool ref, std::uint32_t base, int x0, int y0, int side);
  std::uint32_t fifo_used_mem() const { return wptr_ - rptr_sync_[1]; }
  // Room in the crossing FIFO, as a synchronised read pointer `rptr` shows it, for the
  // next burst (with every word in flight and a command entry) or for a command entry.
  bool burst_fits(std::uint32_t rptr) const;
  bool command_fits(std::uint32_t rptr) const;
  // Whether the fetch, blocked on FIFO room, goes on once its read-pointer synchroniser
  // shows `rptr` (the room sequence_point and issue_burst wait for).
  bool room_with(std::uint32_t rptr) const;
  // Asleep on FIFO room: rptr_sync_ as clocking it on every memory edge up to now would
  // have left it (edges at sync_edge_ + k·period, each sampling the last change before it).
  void follow_rptr_sync();

  AddressGeneratorParams params_;
  int n_, a_, p_, side_;

  // Shared FIFO storage (written by the memory side at wptr, read by the fc side).
  std::vector<Entry> fifo_;

  // ---- memory-domain state
  std::deque<std::pair<std::uint32_t, bool>> corners_;
  bool corner_ready_ = false;
  FetchState state_ = FetchState::Idle;
  int countdown_ = 0;
  std::uint32_t point_addr_ = 0;
  bool point_last_ = false;
  std::uint32_t point_index_ = 0;             // the point's index in the frame's corner list
  std::vector<std::pair<std::int32_t, std::int32_t>> predicted_;  // the predicted-centre register file
  sc_core::sc_event predicted_written_;
  int cx_ = 0, cy_ = 0, sx_ = 0, sy_ = 0;
  std::deque<Burst> bursts_;
  std::deque<Pending> pend_cur_, pend_ref_;   // descriptors of every planned word, in order
  std::uint32_t outstanding_cur_ = 0, outstanding_ref_ = 0;  // requested, not returned
  bool req_ = false, req_ref_ = false;        // a request is being driven (to ref?)
  std::uint32_t wptr_ = 0, rptr_sync_[2] = {0, 0};
  bool mem_clocked_ = true;
  // Asleep on FIFO room, following cdc_rptr (see "Idle"): its changes since sync_edge_,
  // the memory edge whose sample rptr_sync_[0] holds (the first entry: that sample).
  struct RptrChange {
    sc_core::sc_time at;
    std::uint32_t value;
  };
  bool room_asleep_ = false;
  bool corner_valid_asleep_ = false;      // corner_valid_i when it fell asleep
  sc_core::sc_time mem_period_;           // of clk_mem_i (zero: not a known clock)
  sc_core::sc_time sync_edge_;
  std::vector<RptrChange> rptr_changes_;
  ClockDemand mem_demand_;                    // on while the fetch pipeline is awake
  std::uint64_t fetch_cycles_ = 0, sdram_wait_ = 0, words_read_ = 0, requests_ = 0, mem_activations_ = 0;

  // ---- fc-domain state
  std::uint32_t rptr_ = 0, wptr_sync_[2] = {0, 0};
  bool started_last_ = false;    // start_o was driven at the previous edge
  bool in_frame_ = false;
  bool fc_clocked_ = true;
  ClockDemand fc_demand_;        // on while the load pipeline is awake
  // corner_valid_i | cdc_rptr (fetch side), cdc_wptr | ready_i (load side), built once at the start of simulation (next_trigger(a | b) allocates a list per sleep)
  sc_core::sc_event_or_list wake_fetch_, wake_load_;
  bool frame_open_ = false;
  sc_core::sc_time frame_t0_ = sc_core::SC_ZERO_TIME;
  sc_core::sc_time fc_period_ = sc_core::SC_ZERO_TIME;  // zero: clk_i is no clock, never sleep
  std::uint64_t load_cycles_ = 0, stall_cycles_ = 0, frame_cycles_ = 0, points_started_ = 0, fc_activations_ = 0;
};

}  // namespace uwme::rtl
