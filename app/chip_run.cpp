#include "app/chip_run.h"

#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <systemc>

#include "app/input.h"
#include "app/params.h"
#include "app/schedule.h"

namespace uwme::app {

namespace {

// The texture unit's decision as its words came up (pair_record.h), for the host.
host::BoardTextureDecision board_texture_decision(const std::vector<tb::ReceivedPair>& pairs) {
  host::BoardTextureDecision d;
  for (const tb::ReceivedPair& p : pairs) {
    const rtl::PairTextureWord t = p.texture.value_or(rtl::PairTextureWord{});
    add_board_texture_pair(d, t.similarity(), t.kept(), t.outside());
  }
  return d;
}

}  // namespace

tb::ChipTestbenchConfig chip_config(const Config& cfg) {
  tb::ChipTestbenchConfig c;
  rtl::AcceleratorConfig& a = c.accelerator;
  a.width = cfg.get_i("video.width");
  a.height = cfg.get_i("video.height");
  a.algorithm = accelerator_params(cfg);
  a.max_points = std::max(256, a.algorithm.corner.n_points);
  a.fields_per_frame = cfg.get_i("video.fields");
  a.texture_on_board = texture_on_board(cfg);
  a.texture = texture_unit_params(cfg);
  a.sdram.cas_latency = cfg.get_i("memory.cas_latency");
  a.sdram.t_rcd = cfg.get_i("memory.t_rcd");
  a.sdram.t_rp = cfg.get_i("memory.t_rp");
  a.sdram.t_ras = cfg.get_i("memory.t_ras");
  a.sdram.t_rrd = cfg.get_i("memory.t_rrd");
  a.sdram.t_wr = cfg.get_i("memory.t_wr");
  a.sdram.t_rfc = cfg.get_i("memory.t_rfc");
  a.sdram.t_refi = cfg.get_i("memory.t_refi");
  a.sdram.refresh_enabled = cfg.get_bool("memory.refresh");
  a.sdram.max_burst = cfg.get_i("memory.burst");
  a.sdram.clock_hz = cfg.get_double("memory.clock_mhz") * 1e6;
  a.pci.bytes_per_clock = static_cast<int>(cfg.get_double("pci.bytes_per_clock"));
  a.pci.burst_bytes = cfg.get_i("pci.burst_bytes");
  a.pci.clock_hz = cfg.get_double("pci.clock_mhz") * 1e6;
  c.clocks.pixel_hz = cfg.get_double("video.pixel_clock_mhz") * 1e6;
  c.clocks.memory_hz = a.sdram.clock_hz;
  c.clocks.compute_hz = cfg.get_double("match.clock_mhz") * 1e6;
  c.clocks.pci_hz = a.pci.clock_hz;
  c.video.lines_per_frame = cfg.get_i("video.lines_per_frame");
  c.video.line_us = 1e6 / (cfg.get_double("video.fps") * c.video.lines_per_frame);
  c.video.active_window_lines = cfg.get_i("video.active_lines");
  c.video.fault = tb::pal_fault_from_string(cfg.get_string("testbench.fault"));
  c.video.fault_frame = cfg.get_i("testbench.fault_frame");
  c.watchdog_frames = cfg.get_double("testbench.watchdog_frames");
  return c;
}

void check_chip_config(const Config& cfg, const std::function<void(const tb::ChipTestbenchConfig&)>& check_board) {
  const double bpc = cfg.get_double("pci.bytes_per_clock");
  if (bpc != 1 && bpc != 2 && bpc != 4)
    throw ConfigError(fmt::format("config key 'pci.bytes_per_clock': the board's PCI moves 1, 2 or 4 bytes per "
                                  "clock, not {}",
                                  bpc));
  if (std::fabs(cfg.get_double("video.fps") - 25.0) > 1e-9)
    throw ConfigError("config key 'video.fps': the testbench is a PAL camera (25 frames/s of two fields)");
  // The camera (testbench/pal_source.h): the image in the field's active window, the
  // window in the field, the active line in the line.
  const int height = cfg.get_i("video.height"), active = cfg.get_i("video.active_lines");
  const int field_lines = cfg.get_i("video.lines_per_frame") / 2;
  if (height > active)
    throw ConfigError(fmt::format("config key 'video.height': {} lines do not fit the camera's active window of "
                                  "video.active_lines = {}",
                                  height, active));
  // The window starts on field line 23 (pal_source.h) and one line follows it (the
  // extra_line fault) in the shorter field.
  if (active + 24 > field_lines)
    throw ConfigError(fmt::format("config key 'video.active_lines': {} active lines and 24 of vertical blanking do not "
                                  "fit a field of {} lines (video.lines_per_frame / 2)",
                                  active, field_lines));
  try {
    tb::pal_timing(tb::chip_video_params(chip_config(cfg)));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(fmt::format("config key 'video.pixel_clock_mhz': {}", e.what()));
  }
  try {
    check_board(chip_config(cfg));
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const auto colon = what.find(": ");
    throw ConfigError(colon == std::string::npos ? what
                                                 : fmt::format("config key '{}': {}", what.substr(0, colon),
                                                               what.substr(colon + 2)));
  }
}

ChipRun::ChipRun(const Config& cfg, const RunOptions& options, FrameSource& source, RunSession& session,
                 std::string& error)
    : options_(options),
      source_(source),
      session_(session),
      error_(error),
      chip_(chip_config(cfg)),
      progress_(options.quiet || options.verbose, options.frames_to_run),
      max_frames_(cfg.get_int("sim.frames")) {
  // Kernel messages: no banner line for "stopped by user"; errors and fatals of the
  // blocks end the run as an error (exit status 2, outputs of finished frames kept).
  sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
  sc_core::sc_report_handler::set_actions(sc_core::SC_ERROR, sc_core::SC_THROW);
  sc_core::sc_report_handler::set_actions(sc_core::SC_FATAL, sc_core::SC_THROW);
}

tb::ChipTestbench::NextFrame ChipRun::next_frame() {
  return [this](cv::Mat& frame) {
    if (status_ != 0) return false;
    if (const int sig = g_stop_signal.load()) {
      status_ = 128 + sig;
      return false;
    }
    if (max_frames_ > 0 && entered_ >= max_frames_) return false;
    FrameNotes notes;
    try {
      std::optional<cv::Mat> f = source_.next(&notes);
      if (!f) return false;
      frame = *f;
    } catch (const InputError& e) {
      error_ = e.what();
      status_ = 2;
      return false;
    }
    pending_notes_.push_back(notes);
    ++entered_;
    return true;
  };
}

tb::HostDriver::FrameDone ChipRun::frame_done() {
  return [this](const tb::ChipFrame& f) {
    const rtl::FrameMonitor& m = f.monitor;
    AcceleratorOutput acc;
    acc.corners = static_cast<int>(m.corners);
    acc.dropped = f.dropped;
    if (f.dropped) acc.drop_reason = m.drop_reason;
    for (const tb::ReceivedPair& p : f.pairs) acc.pairs.push_back({p.point, p.cx, p.cy, p.rx, p.ry, p.score});
    if (chip_.accelerator.texture_on_board && !f.dropped) acc.texture = board_texture_decision(f.pairs);
    FrameTimingRow t;
    t.corner_cycles = static_cast<long long>(m.corner_cycles);
    t.match_cycles = static_cast<long long>(m.match_cycles);
    t.corner_us = static_cast<double>(m.corner_cycles) / (chip_.clocks.pixel_hz / 1e6);
    // Fetch before the first point and stalls are part of the matcher's frame time.
    t.match_us = static_cast<double>(m.fetch_cycles + m.match_cycles) / (chip_.clocks.compute_hz / 1e6);
    // Counted PCI clocks at the nominal frequency (the simulated time also holds the
    // time resolution's rounding of the 30.303 ns period, 0.12 clock per image).
    t.pci_us = static_cast<double>(m.pci_clocks) / (chip_.clocks.pci_hz / 1e6);
    t.texture_cycles = static_cast<long long>(m.texture_cycles);
    t.texture_us = m.texture_start_us < 0 ? 0.0 : m.texture_end_us - m.last_result_us;
    t.frame_us = t.corner_us + t.match_us + t.texture_us + t.pci_us;
    t.capture_end_us = m.capture_end_us;
    t.corner_end_us = m.corner_end_us;
    t.ref_ready_us = m.ref_down_end_us;
    t.at_host_us = sc_core::sc_time_stamp().to_seconds() * 1e6;
    t.pci_bytes_down = static_cast<long long>(m.pci_bytes_down);
    t.pci_bytes_up = static_cast<long long>(m.pci_bytes_up);
    const FrameNotes notes = pending_notes_.empty() ? FrameNotes{} : pending_notes_.front();
    if (!pending_notes_.empty()) pending_notes_.pop_front();
    session_.record_frame(f.frame, f.image, acc, t, notes);
    progress_.update(f.frame, session_.frames());
    const NextReference next = session_.next_reference();
    tb::HostReply reply;
    reply.has_reference = next.has_reference;
    reply.reference = next.image;
    reply.prediction = next.prediction;
    reply.keep_reference = next.keep_reference;
    reply.host_time = sc_core::sc_time(session_.last_host_cpu_us(), sc_core::SC_US);
    reply.command_first = session_.command_before_host_work();
    return reply;
  };
}

void ChipRun::simulate(const char* view, const std::string& bench_error) {
  // Every check is done (the view's elaboration too): the run takes its output folder.
  session_.begin(options_.vcd ? std::vector<std::filesystem::path>{*options_.vcd} : std::vector<std::filesystem::path>{});
  try {
    sc_core::sc_start();
  } catch (const sc_core::sc_report& e) {
    error_ = fmt::format("{} simulation at {}: {}: {}", view, sc_core::sc_time_stamp().to_string(), e.get_msg_type(),
                         e.get_msg());
    status_ = 2;
  } catch (const std::exception& e) {
    error_ = fmt::format("{} simulation at {}: {}", view, sc_core::sc_time_stamp().to_string(), e.what());
    status_ = 2;
  }
  if (!bench_error.empty() && status_ == 0) {
    error_ = bench_error;
    status_ = 2;
  }
}

nlohmann::json ChipRun::stages(const std::map<int, rtl::FrameMonitor>& monitors, std::uint64_t corner_latency_cycles,
                               const char* timing_source) const {
  // Stages measured in the simulation.
  // One array's cycles per point is the matcher's count; the starts' spacing is that
  // with one lane, less with several; the last start to the last result is one point's
  // array, PPE and hand-over.
  double per_point_sum = 0, spacing_sum = 0, fetch_sum = 0, ppe_sum = 0, stall_sum = 0;
  int per_point_n = 0, fetch_n = 0;
  for (const auto& [k, m] : monitors) {
    if (m.corners > 1 && m.array_cycles > 0) {
      per_point_sum += m.array_schedule_cycles;
      spacing_sum += static_cast<double>(m.array_cycles) / (m.corners - 1);
      ppe_sum += static_cast<double>(m.match_cycles) - static_cast<double>(m.array_cycles) - m.array_schedule_cycles;
      ++per_point_n;
    }
    if (m.first_start_us > 0) {
      fetch_sum += static_cast<double>(m.fetch_cycles);
      stall_sum += static_cast<double>(m.stall_cycles);
      ++fetch_n;
    }
  }
  const double per_point = per_point_n ? per_point_sum / per_point_n : 0.0;
  return {{"timing_source", timing_source},
            {"corner",
             {{"latency_cycles", corner_latency_cycles},
              {"us", static_cast<double>(corner_latency_cycles) / (chip_.clocks.pixel_hz / 1e6)}}},
            {"match",
             {{"cycles_per_point", per_point},
              {"start_spacing_cycles", per_point_n ? spacing_sum / per_point_n : 0.0},
              {"arrays", chip_.accelerator.algorithm.match.arrays},
              {"ppe_cycles", per_point_n ? ppe_sum / per_point_n : 0.0},
              {"fetch_cycles_per_frame", fetch_n ? fetch_sum / fetch_n : 0.0},
              {"stall_cycles_per_frame", fetch_n ? stall_sum / fetch_n : 0.0},
              {"us_per_point", per_point / (chip_.clocks.compute_hz / 1e6)}}}};
}

void ChipRun::write_schedule(const std::map<int, rtl::FrameMonitor>& monitors,
                             const std::vector<tb::HostInterval>& host) const {
  // The frame schedule (thesis fig. 6.15) as it happened in the simulation.
  std::vector<ScheduleEntry> schedule;
  auto add = [&](int k, const char* stage, double t0, double t1) {
    if (t0 >= 0 && t1 >= t0) schedule.push_back({k, stage, t0, t1});
  };
  for (const auto& [k, m] : monitors) {
    if (m.frame < 0) continue;
    add(k, "capture", m.capture_start_us, m.capture_end_us);
    add(k, "corner", m.capture_end_us, m.corner_end_us);
    if (m.ref_down_start_us >= 0) add(k, "reference_down", m.ref_down_start_us, m.ref_down_end_us);
    if (m.first_start_us > 0) {
      add(k, "fetch", m.release_us, m.first_start_us);
      add(k, "match", m.first_start_us, m.last_result_us);
    }
    if (m.texture_start_us >= 0) add(k, "texture", m.last_result_us, m.texture_end_us);  // partition.texture = board
    if (m.image_up_end_us > 0) {
      add(k, "pairs_up", m.pairs_up_start_us, m.pairs_up_end_us);
      add(k, "image_up", m.image_up_start_us, m.image_up_end_us);
    }
  }
  for (const tb::HostInterval& h : host) add(h.frame, "host", h.start_us, h.end_us);
  write_schedule_files(options_.out, schedule, session_.period_us(), session_.frames());
}

}  // namespace uwme::app
