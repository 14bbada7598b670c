// SDRAM frame buffer with images and random traffic (systemc_modules/frame_buffer/
// sdram.h). Two channels side by side:
//  - "fb": a 420x288 image loaded by the backdoor (eq. 6.11 layout) read line by line
//    through the port in bursts of 8 words (= the image), a second image written
//    through the port and read back by the backdoor (= the image); the raster read
//    streams at >= 0.95 words per clock including refreshes.
//  - "rnd": 3000 random reads/writes (bursts 1..8 over 2 rows of each bank, refresh
//    off) against a plain C++ model of memory contents and open rows: every read
//    word, and the hit / miss / empty counters, as the model predicts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "systemc_modules/frame_buffer/sdram.h"
#include "tests/systemc/frame_buffer/sdram_master.h"

namespace {

using uwme::rtl::Sdram;
using uwme::rtl::SdramParams;
using uwme::rtl::test::SdramOp;
using Rig = uwme::rtl::test::SdramRig<Sdram, SdramParams>;

constexpr int kW = 420, kH = 288;

std::uint32_t pack(const std::uint8_t* p) {
  return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

TEST(SdramImages, BackdoorPortRoundTripsAndRandomTrafficAgainstAModel) {
  cv::Mat a(kH, kW, CV_8UC1), b(kH, kW, CV_8UC1);
  cv::RNG(1).fill(a, cv::RNG::UNIFORM, 0, 256);
  cv::RNG(2).fill(b, cv::RNG::UNIFORM, 0, 256);
  const std::uint32_t base_a = 0, base_b = 0x100000;  // pixel bases (word aligned)

  Rig fb(SdramParams{}, "fb");
  fb.mem.load_image(base_a, a);
  auto& ops = fb.master.ops;
  const std::size_t first_read = ops.size();
  for (int y = 0; y < kH; ++y) {  // read image a, bursts of 8 words
    const std::uint32_t row_word = uwme::rtl::pixel_address(base_a, 0, y, kW) / 4;
    for (int wd = 0; wd < kW / 4; wd += 8) {
      SdramOp op;
      op.addr = row_word + wd;
      op.len = std::min(8, kW / 4 - wd);
      ops.push_back(op);
    }
  }
  const std::size_t reads = ops.size() - first_read;
  for (int y = 0; y < kH; ++y) {  // write image b
    const std::uint32_t row_word = uwme::rtl::pixel_address(base_b, 0, y, kW) / 4;
    for (int wd = 0; wd < kW / 4; wd += 8) {
      SdramOp op;
      op.write = true;
      op.addr = row_word + wd;
      op.len = std::min(8, kW / 4 - wd);
      for (std::uint32_t i = 0; i < op.len; ++i) op.data.push_back(pack(b.ptr<std::uint8_t>(y) + 4 * (wd + i)));
      ops.push_back(op);
    }
  }

  // Random traffic and its model.
  SdramParams pr;
  pr.refresh_enabled = false;
  Rig rnd(pr, "rnd");
  std::mt19937 gen(7);
  std::map<std::uint32_t, std::uint32_t> model;  // word -> value (absent: 0)
  std::vector<std::int64_t> open_row(4, -1);
  std::uint64_t hits = 0, misses = 0, empties = 0;
  std::vector<std::vector<std::uint32_t>> expected;  // per op, read words
  for (int i = 0; i < 3000; ++i) {
    SdramOp op;
    op.write = gen() % 2 == 0;
    op.len = 1 + gen() % 8;
    const std::uint32_t bank = gen() % 4, row = gen() % 2, col = gen() % (256 - 8);
    op.addr = rnd.mem.encode(bank, row, col);
    if (open_row[bank] == row) ++hits;
    else if (open_row[bank] < 0) ++empties;
    else ++misses;
    open_row[bank] = row;
    std::vector<std::uint32_t> exp;
    for (std::uint32_t k = 0; k < op.len; ++k) {
      if (op.write) {
        const std::uint32_t v = static_cast<std::uint32_t>(gen());
        op.data.push_back(v);
        model[op.addr + k] = v;
      } else {
        exp.push_back(model.count(op.addr + k) ? model[op.addr + k] : 0u);
      }
    }
    expected.push_back(exp);
    rnd.master.ops.push_back(op);
  }

  sc_core::sc_start(10, sc_core::SC_MS);
  ASSERT_TRUE(fb.master.finished());
  ASSERT_TRUE(rnd.master.finished());
  EXPECT_EQ(fb.master.unexpected_rvalid, 0);
  EXPECT_EQ(rnd.master.unexpected_rvalid, 0);

  // Image a through the port.
  cv::Mat got(kH, kW, CV_8UC1);
  std::size_t words = 0;
  for (std::size_t i = first_read; i < first_read + reads; ++i) {
    for (std::uint32_t v : ops[i].rdata) {
      const std::size_t p = 4 * words++;
      for (int k = 0; k < 4; ++k) got.data[p + k] = static_cast<std::uint8_t>(v >> (8 * k));
    }
  }
  ASSERT_EQ(words, static_cast<std::size_t>(kW * kH / 4));
  EXPECT_EQ(cv::countNonZero(got != a), 0) << "image read through the port differs";
  const std::uint64_t t0 = ops[first_read].accept_edge, t1 = ops[first_read + reads - 1].data_edges.back();
  const double words_per_clock = static_cast<double>(words) / static_cast<double>(t1 - t0 + 1);
  EXPECT_GE(words_per_clock, 0.95);
  std::printf("raster read of %dx%d: %zu words in %llu clocks (%.3f words/clock), %llu refreshes in the 10 ms run\n", kW, kH,
              words, static_cast<unsigned long long>(t1 - t0 + 1), words_per_clock,
              static_cast<unsigned long long>(fb.mem.refreshes()));
  // Image b written through the port.
  EXPECT_EQ(cv::countNonZero(fb.mem.read_image(base_b, kW, kH) != b), 0) << "image written through the port differs";
  EXPECT_EQ(cv::countNonZero(fb.mem.read_image(base_a, kW, kH) != a), 0);

  // Random traffic.
  for (std::size_t i = 0; i < rnd.master.ops.size(); ++i) {
    if (rnd.master.ops[i].write) continue;
    ASSERT_EQ(rnd.master.ops[i].rdata, expected[i]) << "op " << i;
  }
  EXPECT_EQ(rnd.mem.row_hits(), hits);
  EXPECT_EQ(rnd.mem.row_misses(), misses);
  EXPECT_EQ(rnd.mem.row_empties(), empties);
  EXPECT_EQ(rnd.mem.requests(), 3000u);
  EXPECT_EQ(rnd.mem.refreshes(), 0u);
}

}  // namespace
