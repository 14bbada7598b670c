#pragma once
// The pixel line of the digital video interface (pal_source.h: pixel_o -> the corner
// detector's and the frame grabber's pixel_i) as a channel whose driver may post a
// row of samples at once instead of writing one per pixel clock.
//
// A source that knows its samples in advance (the PAL source of the testbench sends an
// image it holds) posts an active row at the edge of its first sample:
//   post_row(samples, count, period): sample i is what a clocked process writing at
//   edge now + i * period would have written, in the delta cycle of this call (the
//   driver's clocked delta, d0 = sc_delta_count_at_current_time(), the same at every
//   edge of a clock whose edges are timed notifications: any edge after time 0, where
//   a clock's first edge is a delta notification).
// From then on read() returns, at time t in delta cycle d, the value a per-edge driver
// would have left in the signal:
//   the value before the row            while t < t0, or t == t0 and d <= d0 (the
//                                       last sample of a row ending at t0, or the
//                                       signal's own value);
//   sample i                            from (t0 + i*period, d0 + 1) on, until
//   the signal's own value again        from (t0 + count*period, d0 + 1) on (the driver
//                                       writes its blanking value with an ordinary
//                                       write() at that edge).
// So a reader clocked by the same clock (running in delta d0 of every edge) sees at
// edge te the sample of the edge before te, exactly as through a register.
// seen_at_edge(te) is that value for any edge time te of the posted row, past or
// present, for a clocked reader that catches up edges it slept through (the corner
// detector, corner_detector.h): the row stays readable until the next post_row.
//
// Nobody sees the per-sample changes as events: the signal's value (m_cur_val) does not
// change during a posted row, no update is requested, no value_changed event fires.
// That is only right when nothing looks at the line except through read():
//   - a waveform (sc_trace keeps a reference to the signal's value, it does not call
//     read() at every time step), and
//   - a process sensitive to the line's value changes
// need the per-sample writes. Any call of read() before the simulation runs (which is
// what sc_trace does when a port or the signal is traced), or of value_changed_event() /
// default_event() (sensitivity) makes the signal "materialised" for good: lazy()
// becomes false, post_row() is refused, and the driver writes every sample as before.
// A driver asks lazy() from start_of_simulation on (the traces and static
// sensitivities are registered by then). set_lazy(false) materialises on request (the
// twin tests of the lazy path).
#include <cstdint>

#include <systemc>

namespace uwme::rtl {

class VideoSampleSignal : public sc_core::sc_signal<std::uint8_t> {
 public:
  explicit VideoSampleSignal(const char* name) : sc_core::sc_signal<std::uint8_t>(name, 0) {}

  const char* kind() const override { return "uwme_video_sample_signal"; }

  // Whether rows may be posted (see the header comment).
  bool lazy() const { return lazy_; }
  void set_lazy(bool on);

  // Driver: posts `count` samples, the first for the edge now (see the header comment).
  // The buffer must stay valid until the next post_row (or the end of simulation).
  // Refused (SC_REPORT_ERROR) on a materialised signal.
  void post_row(const std::uint8_t* samples, int count, const sc_core::sc_time& period);

  // The value a reader clocked in the driver's delta sees at edge time te (a time of
  // the grid t0 + k * period of the posted row, k >= 0): sample k - 1 of the row, or the
  // signal's own value before the row (k == 0) and after it (k > count).
  const std::uint8_t& seen_at_edge(const sc_core::sc_time& te) const;
  int row_samples() const { return count_; }  // of the posted row
  // For a reader clocked with `period` at edge time `now`: how many of its next edges
  // (now + period, now + 2 period, ...) see a sample of the posted row — 0 when none
  // does, the line is materialised or the row has another period. A reader may sleep
  // through that many edges and read them back with seen_at_edge().
  std::uint64_t posted_edges_after(const sc_core::sc_time& now, const sc_core::sc_time& period) const;

  const std::uint8_t& read() const override;
  const std::uint8_t& get_data_ref() const override { return read(); }
  const sc_core::sc_event& value_changed_event() const override;
  const sc_core::sc_event& default_event() const override;

 private:
  void materialise() const;  // const: called from the observers above
  // Samples visible at (t, after the driver's delta or not): 0 .. count + 1.
  std::uint64_t edges_visible(const sc_core::sc_time& t, bool after_driver) const;
  const std::uint8_t& value(std::uint64_t visible) const;  // for that many samples visible

  mutable bool lazy_ = true;
  const std::uint8_t* row_ = nullptr;
  int count_ = 0;
  sc_core::sc_time t0_, period_;
  sc_dt::uint64 driver_delta_ = 0;
  std::uint8_t before_ = 0;  // the value shown before the row's first sample
};

}  // namespace uwme::rtl
