// Clock-domain crossing primitives of the board (explicit crossings,
// docs/design.md#clock-domains-and-crossings):
//   Synchroniser  — the two flip-flops a signal from another clock domain passes through
//                   before it is used (modelled as two registers clocked by the receiver);
//   CdcFifo       — a dual-clock FIFO of 32-bit words: dual-port RAM plus binary pointers
//                   that cross as Gray code through Synchronisers (the sender exports
//                   its pointer in Gray code from a register, an sc_signal the owning
//                   module declares). "Full" and "empty" are judged from the stale,
//                   synchronised copy of the other side's pointer, hence pessimistic.
//   DualClockRam  — a RAM with a write port in one clock domain and a read port in
//                   another (the corner-list RAM, the pair RAM); which words may be read
//                   is told by a toggle crossing, never by the RAM itself.
// Quasi-static data (the list, result and prediction registers: sc_signals between the
// domain modules; the RAMs' contents) crosses as a toggle through a Synchroniser: the
// data is written before the toggle flips, and the receiver reads it only after it has
// seen the flip two of its clocks later.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace uwme::rtl {

template <class T>
struct Synchroniser {
  T stage[2]{};
  // One receiver clock edge: the first flip-flop samples the source, the second the first.
  void clock(const T& source) {
    stage[1] = stage[0];
    stage[0] = source;
  }
  const T& value() const { return stage[1]; }
  bool settled(const T& source) const { return stage[0] == source && stage[1] == source; }
};

inline std::uint32_t to_gray(std::uint32_t b) { return b ^ (b >> 1); }
inline std::uint32_t from_gray(std::uint32_t g) {
  for (std::uint32_t s = 1; s < 32; s <<= 1) g ^= g >> s;
  return g;
}

class CdcFifo {
 public:
  explicit CdcFifo(int depth) : ram_(static_cast<std::size_t>(depth)), mask_(2u * static_cast<std::uint32_t>(depth) - 1u) {
    if (depth < 2 || (depth & (depth - 1)) != 0) throw std::invalid_argument("CdcFifo: depth must be a power of 2 >= 2");
  }
  std::uint32_t depth() const { return static_cast<std::uint32_t>(ram_.size()); }

  // Write side. `rptr_seen` is the synchronised read pointer (binary).
  std::uint32_t room(std::uint32_t rptr_seen) const { return depth() - ((wptr_ - rptr_seen) & mask_); }
  void push(std::uint32_t word) {
    ram_[wptr_ % depth()] = word;
    wptr_ = (wptr_ + 1u) & mask_;
  }
  std::uint32_t wptr() const { return wptr_; }

  // Read side. `wptr_seen` is the synchronised write pointer (binary).
  std::uint32_t available(std::uint32_t wptr_seen) const { return (wptr_seen - rptr_) & mask_; }
  std::uint32_t front() const { return ram_[rptr_ % depth()]; }
  void pop() { rptr_ = (rptr_ + 1u) & mask_; }
  std::uint32_t rptr() const { return rptr_; }

  void reset() { wptr_ = rptr_ = 0; }

 private:
  std::vector<std::uint32_t> ram_;
  std::uint32_t mask_;
  std::uint32_t wptr_ = 0, rptr_ = 0;
};

template <class T>
class DualClockRam {
 public:
  explicit DualClockRam(std::size_t words) : ram_(words) {}
  std::size_t size() const { return ram_.size(); }
  void write(std::size_t addr, const T& value) { ram_[addr] = value; }  // write domain
  const T& read(std::size_t addr) const { return ram_[addr]; }          // read domain

 private:
  std::vector<T> ram_;
};

}  // namespace uwme::rtl
