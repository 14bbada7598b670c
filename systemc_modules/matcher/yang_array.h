#pragma once
// The Yang linear array of PEs (thesis 6.2.3, fig. 6.7, table 6.4, appendix A) as
// plain C++ register state, advanced one clock at a time by the matcher's clocked
// process (one process for all PEs, ANCHORS "simulation speed").
//
// K = (2p+1) − 2α PEs, PE j computing candidate column u = j of the current candidate
// row v. The correlation window (bus r, one pixel per clock, raster order) enters PE 0
// and moves one PE per clock through the r registers, so PE j sees r delayed by j
// clocks. Two search-window buses are broadcast to every PE: s1 reads row v+i, column c
// of the search window while r carries pixel (i, c); s2 reads the row s1 read one
// r-row (L clocks) earlier, column L + c. PE j takes s2 while c < j (the multiplexer of
// table 6.4 "switched to r2"), s1 otherwise. An r-row lasts L = max(p+1, n) clocks (for
// p = 2α: L = n = p+1, the (p+1) factor of eq. 6.14); column 2L−1 of s2 does not exist
// in the window: that slot is the "dummy data" of table 6.4, as are the L−n idle r
// slots when p > 2α and the bus slots of the drain. After the K·n·L slots of the last
// candidate row the array drains for K−1 clocks (the r delay of the last PE), so
//
//   cycles per point = K·n·L − (L − n) + (K − 1)
//                    = (2α+1)(p+1)(2p+1−2α) + 2α        for p = 2α (eq. 6.14).
//
// A PE finishes candidate (j, v) at slot v·n·L + (n−1)·L + (n−1) + j: one result per
// clock in scan order (u = 0…K−1 of row v), rows n·L ≥ K clocks apart, so the PPE takes
// one candidate per clock with no further control.
#include <cstdint>
#include <vector>

namespace uwme::rtl {

// The five sums of eq. 6.6. Widths (table 6.5, widths::acc_bits / macc_bits):
// sum1, sum5: 14…16 bits; sum2, sum3, sum4: 22…24 bits (for n = 7…15).
struct PeSums {
  std::uint32_t sum1 = 0;  // Σ Ic      (current image, the correlation window: bus r)
  std::uint32_t sum2 = 0;  // Σ Ic²
  std::uint32_t sum3 = 0;  // Σ Ic·Ir
  std::uint32_t sum4 = 0;  // Σ Ir²     (reference image, the search window: buses s1/s2)
  std::uint32_t sum5 = 0;  // Σ Ir
};

// What travels with a point through the array, the PPE and the max block (in hardware
// a small context register per point in flight).
struct PointContext {
  std::uint16_t cx = 0, cy = 0;  // point in the current image
  std::uint16_t sx = 0, sy = 0;  // search-window centre in the reference image
};

// The array's output register (the multiplexer picking the PE that just finished).
struct ArrayResult {
  bool valid = false;
  std::uint8_t u = 0, v = 0;  // candidate column (= PE index) and row
  PeSums sums;
  PointContext ctx;
};

class YangArray {
 public:
  YangArray(int corr_window, int search_window);

  int pes() const { return k_; }
  int row_slots() const { return l_; }
  // Length of the schedule (for documentation and assertions; tests count the cycles
  // from the simulation instead).
  std::int64_t schedule_cycles() const { return length_; }

  // Starts a point: `corr` is the n×n correlation window, `search` the (2p+1)² search
  // window (row-major). The array reads them through its three ports (r, s1, s2) while
  // it runs; the caller must keep them unchanged until busy() falls. May be called in
  // the same clock as the previous point's last step (after step()): the output
  // register keeps that step's result, so points follow each other with no bubble.
  void start(const std::uint8_t* corr, const std::uint8_t* search, const PointContext& ctx);
  void reset();
  bool busy() const { return busy_; }
  // Steps still to run (0 when idle).
  std::int64_t remaining() const { return busy_ ? length_ - g_ : 0; }

  // One rising edge: every PE accumulates; the output register is overwritten.
  void step();
  const ArrayResult& out() const { return out_; }
  // Per-PE debug view.
  const PeSums& pe_acc(int j) const { return pe_[static_cast<std::size_t>(j)]; }
  std::int64_t slot() const { return g_; }

 private:
  struct RReg {  // r register of one PE: the correlation pixel and its control bits
    std::uint8_t pix = 0;
    bool valid = false;  // a real pixel (not a dummy slot)
    bool last = false;   // the last pixel of the window: the PE's candidate completes
    std::uint8_t v = 0;  // candidate row the pixel belongs to
  };

  int n_, p_, a_, k_, l_, side_;
  std::int64_t length_;
  const std::uint8_t* corr_ = nullptr;
  const std::uint8_t* search_ = nullptr;
  PointContext ctx_;
  bool busy_ = false;
  std::int64_t g_ = 0;           // slot counter
  int v_ = 0, i_ = 0, c_ = 0;    // address generator of buses r / s1
  int row_s2_ = -1;              // row read by s2 (the previous r-row's s1 row)
  std::vector<RReg> r_;
  std::vector<PeSums> pe_;
  ArrayResult out_;
};

}  // namespace uwme::rtl
