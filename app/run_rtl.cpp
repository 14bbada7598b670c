#include "app/run_rtl.h"

#include <sstream>

#include <fmt/format.h>
// sc_spawn: the thread that opens and closes the waveform window.
#define SC_INCLUDE_DYNAMIC_PROCESSES
#include <systemc>

#include "app/chip_run.h"
#include "app/run.h"
#include "app/session.h"
#include "systemc_modules/common/tracing.h"
#include "testbench/chip_testbench.h"

namespace uwme::app {

namespace {

void check_rtl(const Config& cfg, const RunOptions&) {
  check_chip_config(cfg, [](const tb::ChipTestbenchConfig& chip) { rtl::check_rtl_config(chip.accelerator); });
}

}  // namespace

void register_rtl_model() {
  ModelRunner m;
  m.check = check_rtl;
  m.run = [](const Config& cfg, const RunOptions& options, FrameSource& source, RunSession& session,
             std::string& error, nlohmann::json& stages, nlohmann::json& extra) {
    if (sc_core::sc_get_status() != sc_core::SC_ELABORATION || sc_core::sc_get_curr_simcontext()->elaboration_done())
      throw std::logic_error("the RTL model elaborates once per process");
    ChipRun run(cfg, options, source, session, error);
    tb::ChipTestbench bench("tb", run.chip(), run.next_frame(), run.frame_done());

    // Waveforms: the blocks that trace.scopes selects, recorded over frames
    // [trace.start_frame, trace.start_frame + trace.frames), each frame one PAL frame
    // period from its field's vsync; a GTKWave save file next to the VCD.
    rtl::tracing::WindowedVcd* vcd = nullptr;
    rtl::tracing::TraceIndex trace_index;
    sc_core::sc_time window_start, window_end;
    if (options.vcd) {
      // The selection first, so that a trace.scopes naming no block leaves every file as it was.
      std::vector<std::string> globs;
      std::stringstream list(cfg.get_string("trace.scopes"));
      for (std::string g; std::getline(list, g, ',');) {
        g.erase(0, g.find_first_not_of(' '));
        g.erase(g.find_last_not_of(' ') + 1);
        if (!g.empty()) globs.push_back(g);
      }
      const rtl::tracing::ScopeFilter scopes(globs);
      if (rtl::tracing::count_selected_modules(bench, scopes) == 0)
        throw ConfigError(fmt::format("config key 'trace.scopes': '{}' selects no block (names start with 'tb.', e.g. "
                                      "tb.accelerator.matcher)",
                                      cfg.get_string("trace.scopes")));
      std::filesystem::path vcd_path = *options.vcd;
      if (vcd_path.extension() != ".vcd") vcd_path += ".vcd";
      if (vcd_path.has_parent_path()) {  // e.g. inside the output folder, which the run makes later
        std::error_code ec;
        std::filesystem::create_directories(vcd_path.parent_path(), ec);
      }
      try {
        vcd = rtl::tracing::WindowedVcd::open(vcd_path);
      } catch (const std::exception& e) {
        throw ConfigError(fmt::format("--vcd {}: {}", vcd_path.string(), e.what()));
      }
      rtl::tracing::trace_hierarchy(vcd, bench, scopes, &trace_index);
      std::filesystem::path gtkw = vcd_path;
      gtkw.replace_extension(".gtkw");
      session.begin({vcd_path, gtkw});  // the new VCD stays when the folder is cleared
      session.add_output(vcd_path);
      session.add_output(gtkw);
      // One image period (video.fields = 2: a field, 20 ms for PAL).
      const sc_core::sc_time period(1.0 / (cfg.get_double("video.fps") * cfg.get_i("video.fields")),
                                    sc_core::SC_SEC);
      window_start = period * static_cast<double>(cfg.get_int("trace.start_frame"));
      window_end = window_start + period * static_cast<double>(cfg.get_int("trace.frames"));
      sc_core::sc_spawn([vcd, window_start, window_end] {
        sc_core::wait(window_start);
        vcd->set_recording(true);
        sc_core::wait(window_end - window_start);
        vcd->set_recording(false);
      });
    }
    run.simulate("RTL", bench.error());

    if (vcd != nullptr) {
      const std::filesystem::path vcd_path = vcd->path();
      vcd->close();
      std::filesystem::path gtkw = vcd_path;
      gtkw.replace_extension(".gtkw");
      rtl::tracing::GtkwOptions go;
      go.timestart = rtl::tracing::to_vcd_units(window_start);
      // With the texture unit on the board, one more group: the unit's ports and the
      // board's texture-phase signals (its streams, the predicted-centre read port).
      const rtl::tracing::TraceIndex gtkw_index =
          !bench.accelerator.config().texture_on_board
              ? trace_index
              : rtl::tracing::with_group(trace_index, "texture unit", [](const rtl::tracing::TracedSignal& s) {
                  const std::string leaf = s.name.substr(s.name.rfind('.') + 1);
                  return s.name.find(".texture_unit.") != std::string::npos || leaf.rfind("tx_", 0) == 0 ||
                         leaf.rfind("pred_", 0) == 0;
                });
      rtl::tracing::write_gtkw(gtkw, vcd_path, gtkw_index, go);
      extra["trace"] = {{"vcd", vcd_path.string()},
                        {"gtkw", gtkw.string()},
                        {"signals", trace_index.signal_count()},
                        {"start_us", window_start.to_seconds() * 1e6},
                        {"end_us", window_end.to_seconds() * 1e6}};
    }

    const auto& monitors = bench.accelerator.board.monitors();
    stages = run.stages(monitors, bench.accelerator.board.corner_latency_cycles(), "simulation (RTL model)");
    // Why each dropped frame was dropped (frames.csv's status says only "dropped").
    nlohmann::json dropped = nlohmann::json::array();
    for (const auto& [k, m] : monitors)
      if (m.frame >= 0 && m.dropped) dropped.push_back({{"frame", k}, {"reason", m.drop_reason}});
    extra["dropped"] = dropped;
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

    run.write_schedule(monitors, bench.host_intervals());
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
    return run.status();
  };
  register_model("rtl", m);
}

}  // namespace uwme::app
