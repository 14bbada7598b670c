// Test-side master of the SDRAM controller interface (systemc_modules/frame_buffer/
// sdram.h): plays a script of requests, each not seen by the controller before a given
// edge, and logs when each was first requested, transferred and answered. Edge
// indices count rising edges from 0, as the controller's cycle() does.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <systemc>

#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/frame_buffer/sdram_bus.h"

namespace uwme::rtl::test {

struct SdramOp {
  bool write = false;
  std::uint32_t addr = 0;
  std::uint32_t len = 1;
  std::vector<std::uint32_t> data;  // write data (len words)
  std::uint64_t not_before = 0;     // first edge at which req_i may be seen
  // Log.
  std::uint64_t req_edge = 0, accept_edge = 0, last_accept_edge = 0;
  std::vector<std::uint64_t> data_edges;
  std::vector<std::uint32_t> rdata;
};

class SdramMaster : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  SdramMasterPorts bus{""};  // req_o .. rdata_i (systemc_modules/frame_buffer/sdram_bus.h)

  std::vector<SdramOp> ops;
  std::uint64_t edges = 0;
  int unexpected_rvalid = 0;

  UWME_SC_HAS_PROCESS(SdramMaster);
  explicit SdramMaster(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
    SC_METHOD(on_edge);
    sensitive << clk_i.pos();
    dont_initialize();
  }

  bool finished() const { return current_ >= ops.size() && pending_reads_.empty(); }

 private:
  void on_edge() {
    const std::uint64_t e = edges++;
    if (bus.rvalid.read()) {
      if (pending_reads_.empty()) {
        ++unexpected_rvalid;
      } else {
        SdramOp& op = ops[pending_reads_.front()];
        op.data_edges.push_back(e);
        op.rdata.push_back(bus.rdata.read());
        if (op.rdata.size() == op.len) pending_reads_.pop_front();
      }
    }
    if (driving_ && bus.ack.read()) {  // transfer at this edge
      SdramOp& op = ops[current_];
      if (word_ == 0) op.accept_edge = e;
      op.last_accept_edge = e;
      ++word_;
      if (op.write && word_ < op.len) {
        bus.wdata.write(op.data[word_]);
      } else {
        if (!op.write) pending_reads_.push_back(current_);
        ++current_;
        driving_ = false;
      }
    }
    if (!driving_ && current_ < ops.size() && e + 1 >= ops[current_].not_before) {
      SdramOp& op = ops[current_];
      driving_ = true;
      word_ = 0;
      op.req_edge = e + 1;
      bus.we.write(op.write);
      bus.addr.write(op.addr);
      bus.burst.write(op.len);
      bus.wdata.write(op.write ? op.data[0] : 0u);
    }
    bus.req.write(driving_);
  }
  std::size_t current_ = 0;
  std::uint32_t word_ = 0;
  bool driving_ = false;
  std::deque<std::size_t> pending_reads_;
};

// Controller, master, signals and clock.
template <class Sdram, class Params>
struct SdramRig {
  static std::string n(const std::string& prefix, const char* what) { return prefix + "_" + what; }
  sc_core::sc_clock clk;  // 133.33 MHz
  SdramBusSignals bus;
  Sdram mem;
  SdramMaster master;
  explicit SdramRig(const Params& p, const std::string& prefix = "sdram")
      : clk(n(prefix, "clk").c_str(), sc_core::sc_time(7.5, sc_core::SC_NS)),
        bus(prefix + "_"),
        mem(prefix.c_str(), p), master(n(prefix, "master").c_str()) {
    mem.clk_i(clk);
    mem.bus.bind(bus);
    master.clk_i(clk);
    master.bus.bind(bus);
  }
};

}  // namespace uwme::rtl::test
