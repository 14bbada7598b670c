#pragma once
// The PCI record of one kept pair, as the board's pair RAM holds it and the DMA writes it
// into host RAM after a 4-byte count (both views of the board; testbench/host_driver.h
// decodes it): three little-endian words
//   w[0] = cx | cy << 16,  w[1] = rx | ry << 16,  w[2] = score[21:0] | point << 22
// (the PPE's 22-bit two's-complement score; the point's index in the corner list).
// With the texture unit on the board (partition.texture = board) a fourth word follows,
// the unit's decision on the pair (PairTextureWord):
//   w[3] = similarity[17:0] | kept << 18 | outside << 19 | zero_variance << 20
// (C in Q1.16, two's complement, |C| ≤ 2^16; 0 for a pair outside the window check).
#include <array>
#include <cstdint>

namespace uwme::rtl {

struct PairRecord {
  std::array<std::uint32_t, 3> w{};

  static PairRecord encode(int cx, int cy, int rx, int ry, std::int32_t score, std::uint32_t point) {
    PairRecord r;
    r.w[0] = static_cast<std::uint32_t>(cx) | (static_cast<std::uint32_t>(cy) << 16);
    r.w[1] = static_cast<std::uint32_t>(rx) | (static_cast<std::uint32_t>(ry) << 16);
    r.w[2] = (static_cast<std::uint32_t>(score) & 0x3FFFFFu) | (point << 22);
    return r;
  }
  int cx() const { return static_cast<int>(w[0] & 0xFFFFu); }
  int cy() const { return static_cast<int>(w[0] >> 16); }
  int rx() const { return static_cast<int>(w[1] & 0xFFFFu); }
  int ry() const { return static_cast<int>(w[1] >> 16); }
  std::int32_t score() const { return static_cast<std::int32_t>((w[2] & 0x3FFFFFu) ^ 0x200000u) - 0x200000; }
  int point() const { return static_cast<int>(w[2] >> 22); }
};

struct PairTextureWord {
  std::uint32_t w = 0;

  static PairTextureWord encode(std::int32_t similarity, bool kept, bool outside, bool zero_variance) {
    PairTextureWord t;
    t.w = (static_cast<std::uint32_t>(similarity) & 0x3FFFFu) | (static_cast<std::uint32_t>(kept) << 18) |
          (static_cast<std::uint32_t>(outside) << 19) | (static_cast<std::uint32_t>(zero_variance) << 20);
    return t;
  }
  std::int32_t similarity() const { return static_cast<std::int32_t>((w & 0x3FFFFu) ^ 0x20000u) - 0x20000; }
  bool kept() const { return ((w >> 18) & 1u) != 0; }
  bool outside() const { return ((w >> 19) & 1u) != 0; }
  bool zero_variance() const { return ((w >> 20) & 1u) != 0; }
};

}  // namespace uwme::rtl
