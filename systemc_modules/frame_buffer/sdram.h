// Frame buffer: one SDR SDRAM channel behind a simple memory controller (thesis 6.2.6,
// fig. 6.10; docs/design.md#memories: an SDRAM behind a channel with real timing).
//
// ---- Memory and default timing -----------------------------------------------------
// A 32-bit SDR SDRAM of the PC133 class at a 133.33 MHz memory clock (7.5 ns), the
// numbers of a -75 speed grade 128 Mbit x32 part (4 banks x 4096 rows x 256 columns x
// 32 bit = 16 MB), all in memory clocks (ns rounded up):
//   CL   = 3   CAS latency, READ command to data
//   tRCD = 3   ACTIVATE to READ/WRITE (20 ns)
//   tRP  = 3   PRECHARGE to ACTIVATE (20 ns)
//   tRAS = 6   ACTIVATE to PRECHARGE, minimum (44 ns); tRC = tRAS + tRP = 9 (66 ns)
//   tRRD = 2   ACTIVATE to ACTIVATE, different banks (15 ns)
//   tWR  = 2   last write data to PRECHARGE (15 ns)
//   tRFC = 9   AUTO REFRESH to the next command (66 ns)
//   tREFI = 1041  refresh interval 7.8125 us (64 ms / 8192 AUTO REFRESH, the JEDEC figure;
//                 a 4K-refresh part may use twice) / 7.5 ns, rounded down
//   max_burst = 8  words per request (the mode register's burst length BL)
// Column access: SDR SDRAM accepts a new READ/WRITE every clock to any column of an
// open row (a new command truncates the previous burst), so a burst of L words in one
// row streams one word per clock after the first, whatever its alignment.
//
// ---- Address mapping (eq. 6.11) ----------------------------------------------------
// Pixels are bytes: pixel (x, y) of a frame of line size W stored at pixel base B is
// at pixel address B + y*W + x (eq. 6.11: neighbours of an address differ by ±1 and
// ±W). Pixel address p is in 32-bit word p / 4, byte lane p % 4 (little endian: lane 0
// = bits 7..0), so one word carries 4 horizontally adjacent pixels. Word address a:
//   column = a[col_bits-1 : 0]                    (8 bits: 256 words = 1024 pixels)
//   bank   = a[col_bits+bank_bits-1 : col_bits]   (2 bits)
//   row    = a[... : col_bits+bank_bits]          (12 bits)
// (row-bank-column): a raster scan stays in one row for 256 words, then moves to the
// next bank, so consecutive rows of a frame fall in different banks and a window of
// a few lines keeps up to 4 rows open at once.
//
// ---- Controller interface (clk_i, rising edge) -------------------------------------
// The ports req_i .. rvalid_o are the bundle `bus` (SdramSlavePorts, sdram_bus.h, where
// the bus and its masters' bundles are declared once); bind them with bus.bind().
// A transfer happens at a rising edge where req_i and ack_o are both 1 (as sampled at
// that edge; ack_o is registered, the controller announces one clock ahead that it
// will take the next transfer — the Avalon "waitrequest" rule). The master holds
// req_i, we_i, addr_i, burst_i, wdata_i until the transfer.
//   Read:  one transfer carries addr_i (word address) and burst_i (L, 1..max_burst);
//          the L words come back on rdata_o with rvalid_o = 1, in order, one per clock
//          unless a row boundary or refresh inserts gaps. A row hit returns the first
//          word CL clocks after the transfer edge; a closed bank costs tRCD + CL, a
//          row conflict tRP + tRCD + CL (plus any wait for tRAS / tWR of the open row).
//   Write: L transfers, the first carrying addr_i and burst_i, each one word wdata_i
//          (the address increments by one word per transfer).
// The controller accepts a new transfer when its command stream is free at that edge:
// a request for a closed or conflicting row holds ack_o low while the row is opened.
// Open-row policy: a row stays open after an access until a conflict or refresh.
// Refresh: due every tREFI clocks; the controller finishes the issued commands,
// precharges all banks (PRECHARGE ALL, respecting tRAS/tWR), issues AUTO REFRESH tRP
// later (or at once when all banks are closed) and is busy tRFC; ack_o is low from
// the due edge on, so a request arriving then waits tRP + tRFC (tRFC with all banks
// closed) and then opens its row. Simplification: PRECHARGE/ACTIVATE commands of
// one bank are not arbitrated against the RD/WR commands of another on the command
// bus (the RD/WR stream, one per clock, is), and the controller does not look ahead:
// a bank is opened when the word that needs it is scheduled, not earlier.
//
// Counters (accessors): requests, words read/written, row hits, row misses (another
// row open: precharge + activate), row empties (bank closed: activate), refreshes,
// refresh collisions (requests that waited for a refresh), stall cycles (edges with
// req_i = 1 and ack_o = 0).
// Idle: with nothing in flight (no request, no read data to return), the process sleeps
// (when clk_i is an sc_clock or a GatedClock and sleep_when_idle is set) and releases
// its demand on a GatedClock (systemc_modules/clock/gated_clock.h), so an idle memory
// clock stops; it demands again when it wakes. How it treats the refreshes:
//   Lazy refresh (lazy_refresh, the default): it sleeps until req_i changes, through any
//   number of refreshes, and on that wake (at time t, before the next edge) first
//   catches up what the refresh engine did since it fell asleep: the refreshes that
//   became due (counted, each started at its due edge, the first one precharging the
//   banks left open) and ack_o as the clocked model has it for the next edge: low if a
//   refresh is in progress or due at that edge, so a request arriving then sees the
//   same ack_o edges, waits the same tRP + tRFC / tRFC and counts the same stall cycles
//   and refresh collision. Not visible any more: while req_i is low, ack_o keeps the
//   value it had when the controller fell asleep instead of pulsing low for each
//   refresh. A master looks at ack_o only with req_i high (a transfer needs both), so
//   no master can tell; only a waveform or a monitor of ack_o alone can. rdata_o and
//   rvalid_o are unchanged (nothing is in flight while it sleeps). refreshes() and
//   next_refresh_cycle() include the refreshes due at edges up to now.
//   Clocked refresh (lazy_refresh = false, the previous behaviour): it sleeps until
//   req_i changes or half a clock before the edge before the next refresh is due, then
//   runs through the refresh on the clock (ack_o low from the due edge on, as seen by an
//   observer at any time). Use it when something watches ack_o without a request.
// A req_i change written by a timed process in the first delta of an edge time is seen
// one edge later than by a clocked controller, in both modes (blocks place their timed
// wakes off the clock grid, docs/clocks.md).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <deque>
#include <memory>
#include <new>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <systemc>

#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/frame_buffer/sdram_bus.h"

namespace uwme::rtl {

struct SdramParams {
  double clock_hz = 400.0e6 / 3.0;  // 133.33 MHz, 7.5 ns (documentation; the clock is clk_i)
  int banks_bits = 2;               // 4 banks
  int row_bits = 12;                // 4096 rows
  int col_bits = 8;                 // 256 columns of 32 bits
  int cas_latency = 3;              // CL
  int t_rcd = 3;
  int t_rp = 3;
  int t_ras = 6;
  int t_rrd = 2;
  int t_wr = 2;
  int t_rfc = 9;
  int t_refi = 1041;
  bool refresh_enabled = true;
  int max_burst = 8;                // words per request
  bool sleep_when_idle = true;      // see "Idle" above
  bool lazy_refresh = true;         // see "Lazy refresh" above; false: the clocked refresh
};

// Pixel address of (x, y) in a frame of line size `line_size` at pixel base `base` (eq. 6.11).
inline std::uint32_t pixel_address(std::uint32_t base, int x, int y, int line_size) {
  return base + static_cast<std::uint32_t>(y) * static_cast<std::uint32_t>(line_size) + static_cast<std::uint32_t>(x);
}

// The memory array of an SDRAM: allocated with calloc, so that pages never touched cost
// nothing (the OS maps them zero-filled on first use). A board has three 16 MB SDRAMs of
// which a frame uses 120 KB; zero-filling them with std::vector took a noticeable part of
// a short run's wall time.
class SdramWords {
 public:
  void assign(std::size_t words) {
    words_.reset(static_cast<std::uint32_t*>(std::calloc(words, sizeof(std::uint32_t))));
    if (words != 0 && !words_) throw std::bad_alloc();
    size_ = words;
  }
  std::size_t size() const { return size_; }
  std::uint32_t& operator[](std::size_t i) { return words_.get()[i]; }
  std::uint32_t operator[](std::size_t i) const { return words_.get()[i]; }
  std::uint32_t& at(std::size_t i) {
    if (i >= size_) throw std::out_of_range("Sdram: word address beyond the memory");
    return words_.get()[i];
  }
  std::uint32_t at(std::size_t i) const { return const_cast<SdramWords*>(this)->at(i); }

 private:
  struct Free {
    void operator()(std::uint32_t* p) const { std::free(p); }
  };
  std::unique_ptr<std::uint32_t, Free> words_;
  std::size_t size_ = 0;
};

class Sdram : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  SdramSlavePorts bus{""};  // req_i .. rvalid_o (sdram_bus.h); bind with bus.bind(SdramBus)

  UWME_SC_HAS_PROCESS(Sdram);
  Sdram(const sc_core::sc_module_name& name, const SdramParams& params = {});

  struct Decoded {
    std::uint32_t bank, row, col;
  };
  Decoded decode(std::uint32_t word_address) const;
  std::uint32_t encode(std::uint32_t bank, std::uint32_t row, std::uint32_t col) const;
  std::uint32_t words() const { return static_cast<std::uint32_t>(mem_.size()); }

  // Backdoor (no timing): pixels as bytes at pixel addresses (see the header comment).
  void load_image(std::uint32_t pixel_base, const cv::Mat& gray);  // CV_8UC1, line size = cols
  cv::Mat read_image(std::uint32_t pixel_base, int width, int height) const;
  std::uint32_t peek(std::uint32_t word_address) const { return mem_.at(word_address); }
  void poke(std::uint32_t word_address, std::uint32_t value) { mem_.at(word_address) = value; }

  const SdramParams& params() const { return params_; }
  std::uint64_t cycle() const;  // rising edges of clk_i so far
  std::uint64_t activations() const { return activations_; }  // process runs
  // Refresh counters include the refreshes a lazily sleeping controller has still to
  // catch up (those due at edges up to now).
  std::uint64_t next_refresh_cycle() const {
    return refresh_due_ + pending_refreshes() * static_cast<std::uint64_t>(params_.t_refi);
  }
  std::uint64_t requests() const { return requests_; }
  std::uint64_t read_words() const { return read_words_; }
  std::uint64_t write_words() const { return write_words_; }
  std::uint64_t row_hits() const { return row_hits_; }
  std::uint64_t row_misses() const { return row_misses_; }
  std::uint64_t row_empties() const { return row_empties_; }
  std::uint64_t refreshes() const { return refreshes_ + pending_refreshes(); }
  std::uint64_t refresh_collisions() const { return refresh_collisions_; }
  std::uint64_t stall_cycles() const { return stall_cycles_; }

  void trace(sc_core::sc_trace_file* tf) const;

 private:
  struct Bank {
    std::int64_t open_row = -1;
    std::uint64_t rw_ready = 0;      // earliest READ/WRITE (ACT + tRCD)
    std::uint64_t pre_ready = 0;     // earliest PRECHARGE (ACT + tRAS, write + tWR, read + 1)
    std::uint64_t act_ready = 0;     // earliest ACTIVATE (PRE + tRP, refresh end)
  };
  struct ReadReturn {
    std::uint64_t cycle;  // edge at which the master samples it
    std::uint32_t data;
  };

  void on_clock();
  // The phases of one edge t of on_clock: a transfer (the next word of a write burst, or
  // a new request), then rdata_o / rvalid_o / ack_o for edge t + 1.
  void write_next_word(std::uint64_t t);
  void accept_request(std::uint64_t t);
  void drive_outputs(std::uint64_t t);
  void start_of_simulation() override;
  std::uint64_t schedule_word(std::uint32_t word_address, bool write, std::uint64_t earliest, bool first);
  void start_refresh(std::uint64_t at);
  std::uint64_t last_edge_now() const;
  void wake_lazily();
  std::uint64_t pending_refreshes() const;

  SdramParams params_;
  SdramWords mem_;
  std::vector<Bank> banks_;
  std::deque<ReadReturn> returns_;

  std::uint64_t cycle_ = 0;          // index of the next edge
  sc_core::sc_time period_ = sc_core::SC_ZERO_TIME;  // zero: no sleeping
  sc_core::sc_time origin_ = sc_core::SC_ZERO_TIME;  // time of edge 0
  bool wake_only_ = false;
  bool lazy_asleep_ = false;         // asleep on req_i only; edges from cycle_ on to catch up
  ClockDemand clk_demand_;           // on while awake (GatedClock only)
  std::uint64_t activations_ = 0;
  std::uint64_t cmd_free_ = 0;       // first edge the RD/WR command stream is free
  std::uint64_t last_act_ = 0;       // last ACTIVATE (tRRD)
  bool any_act_ = false;
  std::uint64_t last_read_data_ = 0; // data bus: last read data edge
  std::uint64_t last_write_ = 0;
  std::uint64_t refresh_due_ = 0;
  std::uint64_t refresh_start_ = 0;
  std::uint64_t refresh_end_ = 0;
  bool has_read_ = false, has_write_ = false;
  bool refresh_waited_ = false;      // the waiting request was already counted as colliding

  // Write burst in progress.
  std::uint32_t write_left_ = 0;
  std::uint32_t write_addr_ = 0;

  bool ack_ = false;
  bool rvalid_ = false;

  std::uint64_t requests_ = 0, read_words_ = 0, write_words_ = 0, row_hits_ = 0, row_misses_ = 0, row_empties_ = 0,
                refreshes_ = 0, refresh_collisions_ = 0, stall_cycles_ = 0;
};

}  // namespace uwme::rtl
