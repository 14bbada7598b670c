#pragma once
// The closed loop in time (thesis fig. 6.15, 4.2.2): camera → board → PCI → host → PCI →
// board, as a small discrete-event recurrence over the frames, without SystemC. It is
// the reference model's schedule: the same rules as the board's views (two frame
// memories, two corner-list banks, one matcher, one DMA job at a time in the order they
// were asked for, a serial host), with the durations of the design's closed forms
// (timing.h). Times are integer picoseconds, as the SystemC kernel's 1-ps resolution
// holds them, so that the TLM view's schedule is reproduced to its rounding.
//
// Use, frame by frame in order: admit(k) (does the field find its frame memory and a
// list bank?), then matched(k, ...) or dropped(k), then host_done(k, ...) with the
// host's reply for frame k+1. docs/timing.md defines the deadline measured from it.
#include <cstdint>
#include <map>
#include <vector>

namespace uwme::timing {

using Ps = std::int64_t;  // picoseconds
// A clock period as the kernel holds it: 1 / f rounded to the picosecond.
Ps period_ps(double hz);
inline double us_of(Ps t) { return static_cast<double>(t) * 1e-6; }

// The camera's fields in pixel clocks (the testbench's PAL source): a camera frame of two
// fields starts every `frame_samples`, field 2 `field2_samples` after field 1 (PAL: 313
// lines). `fields` = 1: image k is field 1 of frame k; 2: image k is field k mod 2 + 1 of
// frame k / 2 (fields of 313 and 312 lines alternate). In every field the first active
// pixel is sampled at `first_pixel_sample` from the field's start, the last at
// `last_pixel_sample` (both fields have the same active lines from their vsync).
struct LoopCamera {
  std::int64_t frame_samples = 0;
  std::int64_t field2_samples = 0;
  int fields = 1;
  std::int64_t first_pixel_sample = 0, last_pixel_sample = 0;
  // Pixel clocks from the stream's start to image k's field start.
  std::int64_t field_start_samples(int k) const {
    if (fields != 2) return frame_samples * k;
    return frame_samples * (k / 2) + (k % 2 == 1 ? field2_samples : 0);
  }
};

struct LoopParams {
  Ps pixel = 0, compute = 0, memory = 0, pci = 0;  // clock periods
  LoopCamera camera;
  int width = 0, height = 0;
  double pci_bytes_per_clock = 1.0;
  int pci_burst_bytes = 256;
  int n_points = 100;  // SPE array: the end of field's read-out
  // host.decision_lag: 0, the command for frame k+1 goes down when the host has
  // finished frame k; 1, it was decided from frame k−1 and goes down as soon as the host
  // has frame k's results (and has finished frame k−1), before its work on frame k
  // (command_before_host_work).
  int decision_lag = 0;
  bool texture_on_board = false;  // partition.texture = board: pair records of 16 bytes
};

// Does the command for frame k+1 go down before the host's work on frame k? With a
// decision lag L, once the host has known the motion for L frames (k > L): frames
// 1 .. L+1 are decided as without lag, from the frame just before (a prediction from
// frame 0 alone, two frames ahead, would have no motion at all to go on).
inline bool command_before_host_work(int k, int decision_lag) { return decision_lag > 0 && k > decision_lag; }

// One frame's schedule: every stage's start and end (-1: did not run).
struct LoopFrame {
  int frame = -1;
  bool memory_free = true, list_bank_free = true;  // the field's admission
  bool dropped = false;
  bool has_reference = false, reference_kept = false;  // the command for this frame
  Ps capture_start = 0, capture_end = 0, corner_end = 0;
  Ps ref_down_start = -1, ref_down_end = -1;  // the command's DMA (prediction, image)
  Ps ref_ready = -1;                          // the board has the command for this frame
  Ps release = -1, first_start = -1, last_result = -1;
  Ps texture_end = -1;  // the texture unit's decisions (partition.texture = board)
  Ps pairs_up_start = -1, pairs_up_end = -1, image_up_start = -1, image_up_end = -1;
  Ps at_host = -1;  // the status register tells the host (its results are in host RAM)
  Ps host_start = -1, host_end = -1;
  std::int64_t pci_clocks = 0;
  std::int64_t pci_bytes_down = 0, pci_bytes_up = 0;
};

class LoopSchedule {
 public:
  explicit LoopSchedule(const LoopParams& params);

  // The field of frame k arrives (k = 0, 1, ... in order): which frame memory it takes,
  // whether that memory is free and its corner list finds a bank. The command for frame
  // k must have been given (host_done(k − 1), or frame 0's at the start).
  const LoopFrame& admit(int k);
  // Frame k is matched: `fetch_cycles` (fc clocks before the first point starts),
  // `array_cycles` (first start to last start), `match_cycles` (first start to last
  // result), `corners` streamed into the address generator, `pairs` sent up.
  // match_cycles 0: not matched (no reference, no corners), only its results go up.
  // texture_cycles: memory clocks of the texture unit after the last result (0: none).
  const LoopFrame& processed(int k, std::int64_t fetch_cycles, std::int64_t array_cycles,
                             std::int64_t match_cycles, int corners, int pairs, std::int64_t texture_cycles = 0);
  // Frame k is dropped (admit said so): its memory and bank are freed, no results go up.
  const LoopFrame& dropped(int k);
  // The host has had frame k's results for `host_us` of CPU time; it sends the command
  // for frame k + 1 (unless `last`: the stream has ended) after that, or with a lagging
  // decision before it.
  const LoopFrame& host_done(int k, double host_us, bool next_has_reference, bool next_reference_kept,
                             bool last);

  const LoopFrame& frame(int k) const { return frames_.at(k); }

 private:
  // One DMA job of `clocks` PCI clocks asked for at `asked`: it starts at the next PCI edge
  // once the bus is free; returns its start, sets the end.
  Ps pci_job(Ps asked, std::int64_t clocks, Ps& end);
  Ps next_pci_edge(Ps t) const;
  std::int64_t block(std::int64_t bytes) const;  // one DMA block's PCI clocks (timing.h)
  void command(int k, Ps asked, bool has_reference, bool kept);
  void sequencer_start(LoopFrame& f);
  int lists_in_use(Ps at) const;

  LoopParams p_;
  std::map<int, LoopFrame> frames_;
  Ps pci_free_ = 0;          // the DMA sequencer can start its next job
  Ps sequencer_free_ = 0;    // the board's sequencer has finished the frame before
  Ps memory_held_until_[2] = {0, 0};
  std::vector<Ps> list_release_;  // per list written, when its bank is free again
  std::map<int, int> list_of_;    // frame -> its list (index into list_release_)
  Ps host_free_ = 0;              // the host has finished the frame before
};

}  // namespace uwme::timing
