// Smoke test of the SystemC kernel the project builds against: it elaborates a
// tiny clocked module, simulates 1 us and checks what the kernel did.
//
// SystemC elaborates once per process, so a simulating test is an executable of
// its own with its own main: main -> sc_core::sc_elab_and_sim -> sc_main ->
// RUN_ALL_TESTS (tests/systemc/sc_gtest_main.cpp). SystemC errors and fatals become
// gtest failures.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>
#include <systemc>

#include "systemc_modules/common/sc_compat.h"

namespace {

// Counts rising clock edges in a clocked SC_METHOD (the style of the RTL views).
class EdgeCounter : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk{"clk"};
  sc_core::sc_out<unsigned> count{"count"};

  UWME_SC_HAS_PROCESS(EdgeCounter);
  explicit EdgeCounter(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
    SC_METHOD(on_rising_edge);
    sensitive << clk.pos();
    dont_initialize();
  }

  unsigned value() const { return value_; }

 private:
  void on_rising_edge() {
    ++value_;
    count.write(value_);
  }
  unsigned value_ = 0;
};

// A second, independent observer: a thread that waits for each rising edge
// (exercises the coroutine package as well as the method scheduler).
class EdgeWatcher : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk{"clk"};

  UWME_SC_HAS_PROCESS(EdgeWatcher);
  explicit EdgeWatcher(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
    SC_THREAD(watch);
  }

  unsigned edges() const { return edges_; }

 private:
  void watch() {
    for (;;) {
      wait(clk.posedge_event());
      ++edges_;
    }
  }
  unsigned edges_ = 0;
};

TEST(SystemCKernel, ReportsAVersion) {
  ASSERT_NE(sc_core::sc_version(), nullptr);
  EXPECT_GT(std::strlen(sc_core::sc_version()), 0u);
  EXPECT_GT(std::strlen(sc_core::sc_release()), 0u);
}

TEST(SystemCKernel, CounterSeesEveryRisingEdgeOfA10nsClockIn1us) {
  const sc_core::sc_time period(10, sc_core::SC_NS);
  const sc_core::sc_time duration(1, sc_core::SC_US);

  // The clock starts high at t = 0 (posedge_first), so the rising edges inside
  // [0, 1 us) are at 0, 10, ..., 990 ns: 1 us / 10 ns = 100 of them. The edge at
  // exactly 1 us lies at the end of sc_start's window and is not run.
  constexpr unsigned kExpectedEdges = 100;

  sc_core::sc_clock clk("clk", period);
  sc_core::sc_signal<unsigned> count("count");
  EdgeCounter counter("counter");
  EdgeWatcher watcher("watcher");
  counter.clk(clk);
  counter.count(count);
  watcher.clk(clk);

  sc_core::sc_start(duration);

  EXPECT_EQ(sc_core::sc_time_stamp(), duration);
  EXPECT_EQ(counter.value(), kExpectedEdges);
  EXPECT_EQ(count.read(), kExpectedEdges);
  EXPECT_EQ(watcher.edges(), kExpectedEdges);
  EXPECT_EQ(static_cast<unsigned>(duration / period), kExpectedEdges);
}

}  // namespace

