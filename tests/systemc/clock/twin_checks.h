// Checks shared by the gated-clock twin tests: an SDRAM on a GatedClock against its twin
// on a free-running sc_clock, counter by counter and word by word.
#pragma once

#include <cstdint>

#include <gtest/gtest.h>

#include "systemc_modules/frame_buffer/sdram.h"
#include "tests/systemc/clock/clock_report.h"

namespace uwme::test {

// Every counter and every memory word of an SDRAM equal to its twin's.
inline void expect_same_sdram(const uwme::rtl::Sdram& g, const uwme::rtl::Sdram& f) {
  SCOPED_TRACE(g.name());
  EXPECT_EQ(g.requests(), f.requests());
  EXPECT_EQ(g.write_words(), f.write_words());
  EXPECT_EQ(g.read_words(), f.read_words());
  EXPECT_EQ(g.row_hits(), f.row_hits());
  EXPECT_EQ(g.row_misses(), f.row_misses());
  EXPECT_EQ(g.row_empties(), f.row_empties());
  EXPECT_EQ(g.refreshes(), f.refreshes());
  EXPECT_EQ(g.refresh_collisions(), f.refresh_collisions());
  EXPECT_EQ(g.stall_cycles(), f.stall_cycles());
  EXPECT_EQ(g.cycle(), f.cycle());
  EXPECT_EQ(g.next_refresh_cycle(), f.next_refresh_cycle());
  EXPECT_EQ(g.activations(), f.activations());
  ASSERT_EQ(g.words(), f.words());
  std::uint32_t differing = 0;
  for (std::uint32_t a = 0; a < g.words(); ++a) differing += g.peek(a) != f.peek(a) ? 1u : 0u;
  EXPECT_EQ(differing, 0u) << "memory words";
}

}  // namespace uwme::test
