#include "systemc_modules/common/tracing.h"

#include <fnmatch.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <unordered_set>
#include <utility>

namespace uwme::rtl::tracing {

namespace {

constexpr const char* kMsgType = "uwme/rtl/tracing";

#ifdef _WIN32
constexpr const char* kNullDevice = "NUL";
#else
constexpr const char* kNullDevice = "/dev/null";
#endif

}  // namespace

// ---------------------------------------------------------------------------------
// WindowedVcd

WindowedVcd* WindowedVcd::open(const std::filesystem::path& vcd_path) {
  if (vcd_path.empty()) throw std::invalid_argument("WindowedVcd::open: empty path");
  std::filesystem::path file = vcd_path;
  if (file.extension() != ".vcd") file += ".vcd";  // what SystemC would write anyway
  // Opened here rather than by SystemC at the window's start: a bad path fails before
  // the simulation (SystemC would abort mid-run), and an old file from an earlier run
  // cannot pass for this run's when the window never opens.
  std::FILE* stream = std::fopen(file.string().c_str(), "w");
  if (stream == nullptr) {
    throw std::runtime_error("WindowedVcd::open: cannot write " + file.string() + ": " + std::strerror(errno));
  }
  return new WindowedVcd(file, stream);
}

// SystemC takes the name without ".vcd" and appends it.
WindowedVcd::WindowedVcd(const std::filesystem::path& file, std::FILE* stream)
    : sc_core::vcd_trace_file(std::filesystem::path(file).replace_extension().string().c_str()), path_(file) {
  fp = stream;  // sc_trace_file_base opens its file only if fp is still null
  set_time_unit(1, sc_core::SC_PS);
}

WindowedVcd::~WindowedVcd() {
  // Also when deleted through sc_close_vcd_trace_file: the window ends at the latest
  // when the file is closed.
  if (state_ == State::kRecording) end_window();
}

void WindowedVcd::set_recording(bool on) {
  switch (state_) {
    case State::kWaiting:
      if (on) state_ = State::kRecording;
      break;
    case State::kRecording:
      if (!on) end_window();
      break;
    case State::kEnded:
      if (on) {
        const std::string msg = path_.string() + ": recording switched on again after the window ended at " +
                                window_end_.to_string() + "; a VCD holds one window, ignored";
        SC_REPORT_WARNING(kMsgType, msg.c_str());
      }
      break;
  }
}

// Called by the kernel just before it advances time (and after each delta cycle when
// delta cycles are traced), with sc_time_stamp() = the time being left.
void WindowedVcd::cycle(bool delta_cycle) {
  if (state_ != State::kRecording) return;  // outside the window: not even the header
  if (delta_cycle && !delta_cycles()) return;  // what the base would ignore, cheaply
  if (is_initialized()) {
    sc_core::vcd_trace_file::cycle(delta_cycle);
    last_step_ = sc_core::sc_time_stamp();
    return;
  }
  // The first forwarded step writes the header and $dumpvars (and nothing else). SystemC
  // writes no time stamp before $dumpvars (its dumps start at 0, where viewers put
  // untimed values), so a window starting later would show its initial values at 0.
  // The header goes to a scratch stream first and is copied with the window's start
  // stamp in front of $dumpvars.
  std::FILE* const file = fp;
  std::FILE* const header = std::tmpfile();
  if (header != nullptr) fp = header;
  sc_core::vcd_trace_file::cycle(delta_cycle);
  if (header != nullptr) {
    fp = file;
    std::string text;
    std::rewind(header);
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, header)) > 0;) text.append(buffer, n);
    std::fclose(header);
    const std::size_t at = text.find("$dumpvars");
    if (!text.empty()) text.insert(at == std::string::npos ? text.size() : at, time_stamp_line());
    std::fwrite(text.data(), 1, text.size(), fp);
  }
  window_start_ = last_step_ = sc_core::sc_time_stamp();
}

// "#<now in trace units>\n", formatted as the base class does (its print_time_stamp is
// private).
std::string WindowedVcd::time_stamp_line() const {
  unit_type high = 0, low = 0;
  timestamp_in_trace_units(high, low);
  std::ostringstream stamp;
  stamp << '#' << high;
  if (has_low_units()) stamp << std::setfill('0') << std::setw(low_units_len()) << low;
  stamp << '\n';
  return stamp.str();
}

void WindowedVcd::end_window() {
  state_ = State::kEnded;
  window_end_ = sc_core::sc_time_stamp();
  if (!is_initialized()) return;  // switched on and off within one time step: nothing written

  // The base class writes value changes only, so without a last time stamp a viewer
  // would end the waveforms at the last change rather than at the window's end.
  if (window_end_ > last_step_) std::fputs(time_stamp_line().c_str(), fp);

  // Finish the file now. The base destructor would otherwise append a time stamp of
  // whenever close() is called (stretching the window to it) and then fclose(fp), so fp
  // must stay a valid stream: the null device takes both.
  if (std::FILE* sink = std::fopen(kNullDevice, "w")) {
    std::fclose(fp);
    fp = sink;
  } else {
    std::fflush(fp);  // keep the real file; the only cost is that trailing time stamp
  }
}

void WindowedVcd::close() {
  sc_core::sc_close_vcd_trace_file(this);  // deletes this; the destructor ends the window
}

// Through double: exact below 2^53 ps (about 2.5 hours of simulated time).
std::uint64_t to_vcd_units(const sc_core::sc_time& t) {
  return static_cast<std::uint64_t>(std::llround(t / sc_core::sc_time(1, sc_core::SC_PS)));
}

// ---------------------------------------------------------------------------------
// ScopeFilter

ScopeFilter::ScopeFilter(std::vector<std::string> patterns) : patterns_(std::move(patterns)), everything_(false) {
  for (const std::string& p : patterns_) {
    if (p.empty()) throw std::invalid_argument("ScopeFilter: empty pattern");
    if (p == "*") everything_ = true;
  }
  if (patterns_.empty()) everything_ = true;
}

bool ScopeFilter::accepts(const std::string& full_name) const {
  if (everything_) return true;
  // The name itself, then its ancestors: "a.b.c", "a.b", "a" (SystemC forbids '.' in
  // base names, so every dot is a hierarchy boundary).
  std::string candidate = full_name;
  for (;;) {
    for (const std::string& p : patterns_) {
      if (::fnmatch(p.c_str(), candidate.c_str(), 0) == 0) return true;
    }
    const std::size_t dot = candidate.rfind('.');
    if (dot == std::string::npos) return false;
    candidate.erase(dot);
  }
}

// ---------------------------------------------------------------------------------
// TraceIndex and names

void TraceIndex::add(const std::string& module_name, const std::string& signal_name, int width) {
  TracedModule* entry = nullptr;
  for (TracedModule& m : modules_) {
    if (m.name == module_name) entry = &m;
  }
  if (entry == nullptr) entry = &modules_.emplace_back(TracedModule{module_name, {}});
  entry->signals.push_back(TracedSignal{signal_name, width});
}

TraceIndex with_group(const TraceIndex& index, const std::string& group,
                      const std::function<bool(const TracedSignal&)>& select) {
  TraceIndex out = index;
  for (const TracedModule& m : index.modules())
    for (const TracedSignal& s : m.signals)
      if (select(s)) out.add(group, s.name, s.width);
  return out;
}

std::size_t TraceIndex::signal_count() const {
  std::size_t n = 0;
  for (const TracedModule& m : modules_) n += m.signals.size();
  return n;
}

std::string vcd_name(const std::string& sc_name) {
  std::string name = sc_name;
  for (char& c : name) {
    if (c == '[') c = '(';
    if (c == ']') c = ')';
  }
  return name;
}

std::string gtkwave_name(const TracedSignal& signal) {
  std::string name = std::string(kVcdRootScope) + "." + signal.name;
  if (signal.width > 1) name += "[" + std::to_string(signal.width - 1) + ":0]";
  return name;
}

// ---------------------------------------------------------------------------------
// Generic tracer

namespace {

template <typename T>
constexpr int kBitWidth = std::is_same_v<T, bool> ? 1 : static_cast<int>(8 * sizeof(T));

// Traces a value by reference (the reference must stay valid for the whole
// simulation: a channel's current value). Signed types go through their unsigned
// counterpart, which may alias them: the VCD holds the same bits, and no overload
// resolution can fall back to sc_trace(const int&) on a temporary (int8_t has no
// sc_trace of its own) nor into SystemC's shift-based overflow check of signed values.
template <typename T>
void trace_value(sc_core::sc_trace_file* tf, const T& value, const std::string& name) {
  if constexpr (std::is_same_v<T, bool>) {
    sc_core::sc_trace(tf, value, name);
  } else {
    using Bits = std::make_unsigned_t<T>;
    sc_core::sc_trace(tf, reinterpret_cast<const Bits&>(value), name, kBitWidth<T>);
  }
}

// Traces of ports that were not bound yet when traced. A port's value lives in the
// channel it is bound to, known only once SystemC completes the binding at the end of
// elaboration. SystemC's own deferral (sc_trace on an unbound sc_in) is not used: it
// re-resolves sc_trace on the port's value type and so has the int8_t problem above.
// The prim channel registry calls end_of_elaboration after the port registry has
// completed the bindings.
class PendingPortTraces final : public sc_core::sc_prim_channel {
 public:
  // Created at the first unbound port, which is necessarily during elaboration, when
  // primitive channels may still be created. Owned by the kernel like any channel
  // created with new; it lives as long as the simulation.
  static PendingPortTraces& get() {
    static PendingPortTraces* instance = new PendingPortTraces();
    return *instance;
  }
  void add(std::function<void()> trace) { pending_.push_back(std::move(trace)); }

 private:
  PendingPortTraces() : sc_core::sc_prim_channel("uwme_tracing_pending_ports") {}
  void end_of_elaboration() override {
    for (const auto& trace : pending_) trace();
    pending_.clear();
  }
  std::vector<std::function<void()>> pending_;
};

// Traces a port of value type T (sc_in<T>: IF = sc_signal_in_if<T>; sc_inout<T> and
// sc_out<T>: IF = sc_signal_inout_if<T>) now if bound, else once bound.
template <typename T, typename Port>
void trace_port(sc_core::sc_trace_file* tf, const Port& port, const std::string& name) {
  const auto trace_bound = [tf, &port, name]() {
    const auto* channel = dynamic_cast<const sc_core::sc_signal_in_if<T>*>(port.get_interface());
    if (channel == nullptr) {
      const std::string msg = std::string(port.name()) + ": port not bound to a signal, not traced";
      SC_REPORT_WARNING(kMsgType, msg.c_str());
      return;
    }
    trace_value(tf, channel->read(), name);
  };
  if (port.get_interface() != nullptr) {
    trace_bound();
  } else {
    PendingPortTraces::get().add(trace_bound);  // the port object outlives elaboration
  }
}

// Traces obj if it is a signal or signal port of value type T; returns whether it was.
template <typename T>
bool trace_if(sc_core::sc_trace_file* tf, const sc_core::sc_object& obj, const std::string& name) {
  // Signals first: sc_signal<T, any writer policy>, sc_buffer<T>, sc_clock.
  if (const auto* signal = dynamic_cast<const sc_core::sc_signal_in_if<T>*>(&obj)) {
    trace_value(tf, signal->read(), name);
    return true;
  }
  if (const auto* in = dynamic_cast<const sc_core::sc_in<T>*>(&obj)) {
    trace_port<T>(tf, *in, name);
    return true;
  }
  if (const auto* inout = dynamic_cast<const sc_core::sc_inout<T>*>(&obj)) {  // and sc_out<T>
    trace_port<T>(tf, *inout, name);
    return true;
  }
  return false;
}

// Traces obj if it has one of the supported value types; returns its width, 0 if not.
int trace_object(sc_core::sc_trace_file* tf, const sc_core::sc_object& obj, const std::string& name) {
  int width = 0;
  const auto attempt = [&](auto type_tag) {
    using T = decltype(type_tag);
    if (width == 0 && trace_if<T>(tf, obj, name)) width = kBitWidth<T>;
  };
  attempt(bool{});
  attempt(std::uint8_t{});
  attempt(std::uint16_t{});
  attempt(std::uint32_t{});
  attempt(std::uint64_t{});
  attempt(std::int8_t{});
  attempt(std::int16_t{});
  attempt(std::int32_t{});
  attempt(std::int64_t{});
  return width;
}

// The objects that belong to a module itself, in elaboration order, each once: its
// non-module children and, recursively, the children of those (SystemC 2.3 makes the
// elements of an sc_vector children of the vector's parent, other versions may make
// them the vector's own), and separately its child modules.
struct Members {
  std::vector<const sc_core::sc_object*> objects;
  std::vector<const sc_core::sc_object*> modules;
};

void collect_members(const sc_core::sc_object& parent, Members& out,
                     std::unordered_set<const sc_core::sc_object*>& seen) {
  for (const sc_core::sc_object* child : parent.get_child_objects()) {
    if (!seen.insert(child).second) continue;
    if (dynamic_cast<const sc_core::sc_module*>(child) != nullptr) {
      out.modules.push_back(child);
    } else {
      out.objects.push_back(child);
      collect_members(*child, out, seen);
    }
  }
}

Members members_of(const sc_core::sc_object& module) {
  Members members;
  std::unordered_set<const sc_core::sc_object*> seen;
  collect_members(module, members, seen);
  return members;
}

std::size_t trace_tree(sc_core::sc_trace_file* tf, const sc_core::sc_object& module, const ScopeFilter& filter,
                       TraceIndex* index) {
  std::size_t traced = filter.accepts(module.name()) ? trace_module(tf, module, index) : 0;
  for (const sc_core::sc_object* child : members_of(module).modules) traced += trace_tree(tf, *child, filter, index);
  return traced;
}

}  // namespace

std::size_t trace_module(sc_core::sc_trace_file* tf, const sc_core::sc_object& module, TraceIndex* index) {
  if (tf == nullptr) return 0;
  std::size_t traced = 0;
  for (const sc_core::sc_object* obj : members_of(module).objects) {
    const std::string name = obj->name();
    const int width = trace_object(tf, *obj, name);
    if (width == 0) continue;
    ++traced;
    if (index != nullptr) index->add(module.name(), vcd_name(name), width);
  }
  return traced;
}

std::size_t trace_hierarchy(sc_core::sc_trace_file* tf, const sc_core::sc_object& root, const ScopeFilter& filter,
                            TraceIndex* index) {
  if (tf == nullptr) return 0;
  return trace_tree(tf, root, filter, index);
}

std::size_t count_selected_modules(const sc_core::sc_object& root, const ScopeFilter& filter) {
  std::size_t n = filter.accepts(root.name()) ? 1 : 0;
  for (const sc_core::sc_object* child : members_of(root).modules) n += count_selected_modules(*child, filter);
  return n;
}

// ---------------------------------------------------------------------------------
// GTKWave save file

namespace {

// GTKWave trace flags (gtkwave's analyzer.h): TR_HEX 0x02, TR_BIN 0x08, TR_RJUSTIFY
// 0x20, TR_BLANK 0x200, TR_GRP_BEGIN 0x800000, TR_GRP_END 0x1000000.
constexpr const char* kFlagsHex = "@22";
constexpr const char* kFlagsBinary = "@28";
constexpr const char* kFlagsGroupBegin = "@800200";
constexpr const char* kFlagsGroupEnd = "@1000200";

// path as seen from folder (both made absolute); the absolute path if there is no
// relative one (e.g. another drive).
std::string relative_to(const std::filesystem::path& path, const std::filesystem::path& folder) {
  const std::filesystem::path abs = std::filesystem::weakly_canonical(std::filesystem::absolute(path));
  const std::filesystem::path base = std::filesystem::weakly_canonical(std::filesystem::absolute(folder));
  const std::filesystem::path rel = abs.lexically_relative(base);
  return (rel.empty() ? abs : rel).generic_string();
}

// The signal tree's pane, left of the names: written too, so that the wave pane's width
// is known when the zoom is chosen.
constexpr int kSstWidth = 220;
// Pane handles, the vertical scroll bar and the window's borders (measured on GTKWave
// 3.3's GTK 2 window), and some slack.
constexpr int kChromePixels = 60;

}  // namespace

double gtkw_zoom(std::uint64_t duration, int pixels) {
  if (duration == 0 || pixels <= 0) throw std::invalid_argument("gtkw_zoom: duration and pixels must be positive");
  return -std::log2(static_cast<double>(duration) * 200.0 / static_cast<double>(pixels));
}

int gtkw_wave_pixels(const GtkwOptions& options) {
  return std::max(100, options.window_width - kSstWidth - options.signals_width - kChromePixels);
}

TraceIndex ordered(const TraceIndex& index, const std::vector<std::string>& order) {
  const auto rank = [&order](const std::string& name) {
    for (std::string candidate = name;;) {  // the name, then its ancestors
      for (std::size_t i = 0; i < order.size(); ++i)
        if (::fnmatch(order[i].c_str(), candidate.c_str(), 0) == 0) return i;
      const std::size_t dot = candidate.rfind('.');
      if (dot == std::string::npos) return order.size();
      candidate.erase(dot);
    }
  };
  std::vector<const TracedModule*> modules;
  for (const TracedModule& m : index.modules()) modules.push_back(&m);
  std::stable_sort(modules.begin(), modules.end(),
                   [&rank](const TracedModule* a, const TracedModule* b) { return rank(a->name) < rank(b->name); });
  TraceIndex out;
  for (const TracedModule* m : modules)
    for (const TracedSignal& s : m->signals) out.add(m->name, s.name, s.width);
  return out;
}

void write_gtkw(const std::filesystem::path& gtkw_path, const std::filesystem::path& dump_path, const TraceIndex& index,
                const GtkwOptions& options) {
  if (options.markers.size() > kGtkwMaxMarkers)
    throw std::invalid_argument("write_gtkw: " + std::to_string(options.markers.size()) + " markers, GTKWave has " +
                                std::to_string(kGtkwMaxMarkers));
  const std::filesystem::path folder = std::filesystem::absolute(gtkw_path).parent_path();
  std::ostringstream out;
  out << "[*] GTKWave save file written by uwme-vp (systemc_modules/common/tracing.cpp)\n";
  // GTKWave resolves a relative [dumpfile] against the folder of the save file when it
  // is given with a relative [savefile] too, and against the working directory as a
  // last resort.
  out << "[dumpfile] \"" << relative_to(dump_path, folder) << "\"\n";
  out << "[savefile] \"" << relative_to(gtkw_path, folder) << "\"\n";
  // GTKWave scrolls to [timestart] only if the view, at the zoom below, does not reach
  // past the dump's end; a view wider than the dump starts at its beginning anyway.
  out << "[timestart] " << options.timestart << "\n";
  out << "[size] " << options.window_width << " " << options.window_height << "\n";
  out << "[sst_width] " << kSstWidth << "\n";
  out << "[signals_width] " << options.signals_width << "\n";
  // "*zoom primary-marker A B ... Z", -1 for a marker not set. Without a window, GTKWave's
  // default zoom (0: one time unit per 200 pixels).
  const double zoom = options.timeend > options.timestart
                          ? gtkw_zoom(options.timeend - options.timestart, gtkw_wave_pixels(options))
                          : 0.0;
  out << "*" << std::fixed << std::setprecision(6) << zoom << " -1";
  for (std::size_t i = 0; i < kGtkwMaxMarkers; ++i) {
    if (i < options.markers.size()) out << " " << options.markers[i].time;
    else out << " -1";
  }
  out << "\n";
  // "[markername] <letter><name>": the name follows the letter directly.
  for (std::size_t i = 0; i < options.markers.size(); ++i) {
    std::string name = options.markers[i].name;
    for (char& c : name)
      if (c == '\n' || c == '\r') c = ' ';
    out << "[markername] " << static_cast<char>('A' + i) << name << "\n";
  }
  for (const TracedModule& module : index.modules()) {
    out << kFlagsGroupBegin << "\n-" << module.name << "\n";
    const char* flags = nullptr;  // the flags line applies to all following signals
    for (const TracedSignal& signal : module.signals) {
      const char* wanted = signal.width > 1 ? kFlagsHex : kFlagsBinary;
      if (flags != wanted) out << (flags = wanted) << "\n";
      out << gtkwave_name(signal) << "\n";
    }
    out << kFlagsGroupEnd << "\n-" << module.name << "\n";
  }

  std::ofstream file(gtkw_path, std::ios::binary | std::ios::trunc);
  file << out.str();
  file.close();
  if (!file) throw std::runtime_error("write_gtkw: cannot write " + gtkw_path.string());
}

}  // namespace uwme::rtl::tracing
