#pragma once
// The size of the pair list the board sends up over PCI after each frame (thesis 6.3.4):
// a 4-byte count, then one 12-byte record per kept pair (cx, cy, rx, ry in 16 bits each,
// a 22-bit score and a 10-bit point index; the layout is
// systemc_modules/board_protocol/pair_record.h's). The one definition of these sizes,
// SystemC-free, for the PCI time of the closed forms (timing.cpp) and the board's
// host-memory map (systemc_modules/board_protocol/board_protocol.h).
#include <cstdint>

namespace uwme {

constexpr std::uint32_t kPairCountBytes = 4;    // the list's header word: the count
constexpr std::uint32_t kPairRecordBytes = 12;  // three 32-bit words per pair
// With the texture unit on the board (partition.texture = board) a record has a fourth
// word: the pair's texture similarity and its flags (docs/texture_unit.md).
constexpr std::uint32_t kPairTextureWordBytes = 4;
constexpr std::uint32_t pair_record_bytes(bool texture) {
  return kPairRecordBytes + (texture ? kPairTextureWordBytes : 0);
}
// The pair list of `pairs` pairs: the count and the records (what the DMA sends up).
constexpr std::uint32_t pair_list_bytes(std::uint32_t pairs, bool texture = false) {
  return kPairCountBytes + pair_record_bytes(texture) * pairs;
}

}  // namespace uwme
