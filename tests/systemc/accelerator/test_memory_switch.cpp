// The memory switch (accelerator/memory_switch.h) on its own: three masters (the third
// a sink), two controllers. One scripted process plays masters, controllers and the
// board controller's selection; a watcher records, for every change of a line, the time
// and delta cycle in which processes sensitive to it run. Checked: a change crosses the
// switch in the delta in which it is made (the same delta as on the driven side), with
// its edge events; a selection change reconnects the lines and copies the new source's
// values; unselected controllers see req low, unserved masters ack at their sink value;
// a sink master's request while unserved counts as a dropped transfer.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include <systemc>

#include "systemc_modules/accelerator/memory_switch.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/frame_buffer/sdram_bus.h"

namespace {

using uwme::rtl::MemorySwitch;
using uwme::rtl::SdramBuses;

constexpr int kMasters = 3, kSlaves = 2;
constexpr std::uint32_t kNone = 7;  // a selection that serves no master

// When a line changed, as seen by a process sensitive to it.
struct Seen {
  sc_dt::uint64 delta = 0;
  int changes = 0;
};

class Watcher : public sc_core::sc_module {
 public:
  UWME_SC_HAS_PROCESS(Watcher);
  Watcher(const sc_core::sc_module_name& name, const sc_core::sc_event& event) : sc_core::sc_module(name) {
    SC_METHOD(on_change);
    sensitive << event;
    dont_initialize();
  }
  Seen seen;

 private:
  void on_change() {
    seen.delta = sc_core::sc_delta_count();
    ++seen.changes;
  }
};

class Bench : public sc_core::sc_module {
 public:
  UWME_SC_HAS_PROCESS(Bench);
  explicit Bench(const sc_core::sc_module_name& name)
      : sc_core::sc_module(name),
        m_bus("m_", kMasters),
        s_bus("s_", kSlaves),
        // Controller 0 serves master 0, controller 1 nobody, from the start (two
        // selections of one master would be an error).
        sel("sel", kSlaves,
            [](const char* n, std::size_t i) { return new sc_core::sc_signal<std::uint32_t>(n, i == 0 ? 0 : kNone); }),
        sw("switch", kMasters, kSlaves, {false, false, true}),
        m0_req("m0_req", m_bus.req[0].value_changed_event()),
        s0_req("s0_req", s_bus.req[0].value_changed_event()),
        s0_addr("s0_addr", s_bus.addr[0].value_changed_event()),
        s1_req_rise("s1_req_rise", s_bus.req[1].posedge_event()),
        m0_rdata("m0_rdata", m_bus.rdata[0].value_changed_event()),
        s0_rdata("s0_rdata", s_bus.rdata[0].value_changed_event()),
        m0_rvalid_rise("m0_rvalid_rise", m_bus.rvalid[0].posedge_event()) {
    sw.masters_side.bind(m_bus);
    sw.slaves_side.bind(s_bus);
    sw.sel_i(sel);
    SC_THREAD(script);
  }

  SdramBuses m_bus, s_bus;
  sc_core::sc_vector<sc_core::sc_signal<std::uint32_t>> sel;
  MemorySwitch sw;
  Watcher m0_req, s0_req, s0_addr, s1_req_rise, m0_rdata, s0_rdata, m0_rvalid_rise;
  std::vector<std::string> failures;
  bool finished = false;

 private:
  void expect(bool ok, const std::string& what) {
    if (!ok) failures.push_back(what + " (at " + sc_core::sc_time_stamp().to_string() + ")");
  }
  void settle() { wait(1, sc_core::SC_NS); }

  void script() {
    settle();

    // Master 0's request: the controller it is connected to sees it in the same delta.
    m_bus.req[0].write(true);
    m_bus.addr[0].write(0x1234);
    m_bus.burst[0].write(8);
    settle();
    expect(s_bus.req[0].read() && s_bus.addr[0].read() == 0x1234 && s_bus.burst[0].read() == 8,
           "controller 0 follows master 0's request lines");
    expect(s0_req.seen.changes == 1 && s0_req.seen.delta == m0_req.seen.delta,
           "controller 0's req changes in the delta of master 0's (no delta in the switch)");
    expect(s0_addr.seen.delta == m0_req.seen.delta, "addr crosses in the same delta");
    expect(!s_bus.req[1].read(), "unselected controller 1 sees no request");

    // Controller 0's response, one word: master 0 sees it in the same delta, with the edge event.
    s_bus.ack[0].write(true);
    s_bus.rvalid[0].write(true);
    s_bus.rdata[0].write(0xCAFEF00D);
    wait(sc_core::SC_ZERO_TIME);  // the delta after the writes: both sides updated
    expect(m_bus.ack[0].read() && m_bus.rvalid[0].read() && m_bus.rdata[0].read() == 0xCAFEF00D,
           "master 0 sees controller 0's response in the next delta");
    wait(sc_core::SC_ZERO_TIME);
    expect(m0_rdata.seen.changes == 1 && m0_rdata.seen.delta == s0_rdata.seen.delta,
           "processes sensitive to master 0's rdata run in the delta of controller 0's");
    expect(m0_rvalid_rise.seen.changes == 1, "master 0's rvalid rose (posedge event)");
    expect(!m_bus.ack[1].read() && !m_bus.rvalid[1].read(), "master 1 is not served");

    // Master 1 asks while unserved: nothing reaches the controllers.
    m_bus.req[1].write(true);
    m_bus.addr[1].write(0x55);
    settle();
    expect(s_bus.addr[0].read() == 0x1234 && !s_bus.req[1].read(), "an unserved master reaches no controller");

    // Selection change: controller 0 to master 1, controller 1 to master 0. Each side
    // takes its new source's values; later changes follow the new connections.
    sel[0].write(1);
    sel[1].write(0);
    settle();
    expect(s_bus.req[0].read() && s_bus.addr[0].read() == 0x55, "controller 0 now shows master 1's request");
    expect(s_bus.req[1].read() && s_bus.addr[1].read() == 0x1234 && s_bus.burst[1].read() == 8,
           "controller 1 now shows master 0's request");
    expect(s1_req_rise.seen.changes == 1, "controller 1's req rose at the selection change");
    expect(!m_bus.ack[0].read() && !m_bus.rvalid[0].read(), "master 0 shows controller 1's (idle) response");
    expect(m_bus.ack[1].read() && m_bus.rvalid[1].read() && m_bus.rdata[1].read() == 0xCAFEF00D,
           "master 1 shows controller 0's response");
    m_bus.addr[0].write(0x4321);
    s_bus.rdata[1].write(0xBEEF);
    s_bus.rdata[0].write(0x1111);
    settle();
    expect(s_bus.addr[1].read() == 0x4321 && s_bus.addr[0].read() == 0x55, "master 0's lines go to controller 1 only");
    expect(m_bus.rdata[0].read() == 0xBEEF && m_bus.rdata[1].read() == 0x1111,
           "each controller's response goes to its new master only");
    expect(m0_rdata.seen.changes == 3, "master 0's rdata: controller 0's word, the reconnection, controller 1's word");

    // Controller 0 unselected: its req goes low; master 1, not a sink, sees ack low;
    // the sink master 2 (served by nobody) sees ack high at the selection change.
    sel[0].write(kNone);
    settle();
    expect(!s_bus.req[0].read(), "an unselected controller sees req low");
    expect(!m_bus.ack[1].read() && !m_bus.rvalid[1].read(), "an unserved master sees ack and rvalid low");
    expect(m_bus.ack[2].read() && !m_bus.rvalid[2].read(), "an unserved sink master sees ack high");
    s_bus.rdata[0].write(0x2222);
    settle();
    expect(m_bus.rdata[1].read() == 0x1111, "an unselected controller drives no master");

    // The sink master's requests while unserved are counted as dropped transfers.
    expect(sw.dropped_transfers() == 0, "nothing dropped yet");
    m_bus.req[2].write(true);
    settle();
    m_bus.req[2].write(false);
    settle();
    m_bus.req[2].write(true);
    settle();
    expect(sw.dropped_transfers() == 2, "two requests of the unserved sink master dropped");
    finished = true;
  }
};

TEST(MemorySwitch, LinesFollowTheSelectionWithoutADelta) {
  Bench bench("bench");
  sc_core::sc_start(100, sc_core::SC_NS);
  EXPECT_TRUE(bench.finished);
  for (const std::string& f : bench.failures) ADD_FAILURE() << f;
}

}  // namespace
