// The pixel line with posted rows: see video_sample_signal.h.
#include "systemc_modules/common/video_sample_signal.h"

#include <string>

namespace uwme::rtl {

namespace {
constexpr const char* kMsg = "uwme/rtl/video_sample_signal";

bool before_simulation() {
  const sc_core::sc_status s = sc_core::sc_get_status();
  return s == sc_core::SC_ELABORATION || s == sc_core::SC_BEFORE_END_OF_ELABORATION ||
         s == sc_core::SC_END_OF_ELABORATION || s == sc_core::SC_START_OF_SIMULATION;
}
}  // namespace

void VideoSampleSignal::set_lazy(bool on) {
  if (!on) {
    materialise();
    return;
  }
  if (!lazy_) SC_REPORT_ERROR(kMsg, (std::string("'") + name() + "' is materialised for good").c_str());
}

void VideoSampleSignal::materialise() const {
  if (!lazy_) return;
  if (row_ != nullptr && sc_core::sc_get_status() == sc_core::SC_RUNNING && edges_visible(sc_core::sc_time_stamp(), true) <= static_cast<std::uint64_t>(count_)) {
    // The driver is asleep through the row: its samples would never reach the signal.
    SC_REPORT_ERROR(kMsg, (std::string("'") + name() + "': traced or waited on during a posted row").c_str());
    return;
  }
  lazy_ = false;
}

void VideoSampleSignal::post_row(const std::uint8_t* samples, int count, const sc_core::sc_time& period) {
  if (!lazy_) {
    SC_REPORT_ERROR(kMsg, (std::string("'") + name() + "': row posted to a materialised signal").c_str());
    return;
  }
  if (count < 0 || period == sc_core::SC_ZERO_TIME) {
    SC_REPORT_ERROR(kMsg, (std::string("'") + name() + "': a row needs count >= 0 and a period").c_str());
    return;
  }
  before_ = read();  // what the line shows until the first sample is written: the last
                     // value of a row that ends at this edge, or the signal's own
  row_ = samples;
  count_ = count;
  t0_ = sc_core::sc_time_stamp();
  period_ = period;
  driver_delta_ = sc_core::sc_delta_count_at_current_time();
}

std::uint64_t VideoSampleSignal::edges_visible(const sc_core::sc_time& t, bool after_driver) const {
  if (row_ == nullptr || t < t0_) return 0;
  const sc_dt::uint64 offset = (t - t0_).value(), p = period_.value();
  const sc_dt::uint64 k = offset / p;
  // The edge at t itself has been written only after the driver's delta.
  return offset % p != 0 || after_driver ? k + 1 : k;
}

const std::uint8_t& VideoSampleSignal::value(std::uint64_t visible) const {
  if (visible == 0) return before_;
  if (visible > static_cast<std::uint64_t>(count_)) return m_cur_val;
  return row_[visible - 1];
}

const std::uint8_t& VideoSampleSignal::seen_at_edge(const sc_core::sc_time& te) const {
  return value(edges_visible(te, false));
}

std::uint64_t VideoSampleSignal::posted_edges_after(const sc_core::sc_time& now, const sc_core::sc_time& period) const {
  if (!lazy_ || row_ == nullptr || period != period_ || now + period <= t0_) return 0;
  // Reader edge t0 + k * period sees sample k - 1, so the row's samples are seen up to
  // its edge t0 + count * period.
  const sc_core::sc_time row_end = t0_ + period_ * static_cast<double>(count_);
  return now < row_end ? (row_end - now).value() / period_.value() : 0;
}

const std::uint8_t& VideoSampleSignal::read() const {
  if (row_ == nullptr) {
    if (lazy_ && before_simulation()) materialise();  // sc_trace keeps a reference to m_cur_val
    return m_cur_val;
  }
  return value(edges_visible(sc_core::sc_time_stamp(), sc_core::sc_delta_count_at_current_time() > driver_delta_));
}

const sc_core::sc_event& VideoSampleSignal::value_changed_event() const {
  materialise();
  return sc_core::sc_signal<std::uint8_t>::value_changed_event();
}

const sc_core::sc_event& VideoSampleSignal::default_event() const {
  materialise();
  return sc_core::sc_signal<std::uint8_t>::default_event();
}

}  // namespace uwme::rtl
