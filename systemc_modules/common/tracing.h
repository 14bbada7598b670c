#pragma once
// Waveform tracing for the RTL view (docs/tracing.md):
//   WindowedVcd   a VCD file that records one time window and nothing outside it
//   ScopeFilter   which modules to trace: glob patterns on full hierarchical names
//   trace_module / trace_hierarchy
//                 trace every port and signal of a module (tree) by its own name,
//                 recording what was traced in a TraceIndex
//   write_gtkw    a GTKWave save file for that VCD: one group per traced module, the
//                 window's zoom, named markers
//
// Typical use, before sc_start (ports need not be bound yet):
//   auto* vcd = WindowedVcd::open(out / "chip.vcd");
//   TraceIndex index;
//   trace_hierarchy(vcd, top, ScopeFilter({"top.accelerator.matcher"}), &index);
//   write_gtkw(out / "chip.gtkw", vcd->path(), index);
//   ... vcd->set_recording(true) at the window's start, (false) at its end ...
//   vcd->close();
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "systemc_modules/common/sc_compat.h"
#include "sysc/tracing/sc_vcd_trace.h"  // vcd_trace_file: not included by <systemc>

namespace uwme::rtl::tracing {

// SystemC puts every VCD variable inside one scope of this name, so GTKWave shows
// "SystemC.top.dut.x" for an object named "top.dut.x".
inline constexpr const char* kVcdRootScope = "SystemC";

// ---------------------------------------------------------------------------------
// WindowedVcd: a VCD trace file that records one window [start, end).
//
// SystemC's VCD file writes its header and the $dumpvars of every variable at the
// first time step it sees, then every change. This one passes the kernel's time steps
// on only while recording is on, so:
//   - until recording is first switched on nothing is written (the file exists, empty);
//   - the header and $dumpvars, under the time stamp #start, carry the values settled
//     at the window's start (the kernel reports a time step when it leaves it);
//   - changes at times in (start, end) follow; a last time stamp marks the end;
//   - when recording is switched off the window is over and the file complete (closed
//     on disk). One VCD holds one window: switching recording on again is ignored with
//     a warning (a second window would need a second file).
// Time unit 1 ps, so e.g. a 133 MHz clock's 3.75 ns half periods are exact.
// Traces may be added until the window opens (SystemC refuses them afterwards).
class WindowedVcd final : public sc_core::vcd_trace_file {
 public:
  // Creates (truncates) the file; throws std::runtime_error when it cannot be written.
  // vcd_path should end in ".vcd"; any other path gets ".vcd" appended (see path()).
  // SystemC owns the object: end it with close(), not delete.
  static WindowedVcd* open(const std::filesystem::path& vcd_path);

  // On: the window opens at the next time step (if it has not been open before).
  // Off: the window ends now; later set_recording(true) is ignored (warning).
  // May be called from sc_main between sc_start calls or from a process.
  void set_recording(bool on);

  bool recording() const { return state_ == State::kRecording; }
  // The header and initial values have been written (the window saw a time step).
  bool recorded() const { return is_initialized(); }
  // Recording was switched off after having been on: nothing more will be written.
  bool window_ended() const { return state_ == State::kEnded; }
  // Simulation times of the window's first and last time stamps (valid once recorded(),
  // resp. window_ended()).
  sc_core::sc_time window_start() const { return window_start_; }
  sc_core::sc_time window_end() const { return window_end_; }
  // The file written.
  const std::filesystem::path& path() const { return path_; }

  // Ends the window if it is still open, then closes and deletes this object (the
  // pointer is invalid afterwards).
  void close();

 protected:
  void cycle(bool delta_cycle) override;

 private:
  enum class State { kWaiting, kRecording, kEnded };

  WindowedVcd(const std::filesystem::path& file, std::FILE* stream);
  ~WindowedVcd() override;
  void end_window();
  std::string time_stamp_line() const;

  State state_ = State::kWaiting;
  sc_core::sc_time window_start_;
  sc_core::sc_time window_end_;
  sc_core::sc_time last_step_;  // time of the last time step passed on to SystemC
  std::filesystem::path path_;
};

// Time in the VCD units of a WindowedVcd (1 ps), e.g. for GtkwOptions::timestart.
std::uint64_t to_vcd_units(const sc_core::sc_time& t);

// ---------------------------------------------------------------------------------
// ScopeFilter: selects modules by full hierarchical name (sc_object::name(), e.g.
// "top.accelerator.matcher") with fnmatch(3) glob patterns. A module is selected when
// a pattern matches its name or the name of one of its ancestors, so
// "top.accelerator.matcher" also selects "top.accelerator.matcher.ppe". Patterns are
// exact full names or globs ('*' also matches '.': "top.*" is everything below top);
// there is no implicit top prefix. No patterns, or "*", selects everything.
class ScopeFilter {
 public:
  ScopeFilter() = default;  // everything
  // Throws std::invalid_argument for an empty pattern.
  explicit ScopeFilter(std::vector<std::string> patterns);

  // full_name: e.g. sc_object::name(). (No sc_object overload: sc_object converts
  // implicitly from const char*, which would make accepts("top.x") ambiguous.)
  bool accepts(const std::string& full_name) const;
  bool accepts_everything() const { return everything_; }
  const std::vector<std::string>& patterns() const { return patterns_; }

 private:
  std::vector<std::string> patterns_;
  bool everything_ = true;
};

// ---------------------------------------------------------------------------------
// TraceIndex: what was traced, per module in the order the modules were traced, for
// the save file. Names are the VCD's (vcd_name()); widths in bits (bool 1, uint8 8, ...).
struct TracedSignal {
  std::string name;  // full hierarchical name as written into the VCD
  int width = 1;
};
struct TracedModule {
  std::string name;  // full hierarchical name of the module
  std::vector<TracedSignal> signals;
};
class TraceIndex {
 public:
  void add(const std::string& module_name, const std::string& signal_name, int width);
  const std::vector<TracedModule>& modules() const { return modules_; }
  std::size_t signal_count() const;
  bool empty() const { return modules_.empty(); }

 private:
  std::vector<TracedModule> modules_;
};

// A copy of index with one more group at its end, named `group`, of the traced signals
// `select` accepts (each stays in its module's group too): e.g. a block's ports beside
// the signals of the blocks that talk to it. Without any selected signal, no group.
TraceIndex with_group(const TraceIndex& index, const std::string& group,
                      const std::function<bool(const TracedSignal&)>& select);

// The name SystemC's VCD writer gives a traced object: '[' and ']' become '(' and ')'
// (so that viewers do not read them as bit ranges); dots still separate scopes.
std::string vcd_name(const std::string& sc_name);
// The name GTKWave shows for a traced signal: "SystemC.<name>", plus "[w-1:0]" for a
// vector.
std::string gtkwave_name(const TracedSignal& signal);

// ---------------------------------------------------------------------------------
// Generic tracer.
//
// trace_module traces the module's own sc_in<T>, sc_out<T>, sc_inout<T> and
// sc_signal<T> (any writer policy; sc_clock too), including the elements of sc_vectors
// of those, for T in bool, std::[u]int{8,16,32,64}_t, each under its full name. Child
// modules are not entered (each module is traced on its own). Other objects are
// skipped. A port and the signal bound to it are different objects: both show when
// both modules are traced. Each module must be traced once per file (SystemC does not
// reject duplicate names). Returns the number of objects traced; a null tf traces
// nothing.
//
// Ports not bound yet (before the end of elaboration) are traced once SystemC has
// bound them, by a primitive channel "uwme_tracing_pending_ports" that the first such
// call creates. Signed values are traced through their unsigned counterpart (same bits
// in the VCD): SystemC has no sc_trace for int8_t, whose value would bind to
// sc_trace(const int&) as a temporary and be traced as a dangling 32-bit reference.
std::size_t trace_module(sc_core::sc_trace_file* tf, const sc_core::sc_object& module, TraceIndex* index = nullptr);

// Calls trace_module on root and every module below it (sc_module children, depth
// first, in elaboration order) that the filter accepts.
std::size_t trace_hierarchy(sc_core::sc_trace_file* tf, const sc_core::sc_object& root, const ScopeFilter& filter,
                            TraceIndex* index = nullptr);

// The modules at or below root that the filter accepts, without tracing anything (a
// selection checked before a trace file is opened).
std::size_t count_selected_modules(const sc_core::sc_object& root, const ScopeFilter& filter);

// ---------------------------------------------------------------------------------
// GTKWave save file (.gtkw).

// A named marker: GTKWave has 26, A..Z, each drawn as a dashed line labelled with its
// name across every trace.
struct GtkwMarker {
  std::string name;        // one line, shown at the top of the marker
  std::uint64_t time = 0;  // VCD units
};
inline constexpr std::size_t kGtkwMaxMarkers = 26;

struct GtkwOptions {
  std::uint64_t timestart = 0;  // first time shown, in VCD units (to_vcd_units)
  // When > timestart: the zoom that shows [timestart, timeend] across the wave pane
  // of a window of the size below (gtkw_zoom); otherwise GTKWave's default zoom.
  std::uint64_t timeend = 0;
  int window_width = 1600, window_height = 1000;  // [size], pixels
  int signals_width = 460;                        // [signals_width]: the names' pane
  std::vector<GtkwMarker> markers;                // at most kGtkwMaxMarkers: A, B, ... in this order
};

// GTKWave draws 2^-zoom time units per 200 pixels (its calczoom), so showing `duration`
// units across `pixels` takes zoom = -log2(duration * 200 / pixels) (what its "zoom
// fit" computes for the whole dump). duration and pixels > 0.
double gtkw_zoom(std::uint64_t duration, int pixels);
// The wave pane's width write_gtkw zooms for: the window less the names' pane, the
// signal tree's pane GTKWave opens beside it, the scroll bar and borders. On the smaller
// side, so that the end of [timestart, timeend] stays in view.
int gtkw_wave_pixels(const GtkwOptions& options);

// The modules of index in the order of `order`: each module goes to the first pattern
// (fnmatch, as ScopeFilter) that matches its name or, failing that, its nearest
// ancestor's; modules that match none follow, in their own order. Ties keep their order
// (elaboration order): e.g. a data path's blocks in the order the data flows, each
// block's sub-modules after it.
TraceIndex ordered(const TraceIndex& index, const std::vector<std::string>& order);

// Writes gtkw_path: [dumpfile] and [savefile] relative to the save file's folder (so
// the pair can be moved together; dump_path may be the VCD or an FST made from it),
// [timestart], [size] and the zoom, the named markers, then one group per module of the
// index (named by the module's full name) with its signals by their GTKWave names,
// vectors in hex, 1-bit signals in binary. Throws std::runtime_error on a write error,
// std::invalid_argument for more than kGtkwMaxMarkers markers.
void write_gtkw(const std::filesystem::path& gtkw_path, const std::filesystem::path& dump_path, const TraceIndex& index,
                const GtkwOptions& options = {});

}  // namespace uwme::rtl::tracing
