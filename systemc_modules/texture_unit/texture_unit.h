#pragma once
// The board's texture unit (thesis 4.4 in hardware, 7.3's future work), RTL view. The
// specification, values and clocks, is reference_model/texture_unit.h; this block is
// checked against it bit for bit (tests/systemc/texture_unit/).
//
// Two engines share one clocked process, as the matcher's double-buffered window buffers
// (matcher.h: the next point's windows load while the array works on the current ones):
//   fetch engine    takes the frame's pairs from the input stream one by one, when it
//                   needs one; for each pair whose predicted position passes the window
//                   check it reads the current point's patch from the frame memory
//                   (cur_*), then the reference point's from the reference memory (ref_*):
//                   the patch rectangle [x−H, x+H] × [y−H, y+H] clamped to the image, per
//                   image row the words from the one holding its first column to the one
//                   holding its last (eq. 6.11: pixel (x, y) at pixel address base + y·W + x,
//                   word address pixel address / 4, lane 0 = bits 7..0 = the lowest
//                   address), in bursts of at most max_burst words, one after another.
//                   Patches cur_0, ref_0, cur_1, ref_1, … go to the two patch buffers in
//                   turn (cur_i in buffer 0, ref_i in buffer 1); a fetch waits until its
//                   buffer is free, i.e. until the compute engine has finished the patch
//                   it held. After the ref patch it takes the next pair (an outside pair
//                   is taken, neither fetched nor computed, and the next one follows).
//   compute engine  sequential, as before: cur_i ((2G+1)² + kTextureFillCycles clocks,
//                   texture_patch_cycles), ref_i, the similarity (root_bits +
//                   kTextureDivideCycles), then cur_{i+1}, … each as soon as its buffer is
//                   full; after the frame's last pair the threshold (in_set² +
//                   kTextureMeanCycles clocks), then the decision pass, one clock per pair,
//                   each clock one result transfer on the output stream.
// The next frame's first pair is taken after the frame's last result.
//
// Values: a patch buffer is the image region rebuilt from the words the unit received
// (the rest of a W × H scratch image poisoned); the unit's own datapath
// (texture_datapath.h, stepped once per compute clock) computes on it F, the energies,
// the similarity, the threshold and the window check — no reference-model kernel is
// called: a word fetched from the wrong address, or missing, gives a wrong similarity,
// and a datapath that departs from the specification a wrong value.
//
// Clocks, counted edge by edge: compute_cycles() is texture_frame_cycles exactly whatever
// the SDRAM does (a compute clock is one the compute engine computes in). The stage (first
// input transfer to last result transfer of a frame) is texture_stage_clocks' closed form
// exactly, but for the first patch's fetch (the SDRAM's: first_fetch_cycles(), within
// docs/texture_unit.md's spread of texture_first_fetch_cycles), when every other fetch is
// hidden: it ends before the compute engine needs its patch, which holds when a fetch
// (about 1.3 clocks per word with refreshes and row openings) is shorter than the compute
// before it (a patch, or a patch and a similarity) less the transfers of the outside
// pairs between — by a wide margin at the default, ≈ 450 against 964 clocks — and the
// streams do not wait (in_valid_i on while the unit takes a frame's pairs, out_ready_i on).
// Otherwise the RTL is the truth: the compute engine's wait for a patch shows in
// fetch_wait_cycles() (beyond first_fetch_cycles()), a late pair in input_wait_cycles(),
// a result not taken in output_stall_cycles(); stage_cycles() = compute_cycles() +
// stall_cycles() + one clock per empty frame's output marker, always.
//
// ---- Ports (clk_i: the memory clock, rising edge; every output registered) ----------
//   Pair input stream, a transfer at an edge where in_valid_i and in_ready_o are 1:
//     in_cx_i, in_cy_i   the point in the current image (uint32, inside the image)
//     in_rx_i, in_ry_i   its match in the reference image
//     in_px_i, in_py_i   (int32) the predicted position, the search-window centre before
//                        clamping (the window check's input)
//     in_last_i          the frame's last pair
//     in_empty_i         this transfer is a whole frame without pairs (the other inputs,
//                        in_last_i too, are ignored): a frame of 0 pairs cannot be told
//                        by a pair with in_last_i, so it is this one marker transfer.
//   in_ready_o is 1 while the fetch engine wants a pair: at the frame's start, after an
//   outside pair, after the previous pair's reference patch is in its buffer (the compute
//   engine may still be busy with earlier patches). It is 0 while the fetch engine fetches
//   or waits for a buffer, and from the frame's last pair (or empty-frame marker) to the
//   frame's last result.
//   cur_* / ref_*: SDRAM masters (sdram_bus.h, SdramMasterPorts; reads only, we_o = 0).
//   Result output stream, a transfer at an edge where out_valid_o and out_ready_i are 1,
//   one per pair in input order after the frame's threshold:
//     out_similarity_o   C, Q1.16 (0 for an outside pair)
//     out_kept_o, out_outside_o, out_zero_variance_o
//     out_last_o         the frame's last result
//     out_empty_o        the frame had no pairs: its one transfer (out_last_o = 1,
//                        out_similarity_o = 0, threshold_o = INT32_MIN, not a decision
//                        clock)
//     threshold_o        the frame's threshold, Q1.16 (INT32_MIN: no pair in the set),
//                        valid with out_valid_o
//
// Counters (memory clocks, summed over frames): stage_cycles() the frames' stages, each
// from its first input transfer to its last result transfer, both included;
// compute_cycles() the compute engine's clocks (the closed form's: patches,
// similarities, threshold, the decision pass's transfers); stall_cycles() the stage
// clocks the compute engine waits: fetch_wait_cycles() for a patch being fetched (the
// frame's first patch included: first_fetch_cycles()), input_wait_cycles() for a pair
// (the transfers up to the first pair of the set, the empty frame's marker, a late
// in_valid_i), output_stall_cycles() for out_ready_i; fetch_cycles() the fetch engine's
// clocks with a fetch in flight (behind the compute, not part of the stage but for the
// first patch); fetch_words() words received; frames() frames whose last result was
// taken; frame_clocks() the same per frame.
// Idle: between frames, waiting for a pair with in_valid_i low, the process sleeps
// (sleep_when_idle) until in_valid_i changes, releasing its demand on a GatedClock;
// sleeping moves no clock. Within a frame it runs on every edge (the stage is counted).
#include <cstdint>
#include <deque>
#include <vector>

#include <opencv2/core.hpp>
#include <systemc>

#include "reference_model/texture_unit.h"
#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/frame_buffer/sdram_bus.h"
#include "systemc_modules/texture_unit/texture_datapath.h"

namespace uwme::rtl {

struct TextureUnitConfig {
  TextureUnitParams texture;          // mask, statistic, m, s, w, ε, window check
  int width = 420, height = 288;      // image size W × H (line size W, eq. 6.11)
  std::uint32_t cur_base = 0;         // pixel base of the current image in the frame memory
  std::uint32_t ref_base = 0;         // pixel base of the reference image
  int max_burst = 8;                  // words per SDRAM request (≤ the SDRAM's max_burst)
  int max_pairs = 256;                // result memory: pairs per frame
  bool sleep_when_idle = true;        // see "Idle" (false: the process runs on every edge)
};

// One frame's clocks as the RTL counted them (TextureUnit::frame_clocks()).
struct TextureFrameClocks {
  std::uint64_t stage = 0;              // first input transfer -> last result transfer
  std::uint64_t compute = 0;            // texture_frame_cycles
  std::uint64_t first_fetch = 0;        // the compute engine's wait for the first patch (0: none in the set)
  std::uint64_t first_fetch_words = 0;  // that patch's words
  std::uint64_t fetch_wait = 0;         // every wait for a patch, the first included
  std::uint64_t input_wait = 0, output_stall = 0;
  bool empty = false;                   // an empty frame (its output marker: one stage clock of none of the above)
};

class TextureUnit : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  // Pair input stream.
  sc_core::sc_in<bool> in_valid_i{"in_valid_i"};
  sc_core::sc_out<bool> in_ready_o{"in_ready_o"};
  sc_core::sc_in<std::uint32_t> in_cx_i{"in_cx_i"}, in_cy_i{"in_cy_i"}, in_rx_i{"in_rx_i"}, in_ry_i{"in_ry_i"};
  sc_core::sc_in<std::int32_t> in_px_i{"in_px_i"}, in_py_i{"in_py_i"};
  sc_core::sc_in<bool> in_last_i{"in_last_i"}, in_empty_i{"in_empty_i"};
  // SDRAM masters cur_req_o .. cur_rdata_i, ref_req_o .. ref_rdata_i (sdram_bus.h).
  SdramMasterPorts cur_mem{"cur_"};
  SdramMasterPorts ref_mem{"ref_"};
  // Result output stream.
  sc_core::sc_out<bool> out_valid_o{"out_valid_o"};
  sc_core::sc_in<bool> out_ready_i{"out_ready_i"};
  sc_core::sc_out<std::int32_t> out_similarity_o{"out_similarity_o"};
  sc_core::sc_out<bool> out_kept_o{"out_kept_o"}, out_outside_o{"out_outside_o"},
      out_zero_variance_o{"out_zero_variance_o"}, out_last_o{"out_last_o"}, out_empty_o{"out_empty_o"};
  sc_core::sc_out<std::int32_t> threshold_o{"threshold_o"};

  UWME_SC_HAS_PROCESS(TextureUnit);
  // Throws std::invalid_argument for a configuration the datapath cannot hold (e.g. one
  // whose texture_unit_geometry(...).fits_64_bits is false).
  TextureUnit(const sc_core::sc_module_name& name, const TextureUnitConfig& config);

  const TextureUnitConfig& config() const { return config_; }
  const TextureUnitGeometry& geometry() const { return geom_; }

  std::uint64_t stage_cycles() const { return stage_cycles_; }
  std::uint64_t compute_cycles() const { return compute_cycles_; }
  std::uint64_t stall_cycles() const { return fetch_wait_cycles_ + input_wait_cycles_ + output_stall_cycles_; }
  std::uint64_t fetch_wait_cycles() const { return fetch_wait_cycles_; }
  std::uint64_t first_fetch_cycles() const { return first_fetch_cycles_; }  // the part of fetch_wait_cycles()
  std::uint64_t input_wait_cycles() const { return input_wait_cycles_; }
  std::uint64_t output_stall_cycles() const { return output_stall_cycles_; }
  std::uint64_t fetch_cycles() const { return fetch_cycles_; }
  std::uint64_t fetch_words() const { return fetch_words_; }
  std::uint64_t requests() const { return requests_; }
  std::uint64_t frames() const { return frames_; }
  const std::vector<TextureFrameClocks>& frame_clocks() const { return frame_clocks_; }
  std::uint64_t activations() const { return activations_; }          // process runs
  // The largest |F|, energy, Da/Db and root the datapath's registers held so far.
  const TextureDatapathPeaks& datapath_peaks() const { return dp_.peaks(); }

 private:
  enum class FetchState { Take, Fetch, WaitBuffer, Done };
  enum class ComputeState { Wait, Patch, Similarity, Threshold, Output };
  enum class BufferState { Free, Filling, Full, Busy };
  struct Burst {
    std::uint32_t word = 0, len = 0;
  };
  struct Pair {
    cv::Point c, r;
    TexturePairResult result;
  };

  void start_of_simulation() override;
  void on_clock();
  // One edge: the fetch engine, then the compute engine (which sees a buffer filled at
  // this edge; the fetch engine sees a buffer freed at this edge from the next one), then
  // the registered outputs.
  void step();
  void fetch_engine();
  void accept_input();
  void next_fetch();     // the next patch's fetch, or a wait for its buffer or a pair
  void plan_fetch();     // patch fetch_patch_ into its buffer
  void fetch_step();
  void take_word(std::uint32_t data);
  void compute_engine(const BufferState (&before)[2]);
  void next_compute();   // the next patch, the threshold, or a wait
  void finish_patch();
  void finish_pair();
  void begin_threshold();
  void finish_threshold();
  void output_step();
  void finish_frame();
  void drive_outputs();
  void check_no_read_data();
  // Patch k: side k % 2 (0: the current point's, in buffer 0; 1: the reference point's,
  // in buffer 1) of the set's pair k / 2.
  int patches() const { return 2 * static_cast<int>(set_.size()); }
  cv::Point point_of(int k) const;
  SdramMasterPorts& memory() { return fetch_patch_ % 2 == 0 ? cur_mem : ref_mem; }

  TextureUnitConfig config_;
  TextureUnitGeometry geom_;
  cv::Mat poison_;
  cv::Mat buffer_[2];              // the patch buffers: W × H, poisoned, the fetched words in them
  BufferState buffer_state_[2] = {BufferState::Free, BufferState::Free};
  TextureDatapath dp_;             // F grid, energies, similarity, threshold, window check

  // The frame.
  std::vector<Pair> pairs_;        // its pairs and results, in input order (the result memory)
  std::vector<int> set_;           // the indices of its pairs in the set
  bool in_frame_ = false;          // from its first input transfer to its last result
  bool frame_ended_ = false;       // its last pair (or empty marker) taken
  bool empty_frame_ = false;
  TextureFrameClocks clocks_;      // its clocks so far

  // Fetch engine.
  FetchState fetch_state_ = FetchState::Take;
  int fetch_patch_ = 0;                 // the patch being (or next to be) fetched
  std::deque<Burst> bursts_;            // still to request
  std::deque<std::uint32_t> pending_;   // word addresses of every word not yet received
  std::uint32_t outstanding_ = 0;       // requested, not yet received
  bool req_ = false;                    // a request is being driven (bursts_.front())

  // Compute engine.
  ComputeState compute_state_ = ComputeState::Wait;
  int compute_patch_ = 0;               // the patch being (or next to be) computed
  std::int64_t countdown_ = 0;
  std::int32_t threshold_ = 0;
  std::size_t out_index_ = 0;

  bool in_ready_ = false, out_valid_ = false;
  bool clocked_ = true;
  ClockDemand demand_;
  std::uint64_t stage_cycles_ = 0, compute_cycles_ = 0, fetch_wait_cycles_ = 0, first_fetch_cycles_ = 0,
                input_wait_cycles_ = 0, output_stall_cycles_ = 0, fetch_cycles_ = 0, fetch_words_ = 0,
                requests_ = 0, frames_ = 0, activations_ = 0;
  std::vector<TextureFrameClocks> frame_clocks_;
};

}  // namespace uwme::rtl
