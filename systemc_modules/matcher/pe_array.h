#pragma once
// The matcher's linear PE array (thesis 6.2.3, fig. 6.6/6.7, table 5.2) as plain C++
// register state advanced one clock at a time by the matcher's clocked process (one
// process for all PEs: docs/design.md#simulation-cost). Three arrays share this
// interface: Yang's (yang_array.h, the thesis' choice), AB1 (ab1_array.h) and AS1
// (as1_array.h).
// All emit one candidate result per clock in scan order (row v, then column u), the
// last one in the array's last step, so the PPE and max block behind them need no
// other control; they differ in PEs, memory ports and cycles per point
// (timing::array_cycles_per_point).
#include <cstdint>
#include <memory>

#include "reference_model/array_kind.h"

namespace uwme::rtl {

// The five sums of eq. 6.6. Widths (table 6.5, widths::acc_bits / macc_bits):
// sum1, sum5: 14…16 bits; sum2, sum3, sum4: 22…24 bits (for n = 7…15).
struct PeSums {
  std::uint32_t sum1 = 0;  // Σ Ic      (current image, the correlation window)
  std::uint32_t sum2 = 0;  // Σ Ic²
  std::uint32_t sum3 = 0;  // Σ Ic·Ir
  std::uint32_t sum4 = 0;  // Σ Ir²     (reference image, the search window)
  std::uint32_t sum5 = 0;  // Σ Ir

  // One pixel pair's contribution (the PE's two accumulations and three MACs, fig. 6.8).
  void add(std::uint32_t ic, std::uint32_t ir) {
    sum1 += ic;
    sum2 += ic * ic;
    sum3 += ic * ir;
    sum4 += ir * ir;
    sum5 += ir;
  }
  void add(const PeSums& o) {
    sum1 += o.sum1;
    sum2 += o.sum2;
    sum3 += o.sum3;
    sum4 += o.sum4;
    sum5 += o.sum5;
  }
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
  std::uint8_t u = 0, v = 0;  // candidate column and row
  PeSums sums;
  PointContext ctx;
};

// The slot counters of the two-port arrays (AB1, AS1): slot t of window row i of
// candidate row v, rows of 2p+1 slots (every search pixel of row v+i once).
struct RowScan {
  int v = 0, i = 0, t = 0;
  void next(int side, int n) {
    if (++t == side) {
      t = 0;
      if (++i == n) {
        i = 0;
        ++v;
      }
    }
  }
};

class PeArray {
 public:
  virtual ~PeArray() = default;
  PeArray(const PeArray&) = delete;
  PeArray& operator=(const PeArray&) = delete;

  virtual ArrayKind kind() const = 0;
  virtual int pes() const = 0;
  // Length of one point's schedule: steps from start() to the step writing its last
  // result (for assertions and the bulk-step plan; tests count cycles in simulation).
  std::int64_t schedule_cycles() const { return length_; }

  // Starts a point: `corr` is the n×n correlation window, `search` the (2p+1)² search
  // window (row-major). The array reads them through its ports while it runs; the
  // caller must keep them unchanged until busy() falls. May be called in the same clock
  // as the previous point's last step (after step()): the output register keeps that
  // step's result, so points follow each other with no bubble.
  void start(const std::uint8_t* corr, const std::uint8_t* search, const PointContext& ctx);
  void reset();
  bool busy() const { return busy_; }
  // Steps still to run (0 when idle).
  std::int64_t remaining() const { return busy_ ? length_ - g_ : 0; }
  std::int64_t slot() const { return g_; }

  // One rising edge: every PE computes; the output register is overwritten.
  void step() {
    out_.valid = false;
    if (!busy_) return;
    clock();
    if (++g_ == length_) busy_ = false;
  }
  const ArrayResult& out() const { return out_; }

 protected:
  PeArray(int corr_window, int search_window);
  void set_length(std::int64_t length) { length_ = length; }
  // The array's own registers back to their reset value.
  virtual void clear() = 0;
  // Slot g_ of the running point.
  virtual void clock() = 0;
  // Writes candidate (u, v) into the output register.
  void emit(int u, int v, const PeSums& sums) {
    out_.valid = true;
    out_.u = static_cast<std::uint8_t>(u);
    out_.v = static_cast<std::uint8_t>(v);
    out_.sums = sums;
    out_.ctx = ctx_;
  }

  const int n_, p_, a_, k_, side_;  // n = 2α+1, p, α, K = (2p+1)−2α candidates per line, 2p+1
  const std::uint8_t* corr_ = nullptr;
  const std::uint8_t* search_ = nullptr;

 private:
  std::int64_t length_ = 0;
  std::int64_t g_ = 0;  // slot counter
  bool busy_ = false;
  PointContext ctx_;
  ArrayResult out_;
};

std::unique_ptr<PeArray> make_pe_array(ArrayKind kind, int corr_window, int search_window);

}  // namespace uwme::rtl
