// Frame grabber + double-buffered frame memories (thesis 6.2.6: "two external memories
// alternate as current/previous frame"; docs/design.md#frame-grabber).
//
//   pixel clock domain (pclk_i, 8..12 MHz)        |  memory clock domain (mclk_i, 133.33 MHz)
//   pixel_i/active_i/hsync_i/vsync_i/field_i      |
//     └─► PACK (4 pixels -> 1 word, lane 0 first) |
//           └─► dual-clock FIFO (depth D words, gray pointers, 2-flop synchronisers)
//                                                 |   └─► WRITER ─► SDRAM port 0 | port 1
//                                                 |        (bursts, alternating per field)
//
// ---- Pixel side (rising edge of pclk_i; inputs as registered by the PAL source) -----
// vsync_i starts a field (field_i sampled with it gives its parity). Each active sample
// (active_i = 1) is packed into the word being assembled; every 4th pixel, and the
// W*H-th (the field's last; partial word, upper lanes 0, when W*H % 4 != 0), the word is
// pushed into the FIFO tagged {first of field, parity}. A field is the W*H active pixels
// after a vsync: pixels beyond W*H are dropped (counted, dropped_pixels()); a vsync
// before W*H pixels ends the field short (counted, short_fields(); nothing is flushed,
// the writer never signals that field as ready). Active samples before the first vsync
// are ignored. The packer needs no hsync_i (eq. 6.11: a frame is one contiguous pixel
// range, y*W + x, so it runs across line ends); hsync_i serves the timing checks, the
// corner detector's (corner_detector.h) for the faults seen before a field's last pixel:
// only a vsync together with its line's hsync starts a field; a lone vsync in the
// field's video (vsync glitch), an hsync in the middle of a row (short line) or a row
// after fewer hsyncs than row 1 came after row 0 (missing hsync) make the field broken
// (broken_fields()):
// its words are still written (it takes its turn) but it is never signalled ready. An
// extra line comes after the ready: its pixels are dropped and the field counted broken,
// and the board drops that frame on the corner detector's verdict.
//
// ---- Dual-clock FIFO ----------------------------------------------------------------
// A D-word dual-port RAM (D = fifo_depth, a power of 2) with (log2 D + 1)-bit pointers;
// each side exports its pointer in Gray code from a register (internal signals
// wptr_gray / rptr_gray) and samples the other side's through sync_stages flip-flops
// (default 2). "Full" is judged by the pixel side from its synchronised (stale, hence
// pessimistic) copy of the read pointer; a push into a full FIFO is an overflow: the
// word is dropped, overflows() counts it and SC_REPORT_ERROR is raised. The writer
// judges "words available" from its synchronised copy of the write pointer
// (pessimistic too). Counters: max_fill() (true occupancy, wptr - rptr, after each
// push) and max_fill_seen() (occupancy as the pixel side sees it, what "full" uses).
//
// Why D = 16 never overflows at the PAL rates of table 6.7 (refresh included):
//   a word is pushed every 4 pixel clocks: 4 / 12 MHz = 333 ns = 44.4 memory clocks at
//   630x288 @ 12 MHz (the fastest row), 66.7 at 420x288 @ 8 MHz. The writer starts a
//   burst as soon as it sees L = burst_words (8) words, at most sync_stages + 1 = 3
//   memory clocks after the L-th push, and the controller then needs at most
//     tRP + tRFC (12, a refresh due with banks open) + tRCD (3, reopening the row) +
//     a few clocks of tRAS/tRRD/tWR bookkeeping  (measured: 17 clocks of ack low)
//   + L (8) transfers, so a burst is drained <= 3 + 17 + 8 = 28 clocks < 44.4 after its
//   last word arrived: the (L+1)-th word finds an empty FIFO. One refresh per tREFI =
//   1041 clocks hits at most one burst (a burst is issued every 355 clocks at 12 MHz),
//   so stalls do not pile up. True fill <= L = 8. The pixel side sees the read pointer
//   sync_stages (2) pixel clocks (+ up to one clock of phase) = <= 250 ns late, less
//   than two word intervals: fill seen <= L + 2 = 10 < 16. D = 8 would already pass the
//   tests (measured), but with no margin (the L+1-th push may see the FIFO full if the
//   pop has not crossed back within 44.4 - 22 clocks); D = 16 leaves 6 words of margin
//   (>= 260 memory clocks of extra SDRAM stall at 12 MHz). Measured in
//   test_frame_grabber_420/630: max fill 8, seen 8, longest ack wait 17 clocks.
//
// ---- Writer (rising edge of mclk_i; SDRAM controller protocol of sdram.h) ----------
// The first word of a field selects the frame memory: memory 0 for the first field,
// then alternating per field (a short field still takes its turn). Word i of the field
// goes to word address base_word + i of that memory (pixel base = 4 * base_word,
// eq. 6.11). Bursts: L = min(burst_words, words left in the field, words to the next
// burst_words-aligned address) — aligned bursts never cross an SDRAM row — issued when
// the writer sees L words in the FIFO; back to back when the next burst is ready at the
// last transfer. One word leaves the FIFO per transfer (req && ack at an edge).
// When the field's last word is transferred (every word acknowledged, so it is in the
// memory), frame_ready_o is 1 for one memory clock, together with
//   current_buffer_o  = the memory just completed (holds the current frame Ic(k)),
//   previous_buffer_o = the other one (holds the previous frame Ic(k-1) until the next
//                       field's first word is written into it),
//   current_valid_o   = 1 from the first completed field on,
//   previous_valid_o  = 1 when the field before it was complete too (0 after the first
//                       field and after a short or broken one: the previous memory holds
//                       no image),
//   ready_field_o     = parity (field_i at its vsync) of the completed field;
// writing_buffer_o is the memory being written (or last written).
//
// Idle: the pixel side sleeps while active_i and vsync_i stay low (blanking), woken by
// their change or hsync_i's (the line checks) (the PAL source's outputs change at its clock edges) and working again
// from the next edge; the synchroniser of the read pointer resumes from the current
// pointer (exact: the first push comes >= 3 edges after the wake, by which the stages
// have been clocked through). The writer sleeps while it has no burst in flight, no
// pulse to end and its synchroniser is settled (so it sees fewer than L words), woken by
// the pixel side only when it pushes a field's first word, the word that completes an
// aligned burst, or the field's last word (writer_wake_gray, a Gray-coded count): the
// pushes in between cannot start a burst, and the wake-up's synchroniser catch-up takes
// the same edges as when it woke for every word (so the write timing is unchanged).
// Each side releases its demand on its clock while asleep and demands it again when
// woken (when the clock is a GatedClock, systemc_modules/clock/gated_clock.h): the
// memory clock then runs only for the bursts (and the SDRAMs' refreshes).
// Posted rows: when pixel_i is bound to a VideoSampleSignal that takes the source's rows
// (systemc_modules/common/video_sample_signal.h), the pixel side sleeps through a row as
// well (sleep_in_row), up to the next push that wakes the writer or that its view of the
// FIFO cannot take, releasing the pixel clock; the edges slept through are clocked when
// it wakes (the row's end, a sync, that push's edge) or when the writer samples the
// write pointer (wptr_gray_seen), with the row's pixels from the line and the read
// pointer as each edge sampled it (rptr_gray_at). docs/rtl_frame_grabber.md.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <systemc>

#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/common/video_sample_signal.h"
#include "systemc_modules/common/video_timing.h"
#include "systemc_modules/frame_buffer/sdram_bus.h"

namespace uwme::rtl {

struct FrameGrabberParams {
  int width = 420;            // W, active pixels per line
  int height = 288;           // H, active lines per field
  int fifo_depth = 16;        // words, a power of 2 (>= 2)
  int sync_stages = 2;        // synchroniser flip-flops per crossing (>= 1)
  int burst_words = 8;        // L, <= the SDRAM's max_burst
  std::uint32_t base_word = 0;  // word address of the frame in each memory
};

class FrameGrabber : public sc_core::sc_module {
 public:
  static constexpr int kMemories = 2;

  // Pixel clock domain.
  sc_core::sc_in<bool> pclk_i{"pclk_i"};
  sc_core::sc_in<std::uint8_t> pixel_i{"pixel_i"};
  sc_core::sc_in<bool> hsync_i{"hsync_i"};
  sc_core::sc_in<bool> vsync_i{"vsync_i"};
  sc_core::sc_in<bool> field_i{"field_i"};
  sc_core::sc_in<bool> active_i{"active_i"};

  // Memory clock domain: one controller port per frame memory (sdram.h protocol).
  sc_core::sc_in<bool> mclk_i{"mclk_i"};
  // Write-only: mem_req_o_<m> .. mem_ack_i_<m> (sdram_bus.h); bind with mem.bind(m, SdramBus).
  SdramWritePortVector mem{"mem_", kMemories};

  // Status (memory clock domain).
  sc_core::sc_out<bool> frame_ready_o{"frame_ready_o"};
  sc_core::sc_out<bool> current_buffer_o{"current_buffer_o"};
  sc_core::sc_out<bool> previous_buffer_o{"previous_buffer_o"};
  sc_core::sc_out<bool> current_valid_o{"current_valid_o"};
  sc_core::sc_out<bool> previous_valid_o{"previous_valid_o"};
  sc_core::sc_out<bool> writing_buffer_o{"writing_buffer_o"};
  sc_core::sc_out<bool> ready_field_o{"ready_field_o"};

  UWME_SC_HAS_PROCESS(FrameGrabber);
  FrameGrabber(const sc_core::sc_module_name& name, const FrameGrabberParams& params = {});

  const FrameGrabberParams& params() const { return params_; }
  std::uint32_t field_words() const { return field_words_; }
  std::uint32_t pixel_base() const { return 4u * params_.base_word; }  // for Sdram::read_image

  // Pixel side.
  std::uint64_t fields_started() const { return fields_started_; }
  std::uint64_t short_fields() const { return short_fields_; }
  std::uint64_t broken_fields() const { return broken_fields_; }  // timing checks (no ready, but an extra line)
  std::uint64_t dropped_pixels() const { return dropped_pixels_; }
  std::uint64_t words_pushed() const { return words_pushed_; }
  std::uint64_t overflows() const { return overflows_; }
  std::uint32_t max_fill() const { return max_fill_; }
  std::uint32_t max_fill_seen() const { return max_fill_seen_; }
  std::uint64_t pixel_activations() const { return pixel_activations_; }
  // Writer side.
  std::uint64_t frames_ready() const { return frames_ready_; }
  std::uint64_t incomplete_fields() const { return incomplete_fields_; }
  std::uint64_t write_words(int memory) const { return write_words_[memory & 1]; }
  std::uint64_t write_words() const { return write_words_[0] + write_words_[1]; }
  std::uint64_t bursts() const { return bursts_; }
  std::uint64_t stall_cycles() const { return stall_cycles_; }   // edges with req and no ack
  std::uint32_t max_ack_wait() const { return max_ack_wait_; }   // longest run of such edges
  std::uint64_t memory_activations() const { return memory_activations_; }

  void trace(sc_core::sc_trace_file* tf) const;

 private:
  struct Entry {
    std::uint32_t data = 0;
    bool first = false;
    bool parity = false;
    bool broken = false;  // the field was broken by this word (the last word's counts)
  };

  void start_of_simulation() override;
  void on_pclk();
  void pixel_edge(bool vs, bool act, bool hs, const sc_core::sc_time* caught_up_edge);
  bool wakes_writer(bool first, std::uint32_t pixels) const;
  void sleep_in_row();
  void catch_up_row(const sc_core::sc_time& until, bool inclusive);
  std::uint32_t rptr_gray_at(const sc_core::sc_time& te);
  std::uint32_t wptr_gray_seen();
  void on_mclk();
  // The phases of on_mclk: a burst's word, or the start of the next burst.
  void write_word(std::uint32_t depth_mask);
  void start_burst(std::uint32_t depth_mask);
  void push(const Entry& e, std::uint32_t writer_rptr, bool live);
  std::uint32_t to_gray(std::uint32_t b) const { return b ^ (b >> 1); }
  std::uint32_t from_gray(std::uint32_t g) const;
  std::uint32_t fill(std::uint32_t wptr, std::uint32_t rptr) const { return (wptr - rptr) & ptr_mask_; }

  FrameGrabberParams params_;
  std::uint32_t field_pixels_ = 0, field_words_ = 0;
  std::uint32_t ptr_mask_ = 0;  // 2 * depth - 1
  std::vector<Entry> ram_;      // the FIFO's dual-port RAM

  // Crossing registers (Gray pointers), the only signals inside the block.
  sc_core::sc_signal<std::uint32_t> wptr_gray_{"wptr_gray"};
  // Burst-granular wake-up of the writer (a Gray-coded count, pixel -> memory): the
  // writer sleeps until a field starts, a whole aligned burst is in the FIFO or the
  // field's last word is; waking per word cost ~5 memory clocks per word.
  sc_core::sc_signal<std::uint32_t> writer_wake_gray_{"writer_wake_gray"};
  std::uint32_t writer_wakes_ = 0;
  sc_core::sc_signal<std::uint32_t> rptr_gray_{"rptr_gray"};

  // Pixel side state.
  bool p_wake_only_ = false;
  sc_core::sc_time period_;                        // of pclk_i (zero: not a known clock)
  const VideoSampleSignal* video_line_ = nullptr;  // pixel_i's channel when it takes posted rows
  bool p_row_asleep_ = false;                      // asleep in a posted row since p_next_edge_
  sc_core::sc_time p_next_edge_;
  // The writer's rptr_gray writes (time in resolution units, value) not yet older than
  // the pixel side's next edge, and the value before them: a caught-up edge samples them.
  std::vector<std::pair<sc_dt::uint64, std::uint32_t>> rptr_writes_;
  std::uint32_t rptr_seen_base_ = 0;
  ClockDemand pclk_demand_;           // on while the pixel side is awake (GatedClock only)
  sc_core::sc_event_or_list wake_blanking_;  // active_i | vsync_i | hsync_i, built once at the start of simulation (next_trigger(a | b) allocates a list per sleep)
  bool in_field_ = false;
  bool first_pending_ = false;
  bool parity_ = false;
  std::uint32_t pix_count_ = 0;
  std::uint32_t line_x_ = 0;          // pixel of the row (the line checks)
  LineTimingCheck line_check_;        // the corner detector's line checks (common/video_timing.h)
  bool field_broken_ = false;         // the field being packed failed a timing check
  std::uint32_t pack_ = 0;
  int lanes_ = 0;
  std::uint32_t wptr_ = 0;
  std::vector<std::uint32_t> rsync_;  // synchroniser of rptr_gray, [0] first stage

  // Writer state.
  bool m_wake_only_ = false;
  ClockDemand mclk_demand_;           // on while the writer is awake (GatedClock only)
  std::uint32_t rptr_ = 0;
  std::vector<std::uint32_t> wsync_;  // synchroniser of wptr_gray
  bool busy_ = false;
  int mem_ = 1;                       // memory being written (the first field toggles to 0)
  bool any_field_ = false;
  std::uint32_t index_ = 0;           // next word of the field
  std::uint32_t left_ = 0;            // words left in the burst
  bool field_parity_ = false;
  bool pulse_ = false;
  bool head_opened_ = false;
  bool last_broken_ = false;          // the field being written was broken (no ready)
  bool prev_complete_ = false;       // the field before the one being written was complete        // the head word's field has been opened
  bool req_[kMemories] = {false, false};
  std::uint32_t wait_run_ = 0;

  std::uint64_t broken_fields_ = 0;
  std::uint64_t fields_started_ = 0, short_fields_ = 0, dropped_pixels_ = 0, words_pushed_ = 0, overflows_ = 0;
  std::uint32_t max_fill_ = 0, max_fill_seen_ = 0;
  std::uint64_t pixel_activations_ = 0, memory_activations_ = 0;
  std::uint64_t frames_ready_ = 0, incomplete_fields_ = 0, bursts_ = 0, stall_cycles_ = 0;
  std::uint64_t write_words_[kMemories] = {0, 0};
  std::uint32_t max_ack_wait_ = 0;
};

}  // namespace uwme::rtl
