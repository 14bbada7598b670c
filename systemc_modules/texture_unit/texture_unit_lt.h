#pragma once
// Loosely-timed view of the board's texture unit (RTL view texture_unit.h; the
// specification reference_model/texture_unit.h):
//   frame    from the board controller, one message per frame (TextureFrameLt): the
//            frame's pairs in (each with its predicted position), the results, the
//            threshold and the clocks out, returned at the time of the last result;
//   cur_mem  the frame memories (SdramLt), one or two bindings: the message's `memory`
//            says which holds the current image (the RTL's memory switch selection);
//   ref_mem  the reference memory (SdramLt).
// Per pair in the set it reads the current point's patch, then the reference point's, one
// b_transport per patch row (the row's words, as the RTL's bursts read them: the patch
// rectangle clamped to the image, eq. 6.11 addressing), rebuilds each image region from
// the bytes read and evaluates the reference model's kernels on it, as the RTL does.
// Time, as the RTL takes it (a fetch engine fills one patch buffer while the compute
// engine works on the other, texture_unit.h), in memory clocks: the stage's closed form
// texture_stage_clocks(...).total() — the input transfers up to the first pair of the set
// (an empty frame: its two markers), the first patch's fetch
// (texture_first_fetch_cycles), and texture_frame_cycles (the patches, the similarities,
// the threshold and the decision pass), every later fetch behind the compute. The rows'
// reads are issued at the frame's local time and their annotated delays summed in
// fetch_time, not added to it (as the TLM matcher takes timing::first_fetch_cycles for
// its windows): the time equals the reference model's closed form exactly, which the RTL
// meets but for its measured first fetch (docs/texture_unit.md).
// The local time advances pair by pair under a quantum keeper, synchronised at the
// quantum and at the last result.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <systemc>
#include <tlm>
#include <tlm_utils/multi_passthrough_initiator_socket.h>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>

#include "reference_model/texture_unit.h"
#include "systemc_modules/common/lt_transport.h"

namespace uwme::tlmv {

struct TextureUnitLtConfig {
  TextureUnitParams texture;
  int width = 420, height = 288;     // image size W × H (line size W, eq. 6.11)
  std::uint32_t cur_base = 0;        // pixel base of the current image in its frame memory
  std::uint32_t ref_base = 0;        // pixel base of the reference image
  double clock_hz = 400.0e6 / 3.0;   // the memory clock (the unit's clock)
};

struct TextureFrameLt : Message<TextureFrameLt> {
  const std::vector<TextureUnitInput>* pairs = nullptr;  // in: the frame's pairs (may be empty)
  int memory = 0;                    // in: the cur_mem binding holding the current image
  TextureUnitFrame result;           // out: per pair in input order, the threshold, in_set
  // out, memory clocks (TextureStageClocks): the stage, first input transfer -> last result,
  // = compute_cycles + first_fetch_cycles + transfer_cycles, the frame's time.
  std::uint64_t stage_cycles = 0;
  std::uint64_t compute_cycles = 0;      // texture_frame_cycles
  std::uint64_t first_fetch_cycles = 0;  // texture_first_fetch_cycles of the first pair of the set (0: none)
  std::uint64_t transfer_cycles = 0;     // the input transfers up to the first fetch, the empty frame's markers
  std::uint64_t fetch_words = 0;     // out: words read (both patches of every pair in the set)
  sc_core::sc_time fetch_time;       // out: the patch reads' time as the memories annotated it (not the frame's: hidden)
  sc_core::sc_time first_pair;       // out: when the frame started (the first input transfer)
};

class TextureUnitLt : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<TextureUnitLt> frame{"frame"};
  tlm_utils::multi_passthrough_initiator_socket<TextureUnitLt> cur_mem{"cur_mem"};
  tlm_utils::simple_initiator_socket<TextureUnitLt> ref_mem{"ref_mem"};

  // Throws std::invalid_argument for a configuration the datapath cannot hold (as the RTL).
  TextureUnitLt(const sc_core::sc_module_name& name, const TextureUnitLtConfig& config);

  const TextureUnitGeometry& geometry() const { return geom_; }
  std::uint64_t frames() const { return frames_; }
  std::uint64_t syncs() const { return syncs_; }  // quantum-keeper synchronisations

 private:
  void run_frame(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  // One pair of the set: both patches read and evaluated, its similarity.
  void run_pair(TextureFrameLt& f, const TextureUnitInput& in, TexturePairResult& r);
  // The patch of p from memory `mem` into buffer_, row by row; its energies.
  std::vector<std::uint64_t> read_patch(tlm::tlm_fw_transport_if<>* mem, const char* name, std::uint32_t base,
                                        cv::Point p, TextureFrameLt& f);
  void advance(std::int64_t clocks);  // memory clocks on the local time

  TextureUnitLtConfig config_;
  TextureUnitGeometry geom_;
  sc_core::sc_time period_;
  cv::Mat poison_, buffer_;
  std::vector<std::uint8_t> row_;
  tlm::tlm_fw_transport_if<>* cur_ = nullptr;  // the frame's frame memory
  tlm_utils::tlm_quantumkeeper qk_;
  std::uint64_t frames_ = 0, syncs_ = 0;
};

}  // namespace uwme::tlmv
