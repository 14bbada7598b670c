#pragma once
// `uwme-sim run --model rtl`: the whole board in one SystemC simulation (testbench/
// chip_testbench.h), the host software of app/session.h on the other side of the PCI.
namespace uwme::app {

// Adds "rtl" to the models run_command knows (called once by main before parsing).
void register_rtl_model();

}  // namespace uwme::app
