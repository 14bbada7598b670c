// Unit test of the pipelined square-root unit (Li's non-restoring algorithm, one result
// bit per stage, 32 stages for a 64-bit radicand): every root equals floor(sqrt(D)) on
// edge cases and 10^5 random radicands, checked exactly with 128-bit squares, and every
// result leaves the unit exactly 32 clocks after its radicand was sampled.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "systemc_modules/matcher/li_sqrt_unit.h"
#include "systemc_modules/matcher/ppe.h"

namespace {

__extension__ typedef unsigned __int128 u128;

bool is_floor_sqrt(std::uint64_t d, std::uint64_t q) {
  return static_cast<u128>(q) * q <= d && static_cast<u128>(q + 1) * (q + 1) > d;
}

std::vector<std::uint64_t> radicands() {
  std::vector<std::uint64_t> v = {0, 1, 2, 3, 4, 5, 8, 9, 15, 16, 17, 24, 25, 26, 99, 100, 101};
  for (int b = 1; b < 64; ++b) {
    const std::uint64_t p = std::uint64_t{1} << b;
    v.insert(v.end(), {p - 1, p, p + 1});
  }
  for (std::uint64_t q : {std::uint64_t{2}, std::uint64_t{3}, std::uint64_t{65535}, std::uint64_t{65536},
                          std::uint64_t{0x7FFFFFFF}, std::uint64_t{0x80000000}, std::uint64_t{0xFFFFFFFE},
                          std::uint64_t{0xFFFFFFFF}}) {
    const std::uint64_t s = q * q;
    v.insert(v.end(), {s - 1, s, s + 1});
  }
  v.push_back(~std::uint64_t{0});
  v.push_back(~std::uint64_t{0} - 1);
  std::mt19937_64 rng(20260613);
  for (int i = 0; i < 100000; ++i) {
    const int bits = 1 + static_cast<int>(rng() % 64);  // all magnitudes
    const std::uint64_t x = rng();
    v.push_back(bits == 64 ? x : (x & ((std::uint64_t{1} << bits) - 1)));
    if (i % 4 == 0) {  // perfect squares and their neighbours
      const std::uint64_t q = rng() >> 32;
      v.push_back(q * q - (q > 0 ? 1 : 0));
    }
  }
  return v;
}

class SqrtBench : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  sc_core::sc_out<bool> valid_o{"valid_o"};
  sc_core::sc_out<std::uint64_t> radicand_o{"radicand_o"};
  sc_core::sc_in<bool> out_valid_i{"out_valid_i"};
  sc_core::sc_in<std::uint32_t> root_i{"root_i"};

  std::vector<std::uint64_t> inputs;
  std::size_t next = 0;
  std::int64_t edge = 0;
  std::deque<std::pair<std::uint64_t, std::int64_t>> pending;  // radicand, edge it is sampled
  std::int64_t checked = 0, wrong = 0, bad_latency = 0, first_latency = -1;

  UWME_SC_HAS_PROCESS(SqrtBench);
  explicit SqrtBench(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
    SC_METHOD(on_clock);
    sensitive << clk_i.pos();
    dont_initialize();
  }

 private:
  void on_clock() {
    ++edge;
    if (out_valid_i.read()) {
      if (pending.empty()) {
        ++wrong;
      } else {
        const auto [d, e] = pending.front();
        pending.pop_front();
        const std::int64_t latency = edge - e;
        if (first_latency < 0) first_latency = latency;
        if (latency != 32) ++bad_latency;
        if (!is_floor_sqrt(d, root_i.read())) {
          if (wrong < 5) ADD_FAILURE() << "sqrt(" << d << ") gave " << root_i.read();
          ++wrong;
        }
        ++checked;
      }
    }
    // Driver: one isolated radicand first (latency in an empty pipe), then a bubble
    // every 17 inputs, otherwise one per clock.
    const bool gap = (next == 1 && edge < 40) || (edge % 17 == 0);
    if (next < inputs.size() && !gap) {
      valid_o.write(true);
      radicand_o.write(inputs[next]);
      pending.emplace_back(inputs[next], edge + 1);  // sampled at the next edge
      ++next;
    } else {
      valid_o.write(false);
    }
  }
};

TEST(MatcherSqrtUnit, FloorSqrtIn32ResultBitCycles) {
  const sc_core::sc_time period(10, sc_core::SC_NS);
  sc_core::sc_clock clk("clk", period);
  sc_core::sc_signal<bool> valid("valid"), out_valid("out_valid");
  sc_core::sc_signal<std::uint64_t> radicand("radicand");
  sc_core::sc_signal<std::uint32_t> root("root");
  uwme::rtl::LiSqrtUnit unit("sqrt", uwme::rtl::LiSqrtParams{32});
  SqrtBench bench("bench");
  unit.clk_i(clk);
  unit.in_valid_i(valid);
  unit.radicand_i(radicand);
  unit.out_valid_o(out_valid);
  unit.root_o(root);
  bench.clk_i(clk);
  bench.valid_o(valid);
  bench.radicand_o(radicand);
  bench.out_valid_i(out_valid);
  bench.root_i(root);
  bench.inputs = radicands();
  const std::size_t total = bench.inputs.size();
  EXPECT_EQ(unit.latency_cycles(), 32);

  const auto t0 = std::chrono::steady_clock::now();
  sc_core::sc_start(period * static_cast<double>(total + total / 16 + 200));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  EXPECT_EQ(bench.checked, static_cast<std::int64_t>(total));
  EXPECT_EQ(bench.wrong, 0);
  EXPECT_EQ(bench.bad_latency, 0);
  EXPECT_EQ(bench.first_latency, 32) << "clocks from the edge sampling the radicand to the edge sampling the root";
  std::printf("[ sqrt     ] %zu radicands, latency %lld cycles (32 result-bit stages, no other register), "
              "%.0f cycles/s\n",
              total, static_cast<long long>(bench.first_latency), static_cast<double>(bench.edge) / wall);
}

// The PPE's DIV stage against the divider it stands for: the restoring array, one
// quotient bit per row from the dividend's top bit down (B + 20 rows, B = 32 here), the
// remainder dropped.
std::uint32_t restoring_divide(std::uint64_t a, std::uint32_t d) {
  const u128 dividend = static_cast<u128>(a) << 20;
  u128 rem = 0, q = 0;
  for (int i = 32 + 20 - 1; i >= 0; --i) {
    rem = (rem << 1) | ((dividend >> i) & 1u);
    if (rem >= d) {
      rem -= d;
      q |= u128{1} << i;
    }
  }
  return static_cast<std::uint32_t>(q);
}

TEST(PpeDivide, EqualsTheRestoringArrayDivider) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> cases = {{0, 1}, {1, 1}, {0, 0xFFFFFFFFu}, {0xFFFFFFFFu, 0xFFFFFFFFu},
                                                                {1, 0xFFFFFFFFu}, {0xFFFFFFFEu, 0xFFFFFFFFu}, {2, 3}};
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200000; ++i) {
    const int bits = 1 + static_cast<int>(rng() % 32);
    const auto d = static_cast<std::uint32_t>(std::max<std::uint64_t>(1, rng() >> (64 - bits)));
    cases.emplace_back(rng() % (std::uint64_t{d} + 1), d);  // |num| ≤ Q (Cauchy–Schwarz)
  }
  for (const auto& [a, d] : cases) ASSERT_EQ(uwme::rtl::ppe_divide(a, d), restoring_divide(a, d)) << a << " / " << d;
}

}  // namespace
