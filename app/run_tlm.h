#pragma once
// `uwme-sim run --model tlm`: the board's loosely-timed TLM-2.0 view (systemc_modules/
// accelerator/accelerator_lt.h) in the same testbench as the RTL's (testbench/
// chip_testbench_lt.h), with the host software of app/session.h on the other side of
// the PCI.
namespace uwme::app {

// Adds "tlm" to the models run_command knows (called once by main before parsing).
void register_tlm_model();

}  // namespace uwme::app
