#pragma once
// One PciDma wired to a test's device side, shared by the PCI tests. `Driver` is the
// test's sc_module, derived from PciDriverPorts (the mirror of the DMA's control and
// stream ports, and a clk_i); both are clocked by `clk`.
#include <cstdint>
#include <string>

#include <systemc>

#include "systemc_modules/pci/pci_dma.h"

namespace uwme::test {

// The device side's mirror of PciDma's ports, the base of every test's Driver.
class PciDriverPorts : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  sc_core::sc_out<bool> start_o{"start_o"}, dir_o{"dir_o"};
  sc_core::sc_out<std::uint32_t> host_addr_o{"host_addr_o"}, len_o{"len_o"};
  sc_core::sc_in<bool> busy_i{"busy_i"}, done_i{"done_i"};
  sc_core::sc_in<std::uint32_t> down_data_i{"down_data_i"};
  sc_core::sc_in<bool> down_valid_i{"down_valid_i"};
  sc_core::sc_out<bool> down_ready_o{"down_ready_o"};
  sc_core::sc_out<std::uint32_t> up_data_o{"up_data_o"};
  sc_core::sc_out<bool> up_valid_o{"up_valid_o"};
  sc_core::sc_in<bool> up_ready_i{"up_ready_i"};

 protected:
  explicit PciDriverPorts(const sc_core::sc_module_name& n) : sc_core::sc_module(n) {}
};

template <class Driver>
struct PciRig {
  sc_core::sc_signal<bool> start, dir, busy, done, down_valid, down_ready, up_valid, up_ready;
  sc_core::sc_signal<std::uint32_t> host_addr, len, down_data, up_data;
  uwme::rtl::PciDma dma;
  Driver drv;

  PciRig(const std::string& n, sc_core::sc_signal_in_if<bool>& clk, const uwme::rtl::PciParams& p)
      : dma((n + "_dma").c_str(), p), drv((n + "_drv").c_str()) {
    dma.clk_i(clk);
    drv.clk_i(clk);
    dma.start_i(start);
    drv.start_o(start);
    dma.dir_i(dir);
    drv.dir_o(dir);
    dma.host_addr_i(host_addr);
    drv.host_addr_o(host_addr);
    dma.len_i(len);
    drv.len_o(len);
    dma.busy_o(busy);
    drv.busy_i(busy);
    dma.done_o(done);
    drv.done_i(done);
    dma.down_data_o(down_data);
    drv.down_data_i(down_data);
    dma.down_valid_o(down_valid);
    drv.down_valid_i(down_valid);
    dma.down_ready_i(down_ready);
    drv.down_ready_o(down_ready);
    dma.up_data_i(up_data);
    drv.up_data_o(up_data);
    dma.up_valid_i(up_valid);
    drv.up_valid_o(up_valid);
    dma.up_ready_o(up_ready);
    drv.up_ready_i(up_ready);
  }
};

}  // namespace uwme::test
