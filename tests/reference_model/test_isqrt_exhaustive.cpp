// li_sqrt (and isqrt_floor) over EVERY 32-bit radicand, in 16 shards of 2^28 so that
// ctest runs them in parallel (one ctest entry per shard).
//
// The expected root is tracked incrementally, independently of the code under test:
// q starts at the root of the shard's first radicand (found by brute force from a
// floating-point guess) and steps up exactly when x reaches (q+1)², so every x is
// checked against q² ≤ x < (q+1)².
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "reference_model/isqrt.h"

namespace {

constexpr int kShards = 16;
constexpr std::uint64_t kPerShard = (std::uint64_t{1} << 32) / kShards;

std::uint64_t root_by_search(std::uint64_t x) {
  std::uint64_t q = static_cast<std::uint64_t>(std::sqrt(static_cast<double>(x)));
  while (q * q > x) --q;
  while ((q + 1) * (q + 1) <= x) ++q;
  return q;
}

class IsqrtExhaustive : public ::testing::TestWithParam<int> {};

TEST_P(IsqrtExhaustive, AllRadicandsOfShard) {
  const int shard = GetParam();
  const std::uint64_t begin = kPerShard * shard, end = begin + kPerShard;
  std::uint64_t q = root_by_search(begin);
  std::uint64_t next_square = (q + 1) * (q + 1);
  std::uint64_t bad_li = 0, bad_fast = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t x = begin; x < end; ++x) {
    if (x == next_square) {
      ++q;
      next_square = (q + 1) * (q + 1);
    }
    const std::uint32_t li = uwme::li_sqrt(x);
    const std::uint32_t fast = uwme::isqrt_floor(x);
    if (li != q && ++bad_li <= 5) ADD_FAILURE() << "li_sqrt(" << x << ") = " << li << ", want " << q;
    if (fast != q && ++bad_fast <= 5) ADD_FAILURE() << "isqrt_floor(" << x << ") = " << fast << ", want " << q;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(bad_li, 0u);
  EXPECT_EQ(bad_fast, 0u);
  RecordProperty("seconds", std::to_string(s));
  std::printf("shard %d: [%llu, %llu) checked in %.2f s\n", shard, static_cast<unsigned long long>(begin),
              static_cast<unsigned long long>(end), s);
}

INSTANTIATE_TEST_SUITE_P(Shards, IsqrtExhaustive, ::testing::Range(0, kShards));

}  // namespace
