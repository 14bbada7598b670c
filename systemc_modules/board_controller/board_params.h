#pragma once
// What the board controller's four clock-domain modules share before elaboration: its
// parameters and the memory switch's numbering (accelerator/memory_switch.h).
#include <cstdint>

namespace uwme::rtl {

struct BoardParams {
  int width = 420, height = 288;
  int max_points = 256;       // corner-list RAM entries per bank (N ≤ this)
  int burst_words = 8;        // SDRAM bursts of the loader and uploader
  int fifo_depth = 16;        // dual-clock FIFOs PCI <-> memory
  // The texture unit on the board (partition.texture = board): the memory side's texture
  // phase, the texture-word RAM and 16-byte pair records (pair_record.h).
  bool texture_on_board = false;
  // The PCI side looks again, in the delta after an edge that moved a word, whether the
  // next edge has anything to do (pci_side.cpp); false: it decides in the edge's delta
  // only (the previous model, the twin tests' reference).
  bool pci_recheck_after_word = true;
};

// Switch master and slave numbering (MemorySwitch in accelerator.cpp).
enum SwitchMaster : std::uint32_t {
  kGrabber0 = 0, kGrabber1 = 1, kAgCurrent = 2, kAgReference = 3, kUploader = 4, kLoader = 5, kMasters = 6,
  // With the texture unit on the board, its two read ports (the switch then has 8 masters).
  kTextureCurrent = 6, kTextureReference = 7, kMastersWithTexture = 8
};
enum SwitchSlave : std::uint32_t { kFrameMemory0 = 0, kFrameMemory1 = 1, kReferenceMemory = 2, kSlaves = 3 };
// A frame memory the switch connects to no master: the grabber's writes go to its sink.
constexpr std::uint32_t kNoMaster = 0xFFFFFFFFu;

}  // namespace uwme::rtl
