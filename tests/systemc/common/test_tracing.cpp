// Tracing helpers (systemc_modules/common/tracing.h): scope filter and names on their
// own, then one simulation: two counters under "top", only one of them traced, a window
// from 1 us to 2 us. The VCD is read back by an independent parser and checked against
// the counters' definition; the .gtkw against the VCD; vcd2fst must accept the VCD.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/common/tracing.h"

namespace {

namespace fs = std::filesystem;
using namespace uwme::rtl::tracing;

// ---------------------------------------------------------------------------------
// Scope filter and names (no simulation)

TEST(ScopeFilter, EmptyOrStarSelectsEverything) {
  EXPECT_TRUE(ScopeFilter().accepts("top.anything.below"));
  EXPECT_TRUE(ScopeFilter(std::vector<std::string>{}).accepts("x"));
  EXPECT_TRUE(ScopeFilter({"top.a", "*"}).accepts("other"));
  EXPECT_THROW(ScopeFilter({"top", ""}), std::invalid_argument);
}

TEST(ScopeFilter, NameOrAncestorMatches) {
  const ScopeFilter filter({"top.accelerator.matcher"});
  EXPECT_TRUE(filter.accepts("top.accelerator.matcher"));
  EXPECT_TRUE(filter.accepts("top.accelerator.matcher.ppe"));
  EXPECT_TRUE(filter.accepts("top.accelerator.matcher.ppe.sqrt"));
  EXPECT_FALSE(filter.accepts("top.accelerator"));
  EXPECT_FALSE(filter.accepts("top.accelerator.matcher2"));  // a prefix, not an ancestor
  EXPECT_FALSE(filter.accepts("accelerator.matcher"));       // no implicit top prefix
}

TEST(ScopeFilter, Globs) {
  const ScopeFilter filter({"top.counter_?", "*.fifo"});
  EXPECT_TRUE(filter.accepts("top.counter_a"));
  EXPECT_TRUE(filter.accepts("top.counter_b.probe"));
  EXPECT_FALSE(filter.accepts("top.counter_ab"));
  EXPECT_TRUE(filter.accepts("top.x.y.fifo"));  // '*' crosses dots
  EXPECT_TRUE(ScopeFilter({"top.*"}).accepts("top.a.b"));
  EXPECT_FALSE(ScopeFilter({"top.*"}).accepts("top"));
}

TEST(TraceNames, VcdAndGtkwaveNames) {
  EXPECT_EQ(vcd_name("top.lane[3].x"), "top.lane(3).x");
  EXPECT_EQ(gtkwave_name({"top.dut.result_score_o", 32}), "SystemC.top.dut.result_score_o[31:0]");
  EXPECT_EQ(gtkwave_name({"top.dut.clk_i", 1}), "SystemC.top.dut.clk_i");
}

// ---------------------------------------------------------------------------------
// The design: a 10 ns clock, rising edges at 0, 10, 20, ... ns (sc_clock starts high).

constexpr std::uint64_t kPeriodPs = 10'000;
constexpr std::uint64_t kWindowStartPs = 1'000'000;
constexpr std::uint64_t kWindowEndPs = 2'000'000;
constexpr std::uint32_t kStepA = 3;  // odd, so that odd_o toggles at every edge
constexpr std::uint32_t kStepB = 5;
constexpr int kLanes = 3;

// Squares and negates the counter: a child module (selected through its parent) with
// input ports bound to a parent port and to a parent signal, and the remaining types.
class Probe : public sc_core::sc_module {
 public:
  sc_core::sc_in<std::uint32_t> count_i{"count_i"};
  sc_core::sc_in<std::int8_t> neg_i{"neg_i"};
  sc_core::sc_signal<std::uint64_t> square_s{"square_s"};
  sc_core::sc_signal<std::int16_t> s16_s{"s16_s"};
  sc_core::sc_signal<std::int32_t> s32_s{"s32_s"};
  sc_core::sc_signal<std::int64_t> s64_s{"s64_s"};

  UWME_SC_HAS_PROCESS(Probe);
  explicit Probe(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
    SC_METHOD(update);
    sensitive << count_i;
    dont_initialize();
  }

 private:
  void update() {
    const std::uint64_t c = count_i.read();
    square_s.write(c * c);
    s16_s.write(static_cast<std::int16_t>(-static_cast<std::int32_t>(c)));
    s32_s.write(-static_cast<std::int32_t>(c) * 1000);
    s64_s.write(-static_cast<std::int64_t>(c) * (std::int64_t{1} << 40));
  }
};

// On every rising edge: count += step, and outputs derived from the new count.
class Counter : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  sc_core::sc_out<bool> odd_o{"odd_o"};
  sc_core::sc_out<std::uint8_t> low_o{"low_o"};
  sc_core::sc_out<std::uint32_t> count_o{"count_o"};
  sc_core::sc_vector<sc_core::sc_out<std::uint16_t>> lanes_o{"lanes_o"};  // count * (k + 1)
  sc_core::sc_signal<std::int8_t> neg_s{"neg_s"};                          // -count
  sc_core::sc_signal<std::uint16_t> window_s{"window[0]"};                 // count / 2; VCD: window(0)

  UWME_SC_HAS_PROCESS(Counter);
  Counter(const sc_core::sc_module_name& name, std::uint32_t step, int lanes, bool with_probe)
      : sc_core::sc_module(name), step_(step) {
    lanes_o.init(static_cast<std::size_t>(lanes));
    if (with_probe) {
      probe_ = std::make_unique<Probe>("probe");
      probe_->count_i(count_o);
      probe_->neg_i(neg_s);
    }
    SC_METHOD(on_rising_edge);
    sensitive << clk_i.pos();
    dont_initialize();
  }

 private:
  void on_rising_edge() {
    count_ += step_;
    odd_o.write((count_ & 1u) != 0);
    low_o.write(static_cast<std::uint8_t>(count_));
    count_o.write(count_);
    for (std::size_t k = 0; k < lanes_o.size(); ++k) lanes_o[k].write(static_cast<std::uint16_t>(count_ * (k + 1)));
    neg_s.write(static_cast<std::int8_t>(-static_cast<std::int32_t>(count_ & 0xffu)));
    window_s.write(static_cast<std::uint16_t>(count_ / 2));
  }
  std::uint32_t step_;
  std::uint32_t count_ = 0;
  std::unique_ptr<Probe> probe_;
};

class Top : public sc_core::sc_module {
 public:
  sc_core::sc_clock clk{"clk", sc_core::sc_time(10, sc_core::SC_NS)};
  sc_core::sc_signal<bool> a_odd{"a_odd"}, b_odd{"b_odd"};
  sc_core::sc_signal<std::uint8_t> a_low{"a_low"}, b_low{"b_low"};
  sc_core::sc_signal<std::uint32_t> a_count{"a_count"}, b_count{"b_count"};
  sc_core::sc_vector<sc_core::sc_signal<std::uint16_t>> a_lanes{"a_lanes", kLanes};
  Counter counter_a{"counter_a", kStepA, kLanes, true};
  Counter counter_b{"counter_b", kStepB, 0, false};

  explicit Top(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
    counter_a.clk_i(clk);
    counter_a.odd_o(a_odd);
    counter_a.low_o(a_low);
    counter_a.count_o(a_count);
    counter_a.lanes_o.bind(a_lanes);
    counter_b.clk_i(clk);
    counter_b.odd_o(b_odd);
    counter_b.low_o(b_low);
    counter_b.count_o(b_count);
  }
};

// Every traced value of counter_a (and its probe) at time t ps, settled, by VCD name
// (the VCD's scopes joined by '.'), as bits: straight from the definition above.
std::map<std::string, std::uint64_t> expected_at(std::uint64_t t) {
  const std::uint64_t edges = t / kPeriodPs + 1;  // rising edges at 0, 10 ns, ..., <= t
  const std::uint32_t count = static_cast<std::uint32_t>(kStepA * edges);
  const std::string a = "SystemC.top.counter_a.";
  const std::string p = a + "probe.";
  std::map<std::string, std::uint64_t> v;
  v[a + "clk_i"] = (t % kPeriodPs) < kPeriodPs / 2 ? 1 : 0;
  v[a + "odd_o"] = count & 1u;
  v[a + "low_o"] = count & 0xffu;
  v[a + "count_o"] = count;
  for (int k = 0; k < kLanes; ++k) v[a + "lanes_o_" + std::to_string(k)] = (count * (k + 1u)) & 0xffffu;
  v[a + "neg_s"] = (0x100u - (count & 0xffu)) & 0xffu;  // two's complement, 8 bits
  v[a + "window(0)"] = (count / 2) & 0xffffu;
  v[p + "count_i"] = count;
  v[p + "neg_i"] = v[a + "neg_s"];
  v[p + "square_s"] = std::uint64_t{count} * count;
  v[p + "s16_s"] = (0x10000u - (count & 0xffffu)) & 0xffffu;
  v[p + "s32_s"] = static_cast<std::uint32_t>(0u - count * 1000u);
  v[p + "s64_s"] = 0u - (std::uint64_t{count} << 40);
  return v;
}

// ---------------------------------------------------------------------------------
// An independent VCD reader: scopes, variables, time stamps, value changes.

struct VcdVar {
  std::string name;  // scopes and reference joined by '.', as GTKWave shows it (no range)
  std::string range;  // "[31:0]" or empty
  int width = 0;
};

struct VcdChange {
  std::uint64_t time;
  std::string id;
  std::uint64_t value;
};

struct Vcd {
  std::string timescale;
  std::vector<std::string> scopes;  // full scope paths, in order of appearance
  std::map<std::string, VcdVar> vars;  // by identifier code
  std::vector<std::uint64_t> timestamps;
  std::uint64_t dumpvars_time = 0;
  bool dumpvars_timed = false;  // a time stamp preceded $dumpvars
  std::map<std::string, std::uint64_t> initial;  // $dumpvars values, by id
  std::vector<VcdChange> changes;  // after $dumpvars
};

std::uint64_t parse_bits(const std::string& bits) {
  std::uint64_t v = 0;
  for (char c : bits) {
    if (c != '0' && c != '1') throw std::runtime_error("non-binary value " + bits);
    v = (v << 1) | static_cast<std::uint64_t>(c - '0');
  }
  return v;  // VCD left-extends shortened values with 0
}

Vcd read_vcd(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  Vcd vcd;
  std::vector<std::string> stack;
  std::string tok;
  bool in_dumpvars = false, have_time = false;
  std::uint64_t now = 0;
  const auto skip_to_end = [&](std::string* text) {
    for (std::string t; in >> t && t != "$end";) {
      if (text != nullptr) *text += (text->empty() ? "" : " ") + t;
    }
  };
  while (in >> tok) {
    if (tok == "$date" || tok == "$version" || tok == "$comment") {
      skip_to_end(nullptr);
    } else if (tok == "$timescale") {
      skip_to_end(&vcd.timescale);
    } else if (tok == "$scope") {
      std::string kind, name;
      in >> kind >> name;
      skip_to_end(nullptr);
      stack.push_back(name);
      std::string full;
      for (const std::string& s : stack) full += (full.empty() ? "" : ".") + s;
      vcd.scopes.push_back(full);
    } else if (tok == "$upscope") {
      skip_to_end(nullptr);
      if (stack.empty()) throw std::runtime_error("$upscope without $scope");
      stack.pop_back();
    } else if (tok == "$var") {
      std::string type, id, ref;
      VcdVar var;
      in >> type >> var.width >> id >> ref;
      for (const std::string& s : stack) var.name += s + ".";
      var.name += ref;
      skip_to_end(&var.range);
      if (!vcd.vars.emplace(id, var).second) throw std::runtime_error("duplicate id " + id);
    } else if (tok == "$enddefinitions") {
      skip_to_end(nullptr);
      if (!stack.empty()) throw std::runtime_error("unclosed scope");
    } else if (tok == "$dumpvars") {
      in_dumpvars = true;
      vcd.dumpvars_timed = have_time;
      vcd.dumpvars_time = now;
    } else if (tok == "$end") {
      in_dumpvars = false;
    } else if (tok[0] == '#') {
      now = std::stoull(tok.substr(1));
      have_time = true;
      vcd.timestamps.push_back(now);
    } else {
      std::string id;
      std::uint64_t value = 0;
      if (tok[0] == 'b') {
        in >> id;
        value = parse_bits(tok.substr(1));
      } else {
        id = tok.substr(1);
        value = parse_bits(tok.substr(0, 1));
      }
      if (vcd.vars.count(id) == 0) throw std::runtime_error("value for undeclared id " + id);
      if (in_dumpvars) {
        vcd.initial[id] = value;
      } else {
        vcd.changes.push_back({now, id, value});
      }
    }
  }
  return vcd;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Exit status of a shell command (-1 if it did not exit normally).
int exit_status(int status) { return (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1; }
int run(const std::string& command) { return exit_status(std::system(command.c_str())); }

// Runs a shell command, returns its standard output and sets *status.
std::string capture(const std::string& command, int* status) {
  std::string out;
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    *status = -1;
    return out;
  }
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  *status = exit_status(::pclose(pipe));
  return out;
}

// ---------------------------------------------------------------------------------
// GTKWave save file: zoom, markers, group order (no simulation)

// GTKWave (calczoom) draws 2^-zoom time units per 200 pixels.
double units_shown(double zoom, int pixels) { return std::pow(2.0, -zoom) / 200.0 * pixels; }

TEST(Gtkw, ZoomShowsTheDurationAcrossThePixels) {
  EXPECT_NEAR(units_shown(gtkw_zoom(46'000'000'000ull, 1000), 1000), 46e9, 46e9 * 1e-12);
  EXPECT_NEAR(units_shown(gtkw_zoom(200, 200), 200), 200.0, 1e-9);
  EXPECT_DOUBLE_EQ(gtkw_zoom(1, 200), 0.0);  // GTKWave's default zoom: one unit per 200 pixels
  EXPECT_THROW(gtkw_zoom(0, 100), std::invalid_argument);
  // The pane zoomed for lies inside the window, beside the two panes the file sets.
  GtkwOptions o;
  EXPECT_LT(gtkw_wave_pixels(o), o.window_width - o.signals_width);
  EXPECT_GT(gtkw_wave_pixels(o), o.window_width / 2);
}

TEST(Gtkw, GroupsInTheGivenOrderSubModulesWithTheirBlock) {
  TraceIndex index;
  for (const char* m : {"tb", "tb.acc", "tb.acc.pci", "tb.acc.board", "tb.acc.board.pci_side", "tb.acc.matcher",
                        "tb.acc.matcher.ppe", "tb.video", "other"})
    index.add(m, std::string(m) + ".x", 1);
  const TraceIndex o = ordered(index, {"tb.video", "tb.acc.matcher", "tb.acc.board", "tb.acc.p*", "tb", "tb.acc"});
  std::vector<std::string> names;
  for (const TracedModule& m : o.modules()) names.push_back(m.name);
  EXPECT_EQ(names, (std::vector<std::string>{"tb.video", "tb.acc.matcher", "tb.acc.matcher.ppe", "tb.acc.board",
                                             "tb.acc.board.pci_side", "tb.acc.pci", "tb", "tb.acc", "other"}));
  EXPECT_EQ(o.signal_count(), index.signal_count());
}

TEST(Gtkw, ZoomSizeAndNamedMarkersLines) {
  const fs::path dir = fs::temp_directory_path() / ("uwme_test_gtkw_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  TraceIndex index;
  index.add("top.a", "top.a.x", 1);
  GtkwOptions o;
  o.timestart = 1'000'000;
  o.timeend = 3'000'000;
  o.markers = {{"start here", 1'000'000}, {"B-event", 2'500'000}};
  write_gtkw(dir / "m.gtkw", dir / "m.fst", index, o);
  std::map<std::string, std::string> header;
  std::vector<std::string> star, names;
  for (const std::string& line : lines_of(read_text(dir / "m.gtkw"))) {
    if (line.rfind("[markername] ", 0) == 0) names.push_back(line.substr(13));
    else if (line[0] == '[') header[line.substr(0, line.find(']') + 1)] = line.substr(line.find(']') + 2);
    if (line[0] == '*') {
      std::istringstream w(line.substr(1));
      for (std::string f; w >> f;) star.push_back(f);
    }
  }
  EXPECT_EQ(header["[dumpfile]"], "\"m.fst\"");
  EXPECT_EQ(header["[timestart]"], "1000000");
  EXPECT_EQ(header["[size]"], std::to_string(o.window_width) + " " + std::to_string(o.window_height));
  EXPECT_EQ(header["[signals_width]"], std::to_string(o.signals_width));
  // "*zoom primary A..Z": the zoom shows 2 us on the pane, no primary marker, A and B set.
  ASSERT_EQ(star.size(), 2u + kGtkwMaxMarkers);
  EXPECT_NEAR(units_shown(std::stod(star[0]), gtkw_wave_pixels(o)), 2e6, 2e6 * 1e-6);
  EXPECT_EQ(star[1], "-1");
  EXPECT_EQ(star[2], "1000000");
  EXPECT_EQ(star[3], "2500000");
  for (std::size_t i = 4; i < star.size(); ++i) EXPECT_EQ(star[i], "-1");
  // GTKWave reads the name right after the letter.
  EXPECT_EQ(names, (std::vector<std::string>{"Astart here", "BB-event"}));

  o.markers.assign(kGtkwMaxMarkers + 1, GtkwMarker{"m", 1});
  EXPECT_THROW(write_gtkw(dir / "m.gtkw", dir / "m.fst", index, o), std::invalid_argument);
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------
// The simulation

TEST(Tracing, WindowedVcdOfOneSelectedModuleWithGtkwaveSaveFile) {
  const fs::path dir = fs::temp_directory_path() / ("uwme_test_tracing_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "waves");
  const fs::path vcd_path = dir / "waves" / "counters.vcd";
  const fs::path gtkw_path = dir / "counters.gtkw";

  Top top("top");
  WindowedVcd* vcd = WindowedVcd::open(vcd_path);
  ASSERT_EQ(vcd->path(), vcd_path);
  EXPECT_TRUE(fs::exists(vcd_path));  // created at open, still empty

  // Before sc_start: the ports are not bound yet (traced at the end of elaboration).
  TraceIndex index;
  const std::size_t traced = trace_hierarchy(vcd, top, ScopeFilter({"top.counter_a"}), &index);

  // What the index must hold: counter_a, then its probe, every port and signal once.
  const std::set<std::string> expected_a = {"top.counter_a.clk_i",     "top.counter_a.odd_o",
                                            "top.counter_a.low_o",     "top.counter_a.count_o",
                                            "top.counter_a.lanes_o_0", "top.counter_a.lanes_o_1",
                                            "top.counter_a.lanes_o_2", "top.counter_a.neg_s",
                                            "top.counter_a.window(0)"};
  const std::set<std::string> expected_probe = {
      "top.counter_a.probe.count_i", "top.counter_a.probe.neg_i", "top.counter_a.probe.square_s",
      "top.counter_a.probe.s16_s",   "top.counter_a.probe.s32_s", "top.counter_a.probe.s64_s"};
  ASSERT_EQ(index.modules().size(), 2u);
  EXPECT_EQ(index.modules()[0].name, "top.counter_a");
  EXPECT_EQ(index.modules()[1].name, "top.counter_a.probe");
  std::set<std::string> got_a, got_probe;
  std::map<std::string, int> width_of;
  for (const TracedSignal& s : index.modules()[0].signals) {
    got_a.insert(s.name);
    width_of[s.name] = s.width;
  }
  for (const TracedSignal& s : index.modules()[1].signals) {
    got_probe.insert(s.name);
    width_of[s.name] = s.width;
  }
  EXPECT_EQ(got_a, expected_a);
  EXPECT_EQ(got_probe, expected_probe);
  EXPECT_EQ(traced, expected_a.size() + expected_probe.size());
  EXPECT_EQ(index.signal_count(), traced);
  const std::map<std::string, int> expected_widths = {
      {"top.counter_a.clk_i", 1},        {"top.counter_a.odd_o", 1},          {"top.counter_a.low_o", 8},
      {"top.counter_a.count_o", 32},     {"top.counter_a.lanes_o_0", 16},     {"top.counter_a.lanes_o_1", 16},
      {"top.counter_a.lanes_o_2", 16},   {"top.counter_a.neg_s", 8},          {"top.counter_a.window(0)", 16},
      {"top.counter_a.probe.count_i", 32}, {"top.counter_a.probe.neg_i", 8},  {"top.counter_a.probe.square_s", 64},
      {"top.counter_a.probe.s16_s", 16}, {"top.counter_a.probe.s32_s", 32},   {"top.counter_a.probe.s64_s", 64}};
  EXPECT_EQ(width_of, expected_widths);

  // Window [1 us, 2 us): on from sc_main after 1 us, off after 2 us.
  sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_US));
  EXPECT_FALSE(vcd->recorded());
  EXPECT_EQ(fs::file_size(vcd_path), 0u);  // nothing before the window
  vcd->set_recording(true);
  sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_US));
  EXPECT_TRUE(vcd->recorded());
  EXPECT_EQ(to_vcd_units(vcd->window_start()), kWindowStartPs);
  vcd->set_recording(false);
  EXPECT_TRUE(vcd->window_ended());
  EXPECT_EQ(to_vcd_units(vcd->window_end()), kWindowEndPs);
  GtkwOptions options;
  options.timestart = to_vcd_units(vcd->window_start());
  options.timeend = to_vcd_units(vcd->window_end());
  write_gtkw(gtkw_path, vcd->path(), index, options);

  // One window per file: switching on again is ignored (with a warning), the file is
  // complete already and stays as it is.
  const auto size_at_end = fs::file_size(vcd_path);
  const int warnings = sc_core::sc_report_handler::get_count("uwme/rtl/tracing");
  vcd->set_recording(true);
  EXPECT_EQ(sc_core::sc_report_handler::get_count("uwme/rtl/tracing"), warnings + 1);
  EXPECT_FALSE(vcd->recording());
  sc_core::sc_start(sc_core::sc_time(500, sc_core::SC_NS));
  vcd->close();
  EXPECT_EQ(fs::file_size(vcd_path), size_at_end);

  // --- the VCD
  const Vcd v = read_vcd(vcd_path);
  EXPECT_EQ(v.timescale, "1 ps");

  // Scopes nest as the hierarchy, with SystemC's root scope; only counter_a's are there.
  EXPECT_EQ(v.scopes, (std::vector<std::string>{"SystemC", "SystemC.top", "SystemC.top.counter_a",
                                                "SystemC.top.counter_a.probe"}));
  std::set<std::string> declared;
  std::map<std::string, std::string> id_of;
  for (const auto& [id, var] : v.vars) {
    declared.insert(var.name);
    id_of[var.name] = id;
    const std::string sc_name = var.name.substr(std::string("SystemC.").size());
    ASSERT_EQ(width_of.count(sc_name), 1u) << var.name << " declared but not traced";
    EXPECT_EQ(var.width, width_of.at(sc_name)) << var.name;
    EXPECT_EQ(var.range, var.width > 1 ? "[" + std::to_string(var.width - 1) + ":0]" : "") << var.name;
  }
  EXPECT_EQ(declared.size(), width_of.size());
  for (const std::string& name : declared) EXPECT_EQ(name.rfind("SystemC.top.counter_a.", 0), 0u) << name;

  // Time stamps: the window's start first (before $dumpvars), strictly increasing,
  // ending with the window's end.
  ASSERT_FALSE(v.timestamps.empty());
  EXPECT_TRUE(v.dumpvars_timed);
  EXPECT_EQ(v.dumpvars_time, kWindowStartPs);
  EXPECT_EQ(v.timestamps.front(), kWindowStartPs);
  EXPECT_EQ(v.timestamps.back(), kWindowEndPs);
  for (std::size_t i = 1; i < v.timestamps.size(); ++i) EXPECT_LT(v.timestamps[i - 1], v.timestamps[i]);

  // $dumpvars: the values settled at 1 us (101 rising edges: 0, 10 ns, ..., 1 us).
  const auto at_start = expected_at(kWindowStartPs);
  ASSERT_EQ(at_start.size(), declared.size());
  for (const auto& [name, value] : at_start) {
    ASSERT_EQ(id_of.count(name), 1u) << name << " not declared";
    ASSERT_EQ(v.initial.count(id_of.at(name)), 1u) << name << " not in $dumpvars";
    EXPECT_EQ(v.initial.at(id_of.at(name)), value) << name << " at the window's start";
  }

  // Every change inside the window: replaying them, the state after each time stamp is
  // the design's at that time; and each change is a real change.
  std::map<std::string, std::uint64_t> state = v.initial;
  std::map<std::string, int> change_count;
  for (std::size_t i = 0; i < v.changes.size();) {
    const std::uint64_t t = v.changes[i].time;
    EXPECT_GT(t, kWindowStartPs);
    EXPECT_LT(t, kWindowEndPs);
    for (; i < v.changes.size() && v.changes[i].time == t; ++i) {
      EXPECT_NE(state[v.changes[i].id], v.changes[i].value) << v.vars.at(v.changes[i].id).name << " at " << t;
      state[v.changes[i].id] = v.changes[i].value;
      ++change_count[v.vars.at(v.changes[i].id).name];
    }
    for (const auto& [name, value] : expected_at(t)) EXPECT_EQ(state[id_of.at(name)], value) << name << " at " << t;
  }
  // The clock changes every 5 ns in (1 us, 2 us): 199 times; the counter at every
  // rising edge in (1 us, 2 us): 99 times.
  const std::uint64_t half_periods = (kWindowEndPs - kWindowStartPs) / (kPeriodPs / 2) - 1;
  const std::uint64_t rising_edges = (kWindowEndPs - kWindowStartPs) / kPeriodPs - 1;
  EXPECT_EQ(change_count["SystemC.top.counter_a.clk_i"], static_cast<int>(half_periods));
  EXPECT_EQ(change_count["SystemC.top.counter_a.count_o"], static_cast<int>(rising_edges));
  EXPECT_EQ(change_count["SystemC.top.counter_a.probe.square_s"], static_cast<int>(rising_edges));

  // --- the GTKWave save file
  const std::vector<std::string> gtkw = lines_of(read_text(gtkw_path));
  std::map<std::string, std::string> header;
  for (const std::string& line : gtkw) {
    if (line.rfind("[", 0) == 0 && line.find(']') != std::string::npos) {
      header[line.substr(0, line.find(']') + 1)] = line.substr(line.find(']') + 2);
    }
  }
  EXPECT_EQ(header["[dumpfile]"], "\"waves/counters.vcd\"");  // relative to the .gtkw's folder
  EXPECT_TRUE(fs::exists(gtkw_path.parent_path() / "waves/counters.vcd"));
  EXPECT_EQ(header["[savefile]"], "\"counters.gtkw\"");
  EXPECT_EQ(header["[timestart]"], std::to_string(kWindowStartPs));
  // The zoom shows the window, 1 us, on the wave pane the file's layout leaves.
  for (const std::string& line : gtkw) {
    if (line[0] != '*') continue;
    GtkwOptions layout;
    EXPECT_NEAR(units_shown(std::stod(line.substr(1)), gtkw_wave_pixels(layout)),
                static_cast<double>(kWindowEndPs - kWindowStartPs), 1.0);
  }
  // Groups: "@800200" "-name" ... "@1000200" "-name", one per traced module, holding
  // exactly its signals by GTKWave name (VCD scopes joined by '.', plus the range), hex
  // for vectors, binary for single bits.
  std::map<std::string, std::set<std::string>> groups;
  std::string group, flags;
  for (std::size_t i = 0; i < gtkw.size(); ++i) {
    const std::string& line = gtkw[i];
    if (line.empty() || line[0] == '[' || line[0] == '*') continue;  // '*': zoom and markers
    if (line == "@800200" || line == "@1000200") {
      ASSERT_LT(i + 1, gtkw.size());
      ASSERT_EQ(gtkw[i + 1].substr(0, 1), "-");
      const std::string name = gtkw[++i].substr(1);
      if (line == "@800200") {
        EXPECT_TRUE(group.empty()) << "nested group " << name;
        EXPECT_EQ(groups.count(name), 0u) << "second group " << name;
        group = name;
        groups[name];
      } else {
        EXPECT_EQ(name, group);
        group.clear();
      }
      flags.clear();
    } else if (line[0] == '@') {
      flags = line;
    } else {
      EXPECT_FALSE(group.empty()) << line << " outside a group";
      const bool vector = line.back() == ']';
      EXPECT_EQ(flags, vector ? "@22" : "@28") << line;
      groups[group].insert(line);
    }
  }
  EXPECT_TRUE(group.empty());
  std::map<std::string, std::set<std::string>> expected_groups;
  const std::size_t root = std::string("SystemC.").size();
  for (const auto& [id, var] : v.vars) {
    const std::string module = var.name.substr(root, var.name.rfind('.') - root);
    expected_groups[module].insert(var.name + var.range);
  }
  EXPECT_EQ(groups, expected_groups);

  // --- vcd2fst (Debian's gtkwave) must read the VCD.
  if (run("command -v vcd2fst >/dev/null 2>&1") != 0) {
    FAIL() << "vcd2fst not found: run scripts/install_deps.sh (it installs Debian's gtkwave package)";
  }
  const fs::path fst_path = dir / "waves" / "counters.fst";
  EXPECT_EQ(run("vcd2fst '" + vcd_path.string() + "' '" + fst_path.string() + "' >/dev/null"), 0);
  ASSERT_TRUE(fs::exists(fst_path));
  EXPECT_GT(fs::file_size(fst_path), 0u);

  // GTKWave's own names for the signals: fstminer -n writes them as a save file would
  // (here those of every signal that has a 1 bit at some time, i.e. all of them).
  int status = 0;
  const std::vector<std::string> gtkwave_names =
      lines_of(capture("fstminer -d '" + fst_path.string() + "' -m 1 -n -c", &status));
  EXPECT_EQ(status, 0);
  std::set<std::string> in_gtkw;
  for (const auto& [name, signals] : groups) in_gtkw.insert(signals.begin(), signals.end());
  EXPECT_EQ(std::set<std::string>(gtkwave_names.begin(), gtkwave_names.end()), in_gtkw);

  if (!HasFailure()) fs::remove_all(dir);  // kept for inspection otherwise
}

}  // namespace
