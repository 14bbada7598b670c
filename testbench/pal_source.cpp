// PAL video source: see pal_source.h for the timing and fault definitions.
#include "testbench/pal_source.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "reference_model/timing.h"

namespace uwme::tb {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("PalSource: " + what);
}

}  // namespace

const char* to_string(PalFault fault) {
  switch (fault) {
    case PalFault::none: return "none";
    case PalFault::missing_hsync: return "missing_hsync";
    case PalFault::short_line: return "short_line";
    case PalFault::vsync_glitch: return "vsync_glitch";
    case PalFault::extra_line: return "extra_line";
  }
  return "?";
}

PalFault pal_fault_from_string(const std::string& name) {
  for (PalFault f : {PalFault::none, PalFault::missing_hsync, PalFault::short_line, PalFault::vsync_glitch,
                     PalFault::extra_line}) {
    if (name == to_string(f)) return f;
  }
  throw std::invalid_argument("unknown testbench.fault '" + name +
                              "' (none|missing_hsync|short_line|vsync_glitch|extra_line)");
}

PalTiming pal_timing(const PalSourceParams& p) {
  require(p.clock_hz > 0.0, "clock_hz must be > 0");
  require(p.line_us > 0.0 && p.front_porch_us >= 0.0, "line_us > 0 and front_porch_us >= 0 required");
  require(p.width >= 1 && p.height >= 1, "width and height must be >= 1");
  PalTiming t;
  const double samples_per_us = p.clock_hz * 1e-6;
  const timing::CameraLine line = timing::camera_line(p.clock_hz, p.line_us, p.front_porch_us, p.width);
  t.samples_per_line = line.samples_per_line;
  t.front_porch = line.front_porch;
  t.hsync_tip_samples = timing::samples_at(4.7, p.clock_hz);
  t.h_active_start = line.active_start;
  {
    std::ostringstream msg;
    msg << "width " << p.width << " does not fit a line of " << t.samples_per_line << " samples at "
        << p.clock_hz * 1e-6 << " MHz (front porch " << t.front_porch << ", at least 2 samples of sync)";
    require(line.fits(), msg.str());
  }
  require(p.lines_per_frame >= 4, "lines_per_frame must be >= 4");
  t.lines_field1 = (p.lines_per_frame + 1) / 2;
  t.lines_field2 = p.lines_per_frame / 2;
  require(p.active_window_lines >= 1 && p.height <= p.active_window_lines,
          "height must be <= active_window_lines (" + std::to_string(p.active_window_lines) + ")");
  t.line_step = p.active_window_lines / p.height;
  require(p.first_active_line >= 1, "first_active_line must be >= 1 (line 0 carries vsync)");
  // One spare line after the window for the extra_line fault, in the shorter field.
  require(p.first_active_line + p.active_window_lines < t.lines_field2,
          "the active window must end before the last line of the shorter field");
  require(p.fields_per_image == 1 || p.fields_per_image == 2, "fields_per_image must be 1 or 2");
  t.fault_row = p.fault_row < 0 ? p.height / 2 : p.fault_row;
  require(t.fault_row < p.height, "fault_row must be < height");
  t.fault_short_pixels = p.fault_short_pixels < 0 ? p.width / 2 : p.fault_short_pixels;
  require(t.fault_short_pixels < p.width, "fault_short_pixels must be < width");
  require(p.fault_frame >= 0, "fault_frame must be >= 0");
  t.active_us = p.width / samples_per_us;
  return t;
}

PalSource::PalSource(const sc_core::sc_module_name& name, const PalSourceParams& params)
    : sc_core::sc_module(name), params_(params), timing_(pal_timing(params)) {
  SC_METHOD(on_activation);
  sensitive << clk_i.pos();
  dont_initialize();
}

std::string PalSource::check_frame(const cv::Mat& frame) const {
  if (frame.type() != CV_8UC1 || frame.cols != params_.width || frame.rows != params_.height) {
    std::ostringstream msg;
    msg << "frame must be CV_8UC1 " << params_.width << "x" << params_.height << ", got type " << frame.type()
        << " " << frame.cols << "x" << frame.rows;
    return msg.str();
  }
  return {};
}

void PalSource::push_frame(const cv::Mat& frame) {
  const std::string err = check_frame(frame);
  if (!err.empty()) throw std::invalid_argument(std::string(name()) + ": " + err);
  queue_.push_back(frame.clone());
  if (done_ && state_ == State::idle) {
    done_ = false;
    wake_event_.notify(sc_core::SC_ZERO_TIME);
  }
}

void PalSource::start_of_simulation() {
  clk_demand_.attach(clk_i);
  const sc_core::sc_time period = uwme::rtl::clock_period(clk_i);
  if (period == sc_core::SC_ZERO_TIME) return;  // not a clock: run on every edge
  const double expected = 1.0 / params_.clock_hz;
  const double actual = period.to_seconds();
  // Tolerate the rounding of the period to the kernel's time resolution.
  const double tolerance = std::max(1e-6 * expected, sc_core::sc_get_time_resolution().to_seconds());
  if (std::abs(actual - expected) > tolerance) {
    std::ostringstream msg;
    msg << "clk_i period " << period << " differs from params.clock_hz " << params_.clock_hz << " Hz";
    SC_REPORT_WARNING("uwme/tb/pal_source", msg.str().c_str());
  }
  if (params_.skip_idle_clocks) period_ = period;
  // A pixel line that takes posted rows (video_sample_signal.h); whether it may is asked
  // at each row (it is materialised if traced).
  if (period_ != sc_core::SC_ZERO_TIME) video_line_ = dynamic_cast<uwme::rtl::VideoSampleSignal*>(pixel_o.get_interface());
}

void PalSource::trace(sc_core::sc_trace_file* tf) const {
  if (tf == nullptr) return;
  sc_core::sc_trace(tf, clk_i, clk_i.name());
  sc_core::sc_trace(tf, pixel_o, pixel_o.name());
  sc_core::sc_trace(tf, hsync_o, hsync_o.name());
  sc_core::sc_trace(tf, vsync_o, vsync_o.name());
  sc_core::sc_trace(tf, field_o, field_o.name());
  sc_core::sc_trace(tf, active_o, active_o.name());
}

void PalSource::on_activation() {
  ++activations_;
  if (wake_only_) {  // a timed or push wake-up: the work is done on the next edge
    wake_only_ = false;
    clk_demand_.set(true);
    return;          // static sensitivity: the next rising edge of clk_i
  }
  process_edge();
}

void PalSource::write_outputs(std::uint8_t pixel, bool hsync, bool vsync, bool field, bool active) {
  if (pixel != pixel_) pixel_o.write(pixel_ = pixel);
  if (hsync != hsync_) hsync_o.write(hsync_ = hsync);
  if (vsync != vsync_) vsync_o.write(vsync_ = vsync);
  if (field != field_) field_o.write(field_ = field);
  if (active != active_) active_o.write(active_ = active);
}

void PalSource::go_idle() {
  state_ = State::idle;
  done_ = true;
  done_event_.notify(sc_core::SC_ZERO_TIME);
  wake_only_ = true;
  clk_demand_.set(false);
  next_trigger(wake_event_);
  if (params_.stop_when_done) sc_core::sc_stop();
}

bool PalSource::start_field() {
  const bool next_field2 = !field2_;
  const bool needs_image = params_.fields_per_image == 1 || !next_field2;
  if (needs_image) {
    cv::Mat frame;
    if (!queue_.empty()) {
      frame = std::move(queue_.front());
      queue_.pop_front();
    } else if (callback_ && callback_(frame)) {
      const std::string err = check_frame(frame);
      if (!err.empty()) {
        SC_REPORT_ERROR("uwme/tb/pal_source", (std::string(name()) + ": callback " + err).c_str());
        return false;
      }
      if (!frame.isContinuous()) frame = frame.clone();
    } else {
      return false;
    }
    image_ = frame;
    ++image_index_;
    faulty_ = params_.fault != PalFault::none && image_index_ == params_.fault_frame;
  } else {
    image_.release();
    faulty_ = false;
  }
  image_field_ = needs_image;
  field2_ = next_field2;
  lines_in_field_ = field2_ ? timing_.lines_field2 : timing_.lines_field1;
  line_ = 0;
  col_ = 0;
  return true;
}

void PalSource::begin_line() {
  line_vsync_ = line_ == 0;
  line_hsync_ = true;
  row_ = -1;
  glitch_col_ = -1;
  act_begin_ = timing_.h_active_start;
  act_end_ = timing_.h_active_start + params_.width;
  if (image_field_) {
    const int rel = line_ - params_.first_active_line;
    if (rel >= 0 && rel % timing_.line_step == 0) {
      const int r = rel / timing_.line_step;
      if (r < params_.height || (r == params_.height && faulty_ && params_.fault == PalFault::extra_line)) row_ = r;
    }
  }
  if (row_ < 0) return;
  row_ptr_ = image_.ptr<std::uint8_t>(std::min(row_, params_.height - 1));
  if (faulty_ && row_ == timing_.fault_row) {
    switch (params_.fault) {
      case PalFault::missing_hsync: line_hsync_ = false; break;
      case PalFault::short_line: act_end_ = act_begin_ + timing_.fault_short_pixels; break;
      case PalFault::vsync_glitch: glitch_col_ = act_begin_ + params_.width / 2; break;
      default: break;
    }
  }
}

int PalSource::next_change_after(int col) const {
  int next = timing_.samples_per_line;  // the next line's first sample
  auto consider = [&](int c) {
    if (c > col && c < next) next = c;
  };
  if (line_hsync_ || line_vsync_) consider(1);  // the end of the line-start pulses
  if (row_ >= 0 && act_end_ > act_begin_) {
    if (row_posted_) consider(act_end_);  // the line carries the row: active_o falls next
    else if (col + 1 >= act_begin_ && col + 1 <= act_end_) consider(col + 1);  // pixels, then active_o falls
    consider(act_begin_);
  }
  if (glitch_col_ >= 0) {
    consider(glitch_col_);
    consider(glitch_col_ + 1);
  }
  return next;
}

void PalSource::process_edge() {
  if (state_ == State::trailing) {  // the edge after the trailing pulse
    write_outputs(0, false, false, field_, false);
    go_idle();
    return;
  }
  if (state_ == State::idle || line_ >= lines_in_field_) {
    if (state_ == State::running) {  // the previous field is complete
      ++fields_sent_;
      if (image_field_) ++frames_sent_;
    }
    if (!start_field()) {
      if (state_ == State::running && params_.trailing_vsync) {
        // The vsync (and hsync) a next field would start with; parity of that field.
        write_outputs(0, true, true, !field2_, false);
        state_ = State::trailing;
        return;  // static sensitivity: the next edge clears the pulse
      }
      write_outputs(0, false, false, field_, false);
      go_idle();
      return;
    }
    state_ = State::running;
  }
  if (col_ == 0) begin_line();

  const bool active = row_ >= 0 && col_ >= act_begin_ && col_ < act_end_;
  std::uint8_t pixel = active ? row_ptr_[col_ - act_begin_] : 0;
  if (active && col_ == act_begin_ && video_line_ != nullptr && video_line_->lazy()) {
    // The whole row at once: the line returns sample i at edge i of the row as if it had
    // been written then (video_sample_signal.h); no write, no event per pixel.
    video_line_->post_row(row_ptr_, act_end_ - act_begin_, period_);
    posted_image_ = image_;
    row_posted_ = true;
  }
  if (!active) row_posted_ = false;
  if (row_posted_) pixel = pixel_;  // the signal's own value stays (blanking, 0)
  const bool hsync = col_ == 0 && line_hsync_;
  const bool vsync = (col_ == 0 && line_vsync_) || col_ == glitch_col_;
  write_outputs(pixel, hsync, vsync, field2_, active);

  // Advance to the next edge at which an output changes.
  const int next = next_change_after(col_);
  const int edges = next - col_;
  col_ = next;
  if (col_ >= timing_.samples_per_line) {
    col_ = 0;
    ++line_;
  }
  if (edges > 1 && period_ != sc_core::SC_ZERO_TIME) {
    // Sleep to half a period before the edge `edges` clocks ahead, then take it (through a
    // posted row as well: the line needs no edges to show its samples; a traced clock
    // keeps them, as when the source ran on every pixel).
    wake_only_ = true;
    clk_demand_.set(row_posted_ && clk_demand_.clock_observed());
    next_trigger(period_ * static_cast<double>(edges - 1) + period_ / 2.0);
  }
}

}  // namespace uwme::tb
