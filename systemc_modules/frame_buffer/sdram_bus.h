// The SDRAM controller's bus (thesis 6.2.6, fig. 6.10; the protocol is described in
// sdram.h, "Controller interface"), declared once: the signals of the board's buses
// and the port bundles of the blocks on them, each with one bind() per bus.
//
//   signal   width  master -> controller
//   req      1      a transfer is wanted (held until ack)
//   we       1      write
//   addr     32     word address (first word of the burst)
//   wdata    32     write data, 4 pixels, lane 0 = first pixel
//   burst    32     L words, 1..max_burst
//            controller -> master
//   ack      1      the transfer happens at an edge with req and ack both 1
//   rvalid   1      rdata carries a read word
//   rdata    32     read data
//
// Every bundle names its ports prefix + the port's own name ("cur_" + "req_o", ...) and
// constructs them in the order the block's ports are listed in its waveforms, because
// the waveform tracer traces a module's objects by their SystemC names in elaboration
// order (common/tracing.h): the VCD and the GTKWave save file keep the names and places
// of the signals. That is why the bundles differ in their member order (the controller
// lists rdata before rvalid) and why the board's signals and the memory switch's ports
// are vectors per signal (all req, then all we, ...) rather than vectors of buses.
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>

#include <systemc>

namespace uwme::rtl {

namespace sdram_bus_detail {
inline std::string join(const char* prefix, const char* name) { return std::string(prefix) + name; }
}  // namespace sdram_bus_detail

// A bus line. The memory switch connects a controller's request lines to the master it
// serves and that master's response lines to the controller (accelerator/memory_switch.h),
// and a line may have another writer after a selection change: SC_MANY_WRITERS, which
// still reports two writers in one delta cycle.
// The switch is a multiplexer, combinational: a line on one side of it can follow a line
// on the other (set_follower), so that each new value of this line becomes the
// follower's value in the same update phase. A change then reaches the other side in
// the delta in which it is made, with its value-changed (and edge) events, without a
// process run or a delta cycle of its own; a waveform shows the same values at the same
// times, since it samples the lines at the end of a time step.
template <class T>
class SdramBusSignal : public sc_core::sc_signal<T, sc_core::SC_MANY_WRITERS> {
  using Base = sc_core::sc_signal<T, sc_core::SC_MANY_WRITERS>;

 public:
  using Base::Base;
  using Base::operator=;

  // From now on (nullptr: no longer) `follower` takes every new value of this line.
  void set_follower(SdramBusSignal* follower) { follower_ = follower; }
  // The follower's value now, in this evaluation phase: it changes in the update phase
  // (a write, as by a process).
  void copy_to_follower() {
    if (follower_ != nullptr) follower_->write(this->read());
  }

 protected:
  void update() override {
    Base::update();
    if (follower_ != nullptr && !(follower_->m_new_val == this->m_cur_val)) {
      follower_->m_new_val = this->m_cur_val;
      follower_->update();
    }
  }

 private:
  SdramBusSignal* follower_ = nullptr;
};

// One bus: references to its signals (a view into SdramBuses).
struct SdramBus {
  SdramBusSignal<bool>& req;
  SdramBusSignal<bool>& we;
  SdramBusSignal<std::uint32_t>& addr;
  SdramBusSignal<std::uint32_t>& wdata;
  SdramBusSignal<std::uint32_t>& burst;
  SdramBusSignal<bool>& ack;
  SdramBusSignal<bool>& rvalid;
  SdramBusSignal<std::uint32_t>& rdata;
};

// The signals of one bus (block testbenches), named prefix + "req", ...; default
// constructed, SystemC names them.
struct SdramBusSignals {
  SdramBusSignals() = default;
  explicit SdramBusSignals(const std::string& prefix)
      : req((prefix + "req").c_str()), we((prefix + "we").c_str()), ack((prefix + "ack").c_str()),
        rvalid((prefix + "rvalid").c_str()), addr((prefix + "addr").c_str()), wdata((prefix + "wdata").c_str()),
        burst((prefix + "burst").c_str()), rdata((prefix + "rdata").c_str()) {}

  operator SdramBus() { return {req, we, addr, wdata, burst, ack, rvalid, rdata}; }

  SdramBusSignal<bool> req, we, ack, rvalid;
  SdramBusSignal<std::uint32_t> addr, wdata, burst, rdata;
};

// The signals of n buses, named prefix + "req" + "_<i>", ... (e.g. "m_req_2").
struct SdramBuses {
  SdramBuses(const char* prefix, int n)
      : req(sdram_bus_detail::join(prefix, "req").c_str(), n),
        we(sdram_bus_detail::join(prefix, "we").c_str(), n),
        ack(sdram_bus_detail::join(prefix, "ack").c_str(), n),
        rvalid(sdram_bus_detail::join(prefix, "rvalid").c_str(), n),
        addr(sdram_bus_detail::join(prefix, "addr").c_str(), n),
        wdata(sdram_bus_detail::join(prefix, "wdata").c_str(), n),
        burst(sdram_bus_detail::join(prefix, "burst").c_str(), n),
        rdata(sdram_bus_detail::join(prefix, "rdata").c_str(), n) {}

  SdramBus operator[](int i) {
    return {req[i], we[i], addr[i], wdata[i], burst[i], ack[i], rvalid[i], rdata[i]};
  }
  int size() const { return static_cast<int>(req.size()); }

  sc_core::sc_vector<SdramBusSignal<bool>> req, we, ack, rvalid;
  sc_core::sc_vector<SdramBusSignal<std::uint32_t>> addr, wdata, burst, rdata;
};

// A master that reads and writes (the board controller's uploader and loader).
struct SdramMasterPorts {
  explicit SdramMasterPorts(const char* prefix)
      : req(sdram_bus_detail::join(prefix, "req_o").c_str()),
        we(sdram_bus_detail::join(prefix, "we_o").c_str()),
        addr(sdram_bus_detail::join(prefix, "addr_o").c_str()),
        wdata(sdram_bus_detail::join(prefix, "wdata_o").c_str()),
        burst(sdram_bus_detail::join(prefix, "burst_o").c_str()),
        ack(sdram_bus_detail::join(prefix, "ack_i").c_str()),
        rvalid(sdram_bus_detail::join(prefix, "rvalid_i").c_str()),
        rdata(sdram_bus_detail::join(prefix, "rdata_i").c_str()) {}

  void bind(const SdramBus& bus) {
    req(bus.req);
    we(bus.we);
    addr(bus.addr);
    wdata(bus.wdata);
    burst(bus.burst);
    ack(bus.ack);
    rvalid(bus.rvalid);
    rdata(bus.rdata);
  }
  // To the same ports of the enclosing module (a block inside a block, e.g. the board
  // controller's memory side inside the board controller).
  void bind(SdramMasterPorts& parent) {
    req(parent.req);
    we(parent.we);
    addr(parent.addr);
    wdata(parent.wdata);
    burst(parent.burst);
    ack(parent.ack);
    rvalid(parent.rvalid);
    rdata(parent.rdata);
  }

  sc_core::sc_out<bool> req, we;
  sc_core::sc_out<std::uint32_t> addr, wdata, burst;
  sc_core::sc_in<bool> ack, rvalid;
  sc_core::sc_in<std::uint32_t> rdata;
};

// A master that only reads (the address generator's current and reference ports): no
// wdata port; the bus's wdata signal stays undriven.
struct SdramReadPorts {
  explicit SdramReadPorts(const char* prefix)
      : req(sdram_bus_detail::join(prefix, "req_o").c_str()),
        we(sdram_bus_detail::join(prefix, "we_o").c_str()),
        addr(sdram_bus_detail::join(prefix, "addr_o").c_str()),
        burst(sdram_bus_detail::join(prefix, "burst_o").c_str()),
        ack(sdram_bus_detail::join(prefix, "ack_i").c_str()),
        rvalid(sdram_bus_detail::join(prefix, "rvalid_i").c_str()),
        rdata(sdram_bus_detail::join(prefix, "rdata_i").c_str()) {}

  void bind(const SdramBus& bus) {
    req(bus.req);
    we(bus.we);
    addr(bus.addr);
    burst(bus.burst);
    ack(bus.ack);
    rvalid(bus.rvalid);
    rdata(bus.rdata);
  }

  sc_core::sc_out<bool> req, we;
  sc_core::sc_out<std::uint32_t> addr, burst;
  sc_core::sc_in<bool> ack, rvalid;
  sc_core::sc_in<std::uint32_t> rdata;
};

// The controller side (Sdram).
struct SdramSlavePorts {
  explicit SdramSlavePorts(const char* prefix)
      : req(sdram_bus_detail::join(prefix, "req_i").c_str()),
        we(sdram_bus_detail::join(prefix, "we_i").c_str()),
        addr(sdram_bus_detail::join(prefix, "addr_i").c_str()),
        wdata(sdram_bus_detail::join(prefix, "wdata_i").c_str()),
        burst(sdram_bus_detail::join(prefix, "burst_i").c_str()),
        ack(sdram_bus_detail::join(prefix, "ack_o").c_str()),
        rdata(sdram_bus_detail::join(prefix, "rdata_o").c_str()),
        rvalid(sdram_bus_detail::join(prefix, "rvalid_o").c_str()) {}

  void bind(const SdramBus& bus) {
    req(bus.req);
    we(bus.we);
    addr(bus.addr);
    wdata(bus.wdata);
    burst(bus.burst);
    ack(bus.ack);
    rdata(bus.rdata);
    rvalid(bus.rvalid);
  }

  sc_core::sc_in<bool> req, we;
  sc_core::sc_in<std::uint32_t> addr, wdata, burst;
  sc_core::sc_out<bool> ack;
  sc_core::sc_out<std::uint32_t> rdata;
  sc_core::sc_out<bool> rvalid;
};

// n write-only masters (the frame grabber's ports to its two memories): no rvalid or
// rdata ports. Vectors per signal, named prefix + "req_o_<i>", ...
struct SdramWritePortVector {
  SdramWritePortVector(const char* prefix, int n)
      : req(sdram_bus_detail::join(prefix, "req_o").c_str(), n),
        we(sdram_bus_detail::join(prefix, "we_o").c_str(), n),
        addr(sdram_bus_detail::join(prefix, "addr_o").c_str(), n),
        wdata(sdram_bus_detail::join(prefix, "wdata_o").c_str(), n),
        burst(sdram_bus_detail::join(prefix, "burst_o").c_str(), n),
        ack(sdram_bus_detail::join(prefix, "ack_i").c_str(), n) {}

  void bind(int i, const SdramBus& bus) {
    req[i](bus.req);
    we[i](bus.we);
    addr[i](bus.addr);
    wdata[i](bus.wdata);
    burst[i](bus.burst);
    ack[i](bus.ack);
  }

  sc_core::sc_vector<sc_core::sc_out<bool>> req, we;
  sc_core::sc_vector<sc_core::sc_out<std::uint32_t>> addr, wdata, burst;
  sc_core::sc_vector<sc_core::sc_in<bool>> ack;
};

// Both sides of the memory switch, n buses each: kSlaveSide = true is the side facing
// the masters (there the switch is the memory), false the side facing the controllers
// (there it is the master). Ports named prefix + "req_i_<i>" (slave side) or "req_o_<i>".
template <bool kSlaveSide>
struct SdramPortVectors {
  template <class T>
  using to_slave = std::conditional_t<kSlaveSide, sc_core::sc_in<T>, sc_core::sc_out<T>>;
  template <class T>
  using to_master = std::conditional_t<kSlaveSide, sc_core::sc_out<T>, sc_core::sc_in<T>>;

  SdramPortVectors(const char* prefix, int n)
      : req(name(prefix, "req", true).c_str(), n),
        we(name(prefix, "we", true).c_str(), n),
        addr(name(prefix, "addr", true).c_str(), n),
        wdata(name(prefix, "wdata", true).c_str(), n),
        burst(name(prefix, "burst", true).c_str(), n),
        ack(name(prefix, "ack", false).c_str(), n),
        rvalid(name(prefix, "rvalid", false).c_str(), n),
        rdata(name(prefix, "rdata", false).c_str(), n) {}

  // Binds port i to buses[i], for every i.
  void bind(SdramBuses& buses) {
    req(buses.req);
    we(buses.we);
    addr(buses.addr);
    wdata(buses.wdata);
    burst(buses.burst);
    ack(buses.ack);
    rvalid(buses.rvalid);
    rdata(buses.rdata);
  }
  int size() const { return static_cast<int>(req.size()); }

  sc_core::sc_vector<to_slave<bool>> req, we;
  sc_core::sc_vector<to_slave<std::uint32_t>> addr, wdata, burst;
  sc_core::sc_vector<to_master<bool>> ack, rvalid;
  sc_core::sc_vector<to_master<std::uint32_t>> rdata;

 private:
  // Master-to-controller signals are inputs on the slave side.
  static std::string name(const char* prefix, const char* signal, bool master_to_slave) {
    return sdram_bus_detail::join(prefix, signal) + (master_to_slave == kSlaveSide ? "_i" : "_o");
  }
};
using SdramSlavePortVector = SdramPortVectors<true>;
using SdramMasterPortVector = SdramPortVectors<false>;

}  // namespace uwme::rtl
