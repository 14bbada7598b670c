#pragma once
// Cycle-accurate RTL view of the corner detector (thesis 6.2.1, fig. 6.2–6.5, tables
// 6.1/6.2, eq. 6.12/6.13). Bit-exact with uwme::detect_corners (reference_model/
// corner_detector.h, whose definitions are the specification).
//
// Pipeline (one clock enable = one active pixel, or one drain step after the field's
// last pixel; registers named as in docs/rtl_corner_detector.md):
//
//   pixel_i ─► IN ─► WG1 (2 line FIFOs of W + 3×3) ─► PREWITT ─► PRODUCTS
//           ─► WG2 (over the products) ─► SUMS ─► P ─► WG3 (over P) ─► COMPARE (NMS)
//           (P: the full-width eq. 6.3 saturated, or normalised to exponent and mantissa,
//           into p_bits; WG3, NMS and the SPE array work on that p_bits-bit value)
//           ─► SPE array (N elements, or (N+1)/2 time-shared ones)
//
// Each window generator spans 2W + 3 enables from the capture of its window's first
// (top-left) element in the register feeding it (IN, PRODUCTS, P) to the capture of the
// window's last element in its nine registers; PREWITT, PRODUCTS, SUMS, P, COMPARE are
// one register each. From the capture of a pixel in IN to the capture in COMPARE of the
// NMS result of the window whose 7×7 support starts at that pixel the pipeline therefore
// takes 3·(2W + 3) + 5 enables (eq. 6.13). The model measures this with a sideband tag
// (the enable index at which the support's first pixel arrived), see latency_cycles().
//
// End of field: self-timed. After the W·H-th active pixel the pipeline keeps stepping
// on every clock (drain) until COMPARE has evaluated the last NMS centre (W−4, H−4);
// the SPE array then settles behind its last input while it is read out best first, one
// entry per clock (corner_valid_o / corner_addr_o / corner_p_o, corner_last_o with the
// last entry, field_done_o with corner_count_o). Then the array is cleared. vsync_i
// starts a field; a vsync before the read-out of the previous field is complete is an
// error (SC_REPORT_ERROR): that field's list is dropped and the new field starts.
//
// Video timing checks (testbench.fault, docs/design.md#video-timing-faults,
// pal_source.h): only a vsync together with its line's hsync starts a field. A field is
// broken when, in it,
//   an hsync comes in the middle of a row (short line: fewer than W pixels),
//   a row's first pixel comes after fewer hsyncs since the previous row than row 1 did
//   after row 0 (missing hsync; the rows are every line_step-th line),
//   a vsync without hsync comes during active video (vsync glitch),
//   the next field's vsync comes before W·H pixels (short field), or
//   active video comes in the drain / read-out, after W·H pixels (extra line).
// The first fault found abandons the field (its list is not read out, or no further;
// the detector waits for the next field), and the vsync that starts the next field
// pulses field_done_o with no entries and corner_count_o = a broken-field status word
// (kFieldBroken | kind << 24 | row, describe_field_status()): every field started
// gets exactly one field_done_o, so the board counts frames as the source sent them.
// An extra line that comes after the list is out (a short list, or rows every other
// line) gets a late status word (| kFieldLate) at its first pixel, a second
// field_done_o for that field: the board then reports the frame dropped.
//
// Sleeping (params.sleep_when_idle): the pipeline steps only on clock enables (active_i)
// and in the drain / read-out, so on an edge that samples no active pixel, no vsync, and
// (mid-line only) no hsync, with the outputs already low, the next edge does nothing
// unless one of those inputs changes. The process then stops listening to the clock
// (releasing its demand on a GatedClock, docs/clocks.md) and waits for vsync_i, for
// active_i in a field, for hsync_i in a field (the line checks). The sources
// are registered: a change at edge t wakes the process in a later delta of t, and it
// resumes with edge t + 1, the edge that samples the change, as if clocked throughout.
// In WaitField (vertical blanking, fields without an image) it waits for vsync_i alone.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "reference_model/bit_widths.h"
#include "reference_model/corner_detector.h"
#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/common/video_sample_signal.h"
#include "systemc_modules/common/video_timing.h"

namespace uwme::rtl {

// Broken-field status word on corner_count_o (with field_done_o, no entries; FieldFault
// in common/video_timing.h).
constexpr std::uint32_t kFieldBroken = 0x80000000u;
// With kFieldBroken: the field whose list has already gone out (an extra line after it).
constexpr std::uint32_t kFieldLate = 0x40000000u;
constexpr std::uint32_t field_status(FieldFault fault, std::uint32_t row) {
  return kFieldBroken | (static_cast<std::uint32_t>(fault) << 24) | (row & 0xFFFFu);
}
constexpr bool field_broken(std::uint32_t count) { return (count & kFieldBroken) != 0; }
constexpr FieldFault field_fault(std::uint32_t status) { return static_cast<FieldFault>((status >> 24) & 0x3Fu); }
constexpr bool field_late(std::uint32_t count) { return field_broken(count) && (count & kFieldLate) != 0; }
constexpr std::uint32_t field_fault_row(std::uint32_t status) { return status & 0xFFFFu; }
// "short line at row 144", ... (the board's drop reason).
inline std::string describe_field_status(std::uint32_t status) {
  const std::string row = std::to_string(field_fault_row(status));
  switch (field_fault(status)) {
    case FieldFault::short_line: return "short line at row " + row;
    case FieldFault::missing_hsync: return "missing hsync before row " + row;
    case FieldFault::vsync_glitch: return "vsync glitch at row " + row;
    case FieldFault::short_field: return "short field, vsync at row " + row;
    case FieldFault::extra_line: return "extra line after row " + std::to_string(field_fault_row(status) - 1);
    case FieldFault::none: break;
  }
  return "broken field";
}

struct CornerDetectorParams {
  int width = 420;   // W, active pixels per line (8 ≤ W ≤ 65535)
  int height = 288;  // H, active lines per field (8 ≤ H ≤ 65535, W·H < 2^32)
  CornerParams corner;  // λ, N, margin, p_bits (≤ 63), SPE mode, P format
  // Sleep while no clock can change anything (see "Sleeping" in the header comment):
  // false = clocked on every pixel clock (the reference the twin tests compare with).
  bool sleep_when_idle = true;
};

// Debug taps (not hardware): called from inside the clocked process when the named
// register is written with a value for an in-image centre. Empty = not called.
struct CornerDetectorProbes {
  // PREWITT register, centre (x, y) with 1 ≤ x ≤ W−2, 1 ≤ y ≤ H−2.
  std::function<void(int x, int y, std::int32_t ix, std::int32_t iy)> prewitt;
  // P register (with the SUMS it was computed from), 2 ≤ x ≤ W−3, 2 ≤ y ≤ H−3.
  std::function<void(int x, int y, std::int32_t a, std::int32_t b, std::int32_t c, std::uint64_t p)> cornerness;
  // COMPARE register, 3 ≤ x ≤ W−4, 3 ≤ y ≤ H−4. latency: enables from the arrival of
  // the first pixel of the 7×7 support ((x−3, y−3)) to this write (sideband tag).
  std::function<void(int x, int y, std::uint64_t p, bool is_max, std::uint32_t latency)> nms;
};

class CornerDetector : public sc_core::sc_module {
 public:
  // Pixel clock domain inputs.
  sc_core::sc_in<bool> clk_i{"clk_i"};
  sc_core::sc_in<std::uint8_t> pixel_i{"pixel_i"};  // 8 bit (widths::kPixelBits)
  sc_core::sc_in<bool> active_i{"active_i"};        // active pixel on pixel_i (clock enable)
  sc_core::sc_in<bool> hsync_i{"hsync_i"};          // one-clock pulse at the start of a line
  sc_core::sc_in<bool> vsync_i{"vsync_i"};          // one-clock pulse at the start of a field

  // Corner list, best first, one per clock after the field.
  sc_core::sc_out<bool> corner_valid_o{"corner_valid_o"};
  sc_core::sc_out<std::uint32_t> corner_addr_o{"corner_addr_o"};  // y·W + x (eq. 6.11)
  sc_core::sc_out<std::uint64_t> corner_p_o{"corner_p_o"};        // P register, p_bits (34) bits (p_format)
  sc_core::sc_out<bool> corner_last_o{"corner_last_o"};           // with the last entry
  sc_core::sc_out<bool> field_done_o{"field_done_o"};             // list complete (also if empty)
  sc_core::sc_out<std::uint32_t> corner_count_o{"corner_count_o"};  // entries emitted, valid with field_done_o

  UWME_SC_HAS_PROCESS(CornerDetector);
  CornerDetector(const sc_core::sc_module_name& name, const CornerDetectorParams& params);

  void trace(sc_core::sc_trace_file* tf) const;
  void set_probes(CornerDetectorProbes probes) { probes_ = std::move(probes); }
  const CornerDetectorParams& params() const { return params_; }

  // Measured (sideband tag) latency of the most recent field's first NMS result, centre
  // (3, 3), whose support starts at the field's first pixel; 0 before the first one.
  std::uint32_t latency_cycles() const { return latency_first_; }
  // Min / max of the measured latency over every NMS result of the most recent field.
  std::uint32_t latency_min() const { return latency_min_; }
  std::uint32_t latency_max() const { return latency_max_; }
  // Enables after the field's last pixel until COMPARE held centre (W−4, H−4).
  std::uint32_t drain_cycles() const { return drain_cycles_; }
  // Clocks from the last COMPARE write to the field_done_o pulse (SPE settle + read-out).
  std::uint32_t readout_cycles() const { return readout_cycles_; }
  std::uint64_t fields_done() const { return fields_done_; }
  // Fields found broken by the timing checks (reported with a status word).
  std::uint64_t fields_broken() const { return fields_broken_; }
  std::uint64_t pipeline_enables() const { return enable_count_; }
  // Process activations (simulation cost): clocked edges plus wake-ups.
  std::uint64_t activations() const { return activations_; }

 private:
  // Demands the pixel clock while awake (on at the start), releases it while asleep.
  void start_of_simulation() override;
  ClockDemand clk_demand_;
  // vsync_i | active_i (| hsync_i), built once at the start of simulation (next_trigger(a | b) allocates a list per sleep)
  sc_core::sc_event_or_list wake_field_, wake_line_;
  bool wake_only_ = false;  // the next activation is a wake-up by an input, not an edge
  sc_core::sc_time period_;  // of clk_i (zero: not a known clock)
  const VideoSampleSignal* video_line_ = nullptr;  // pixel_i's channel when it takes posted rows
  bool row_asleep_ = false;                        // asleep in a posted row since row_next_edge_
  sc_core::sc_time row_next_edge_;
  std::uint64_t activations_ = 0;

  // Sideband carried with every element (debug/control, not datapath): the element's
  // position in the stream, its field and the arrival enable of its support's first pixel.
  struct Tag {
    std::uint16_t x = 0, y = 0;
    std::uint8_t field = 0;
    bool valid = false;       // the register holds an in-region value
    std::uint32_t birth = 0;  // enable index at which the support's first pixel entered IN
  };
  struct Pix { std::uint8_t v = 0; Tag t; };
  struct Prod { std::int32_t xx = 0, xy = 0, yy = 0; Tag t; };  // 20-bit products
  struct Pval { std::uint64_t p = 0; Tag t; };                    // p_bits-bit P (saturated or packed)

  // Fig. 6.3: two line FIFOs of W elements and nine registers. push() is one clock
  // enable: the row inputs are the new element and the two FIFO outputs.
  template <class T>
  struct WindowGenerator {
    std::vector<T> fifo_a, fifo_b;
    std::size_t rd = 0;
    T win[3][3]{};  // [row][col], row 2 / col 2 = newest
    void configure(int w) {
      fifo_a.assign(static_cast<std::size_t>(w), T{});
      fifo_b.assign(static_cast<std::size_t>(w), T{});
      rd = 0;
    }
    void push(const T& in) {
      const T a_out = fifo_a[rd];
      const T b_out = fifo_b[rd];
      fifo_b[rd] = a_out;
      fifo_a[rd] = in;
      if (++rd == fifo_a.size()) rd = 0;
      for (auto& row : win) {
        row[0] = row[1];
        row[1] = row[2];
      }
      win[0][2] = b_out;
      win[1][2] = a_out;
      win[2][2] = in;
    }
  };

  struct SpeEntry {
    bool full = false;
    std::uint64_t p = 0;
    std::uint32_t addr = 0;
  };

  enum class State : std::uint8_t { WaitField, Active, Drain, Readout };

  void on_clock();
  // One clock edge with the inputs sampled there; the pixel from pixel_i, or for an edge
  // slept through in a posted row (caught_up_edge, its time) from the line.
  void clock_edge(bool vsync, bool hsync, bool active, const sc_core::sc_time* caught_up_edge);
  void catch_up_row();
  // The phases of on_clock: the field's timing checks (true: drove field_done_o), then
  // by state one active pixel, one drain element or one read-out entry (true: drove
  // the corner outputs).
  bool check_field_timing(bool vsync, bool hsync, bool active);
  void clock_pixel(std::uint8_t pixel);
  void clock_drain();
  bool clock_readout();
  void sleep_if_idle(bool vsync, bool hsync, bool active);
  void start_field();
  void break_field(FieldFault fault, std::uint32_t row);
  // One clock enable of the pipeline, and its stages (drawn at the top), last to first.
  void step_pipeline(const Pix& in);
  SpeEntry compare_entry() const;  // the COMPARE register as the SPE array's input
  void compare_stage(std::uint32_t enable);
  void cornerness_stage();
  std::uint64_t normalise_p(std::uint64_t v) const;  // PFormat::Float: leading-one detector + shifter
  void sums_stage();
  void products_stage();
  void prewitt_stage();
  void spe_step(SpeEntry in);  // one clock of the SPE array, `in` enters element 0
  SpeEntry spe_element(std::size_t k, const SpeEntry& x);
  bool read_entry(int r, SpeEntry& e, bool& last) const;
  void set_outputs(bool valid, std::uint32_t addr, std::uint64_t p, bool last, bool done, std::uint32_t count);

  CornerDetectorParams params_;
  CornerDetectorProbes probes_;
  int w_ = 0, h_ = 0, margin_ = 3;
  std::uint64_t p_limit_ = 0;
  bool p_float_ = false;  // p_format == Float
  PFloatFields p_fields_;
  bool time_shared_ = false;

  // Control.
  State state_ = State::WaitField;
  std::uint8_t field_ = 0;
  std::uint16_t in_x_ = 0, in_y_ = 0;  // position of the next element entering IN
  std::uint32_t pixels_ = 0;           // active pixels of the field so far
  std::uint32_t enable_count_ = 0;     // clock enables of the pipeline (sideband clock)
  LineTimingCheck line_check_;         // the line checks, shared with the frame grabber
  std::uint32_t broken_ = 0;           // status word of the abandoned field, 0: none
  bool list_out_ = false;              // the field's list is out, its next vsync not yet seen

  // Datapath registers.
  Pix in_r_;
  WindowGenerator<Pix> wg1_;
  struct { std::int32_t ix = 0, iy = 0; Tag t; } prewitt_r_;  // 11-bit signed (|I| ≤ 765)
  Prod products_r_;
  WindowGenerator<Prod> wg2_;
  struct { std::int32_t a = 0, b = 0, c = 0; Tag t; } sums_r_;  // 24 bits (table 6.1)
  Pval p_r_;
  std::uint8_t state_code_ = 0;  // for tracing
  WindowGenerator<Pval> wg3_;
  struct { bool candidate = false; std::uint64_t p = 0; std::uint32_t addr = 0; Tag t; } compare_r_;

  // SPE array: Full = N elements (hi only); TimeShared = (N+1)/2 elements (hi + lo).
  // link_[i] is the output register of element i feeding element i + 1.
  std::vector<SpeEntry> hi_, lo_, link_;
  std::vector<std::size_t> valid_links_, next_links_;  // indices of valid links, descending
  int readout_index_ = -1;
  std::uint32_t emitted_ = 0;

  // Measurements.
  std::uint32_t latency_first_ = 0, latency_min_ = 0, latency_max_ = 0;
  std::uint32_t cur_lat_first_ = 0, cur_lat_min_ = 0, cur_lat_max_ = 0;
  std::uint32_t last_pixel_enable_ = 0, drain_cycles_ = 0, readout_cycles_ = 0, readout_clocks_ = 0;
  std::uint64_t fields_done_ = 0, fields_broken_ = 0;

  // Output shadow (written only on change).
  bool out_valid_ = false, out_last_ = false, out_done_ = false;
  bool outputs_initialised_ = false;
};

}  // namespace uwme::rtl
