// The loop's recurrence (reference_model/loop_schedule.h) against figures worked out here
// from the PAL camera, the clocks and the DMA's burst rule, and the board's reservation
// rules (a field needs the frame memory frame k − 2 used; the camera does not wait).
#include "reference_model/loop_schedule.h"

#include <gtest/gtest.h>

namespace {

using uwme::timing::LoopFrame;
using uwme::timing::LoopParams;
using uwme::timing::LoopSchedule;
using uwme::timing::Ps;

// PAL at 8 MHz with 420 active pixels: 64 µs lines of 512 samples, a front porch of
// round(1.65 µs · 8 MHz) = 13 samples, so the active line starts at sample
// 512 − 420 − 13 = 79; 625 lines per frame; rows on field lines 23 … 310.
LoopParams pal_params() {
  LoopParams p;
  p.pixel = 125000;   // 8 MHz
  p.compute = 66667;  // 15 MHz, rounded to the picosecond
  p.memory = 10000;   // 100 MHz
  p.pci = 30303;      // 33 MHz
  p.width = 420;
  p.height = 288;
  p.camera.frame_samples = 512 * 625;
  p.camera.first_pixel_sample = 512 * 23 + 79 + 1;
  p.camera.last_pixel_sample = 512 * 310 + 79 + 420;
  return p;
}

// One DMA block at one byte per PCI clock: a start clock, then per 256-byte burst its
// bytes and 4 clocks of arbitration, address and turnaround.
std::int64_t block_clocks(std::int64_t bytes) { return 1 + bytes + 4 * ((bytes + 255) / 256); }

TEST(LoopSchedule, ThePeriodsAreTheKernelsPicoseconds) {
  EXPECT_EQ(uwme::timing::period_ps(33e6), 30303);
  EXPECT_EQ(uwme::timing::period_ps(15e6), 66667);
  EXPECT_EQ(uwme::timing::period_ps(8e6), 125000);
}

TEST(LoopSchedule, CaptureAndCornerTimesFollowThePalField) {
  LoopSchedule loop(pal_params());
  const LoopFrame& f0 = loop.admit(0);
  EXPECT_EQ(f0.capture_start, 125000);                        // vsync, sampled at the first edge
  EXPECT_EQ(f0.capture_end, Ps{159219} * 125000);             // 19902.375 µs
  EXPECT_EQ(f0.corner_end, f0.capture_end + 110 * 125000);    // 8 + N + 2 clocks, N = 100
  EXPECT_TRUE(f0.memory_free && f0.list_bank_free && !f0.dropped);
  loop.processed(0, 0, 0, 0, 100, 0);
  loop.host_done(0, 3500.0, true, false, false);
  const LoopFrame& f1 = loop.admit(1);
  EXPECT_EQ(f1.capture_end - f0.capture_end, Ps{40} * 1000 * 1000 * 1000);  // one 40 ms frame
}

TEST(LoopSchedule, ACommandIsThePredictionAndTheImageUnlessTheReferenceIsKept) {
  LoopSchedule loop(pal_params());
  loop.admit(0);
  const LoopFrame& f0 = loop.processed(0, 0, 0, 0, 100, 0);
  // Frame 0's results: the 4-byte empty pair list, then the image, back to back.
  EXPECT_EQ(f0.pairs_up_end - f0.pairs_up_start, block_clocks(4) * 30303);
  EXPECT_EQ(f0.image_up_start, f0.pairs_up_end);
  EXPECT_EQ(f0.image_up_end - f0.image_up_start, block_clocks(420 * 288) * 30303);
  loop.host_done(0, 3500.0, true, false, false);
  const LoopFrame& f1 = loop.frame(1);
  EXPECT_EQ(f1.ref_down_end - f1.ref_down_start, (block_clocks(72) + block_clocks(420 * 288)) * 30303);
  EXPECT_EQ(f1.pci_bytes_down, 72 + 420 * 288);
  // The host's reply starts at the next PCI edge after its 3.5 ms.
  EXPECT_GE(f1.ref_down_start, f0.host_end);
  EXPECT_LT(f1.ref_down_start - f0.host_end, 30303);
  EXPECT_EQ(f1.ref_down_start % 30303, 0);

  loop.admit(1);
  // Frame 1 matched: 100 points of 3389 cycles, the PPE and hand-over once (eq. 6.14).
  const LoopFrame& m1 = loop.processed(1, 300, 99 * 3389, 100 * 3389 + 37, 100, 80);
  EXPECT_EQ(m1.release, m1.corner_end);  // its reference came before its corners
  EXPECT_EQ(m1.first_start - m1.release, 300 * 66667);
  EXPECT_EQ(m1.last_result - m1.first_start, 99 * (3389 * Ps{66667}) + (3389 + 37) * Ps{66667});
  EXPECT_EQ(m1.pci_bytes_up, 4 + 12 * 80 + 420 * 288);
  loop.host_done(1, 10000.0, true, true, false);
  const LoopFrame& f2 = loop.frame(2);
  EXPECT_TRUE(f2.reference_kept);
  EXPECT_EQ(f2.ref_down_end - f2.ref_down_start, block_clocks(72) * 30303);  // 2.33 µs
  EXPECT_EQ(f2.pci_bytes_down, 72);
}

// A host far too slow: frame 1's command comes 100 ms after frame 0's image, so frame 1
// is matched and its image goes up only after 123.6 ms, while frame 3's field (frame
// memory 1, like frame 1's) starts its active lines at 3 · 40 ms + (23 · 512 + 80) · 125 ns
// = 121.48 ms: frame 3 is dropped; frame 2's field finds memory 0 free (frame 0's image
// went up at 23.6 ms).
TEST(LoopSchedule, AFieldWhoseFrameMemoryIsStillHeldIsDropped) {
  LoopSchedule loop(pal_params());
  loop.admit(0);
  loop.processed(0, 0, 0, 0, 100, 0);
  loop.host_done(0, 100000.0, true, false, false);
  EXPECT_FALSE(loop.admit(1).dropped);
  const LoopFrame& m1 = loop.processed(1, 300, 99 * 3389, 100 * 3389 + 37, 100, 80);
  EXPECT_GT(m1.release, m1.corner_end) << "frame 1 waits for its reference";
  EXPECT_GT(m1.image_up_end, Ps{121482} * 1000 * 1000);
  loop.host_done(1, 10000.0, true, true, false);
  EXPECT_FALSE(loop.admit(2).dropped);
  loop.processed(2, 300, 99 * 3389, 100 * 3389 + 37, 100, 80);
  loop.host_done(2, 10000.0, true, true, false);
  const LoopFrame& f3 = loop.admit(3);
  EXPECT_TRUE(f3.dropped);
  EXPECT_FALSE(f3.memory_free);
  EXPECT_TRUE(f3.list_bank_free);
  const LoopFrame& d3 = loop.dropped(3);
  EXPECT_EQ(d3.pci_bytes_up, 0);
  EXPECT_EQ(d3.image_up_end, -1);
  EXPECT_GE(d3.at_host, d3.corner_end);
}

TEST(LoopSchedule, AFrameWithoutItsCommandCannotBeAdmitted) {
  LoopSchedule loop(pal_params());
  loop.admit(0);
  EXPECT_THROW(loop.admit(1), std::logic_error);
}

}  // namespace

// host.decision_lag = 1: frames 1 and 2 are decided as without lag (after the host's
// work on frames 0 and 1); from frame 3 on, frame k+1's command leaves at the first PCI
// edge once frame k's results are in host RAM and the host has finished frame k−1, and
// the host's work on frame k follows it.
TEST(LoopSchedule, ALaggingDecisionSendsTheCommandBeforeTheHostsWork) {
  EXPECT_FALSE(uwme::timing::command_before_host_work(5, 0));
  EXPECT_FALSE(uwme::timing::command_before_host_work(1, 1));
  EXPECT_TRUE(uwme::timing::command_before_host_work(2, 1));
  LoopParams p = pal_params();
  p.decision_lag = 1;
  LoopSchedule loop(p);
  const double host_us = 10000.0;
  for (int k = 0; k < 6; ++k) {
    loop.admit(k);
    loop.processed(k, 300, 99 * 3389, 100 * 3389 + 37, 100, 80);
    const LoopFrame& f = loop.host_done(k, host_us, true, k >= 1, false);
    const LoopFrame& next = loop.frame(k + 1);
    // The host takes frame k when its image is up and frame k−1 is done.
    const Ps host_free = k == 0 ? 0 : loop.frame(k - 1).host_end;
    EXPECT_EQ(f.host_start, std::max(f.at_host, host_free)) << "frame " << k;
    EXPECT_EQ(f.host_end - f.host_start, Ps{10000} * 1000 * 1000) << "frame " << k;
    const Ps asked = k <= 1 ? f.host_end : f.host_start;
    // The status registers hold for a PCI clock after the image is up; then the next edge.
    const Ps first_edge = std::max((asked + 30302) / 30303 * 30303, f.image_up_end + 30303);
    EXPECT_EQ(next.ref_down_start, first_edge) << "frame " << k + 1;
    if (k >= 2) {
      EXPECT_LT(next.ref_down_end, f.host_end) << "frame " << k + 1 << "'s command waits for nothing";
    }
  }
}
