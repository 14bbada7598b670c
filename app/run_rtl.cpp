#include "app/run_rtl.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <memory>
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

namespace tracing = rtl::tracing;

// Whether `program` is an executable file in one of $PATH's folders.
bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / program;
    if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate)) return true;
  }
  return false;
}

void check_rtl(const Config& cfg, const RunOptions& options) {
  check_chip_config(cfg, [](const tb::ChipTestbenchConfig& chip) { rtl::check_rtl_config(chip.accelerator); });
  // Before the simulation: finding out after a long run that the FST cannot be made
  // would cost the run.
  if (options.vcd && cfg.get_string("trace.format") == "fst" && !on_path("vcd2fst"))
    throw ConfigError("config key 'trace.format': fst needs GTKWave's vcd2fst, which is not on PATH (Debian package "
                      "gtkwave; scripts/install_deps.sh installs it)");
}

// vcd2fst VCD FST, its output to /dev/null; throws with its exit status when it fails.
void vcd_to_fst(const std::filesystem::path& vcd, const std::filesystem::path& fst) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  const std::string in = vcd.string(), out = fst.string();
  char* argv[] = {const_cast<char*>("vcd2fst"), const_cast<char*>(in.c_str()), const_cast<char*>(out.c_str()),
                  nullptr};
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, "vcd2fst", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  if (spawned != 0 || ::waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
      !std::filesystem::exists(fst))
    throw std::runtime_error(fmt::format("trace.format=fst: vcd2fst {} {} failed (status {})", in, out,
                                         spawned != 0 ? spawned : status));
}

// The blocks along the data path, for the order of the .gtkw's groups: the camera's pins
// and clocks, the PAL source and field select, corner detector, frame grabber, the
// memories and their switch, address generator, matcher, the texture unit (it takes the
// matched pairs), the board controller, PCI, the host; last the board's wires between
// the blocks (tb.accelerator's own signals).
const std::vector<std::string> kDataPathOrder = {
    "tb",
    "tb.video",
    "tb.accelerator.field_select",
    "tb.accelerator.corner_detector",
    "tb.accelerator.frame_grabber",
    "tb.accelerator.frame_memory0",
    "tb.accelerator.frame_memory1",
    "tb.accelerator.reference_memory",
    "tb.accelerator.memory_switch",
    "tb.accelerator.address_generator",
    "tb.accelerator.matcher",
    "texture unit",
    "tb.accelerator.texture_unit",
    "tb.accelerator.board",
    "tb.accelerator.pci",
    "tb.host",
    "tb.accelerator",
};

// The events the .gtkw marks, as the simulation produced them: each watcher wakes on a
// change of one of the board's signals and notes the time; only those inside the
// recorded window are kept (times at or after its start, before its end). Watching from
// time 0 rather than from the window's start: the traced frame's vsync comes in the very
// time step the window opens. A few hundred wake-ups per frame, with --vcd only.
class WaveMarkers {
 public:
  WaveMarkers(const rtl::Accelerator& acc, int first_frame, sc_core::sc_time start)
      : acc_(acc), frame_(first_frame - 1), start_(start) {}

  void watch() {
    // The selected field's vsync: frame first_frame's at the window's start, then one per image.
    on_change(acc_.field_select.vsync_o, [this](bool v) {
      if (v) add(fmt::format("vsync {}", ++frame_));
    });
    // The corner list is complete (field_done_o with the last entry): the end of the read-out.
    on_change(acc_.corner_detector.field_done_o, [this](bool v) {
      if (!v) return;
      add(fmt::format("corners {}", frame_));
      await_start_ = true;
    });
    // The first point of the list entering the matcher, and its result.
    on_change(acc_.matcher.start_i, [this](bool v) {
      if (!v || !await_start_) return;
      await_start_ = false;
      await_result_ = true;
      add(fmt::format("match {}", frame_));
    });
    on_change(acc_.matcher.result_valid_o, [this](bool v) {
      if (!v || !await_result_) return;
      await_result_ = false;
      add(fmt::format("result {}", frame_));
    });
    // Every DMA job: busy from its start to its end, its direction and length set at the start.
    on_change(acc_.pci.busy_o, [this](bool v) {
      if (v) {
        up_ = acc_.pci.dir_i.read();
        add(fmt::format("pci {} {} B", up_ ? "up" : "down", acc_.pci.len_i.read()));
      } else {
        add(fmt::format("pci {} end", up_ ? "up" : "down"));
      }
    });
  }
  void stop() { stopped_ = true; }

  // The events in [start, end) in time order, at most GTKWave's 26 (the first ones).
  std::vector<tracing::GtkwMarker> markers(sc_core::sc_time end) const {
    std::vector<tracing::GtkwMarker> out;
    for (const Event& e : events_)
      if (e.time >= start_ && e.time < end && out.size() < tracing::kGtkwMaxMarkers)
        out.push_back({e.name, tracing::to_vcd_units(e.time)});
    return out;
  }

 private:
  struct Event {
    sc_core::sc_time time;
    std::string name;
  };
  // f(new value) at each change from the window's start on, until stop().
  template <class Port, class F>
  void on_change(const Port& port, F f) {
    sc_core::sc_spawn([this, &port, f] {
      for (;;) {
        sc_core::wait(port.value_changed_event());
        if (stopped_) return;
        if (sc_core::sc_time_stamp() >= start_) f(port.read());
      }
    });
  }
  void add(std::string name) { events_.push_back({sc_core::sc_time_stamp(), std::move(name)}); }

  const rtl::Accelerator& acc_;
  int frame_;  // the frame whose vsync came last in the window (the first is trace.start_frame's)
  sc_core::sc_time start_;
  bool await_start_ = false, await_result_ = false, up_ = false, stopped_ = false;
  std::vector<Event> events_;
};

// The trace.scopes globs; a selection of no block is a config error (before any file is touched).
tracing::ScopeFilter trace_scopes(const Config& cfg, const sc_core::sc_object& bench) {
  std::vector<std::string> globs;
  std::stringstream list(cfg.get_string("trace.scopes"));
  for (std::string g; std::getline(list, g, ',');) {
    g.erase(0, g.find_first_not_of(' '));
    g.erase(g.find_last_not_of(' ') + 1);
    if (!g.empty()) globs.push_back(g);
  }
  tracing::ScopeFilter scopes(globs);
  if (tracing::count_selected_modules(bench, scopes) == 0)
    throw ConfigError(fmt::format("config key 'trace.scopes': '{}' selects no block (names start with 'tb.', e.g. "
                                  "tb.accelerator.matcher)",
                                  cfg.get_string("trace.scopes")));
  return scopes;
}

// Waveforms (--vcd): the blocks that trace.scopes selects, from frame trace.start_frame's
// vsync (k image periods) until the board has reported the last recorded frame to the
// host (trace.window = frame) or for trace.frames image periods (periods); a GTKWave
// save file next to the VCD that opens on the window with the frame's events marked.
class Waves {
 public:
  Waves(const Config& cfg, const RunOptions& options, tb::ChipTestbench& bench, RunSession& session)
      : cfg_(cfg), bench_(bench) {
    const tracing::ScopeFilter scopes = trace_scopes(cfg, bench);
    std::filesystem::path vcd_path = *options.vcd;
    if (vcd_path.extension() != ".vcd") vcd_path += ".vcd";
    if (vcd_path.has_parent_path()) {  // e.g. inside the output folder, which the run makes later
      std::error_code ec;
      std::filesystem::create_directories(vcd_path.parent_path(), ec);
    }
    try {
      vcd_ = tracing::WindowedVcd::open(vcd_path);
    } catch (const std::exception& e) {
      throw ConfigError(fmt::format("--vcd {}: {}", vcd_path.string(), e.what()));
    }
    tracing::trace_hierarchy(vcd_, bench, scopes, &index_);
    gtkw_ = std::filesystem::path(vcd_path).replace_extension(".gtkw");
    fst_ = std::filesystem::path(vcd_path).replace_extension(".fst");
    fst_wanted_ = cfg.get_string("trace.format") == "fst";
    session.begin({vcd_path, gtkw_});  // the new VCD stays when the folder is cleared
    session.add_output(vcd_path);
    session.add_output(gtkw_);
    if (fst_wanted_) session.add_output(fst_);

    // One image period (video.fields = 2: a field, 20 ms for PAL).
    const sc_core::sc_time period(1.0 / (cfg.get_double("video.fps") * cfg.get_i("video.fields")), sc_core::SC_SEC);
    const int first = cfg.get_i("trace.start_frame"), frames = cfg.get_i("trace.frames");
    start_ = period * static_cast<double>(first);
    markers_ = std::make_unique<WaveMarkers>(bench.accelerator, first, start_);
    markers_->watch();
    const bool until_reported = cfg.get_string("trace.window") == "frame";
    const sc_core::sc_time length = period * static_cast<double>(frames);
    const auto last_reported = static_cast<std::uint32_t>(first + frames);  // done_frames_o after the last frame
    sc_core::sc_spawn([this, until_reported, length, last_reported] {
      sc_core::wait(start_);
      vcd_->set_recording(true);
      if (until_reported) {
        const auto& done = bench_.accelerator.done_frames_o;
        while (done.read() < last_reported) sc_core::wait(done.value_changed_event());
        // A little past the interrupt, so that the last DMA's edges lie inside the window.
        sc_core::wait(sc_core::sc_time(1, sc_core::SC_US));
      } else {
        sc_core::wait(length);
      }
      vcd_->set_recording(false);
      markers_->stop();
    });
  }

  // After the simulation: closes the VCD (ending the window if the run ended first),
  // converts it for trace.format = fst, writes the .gtkw; report.json's "trace".
  nlohmann::json finish() {
    const std::filesystem::path vcd_path = vcd_->path();
    // A window still open ends now, when the file is closed.
    const bool opened = vcd_->recorded();
    const sc_core::sc_time end = !opened                ? start_
                                 : vcd_->window_ended() ? vcd_->window_end()
                                                        : sc_core::sc_time_stamp();
    vcd_->close();
    vcd_ = nullptr;
    // A window that never opened (trace.start_frame after the run's last frame) leaves an
    // empty VCD, which vcd2fst would not take: it stays as it is.
    const bool fst = fst_wanted_ && opened;
    std::filesystem::path dump = vcd_path;
    if (fst) {
      vcd_to_fst(vcd_path, fst_);
      std::filesystem::remove(vcd_path);  // the FST holds the same: only one of them is kept
      dump = fst_;
    }
    tracing::GtkwOptions go;
    go.timestart = tracing::to_vcd_units(start_);
    go.timeend = tracing::to_vcd_units(end);
    go.markers = markers_->markers(end);
    tracing::write_gtkw(gtkw_, dump, tracing::ordered(gtkw_index(), kDataPathOrder), go);
    nlohmann::json markers = nlohmann::json::array();
    for (const tracing::GtkwMarker& m : go.markers) markers.push_back({{"name", m.name}, {"ps", m.time}});
    nlohmann::json trace = {{"format", fst ? "fst" : "vcd"},
                            {"gtkw", gtkw_.string()},
                            {"signals", index_.signal_count()},
                            {"window", cfg_.get_string("trace.window")},
                            {"start_us", start_.to_seconds() * 1e6},
                            {"end_us", end.to_seconds() * 1e6},
                            {"markers", markers}};
    if (fst) trace["fst"] = fst_.string();
    else trace["vcd"] = vcd_path.string();
    return trace;
  }

 private:
  // With the texture unit on the board, one more group: the unit's ports and the board's
  // texture-phase signals (its streams, the predicted-centre read port).
  tracing::TraceIndex gtkw_index() const {
    if (!bench_.accelerator.config().texture_on_board) return index_;
    return tracing::with_group(index_, "texture unit", [](const tracing::TracedSignal& s) {
      const std::string leaf = s.name.substr(s.name.rfind('.') + 1);
      return s.name.find(".texture_unit.") != std::string::npos || leaf.rfind("tx_", 0) == 0 ||
             leaf.rfind("pred_", 0) == 0;
    });
  }

  const Config& cfg_;
  tb::ChipTestbench& bench_;
  tracing::WindowedVcd* vcd_ = nullptr;
  tracing::TraceIndex index_;
  std::filesystem::path gtkw_, fst_;
  bool fst_wanted_ = false;
  sc_core::sc_time start_;
  std::unique_ptr<WaveMarkers> markers_;
};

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

    std::unique_ptr<Waves> waves;
    if (options.vcd) waves = std::make_unique<Waves>(cfg, options, bench, session);
    run.simulate("RTL", bench.error());
    if (waves) extra["trace"] = waves->finish();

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
