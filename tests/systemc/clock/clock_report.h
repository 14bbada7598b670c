// The gated-clock tests' report line: how many edges a GatedClock produced.
#pragma once

#include <cstdio>

#include "systemc_modules/clock/gated_clock.h"

namespace uwme::test {

// "name: N posedges of M free-running (x %), R restarts"
inline void print_posedges(const uwme::rtl::GatedClock& c) {
  const auto n = static_cast<unsigned long long>(c.posedges());
  const auto m = static_cast<unsigned long long>(c.free_running_posedges());
  std::printf("  gated clock %-28s %10llu posedges of %10llu free-running (%6.2f %%), %llu restarts\n", c.name(), n, m,
              m == 0 ? 0.0 : 100.0 * static_cast<double>(n) / static_cast<double>(m),
              static_cast<unsigned long long>(c.restarts()));
}

}  // namespace uwme::test
