// The pixel line with posted rows (systemc_modules/common/video_sample_signal.h) against
// a plain sc_signal written on every edge by the same driver, in one elaboration:
//   - a reader clocked by the driver's clock, one clocked on the other edge (between the
//     driver's edges) and one run in the delta after the driver's writes (delta 2 of an
//     edge) read the same value from both lines at every one of their activations;
//   - seen_at_edge() returns, for every edge of a row after the row, what the clocked
//     reader read from the plain signal at that edge;
//   - a traced line, and a line something is sensitive to, are materialised (lazy() is
//     false) and refuse rows; set_lazy(false) materialises.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <vector>

#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/common/video_sample_signal.h"

namespace {

using uwme::rtl::VideoSampleSignal;

struct Row {
  int start, count;  // edge index of the first sample, samples
};

// Writes the plain line on every edge and posts the same rows to the lazy one; outside
// the rows both get the same blanking values (which change now and then).
class Driver : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk{"clk"};
  sc_core::sc_out<std::uint8_t> plain{"plain"}, lazy{"lazy"};
  sc_core::sc_event written;  // notified in the delta of the writes (delta-2 reader)

  UWME_SC_HAS_PROCESS(Driver);
  Driver(const sc_core::sc_module_name& n, std::vector<Row> rows, const sc_core::sc_time& period)
      : sc_core::sc_module(n), rows_(std::move(rows)), period_(period) {
    for (const Row& r : rows_)
      for (int i = 0; i < r.count; ++i) samples_[r.start].push_back(static_cast<std::uint8_t>(11 + 7 * (r.start + i)));
    SC_METHOD(edge);
    sensitive << clk.pos();
    dont_initialize();
  }
  int edges() const { return k_; }

 private:
  void edge() {
    const int k = k_++;
    written.notify(sc_core::SC_ZERO_TIME);
    auto* line = dynamic_cast<VideoSampleSignal*>(lazy.get_interface());
    for (const Row& r : rows_) {
      if (k >= r.start && k < r.start + r.count) {
        const std::vector<std::uint8_t>& s = samples_[r.start];
        plain.write(s[static_cast<std::size_t>(k - r.start)]);
        if (k == r.start) line->post_row(s.data(), r.count, period_);
        return;
      }
    }
    const std::uint8_t blank = static_cast<std::uint8_t>(k % 9 < 5 ? 0 : 3);  // changes now and then
    plain.write(blank);
    lazy.write(blank);
  }
  std::vector<Row> rows_;
  std::map<int, std::vector<std::uint8_t>> samples_;
  sc_core::sc_time period_;
  int k_ = 0;
};

// Reads both lines when triggered; counts activations and mismatches.
class Reader : public sc_core::sc_module {
 public:
  sc_core::sc_in<std::uint8_t> plain{"plain"}, lazy{"lazy"};
  int reads = 0, mismatches = 0;
  std::map<std::uint64_t, std::uint8_t> plain_at;  // time (ps) -> value read from the plain line

  UWME_SC_HAS_PROCESS(Reader);
  Reader(const sc_core::sc_module_name& n, const sc_core::sc_event& trigger) : sc_core::sc_module(n) {
    SC_METHOD(read);
    sensitive << trigger;
    dont_initialize();
  }

 private:
  void read() {
    ++reads;
    const std::uint8_t p = plain.read();
    plain_at[sc_core::sc_time_stamp().value()] = p;
    if (p != lazy.read()) {
      if (++mismatches <= 5)
        ADD_FAILURE() << name() << " at " << sc_core::sc_time_stamp() << " delta "
                      << sc_core::sc_delta_count_at_current_time() << ": plain " << int(p) << ", lazy "
                      << int(lazy.read());
    }
  }
};

// Something statically sensitive to a line (materialises it).
class Watcher : public sc_core::sc_module {
 public:
  sc_core::sc_in<std::uint8_t> in{"in"};
  UWME_SC_HAS_PROCESS(Watcher);
  explicit Watcher(const sc_core::sc_module_name& n) : sc_core::sc_module(n) {
    SC_METHOD(on_change);
    sensitive << in;
    dont_initialize();
  }
  int changes = 0;

 private:
  void on_change() { ++changes; }
};

TEST(VideoSampleSignal, ReadsAsTheLineWrittenOnEveryEdge) {
  const sc_core::sc_time period(10, sc_core::SC_NS);
  sc_core::sc_clock clk("clk", period);
  sc_core::sc_signal<std::uint8_t> plain("plain");
  VideoSampleSignal lazy("lazy");
  // Rows with gaps, back to back (19 follows 15 + 4), of one sample. (Not at time 0: the
  // clock's first edge there comes in a later delta than its timed edges, see the header.)
  const std::vector<Row> rows = {{1, 3}, {6, 5}, {14, 1}, {15, 4}, {19, 3}, {30, 12}, {45, 2}};
  Driver driver("driver", rows, period);
  driver.clk(clk);
  driver.plain(plain);
  driver.lazy(lazy);
  Reader on_edge("on_edge", clk.posedge_event());  // clocked by the driver's clock
  Reader between("between", clk.negedge_event());  // half a period after each edge
  Reader after("after", driver.written);           // delta 2 of each edge, after the writes
  for (Reader* r : {&on_edge, &between, &after}) {
    r->plain(plain);
    r->lazy(lazy);
  }

  // Materialised: by a trace, by sensitivity, on request.
  VideoSampleSignal traced("traced"), watched("watched"), requested("requested");
  sc_core::sc_trace_file* tf = sc_core::sc_create_vcd_trace_file("test_video_sample_signal");
  sc_core::sc_trace(tf, traced, "traced");
  Watcher watcher("watcher");
  watcher.in(watched);
  requested.set_lazy(false);

  sc_core::sc_start(period * 60.0);
  EXPECT_EQ(driver.edges(), 60);
  for (Reader* r : {&on_edge, &between, &after}) {
    EXPECT_EQ(r->mismatches, 0) << r->name();
    EXPECT_GE(r->reads, 59) << r->name();
  }
  // The last row (45, 2) is still readable after it: each of its edges and the one after.
  for (int k = 45; k <= 47; ++k) {
    const sc_core::sc_time te = period * static_cast<double>(k);
    EXPECT_EQ(lazy.seen_at_edge(te), on_edge.plain_at.at(te.value())) << "edge " << k;
  }
  EXPECT_EQ(lazy.row_samples(), 2);
  // Edges 46 and 47 see the row's two samples: a reader at edge 45 may sleep through two
  // edges, at 46 through one, from 47 on through none; not on another clock.
  EXPECT_EQ(lazy.posted_edges_after(period * 45.0, period), 2u);
  EXPECT_EQ(lazy.posted_edges_after(period * 46.0, period), 1u);
  EXPECT_EQ(lazy.posted_edges_after(period * 47.0, period), 0u);
  EXPECT_EQ(lazy.posted_edges_after(period * 44.0, period), 0u) << "edge 45 still sees the value before the row";
  EXPECT_EQ(lazy.posted_edges_after(period * 45.0, period * 2.0), 0u);
  EXPECT_TRUE(lazy.lazy());
  EXPECT_FALSE(traced.lazy());
  EXPECT_FALSE(watched.lazy());
  EXPECT_FALSE(requested.lazy());
  // Refusals are SystemC errors (thrown; the test main's handler would count them as
  // failures, so the default handler takes them here).
  const std::uint8_t row[2] = {1, 2};
  const sc_core::sc_report_handler_proc handler = sc_core::sc_report_handler::get_handler();
  sc_core::sc_report_handler::set_handler(sc_core::sc_report_handler::default_handler);
  const sc_core::sc_actions log = sc_core::sc_report_handler::set_actions(sc_core::SC_ERROR, sc_core::SC_THROW);
  EXPECT_THROW(traced.post_row(row, 2, period), sc_core::sc_report);
  EXPECT_THROW(requested.set_lazy(true), sc_core::sc_report);
  sc_core::sc_report_handler::set_actions(sc_core::SC_ERROR, log);
  sc_core::sc_report_handler::set_handler(handler);
  sc_core::sc_close_vcd_trace_file(tf);
}

}  // namespace
