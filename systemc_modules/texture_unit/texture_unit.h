#pragma once
// The board's texture unit (thesis 4.4 in hardware, 7.3's future work), RTL view. The
// specification, values and clocks, is reference_model/texture_unit.h; this block is
// checked against it bit for bit (tests/systemc/texture_unit/).
//
// Per frame it takes the matched pairs one by one, and for each pair whose predicted
// position passes the window check it
//   fetch    reads the current point's patch from the frame memory (cur_*), the patch
//            rectangle [x−H, x+H] × [y−H, y+H] clamped to the image: per image row the
//            words from the one holding its first column to the one holding its last
//            (eq. 6.11: pixel (x, y) at pixel address base + y·W + x, word address
//            pixel address / 4, lane 0 = bits 7..0 = the lowest address), in bursts of
//            at most max_burst words, one burst after another, into its patch buffer;
//   compute  (2G+1)² F positions, one per clock, + kTextureFillCycles of pipeline
//            (texture_patch_cycles) on the patch buffer;
//   the same for the reference point's patch from the reference memory (ref_*), then
//   similarity  root_bits + kTextureDivideCycles clocks;
// a pair outside the window check is neither fetched nor computed. After the frame's last
// pair: the threshold (in_set² + kTextureMeanCycles clocks), then the decision pass, one
// clock per pair, each clock one result transfer on the output stream.
//
// Values: the patch buffer is the image region rebuilt from the words the unit received
// (the rest of a W × H scratch image poisoned); the unit's own datapath
// (texture_datapath.h, stepped once per compute clock) computes on it F, the energies,
// the similarity, the threshold and the window check — no reference-model kernel is
// called: a word fetched from the wrong address, or missing, gives a wrong similarity,
// and a datapath that departs from the specification a wrong value. Clocks are the
// unit's own, counted edge by edge: fetch and compute never overlap (fetch, then
// compute), so compute_cycles() is texture_frame_cycles exactly whatever the SDRAM does.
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
//   in_ready_o is 1 only while the unit waits for a pair (it does not take the next pair
//   while it fetches or computes one, nor the next frame while it streams out results).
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
// Counters (memory clocks): compute_cycles() the clocks in which the unit computes (the
// closed form's clocks: patches, similarities, threshold, the decision pass's transfers);
// stall_cycles() clocks waiting for memory (fetching) or for out_ready_i; fetch_words()
// words received; frames() frames whose last result was taken.
// Idle: waiting for a pair with in_valid_i low the process sleeps (sleep_when_idle) until
// in_valid_i changes, releasing its demand on a GatedClock; sleeping moves no clock.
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

  std::uint64_t compute_cycles() const { return compute_cycles_; }
  std::uint64_t stall_cycles() const { return stall_cycles_; }
  std::uint64_t fetch_cycles() const { return fetch_cycles_; }        // the memory part of stall_cycles()
  std::uint64_t fetch_words() const { return fetch_words_; }
  std::uint64_t requests() const { return requests_; }
  std::uint64_t frames() const { return frames_; }
  std::uint64_t activations() const { return activations_; }          // process runs
  // The largest |F|, energy, Da/Db and root the datapath's registers held so far.
  const TextureDatapathPeaks& datapath_peaks() const { return dp_.peaks(); }

 private:
  enum class State { Idle, Fetch, Compute, Similarity, Threshold, Output };
  struct Burst {
    std::uint32_t word = 0, len = 0;
  };
  struct Pair {
    cv::Point c, r;
    TexturePairResult result;
  };

  void start_of_simulation() override;
  void on_clock();
  // The phases of one edge: the state's work, then the registered outputs.
  void step();
  void accept_input();
  void plan_fetch(int patch);   // 0: the current point's patch, 1: the reference point's
  void fetch_step();
  void take_word(std::uint32_t data);
  void finish_patch();
  void finish_pair();
  void begin_threshold();
  void finish_threshold();
  void output_step();
  void drive_outputs();
  void check_no_read_data();
  SdramMasterPorts& memory() { return patch_ == 0 ? cur_mem : ref_mem; }

  TextureUnitConfig config_;
  TextureUnitGeometry geom_;
  cv::Mat poison_, buffer_;     // the patch buffer: W × H, poisoned, the fetched words in it
  TextureDatapath dp_;          // F grid, energies, similarity, threshold, window check

  State state_ = State::Idle;
  std::int64_t countdown_ = 0;
  int patch_ = 0;
  bool last_ = false;           // the pair being processed is the frame's last
  bool empty_frame_ = false;
  std::vector<Pair> pairs_;     // the frame's pairs and results, in input order
  std::int32_t threshold_ = 0;
  std::size_t out_index_ = 0;

  std::deque<Burst> bursts_;            // still to request
  std::deque<std::uint32_t> pending_;   // word addresses of every word not yet received
  std::uint32_t outstanding_ = 0;       // requested, not yet received
  bool req_ = false;                    // a request is being driven (bursts_.front())

  bool in_ready_ = false, out_valid_ = false;
  bool clocked_ = true;
  ClockDemand demand_;
  std::uint64_t compute_cycles_ = 0, stall_cycles_ = 0, fetch_cycles_ = 0, fetch_words_ = 0, requests_ = 0,
                frames_ = 0, activations_ = 0;
};

}  // namespace uwme::rtl
