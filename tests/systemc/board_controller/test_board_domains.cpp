// The RTL board controller by clock domain (board_controller.h): the wrapper holds no
// process of its own; each of its four modules runs one process, with exactly one input
// bound to a clock, the clock of its domain (docs/architecture.md "Clock domains and
// crossings"); and every signal of the wrapper is a crossing: written by one side,
// read by another. The sides' own names say which domain each is in; the clocks come
// from the elaborated chip, not from this test.
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "systemc_modules/clock/gated_clock.h"
#include "testbench/chip_testbench.h"

namespace {

std::vector<sc_core::sc_object*> children_of_kind(const sc_core::sc_object& parent, const std::string& kind) {
  std::vector<sc_core::sc_object*> out;
  for (sc_core::sc_object* c : parent.get_child_objects())
    if (std::string(c->kind()) == kind) out.push_back(c);
  return out;
}

// The sc_in<bool> ports of a module that are bound to a clock (GatedClock or sc_clock).
std::vector<const sc_core::sc_in<bool>*> clock_inputs(const sc_core::sc_object& module) {
  std::vector<const sc_core::sc_in<bool>*> out;
  for (sc_core::sc_object* c : module.get_child_objects())
    if (const auto* in = dynamic_cast<const sc_core::sc_in<bool>*>(c))
      if (uwme::rtl::clock_period(*in) != sc_core::SC_ZERO_TIME) out.push_back(in);
  return out;
}

TEST(BoardDomains, OneModulePerClockDomainAndEveryCrossingASignalOfTheWrapper) {
  uwme::tb::ChipTestbenchConfig cfg;
  uwme::tb::ChipTestbench bench(
      "tb", cfg, [](cv::Mat&) { return false; },
      [](const uwme::tb::ChipFrame&) { return uwme::tb::HostReply{}; });
  sc_core::sc_start(sc_core::SC_ZERO_TIME);  // elaboration complete: ports bound
  const uwme::rtl::BoardController& board = bench.accelerator.board;

  EXPECT_TRUE(children_of_kind(board, "sc_method_process").empty()) << "the wrapper has a process of its own";
  EXPECT_TRUE(children_of_kind(board, "sc_thread_process").empty()) << "the wrapper has a process of its own";

  // Each side: one process, one clock; the four clocks are the chip's four domains.
  const std::map<std::string, const sc_core::sc_signal<bool>*> domain_clock = {
      {"pixel_side", bench.pixel_clock.get()},
      {"memory_side", bench.memory_clock.get()},
      {"matcher_side", bench.compute_clock.get()},
      {"pci_side", bench.pci_clock.get()}};
  const std::vector<sc_core::sc_object*> sides = children_of_kind(board, "sc_module");
  ASSERT_EQ(sides.size(), 4u);
  std::map<const sc_core::sc_interface*, std::string> side_of_writer;
  for (sc_core::sc_object* side : sides) {
    const std::string name = side->basename();
    SCOPED_TRACE(name);
    ASSERT_EQ(domain_clock.count(name), 1u) << "not a domain of the board: " << name;
    EXPECT_EQ(children_of_kind(*side, "sc_method_process").size() + children_of_kind(*side, "sc_thread_process").size(),
              1u);
    const auto clocks = clock_inputs(*side);
    ASSERT_EQ(clocks.size(), 1u) << "a side sees one clock";
    EXPECT_EQ(clocks[0]->get_interface(), static_cast<const sc_core::sc_signal_in_if<bool>*>(domain_clock.at(name)))
        << clocks[0]->name() << " is not the " << name << "'s domain clock";
  }

  // Every signal of the wrapper: exactly one side writes it, another side reads it.
  const std::vector<sc_core::sc_object*> signals = children_of_kind(board, "sc_signal");
  ASSERT_GE(signals.size(), 13u);  // the toggles, Gray counts and quasi-static registers
  for (sc_core::sc_object* sig : signals) {
    SCOPED_TRACE(sig->name());
    const auto* channel = dynamic_cast<const sc_core::sc_interface*>(sig);
    ASSERT_NE(channel, nullptr);
    std::set<std::string> writers, readers;
    for (sc_core::sc_object* side : sides)
      for (sc_core::sc_object* obj : side->get_child_objects()) {
        auto* port = dynamic_cast<sc_core::sc_port_base*>(obj);
        if (port == nullptr || port->get_interface() != channel) continue;
        (std::string(port->kind()) == "sc_in" ? readers : writers).insert(side->basename());
      }
    ASSERT_EQ(writers.size(), 1u) << "written by " << writers.size() << " sides";
    ASSERT_FALSE(readers.empty()) << "read by no side";
    for (const std::string& r : readers) EXPECT_NE(r, *writers.begin()) << "read in the domain that writes it";
  }
}

}  // namespace
