#pragma once
// The board's protocol with the host PC, written once for every view that speaks it: the
// RTL board controller (board_controller/board_controller.h), the TLM board controller
// (board_controller/board_controller_lt.h) and the host driver (testbench/host_driver.h).
// No SystemC: only the layout of host RAM the board's bus-master DMA reads and writes
// (thesis 6.3.4, fig. 6.15), the encoding of the prediction in it, and the reasons a frame
// is reported dropped.
//
// ---- Host memory (the PciDma's host buffer) -----------------------------------------
//   prediction (0):   9 × int64 little endian, the prediction rHc(k−1) in Q39.24 (eq. 4.3)
//   reference (128):  W·H bytes, the reference image, after a 128-byte header
//   pairs:            4-byte count, then N_max records of 12 bytes (pair_record.h), of
//                     16 with the texture unit on the board (its decision word)
//   image:            W·H bytes, the current image
// The thesis fixes no layout; this one starts every block after the header on a 64-byte
// boundary (a host cache line), so no two blocks share a line.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <tuple>

#include "reference_model/drop_reason.h"
#include "reference_model/pair_list.h"
#include "reference_model/prediction.h"
#include "systemc_modules/board_protocol/pair_record.h"

namespace uwme::board {

// ---- Host-memory map ----------------------------------------------------------------

constexpr std::uint32_t kAlignment = 64;         // every block after the header
constexpr std::uint32_t kPredictionAddr = 0;
using uwme::kPredictionWords;  // h11..h33, row-major (reference_model/prediction.h)
using uwme::kPredictionBytes;  // int64 each
constexpr std::uint32_t kHeaderBytes = 128;      // the prediction's block (room to spare)
using uwme::kPairCountBytes;                     // the pair list's sizes (reference_model/pair_list.h)
using uwme::kPairRecordBytes;
static_assert(kPairRecordBytes == 4 * std::tuple_size_v<decltype(rtl::PairRecord::w)>, "a record is PairRecord's words");
static_assert(kPredictionAddr + kPredictionBytes <= kHeaderBytes, "the prediction fits in the header");

constexpr std::uint32_t align(std::uint32_t addr) { return (addr + kAlignment - 1) & ~(kAlignment - 1); }
using uwme::pair_list_bytes;  // the count and the records of `pairs` pairs (what the DMA sends up)

// Where each block lies, for a W×H frame and a pair RAM of max_points records (of 16
// bytes with the texture unit on the board, `texture`).
struct HostMemoryMap {
  std::uint32_t frame_bytes = 0;  // W·H, one byte per pixel
  std::uint32_t prediction = kPredictionAddr;
  std::uint32_t reference = kHeaderBytes;
  std::uint32_t pairs = 0;
  std::uint32_t image = 0;
  std::uint32_t total = 0;        // the host buffer's size in bytes
  bool texture = false;           // records carry the texture unit's word (pair_record.h)
  std::uint32_t record_bytes = kPairRecordBytes;

  constexpr HostMemoryMap() = default;
  constexpr HostMemoryMap(int width, int height, int max_points, bool texture_on_board = false)
      : frame_bytes(static_cast<std::uint32_t>(width) * static_cast<std::uint32_t>(height)),
        pairs(align(kHeaderBytes + frame_bytes)),
        image(align(pairs + pair_list_bytes(static_cast<std::uint32_t>(max_points), texture_on_board))),
        total(align(image + frame_bytes)),
        texture(texture_on_board),
        record_bytes(pair_record_bytes(texture_on_board)) {}

  // The i-th pair record (0-based) of the list at `pairs`.
  constexpr std::uint32_t pair_record(std::uint32_t i) const { return pairs + kPairCountBytes + record_bytes * i; }
};

// ---- Little-endian words in host RAM (the PC is little endian, PCI is too) ------------

inline std::uint32_t load_word(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline void store_word(std::uint8_t* p, std::uint32_t w) {
  for (int b = 0; b < 4; ++b) p[b] = static_cast<std::uint8_t>(w >> (8 * b));
}

// ---- Prediction codec -----------------------------------------------------------------
// The host writes nine int64 (two's complement, little endian); the board's DMA brings
// them down as 18 32-bit words, low word first, into its prediction registers.

using PredictionBytes = std::array<std::uint8_t, kPredictionBytes>;
using PredictionWords = std::array<std::uint32_t, 2 * kPredictionWords>;

PredictionBytes encode_prediction(const FixedHomography& h);
FixedHomography decode_prediction(const PredictionWords& words);
// The same from the bytes as they lie in host RAM (kPredictionBytes from `bytes`).
FixedHomography decode_prediction(const std::uint8_t* bytes);

// ---- Dropped frames ---------------------------------------------------------------------
// DropReason, FieldFate, drop_reason() and drop_reason_text(): reference_model/drop_reason.h.
using ::uwme::DropReason;
using ::uwme::FieldFate;
using ::uwme::drop_reason;
using ::uwme::drop_reason_text;

// ---- Reservations: what the board holds for a frame, and which reason a drop gets ------
// Two frame memories (frame k's field goes into the one the grabber alternates to) and a
// corner-list RAM of two banks. A frame holds its frame memory from its complete field
// until its image has gone up over PCI, and its bank from its list's read-out until the
// list has been streamed to the address generator; a field that finds its memory held,
// or a list that finds both banks held, is dropped, not queued (the camera does not wait).
constexpr int kFrameMemories = 2;
constexpr int kCornerListBanks = 2;

class FrameMemoryReservations {
 public:
  bool held(int memory) const { return held_[memory]; }
  void hold(int memory) { held_[memory] = true; }
  void release(int memory) { held_[memory] = false; }

 private:
  bool held_[kFrameMemories] = {false, false};
};

}  // namespace uwme::board
