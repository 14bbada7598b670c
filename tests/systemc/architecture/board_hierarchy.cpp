// Prints the module hierarchy of one view of the board, as docs/architecture.dot must
// show it (tests/systemc/architecture/check_architecture_dot.sh compares the two):
// elaborates the whole-chip testbench of that view (testbench/chip_testbench.h or
// chip_testbench_lt.h, the default configuration, no frames) and lists every module,
// process and TLM socket in the testbench (camera, board, host), one per line, as
//   <kind> <name>
// (the RTL board with its optional texture unit, partition.texture = board),
// e.g. "sc_module accelerator.corner_detector", "sc_method_process accelerator.board.on_pixel",
// names relative to the testbench (without the watchdog messages' leading "tb."),
// parents before their children; the first line is "board <name>", the board's name
// ("accelerator"). Signals, ports and clocks are left out: they are wiring, not blocks.
//
// Usage: board_hierarchy rtl|tlm
// SystemC elaborates once per process: one view per run.
#include <iostream>
#include <string>
#include <vector>

#include <systemc>

#include "testbench/chip_testbench.h"
#include "testbench/chip_testbench_lt.h"

namespace {

bool listed(const sc_core::sc_object& o) {
  const std::string kind = o.kind();
  return kind == "sc_module" || kind.find("process") != std::string::npos ||
         kind.find("socket") != std::string::npos;
}

void print_tree(const sc_core::sc_object& o, const std::string& prefix) {
  std::string name = o.name();
  if (name.compare(0, prefix.size(), prefix) == 0) name.erase(0, prefix.size());
  std::cout << o.kind() << ' ' << name << '\n';
  for (const sc_core::sc_object* child : o.get_child_objects()) {
    if (listed(*child)) print_tree(*child, prefix);
  }
}

int usage() {
  std::cerr << "usage: board_hierarchy rtl|tlm\n";
  return 2;
}

}  // namespace

int sc_main(int argc, char* argv[]) {
  if (argc != 2) return usage();
  const std::string view = argv[1];
  if (view != "rtl" && view != "tlm") return usage();

  // The default board (docs/config.md's defaults); the RTL one with every optional block
  // (the texture unit, partition.texture = board), so that the picture draws it.
  uwme::tb::ChipTestbenchConfig config;
  config.accelerator.texture_on_board = true;
  auto no_frames = [](cv::Mat&) { return false; };
  auto no_reply = [](const uwme::tb::ChipFrame&) { return uwme::tb::HostReply{}; };
  std::unique_ptr<sc_core::sc_module> bench;
  const sc_core::sc_module* board = nullptr;
  if (view == "rtl") {
    auto b = std::make_unique<uwme::tb::ChipTestbench>("tb", config, no_frames, no_reply);
    board = &b->accelerator;
    bench = std::move(b);
  } else {
    auto b = std::make_unique<uwme::tb::ChipTestbenchLt>("tb", config, sc_core::sc_time(10, sc_core::SC_US),
                                                         no_frames, no_reply);
    board = &b->accelerator;
    bench = std::move(b);
  }
  // Elaboration to its end (before_end_of_elaboration may still add objects), without
  // starting the simulation: sc_simcontext::elaborate() is what sc_start() calls first.
  sc_core::sc_get_curr_simcontext()->elaborate();
  const std::string prefix = std::string(bench->name()) + ".";
  std::cout << "board " << std::string(board->name()).substr(prefix.size()) << '\n';
  for (const sc_core::sc_object* child : bench->get_child_objects()) {  // the modules: not the clocks' processes
    if (std::string(child->kind()) == "sc_module") print_tree(*child, prefix);
  }
  return 0;
}
