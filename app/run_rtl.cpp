#include "app/run_rtl.h"

#include <cmath>
#include <deque>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
// sc_spawn: the thread that opens and closes the waveform window.
#define SC_INCLUDE_DYNAMIC_PROCESSES
#include <systemc>

#include "app/input.h"
#include "app/params.h"
#include "app/run.h"
#include "app/schedule.h"
#include "app/session.h"
#include "reference_model/timing.h"
#include "systemc_modules/common/tracing.h"
#include "testbench/chip_testbench.h"

namespace uwme::app {

namespace {

tb::ChipTestbenchConfig chip_config(const Config& cfg) {
  tb::ChipTestbenchConfig c;
  rtl::AcceleratorConfig& a = c.accelerator;
  a.width = cfg.get_i("video.width");
  a.height = cfg.get_i("video.height");
  a.algorithm = accelerator_params(cfg);
  a.max_points = std::max(256, a.algorithm.corner.n_points);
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
  c.video.fault = tb::pal_fault_from_string(cfg.get_string("testbench.fault"));
  c.video.fault_frame = cfg.get_i("testbench.fault_frame");
  return c;
}

void check_rtl(const Config& cfg, const RunOptions&) {
  const double bpc = cfg.get_double("pci.bytes_per_clock");
  if (bpc != 1 && bpc != 2 && bpc != 4)
    throw ConfigError(fmt::format("config key 'pci.bytes_per_clock': the RTL PCI model moves 1, 2 or 4 bytes per "
                                  "clock, not {}",
                                  bpc));
  if (std::fabs(cfg.get_double("video.fps") - 25.0) > 1e-9)
    throw ConfigError("config key 'video.fps': the RTL testbench is a PAL camera (25 frames/s, one field each)");
  try {
    rtl::check_rtl_config(chip_config(cfg).accelerator);
  } catch (const std::invalid_argument& e) {
    // The board's messages start with the key they are about ("match.prefilter: ...").
    const std::string what = e.what();
    const auto colon = what.find(": ");
    throw ConfigError(colon == std::string::npos ? what
                                                 : fmt::format("config key '{}': {}", what.substr(0, colon),
                                                               what.substr(colon + 2)));
  }
}


}  // namespace

void register_rtl_model() {
  ModelRunner m;
  m.check = check_rtl;
  m.run = [](const Config& cfg, const RunOptions& options, FrameSource& source, RunSession& session,
             std::string& error, nlohmann::json& stages, nlohmann::json& extra) {
    if (sc_core::sc_get_status() != sc_core::SC_ELABORATION || sc_core::sc_get_curr_simcontext()->elaboration_done())
      throw std::logic_error("the RTL model elaborates once per process");
    const long long max_frames = cfg.get_int("sim.frames");
    const ProgressLine progress(options.quiet || options.verbose, source.size_hint());
    std::deque<FrameNotes> pending_notes;  // per frame that entered the board, oldest first
    int status = 0;
    int entered = 0;
    const tb::ChipTestbenchConfig chip = chip_config(cfg);
    const double fc_mhz = chip.clocks.compute_hz / 1e6, pix_mhz = chip.clocks.pixel_hz / 1e6;
    const double pci_mhz = chip.clocks.pci_hz / 1e6;

    auto next_frame = [&](cv::Mat& frame) {
      if (status != 0) return false;
      if (const int sig = g_stop_signal.load()) {
        status = 128 + sig;
        return false;
      }
      if (max_frames > 0 && entered >= max_frames) return false;
      FrameNotes notes;
      try {
        std::optional<cv::Mat> f = source.next(&notes);
        if (!f) return false;
        frame = *f;
      } catch (const InputError& e) {
        error = e.what();
        status = 2;
        return false;
      }
      pending_notes.push_back(notes);
      ++entered;
      return true;
    };
    auto frame_done = [&](const tb::ChipFrame& f) {
      const rtl::FrameMonitor& m = f.monitor;
      AcceleratorOutput acc;
      acc.corners = static_cast<int>(m.corners);
      acc.dropped = f.dropped;
      for (const tb::ReceivedPair& p : f.pairs) acc.pairs.push_back({p.point, p.cx, p.cy, p.rx, p.ry, p.score});
      FrameTimingRow t;
      t.corner_cycles = static_cast<long long>(m.corner_cycles);
      t.match_cycles = static_cast<long long>(m.match_cycles);
      t.corner_us = static_cast<double>(m.corner_cycles) / pix_mhz;
      // Fetch before the first point and stalls are part of the matcher's frame time.
      t.match_us = static_cast<double>(m.fetch_cycles + m.match_cycles) / fc_mhz;
      // Counted PCI clocks at the nominal frequency (the simulated time also holds the
      // time resolution's rounding of the 30.303 ns period, 0.12 clock per image).
      t.pci_us = static_cast<double>(m.pci_clocks) / pci_mhz;
      t.frame_us = t.corner_us + t.match_us + t.pci_us;
      const FrameNotes notes = pending_notes.empty() ? FrameNotes{} : pending_notes.front();
      if (!pending_notes.empty()) pending_notes.pop_front();
      session.record_frame(f.frame, f.image, acc, t, notes);
      progress.update(session.frames());
      const NextReference next = session.next_reference();
      tb::HostReply reply;
      reply.has_reference = next.has_reference;
      reply.reference = next.image;
      reply.prediction = next.prediction;
      reply.host_time = sc_core::sc_time(session.last_host_cpu_us(), sc_core::SC_US);
      return reply;
    };

    // Kernel messages: no banner line for "stopped by user"; errors and fatals of the
    // blocks end the run as an error (exit status 2, outputs of finished frames kept).
    sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
    sc_core::sc_report_handler::set_actions(sc_core::SC_ERROR, sc_core::SC_THROW);
    sc_core::sc_report_handler::set_actions(sc_core::SC_FATAL, sc_core::SC_THROW);
    tb::ChipTestbench bench("tb", chip, next_frame, frame_done);

    // Waveforms: the blocks that trace.scopes selects, recorded over frames
    // [trace.start_frame, trace.start_frame + trace.frames), each frame one PAL frame
    // period from its field's vsync; a GTKWave save file next to the VCD.
    rtl::tracing::WindowedVcd* vcd = nullptr;
    rtl::tracing::TraceIndex trace_index;
    sc_core::sc_time window_start, window_end;
    if (options.vcd) {
      std::filesystem::path vcd_path = *options.vcd;
      if (vcd_path.extension() != ".vcd") vcd_path += ".vcd";
      try {
        vcd = rtl::tracing::WindowedVcd::open(vcd_path);
      } catch (const std::exception& e) {
        throw ConfigError(fmt::format("--vcd {}: {}", vcd_path.string(), e.what()));
      }
      std::vector<std::string> globs;
      std::stringstream list(cfg.get_string("trace.scopes"));
      for (std::string g; std::getline(list, g, ',');) {
        g.erase(0, g.find_first_not_of(' '));
        g.erase(g.find_last_not_of(' ') + 1);
        if (!g.empty()) globs.push_back(g);
      }
      const std::size_t traced = rtl::tracing::trace_hierarchy(vcd, bench, rtl::tracing::ScopeFilter(globs), &trace_index);
      if (traced == 0)
        throw ConfigError(fmt::format("config key 'trace.scopes': '{}' selects no block (names start with 'tb.', e.g. "
                                      "tb.accelerator.matcher)",
                                      cfg.get_string("trace.scopes")));
      const sc_core::sc_time period(1.0 / cfg.get_double("video.fps"), sc_core::SC_SEC);
      window_start = period * static_cast<double>(cfg.get_int("trace.start_frame"));
      window_end = window_start + period * static_cast<double>(cfg.get_int("trace.frames"));
      sc_core::sc_spawn([vcd, window_start, window_end] {
        sc_core::wait(window_start);
        vcd->set_recording(true);
        sc_core::wait(window_end - window_start);
        vcd->set_recording(false);
      });
    }
    try {
      sc_core::sc_start();
    } catch (const sc_core::sc_report& e) {
      error = fmt::format("RTL simulation at {}: {}: {}", sc_core::sc_time_stamp().to_string(), e.get_msg_type(),
                          e.get_msg());
      status = 2;
    } catch (const std::exception& e) {
      error = fmt::format("RTL simulation at {}: {}", sc_core::sc_time_stamp().to_string(), e.what());
      status = 2;
    }
    if (!bench.error().empty() && status == 0) {
      error = bench.error();
      status = 2;
    }

    if (vcd != nullptr) {
      const std::filesystem::path vcd_path = vcd->path();
      vcd->close();
      std::filesystem::path gtkw = vcd_path;
      gtkw.replace_extension(".gtkw");
      rtl::tracing::GtkwOptions go;
      go.timestart = rtl::tracing::to_vcd_units(window_start);
      rtl::tracing::write_gtkw(gtkw, vcd_path, trace_index, go);
      extra["trace"] = {{"vcd", vcd_path.string()},
                        {"gtkw", gtkw.string()},
                        {"signals", trace_index.signal_count()},
                        {"start_us", window_start.to_seconds() * 1e6},
                        {"end_us", window_end.to_seconds() * 1e6}};
    }

    // Stages measured in the simulation.
    const auto& monitors = bench.accelerator.board.monitors();
    double per_point_sum = 0, fetch_sum = 0, ppe_sum = 0, stall_sum = 0;
    int per_point_n = 0, fetch_n = 0;
    for (const auto& [k, m] : monitors) {
      if (m.corners > 1 && m.array_cycles > 0) {
        const double per_point = static_cast<double>(m.array_cycles) / (m.corners - 1);
        per_point_sum += per_point;
        ppe_sum += static_cast<double>(m.match_cycles) - static_cast<double>(m.array_cycles) - per_point;
        ++per_point_n;
      }
      if (m.first_start_us > 0) {
        fetch_sum += static_cast<double>(m.fetch_cycles);
        stall_sum += static_cast<double>(m.stall_cycles);
        ++fetch_n;
      }
    }
    const double per_point = per_point_n ? per_point_sum / per_point_n : 0.0;
    stages = {{"timing_source", "simulation (RTL model)"},
              {"corner",
               {{"latency_cycles", bench.accelerator.board.corner_latency_cycles()},
                {"us", static_cast<double>(bench.accelerator.board.corner_latency_cycles()) / pix_mhz}}},
              {"match",
               {{"cycles_per_point", per_point},
                {"ppe_cycles", per_point_n ? ppe_sum / per_point_n : 0.0},
                {"fetch_cycles_per_frame", fetch_n ? fetch_sum / fetch_n : 0.0},
                {"stall_cycles_per_frame", fetch_n ? stall_sum / fetch_n : 0.0},
                {"us_per_point", per_point / fc_mhz}}}};
    nlohmann::json memories = nlohmann::json::object();
    const rtl::Sdram* mems[] = {&bench.accelerator.frame_memory0, &bench.accelerator.frame_memory1,
                                &bench.accelerator.reference_memory};
    for (const rtl::Sdram* mem : mems)
      memories[std::string(mem->basename())] = {{"requests", mem->requests()},
                                                {"words_read", mem->read_words()},
                                                {"words_written", mem->write_words()},
                                                {"row_hits", mem->row_hits()},
                                                {"row_misses", mem->row_misses()},
                                                {"row_empties", mem->row_empties()},
                                                {"refreshes", mem->refreshes()},
                                                {"refresh_collisions", mem->refresh_collisions()},
                                                {"stall_cycles", mem->stall_cycles()}};
    extra["memory"] = memories;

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
      if (m.image_up_end_us > 0) {
        add(k, "pairs_up", m.pairs_up_start_us, m.pairs_up_end_us);
        add(k, "image_up", m.image_up_start_us, m.image_up_end_us);
      }
    }
    for (const tb::HostInterval& h : bench.host_intervals()) add(h.frame, "host", h.start_us, h.end_us);
    if (!schedule.empty()) {
      write_schedule_csv(options.out / "schedule.csv", schedule);
      ScheduleStyle style;
      style.period_us = session.period_us();
      style.first_frame = 0;
      style.frames = std::min(4, session.frames());
      if (!cv::imwrite((options.out / "schedule.png").string(), draw_schedule(schedule, style)))
        throw std::runtime_error((options.out / "schedule.png").string() + ": cannot write");
    }
    // Simulation effort: clock edges per domain (a gated domain stops while its blocks sleep).
    nlohmann::json clocks = nlohmann::json::object();
    const std::pair<const char*, const sc_core::sc_signal<bool>*> domains[] = {
        {"pixel", bench.pixel_clock.get()}, {"memory", bench.memory_clock.get()},
        {"compute", bench.compute_clock.get()}, {"pci", bench.pci_clock.get()}};
    for (const auto& [name, clk] : domains)
      if (const auto* g = dynamic_cast<const rtl::GatedClock*>(clk))
        clocks[name] = {{"posedges", g->posedges()}, {"free_running_posedges", g->free_running_posedges()}};
    // ... and process activations per block (where the kernel's time goes).
    const rtl::Accelerator& acc = bench.accelerator;
    const nlohmann::json activations = {
        {"pal_source", bench.video.activations()},
        {"corner_detector", acc.corner_detector.activations()},
        {"frame_grabber_pixel", acc.frame_grabber.pixel_activations()},
        {"frame_grabber_memory", acc.frame_grabber.memory_activations()},
        {"sdram", acc.frame_memory0.activations() + acc.frame_memory1.activations() +
                      acc.reference_memory.activations()},
        {"address_generator_memory", acc.address_generator.mem_activations()},
        {"address_generator_fc", acc.address_generator.fc_activations()},
        {"matcher", acc.matcher.activations()},
        {"board_memory", acc.board.mem_activations()},
        {"board_pci", acc.board.pci_activations()},
        {"pci_dma", acc.pci.activations()}};
    extra["sim"] = {{"simulated_us", sc_core::sc_time_stamp().to_seconds() * 1e6},
                    {"clock_edges", clocks},
                    {"activations", activations}};
    return status;
  };
  register_model("rtl", m);
}

}  // namespace uwme::app
