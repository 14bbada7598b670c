// PAL video source of the RTL testbench (thesis 6.3.2, fig. 6.12, tables 6.7/6.8;
// docs/design.md#video-input-and-timing; faults: docs/design.md#video-timing-faults).
//
// The digitised output of a PAL camera + A/D converter, one sample per rising edge
// of the pixel clock clk_i. Each 8-bit grey cv::Mat given to the source (a queue
// filled with push_frame(), and/or a callback asked when the queue is empty) is sent
// as one field. All outputs are registered: they change on a rising edge of clk_i
// and a consumer clocked by the same edge sees them one clock later.
//
// ---- Line timing (one line = samples_per_line clocks) ------------------------------
//   samples_per_line N = round(line_us * f)            64 us  -> 512 @ 8 MHz
//   sample 0           : hsync_o = 1 for this one clock (the leading edge of the
//                        horizontal sync; the 4.7 us analogue sync tip and the back
//                        porch follow, blanked)
//   samples [h_start, h_start + W) : active video, active_o = 1, pixel_o = image
//   samples [h_start + W, N)        : front porch, blanked (active_o = 0)
//   front porch        F = round(front_porch_us * f)    (PAL 1.65 us)
//   h_start            = N - W - F                      (sync + back porch)
//   Per row of table 6.7 (defaults line_us = 64, front_porch_us = 1.65):
//     630x288 @ 12 MHz: N = 768, W = 630 (52.50 us), F = 20, h_start = 118 (9.83 us)
//     524x288 @ 10 MHz: N = 640, W = 524 (52.40 us), F = 17, h_start =  99 (9.90 us)
//     420x288 @  8 MHz: N = 512, W = 420 (52.50 us), F = 13, h_start =  79 (9.88 us)
//     210x144 @  4 MHz: N = 256, W = 210 (52.50 us), F =  7, h_start =  39 (9.75 us)
//   (the thesis' 52.48 us = 82 % of the line is 419.84 samples at 8 MHz, rounded to
//   the 420 of table 6.7.) Blanked samples carry pixel_o = 0. This is the digital
//   interface after sync separation: one hsync per line, one vsync per field, no
//   analogue equalising/broad pulses or half lines.
//
// ---- Field timing -----------------------------------------------------------------
//   625 lines per frame = two fields of 312.5 lines; digitally the fields alternate
//   field 1 (field_o = 0, "odd"):  313 lines;  field 2 (field_o = 1, "even"): 312 lines
//   (lines_per_frame L: ⌈L/2⌉ and ⌊L/2⌋, for cameras other than PAL, e.g. 1050 lines of
//   38.1 µs for 640×480 with active_window_lines = 480)
//   (BT.656 convention for field_o). Mean 312.5 lines; two fields = 625 * 64 us = 40 ms
//   exactly. Line 0 of a field carries vsync_o = 1 (one clock, together with that
//   line's hsync pulse) and field_o changes on that same edge.
//   Lines [first_active_line, first_active_line + active_window_lines) (23 .. 310)
//   are the active window: 288 lines; an image of height H uses every
//   step = active_window_lines / H th line of it (H = 288: every line, step 1;
//   H = 144 (210x144 @ 4 MHz, table 6.7): every other line, step 2, the vertical
//   counterpart of halving the sampling rate). The remaining lines are vertical
//   blanking: 25 (field 1) and 24 (field 2), mean 24.5 = 312.5 - 288. The thesis
//   writes 25.5 lines because PAL's 287.5 active lines are rounded up to 288 (the
//   half line counted as a whole one).
//   fields_per_image = 1 (default): every field carries an image (50 images/s).
//   fields_per_image = 2: 25 images/s as the accelerator processes them (one field
//   per PAL frame): images go into field 1 only, field 2 keeps its syncs but
//   active_o stays low (consumers that flush on vsync should gate it with field_o).
//
// ---- End of stream / idle ---------------------------------------------------------
//   At the start of each image field the next frame is taken from the queue, else
//   from the callback. If there is none, the stream ends: the source emits one
//   trailing vsync + hsync pulse at the time the next field would have started (so
//   the last field's length is observable and a consumer that empties on vsync
//   flushes the last image), then drives all outputs low and stops activating (no
//   clock sensitivity) until push_frame() is called again, which starts a new field
//   on the next clock edge. done_event() is notified when the stream ends;
//   frames_sent() counts images whose field has been completely sent. With
//   stop_when_done, sc_stop() is called at the end of the stream.
//   During blanking the source does not run on every clock either: when its outputs
//   are constant for k > 1 edges (and clk_i is bound to an sc_clock or a GatedClock) it
//   sleeps until half a clock before the next edge at which an output changes. While
//   asleep (and after the end of the stream) it releases its demand on a GatedClock
//   (systemc_modules/clock/gated_clock.h), so a gated pixel clock can stop in blanking.
//   Nor during active video, when pixel_o is bound to a VideoSampleSignal that is not
//   materialised (systemc_modules/common/video_sample_signal.h: nothing traces the
//   pixel line or waits on its changes): at a row's first sample the source posts the
//   row's samples to the line, which returns each one at its edge as if written then,
//   and sleeps to the edge where active_o falls (or a vsync glitch), releasing its demand
//   on the pixel clock as in blanking: the line needs no edges to show its samples.
//
// ---- Fault injection (testbench.fault), applied to the image of index fault_frame only ---
//   (indices count images from 0; R = fault_row, default H / 2; the "line of row R" is
//   the field line that carries active row R)
//   missing_hsync: the hsync pulse of the line of row R is not emitted (its video is
//                  sent as usual). Signature: that field has one hsync fewer, one
//                  hsync-to-hsync interval of 2N clocks and 2W active samples.
//   short_line:    the line of row R ends its active video early: only the first
//                  fault_short_pixels (default W / 2) samples of the row are sent,
//                  active_o falls after them. Signature: one line with fewer than W
//                  active samples; the field has H*W - (W - short) pixels.
//   vsync_glitch:  a spurious one-clock vsync pulse in the middle of the field: at
//                  sample h_start + W / 2 of the line of row R (during active video;
//                  pixels continue). Signature: two vsync pulses in that field, the
//                  real one at line 0 and the glitch; line and field timing unchanged.
//   extra_line:    the field carries H + 1 active lines: after the last active row,
//                  the next line of the active grid (first_active_line + H * step, a
//                  line of bottom blanking otherwise) repeats the last row. Field
//                  length unchanged. Signature: H + 1 active lines, (H + 1) * W pixels.
//   The accelerator finds each by its signature (the corner detector's and the frame
//   grabber's timing checks, corner_detector.h) and drops that frame (docs/architecture.md).
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <string>

#include <opencv2/core.hpp>
#include <systemc>

#include "reference_model/timing.h"
#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/video_sample_signal.h"
#include "systemc_modules/common/sc_compat.h"

namespace uwme::tb {

enum class PalFault { none, missing_hsync, short_line, vsync_glitch, extra_line };

// "none", "missing_hsync", ... (the config spelling of testbench.fault).
const char* to_string(PalFault fault);
// Parses the config spelling; throws std::invalid_argument on an unknown name.
PalFault pal_fault_from_string(const std::string& name);

struct PalSourceParams {
  int width = 420;                // W: active samples per line
  int height = 288;               // H: active lines per field (288, or 288 / k)
  double clock_hz = 8.0e6;        // pixel (sampling) clock, table 6.7
  double line_us = 64.0;          // PAL line period
  int lines_per_frame = 625;      // two fields: field 1 ⌈L/2⌉ lines, field 2 ⌊L/2⌋ (PAL 313 + 312)
  double front_porch_us = timing::kFrontPorchUs;  // end of active video to the next hsync (1.65 µs)
  int first_active_line = timing::kFirstActiveLine;  // field line (0 = vsync line) of the active window start
  int active_window_lines = 288;  // lines of the active window
  int fields_per_image = 1;       // 1: every field an image; 2: field 1 only (25 images/s)
  bool trailing_vsync = true;     // the end-of-stream vsync pulse (see above)
  bool stop_when_done = false;    // sc_stop() at the end of the stream
  bool skip_idle_clocks = true;   // sleep through constant blanking intervals
  PalFault fault = PalFault::none;
  int fault_frame = 0;            // image index the fault applies to
  int fault_row = -1;             // active row R of the fault; -1: H / 2
  int fault_short_pixels = -1;    // samples of the short line; -1: W / 2
};

// The timing derived from the parameters (numbers of the header comment).
struct PalTiming {
  int samples_per_line = 0;   // N
  int h_active_start = 0;     // first active sample of a line
  int front_porch = 0;        // F
  int hsync_tip_samples = 0;  // analogue sync tip length (4.7 us), information only
  int lines_field1 = 313;
  int lines_field2 = 312;
  int line_step = 1;          // field lines per image row
  int fault_row = 0;          // resolved
  int fault_short_pixels = 0; // resolved
  double active_us = 0.0;     // W / f
};

// Computes and checks the timing; throws std::invalid_argument when the parameters
// cannot make a valid PAL field (W does not fit the line, H the window, ...).
PalTiming pal_timing(const PalSourceParams& params);

class PalSource : public sc_core::sc_module {
 public:
  using FrameCallback = std::function<bool(cv::Mat& frame)>;  // false: no more frames

  sc_core::sc_in<bool> clk_i{"clk_i"};
  sc_core::sc_out<std::uint8_t> pixel_o{"pixel_o"};
  sc_core::sc_out<bool> hsync_o{"hsync_o"};
  sc_core::sc_out<bool> vsync_o{"vsync_o"};
  sc_core::sc_out<bool> field_o{"field_o"};
  sc_core::sc_out<bool> active_o{"active_o"};

  UWME_SC_HAS_PROCESS(PalSource);
  PalSource(const sc_core::sc_module_name& name, const PalSourceParams& params = {});

  // Queues a frame (CV_8UC1, width x height; copied). Throws std::invalid_argument
  // otherwise. Callable before and during simulation (restarts an ended stream).
  void push_frame(const cv::Mat& frame);
  // Asked for the next frame when the queue is empty.
  void set_frame_callback(FrameCallback callback) { callback_ = std::move(callback); }

  const PalSourceParams& params() const { return params_; }
  const PalTiming& timing() const { return timing_; }
  int frames_sent() const { return frames_sent_; }
  int fields_sent() const { return fields_sent_; }
  bool done() const { return done_; }
  const sc_core::sc_event& done_event() const { return done_event_; }
  // Number of times the process ran (for checking that idle clocks are skipped).
  std::uint64_t activations() const { return activations_; }

  void trace(sc_core::sc_trace_file* tf) const;

 protected:
  void start_of_simulation() override;

 private:
  enum class State { idle, running, trailing };

  void on_activation();
  void process_edge();
  bool start_field();        // false: no frame, stream ends
  void begin_line();         // computes the current line's layout
  int next_change_after(int col) const;  // next sample index with an output change (N: line end)
  void write_outputs(std::uint8_t pixel, bool hsync, bool vsync, bool field, bool active);
  void go_idle();
  std::string check_frame(const cv::Mat& frame) const;  // empty: valid

  PalSourceParams params_;
  PalTiming timing_;
  FrameCallback callback_;
  std::deque<cv::Mat> queue_;

  // Current position: the edge about to be processed.
  State state_ = State::idle;
  bool wake_only_ = false;   // the next activation is a timed/event wake, not an edge
  uwme::rtl::ClockDemand clk_demand_;  // on while awake (GatedClock only)
  int line_ = 0;
  int col_ = 0;
  int lines_in_field_ = 313;
  bool field2_ = true;       // parity of the field being sent (first field: field 1)
  bool image_field_ = false;
  bool faulty_ = false;
  int image_index_ = -1;
  cv::Mat image_;
  const std::uint8_t* row_ptr_ = nullptr;

  // Layout of the current line.
  int row_ = -1;             // image row, -1: no video
  int act_begin_ = 0, act_end_ = 0;
  bool line_hsync_ = true;
  bool line_vsync_ = false;
  int glitch_col_ = -1;

  // Output registers (written only when they change).
  std::uint8_t pixel_ = 0;
  bool hsync_ = false, vsync_ = false, field_ = false, active_ = false;

  sc_core::sc_time period_ = sc_core::SC_ZERO_TIME;  // zero: cannot skip
  // pixel_o's channel when it takes posted rows (video_sample_signal.h), else nullptr.
  uwme::rtl::VideoSampleSignal* video_line_ = nullptr;
  bool row_posted_ = false;  // the current line's active samples are posted
  cv::Mat posted_image_;     // holds the posted row's image until the next post
  sc_core::sc_event wake_event_;
  sc_core::sc_event done_event_;
  int frames_sent_ = 0;
  int fields_sent_ = 0;
  bool done_ = false;
  std::uint64_t activations_ = 0;
};

}  // namespace uwme::tb
