// Square roots of the PPE (thesis 6.2.5): Li's non-restoring root and the fast path,
// against the definition floor(sqrt(x)): q² ≤ x < (q+1)², checked in 128 bits.
#include "reference_model/isqrt.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

namespace {

using namespace uwme;
__extension__ typedef unsigned __int128 u128;

bool is_floor_sqrt(std::uint64_t x, std::uint64_t q) {
  const u128 q2 = static_cast<u128>(q) * q, q1 = static_cast<u128>(q + 1) * (q + 1);
  return q2 <= x && static_cast<u128>(x) < q1;
}

std::vector<std::uint64_t> edge_cases() {
  std::vector<std::uint64_t> v = {0, 1, 2, 3, 4, 5, 8, 9, 10, 15, 16, 17, 255, 256, 65535, 65536,
                                  0xFFFFFFFFull, 0x100000000ull, 0x100000001ull,
                                  0x7FFFFFFFFFFFFFFFull, 0x8000000000000000ull,
                                  0xFFFFFFFFFFFFFFFEull, 0xFFFFFFFFFFFFFFFFull};
  // k² − 1, k², k² + 1 around 2^32 (k near 2^16) and near 2^64 − 1 (k near 2^32 − 1).
  for (std::uint64_t k : {65534ull, 65535ull, 65536ull, 65537ull, 4294967293ull, 4294967294ull, 4294967295ull}) {
    const std::uint64_t k2 = k * k;  // k ≤ 2^32 − 1: fits
    v.push_back(k2 - 1);
    v.push_back(k2);
    if (k2 != 0xFFFFFFFFFFFFFFFFull) v.push_back(k2 + 1);
  }
  // Every power of two and its neighbours, and squares of powers of two.
  for (int b = 0; b < 64; ++b) {
    const std::uint64_t p = std::uint64_t{1} << b;
    v.push_back(p);
    v.push_back(p - 1);
    v.push_back(p + 1);
  }
  for (int b = 0; b < 32; ++b) {
    const std::uint64_t k = std::uint64_t{1} << b, k2 = k * k;
    v.push_back(k2 - 1);
    v.push_back(k2 + 2 * k);      // (k+1)² − 1
    v.push_back(k2 + 2 * k + 1);  // (k+1)²
  }
  return v;
}

TEST(Isqrt, EdgeCasesBothRoots) {
  for (std::uint64_t x : edge_cases()) {
    const std::uint32_t q = li_sqrt(x);
    EXPECT_TRUE(is_floor_sqrt(x, q)) << "li_sqrt(" << x << ") = " << q;
    const std::uint32_t f = isqrt_floor(x);
    EXPECT_TRUE(is_floor_sqrt(x, f)) << "isqrt_floor(" << x << ") = " << f;
    EXPECT_EQ(q, f) << x;
  }
  EXPECT_EQ(li_sqrt(0), 0u);
  EXPECT_EQ(li_sqrt(1), 1u);
  EXPECT_EQ(li_sqrt(3), 1u);
  EXPECT_EQ(li_sqrt(4), 2u);
  EXPECT_EQ(li_sqrt(0xFFFFFFFFFFFFFFFFull), 0xFFFFFFFFu);
  EXPECT_EQ(isqrt_floor(0xFFFFFFFFFFFFFFFFull), 0xFFFFFFFFu);
  EXPECT_EQ(li_sqrt(0xFFFFFFFE00000001ull), 0xFFFFFFFFu);  // (2^32 − 1)²
  EXPECT_EQ(li_sqrt(0xFFFFFFFE00000000ull), 0xFFFFFFFEu);  // (2^32 − 1)² − 1
}

TEST(Isqrt, MillionRandom64BitRadicands) {
  std::mt19937_64 rng(0x5eed);
  int bad_li = 0, bad_fast = 0, differ = 0;
  for (int i = 0; i < 1000000; ++i) {
    std::uint64_t x = rng();
    // Spread over all magnitudes, not only the top bits.
    if (i % 4 == 1) x >>= (rng() % 64);
    if (i % 4 == 2) {  // near a square
      const std::uint64_t k = rng() >> 32;
      x = k * k + (rng() % 3) - 1;
    }
    const std::uint32_t q = li_sqrt(x), f = isqrt_floor(x);
    if (!is_floor_sqrt(x, q) && ++bad_li < 5) ADD_FAILURE() << "li_sqrt(" << x << ") = " << q;
    if (!is_floor_sqrt(x, f) && ++bad_fast < 5) ADD_FAILURE() << "isqrt_floor(" << x << ") = " << f;
    differ += q != f;
  }
  EXPECT_EQ(bad_li, 0);
  EXPECT_EQ(bad_fast, 0);
  EXPECT_EQ(differ, 0);
}

// Run the stepping API to the end, counting steps and checking the state as it goes.
std::uint32_t step_through(std::uint64_t x, int* steps) {
  LiSqrtState s = li_sqrt_begin(x);
  EXPECT_EQ(s.radicand, x);
  EXPECT_EQ(s.k, 31);
  EXPECT_EQ(s.root, 0u);       // Q31.. = 0 (step 1 of Li's algorithm)
  EXPECT_EQ(s.remainder, 0);   // R32 = 0
  *steps = 0;
  while (!li_sqrt_done(s) && *steps < 100) {
    const int k = s.k;
    li_sqrt_step(s);
    ++*steps;
    EXPECT_EQ(s.k, k - 1);
    // The remainder is signed and needs 34 bits (header): −2^33 ≤ r < 2^33.
    EXPECT_GE(s.remainder, -(std::int64_t{1} << 33));
    EXPECT_LT(s.remainder, std::int64_t{1} << 33);
    // Li's q_k = q_{k+1} followed by the new bit: after producing bit k, the partial
    // root is floor(sqrt(x >> 2k)), the root of the radicand's top 64 − 2k bits.
    EXPECT_TRUE(is_floor_sqrt(x >> (2 * k), s.root)) << "x=" << x << " after bit " << k << " root " << s.root;
  }
  return s.root;
}

TEST(Isqrt, SteppingApiTakes32StepsAndAgrees) {
  std::vector<std::uint64_t> xs = edge_cases();
  std::mt19937_64 rng(77);
  for (int i = 0; i < 20000; ++i) xs.push_back(i % 2 ? rng() : rng() >> (rng() % 64));
  for (std::uint64_t x : xs) {
    int steps = 0;
    const std::uint32_t q = step_through(x, &steps);
    ASSERT_EQ(steps, 32) << x;
    ASSERT_EQ(q, li_sqrt(x)) << x;
    ASSERT_TRUE(is_floor_sqrt(x, q)) << x;
    if (HasFailure()) break;
  }
}

}  // namespace
