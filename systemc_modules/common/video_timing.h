#pragma once
// The video-timing rule the corner detector and the frame grabber both apply to the PAL
// stream (docs/design.md "Video-timing faults"): one check both instantiate, so that the
// two blocks always find the same fields broken and the board's verdict (the detector's
// status word) matches what the grabber stored. No SystemC.
//   Only a vsync together with its line's hsync starts a field (pal_source.h). In a
//   field's video, after its first active pixel and before its last, a field is broken
//   by a lone vsync (vsync glitch), an hsync in the middle of a row (short line), or a
//   row that starts after fewer hsyncs since the previous row than row 1 did after row 0
//   (missing hsync; the rows are every line_step-th line, so the gap is learnt, not fixed).
// Short fields and extra lines depend on each block's own position in the field and stay
// with the blocks.
#include <cstdint>

namespace uwme::rtl {

// A broken field's fault (the corner detector's status word, corner_detector.h).
enum class FieldFault : std::uint8_t { none, short_line, missing_hsync, vsync_glitch, short_field, extra_line };

class LineTimingCheck {
 public:
  static constexpr bool starts_field(bool vsync, bool hsync) { return vsync && hsync; }

  void start_field() {
    hsyncs_since_row_ = 0;
    row_gap_ = 0;
  }

  // One pixel clock in a field's video (after its first active pixel, before its last)
  // that does not start a field; x is the column of the row's next pixel, first_row
  // whether that row is row 0. Returns the fault the clock shows, the first of vsync
  // glitch, short line, missing hsync, or none.
  FieldFault clock(bool vsync, bool hsync, bool active, std::uint32_t x, bool first_row) {
    if (vsync) return FieldFault::vsync_glitch;
    if (hsync) {
      if (x != 0) return FieldFault::short_line;
      if (hsyncs_since_row_ < 0xFFFFu) ++hsyncs_since_row_;
    }
    if (active && x == 0 && !first_row) {  // a row starts: as many hsyncs before it as before row 1
      if (hsyncs_since_row_ == 0 || (row_gap_ != 0 && hsyncs_since_row_ < row_gap_)) return FieldFault::missing_hsync;
      if (row_gap_ == 0) row_gap_ = hsyncs_since_row_;
    }
    return FieldFault::none;
  }

  // The row's last pixel went in: the next row's hsyncs count from here.
  void row_done() { hsyncs_since_row_ = 0; }

 private:
  std::uint16_t hsyncs_since_row_ = 0;  // since the last row's last pixel (a 16-bit register, saturating)
  std::uint16_t row_gap_ = 0;           // hsyncs between row 0 and row 1 (0: not yet seen)
};

}  // namespace uwme::rtl
