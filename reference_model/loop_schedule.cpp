#include "reference_model/loop_schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "reference_model/pair_list.h"
#include "reference_model/prediction.h"
#include "reference_model/timing.h"

namespace uwme::timing {

namespace {
constexpr Ps kForever = std::numeric_limits<Ps>::max();
// t · x rounded to the picosecond, as sc_time · double is.
Ps times(Ps t, double x) { return static_cast<Ps>(std::floor(static_cast<double>(t) * x + 0.5)); }
}  // namespace

Ps period_ps(double hz) { return static_cast<Ps>(std::floor(1e12 / hz + 0.5)); }

LoopSchedule::LoopSchedule(const LoopParams& params) : p_(params) {
  // Before the first field the host says that frame 0 has no reference.
  command(0, 0, false, false);
}

std::int64_t LoopSchedule::block(std::int64_t bytes) const {
  return std::llround(pci_block_clocks(bytes, p_.pci_bytes_per_clock, p_.pci_burst_bytes));
}

Ps LoopSchedule::next_pci_edge(Ps t) const { return (t + p_.pci - 1) / p_.pci * p_.pci; }

Ps LoopSchedule::pci_job(Ps asked, std::int64_t clocks, Ps& end) {
  const Ps start = next_pci_edge(std::max(asked, pci_free_));
  end = start + p_.pci * clocks;
  pci_free_ = end;
  return start;
}

void LoopSchedule::command(int k, Ps asked, bool has_reference, bool kept) {
  LoopFrame& f = frames_[k];
  f.frame = k;
  f.has_reference = has_reference;
  f.reference_kept = has_reference && kept;
  if (!has_reference) {
    f.ref_ready = asked;
    return;
  }
  // The prediction's nine words, then (unless the reference is kept) the reference image.
  Ps end = 0;
  const std::int64_t prediction = block(kPredictionBytes);
  f.ref_down_start = pci_job(asked, prediction, end);
  f.pci_clocks += prediction;
  f.pci_bytes_down = kPredictionBytes;
  if (!f.reference_kept) {
    const std::int64_t image = std::int64_t{p_.width} * p_.height;
    const std::int64_t image_clocks = block(image);
    pci_job(end, image_clocks, end);
    f.pci_clocks += image_clocks;
    f.pci_bytes_down += image;
  }
  f.ref_down_end = end;
  f.ref_ready = end;
}

int LoopSchedule::lists_in_use(Ps at) const {
  return static_cast<int>(std::count_if(list_release_.begin(), list_release_.end(), [&](Ps r) { return r > at; }));
}

const LoopFrame& LoopSchedule::admit(int k) {
  const auto it = frames_.find(k);
  if (it == frames_.end() || it->second.ref_ready < 0)
    throw std::logic_error("LoopSchedule::admit: no command for frame " + std::to_string(k));
  LoopFrame& f = it->second;
  const Ps field_start = p_.pixel * p_.camera.field_start_samples(k);
  f.capture_start = field_start + p_.pixel;
  f.capture_end = field_start + p_.pixel * p_.camera.last_pixel_sample;
  f.corner_end = f.capture_end + p_.pixel * corner_end_of_field_cycles(p_.n_points);
  // The grabber takes the field's frame memory at its first pixel, if frame k − 2's image
  // has gone up; the list takes a bank as its read-out starts (board_protocol.h).
  Ps& held = memory_held_until_[k % 2];
  f.memory_free = held <= field_start + p_.pixel * p_.camera.first_pixel_sample;
  if (f.memory_free) held = kForever;
  const Ps readout = f.capture_end + p_.pixel * kCornerDrainCycles;
  f.list_bank_free = lists_in_use(readout) < 2;
  if (f.list_bank_free) {
    list_of_[k] = static_cast<int>(list_release_.size());
    list_release_.push_back(kForever);
  }
  f.dropped = !f.memory_free || !f.list_bank_free;
  return f;
}

void LoopSchedule::sequencer_start(LoopFrame& f) {
  // The sequencer takes the frames in order, once the list is read out and the frame's
  // command is on the board.
  f.release = std::max({f.corner_end, sequencer_free_, f.ref_ready});
  sequencer_free_ = f.release;
}

const LoopFrame& LoopSchedule::dropped(int k) {
  LoopFrame& f = frames_.at(k);
  sequencer_start(f);
  const auto list = list_of_.find(k);
  if (list != list_of_.end()) list_release_[static_cast<std::size_t>(list->second)] = f.release;
  if (f.memory_free) memory_held_until_[k % 2] = f.release;
  // The status registers say "dropped" at the next PCI edge, then hold for a clock.
  Ps end = 0;
  f.at_host = pci_job(f.release, 0, end);
  pci_free_ = end + p_.pci;
  f.release = -1;
  return f;
}

const LoopFrame& LoopSchedule::processed(int k, std::int64_t fetch_cycles, std::int64_t array_cycles,
                                         std::int64_t match_cycles, int corners, int pairs,
                                         std::int64_t texture_cycles) {
  LoopFrame& f = frames_.at(k);
  if (f.dropped) throw std::logic_error("LoopSchedule::processed: frame " + std::to_string(k) + " was dropped");
  sequencer_start(f);
  Ps& list = list_release_[static_cast<std::size_t>(list_of_.at(k))];
  Ps asked = f.release;
  if (match_cycles > 0 && corners > 0) {
    list = f.release + p_.memory * corners;  // streamed to the address generator, one corner per clock
    f.first_start = f.release + times(p_.compute, static_cast<double>(fetch_cycles));
    // The starts' spacing, then the last point's array, PPE and hand-over (as the TLM
    // matcher advances its local time).
    Ps t = f.first_start;
    if (corners > 1) {
      const Ps step = times(p_.compute, static_cast<double>(array_cycles) / static_cast<double>(corners - 1));
      t += step * (corners - 1);
    }
    f.last_result = t + times(p_.compute, static_cast<double>(match_cycles - array_cycles));
    asked = f.last_result;
    if (texture_cycles > 0) {  // the texture unit, on the memory clock, before the pairs go up
      f.texture_end = f.last_result + p_.memory * texture_cycles;
      asked = f.texture_end;
    }
    sequencer_free_ = asked;
  } else {
    list = f.release;
  }
  const std::int64_t list_bytes = pair_list_bytes(static_cast<std::uint32_t>(pairs), p_.texture_on_board);
  const std::int64_t image = std::int64_t{p_.width} * p_.height;
  const std::int64_t pairs_clocks = block(list_bytes);
  const std::int64_t image_clocks = block(image) + image_up_wait_clocks(p_.pci_bytes_per_clock);
  f.pairs_up_start = pci_job(asked, pairs_clocks, f.pairs_up_end);
  f.image_up_start = pci_job(f.pairs_up_end, image_clocks, f.image_up_end);
  pci_free_ = f.image_up_end + p_.pci;  // the status registers hold for a clock
  f.pci_clocks += pairs_clocks + image_clocks;
  f.pci_bytes_up = list_bytes + image;
  f.at_host = f.image_up_end;
  memory_held_until_[k % 2] = f.image_up_end;
  return f;
}

const LoopFrame& LoopSchedule::host_done(int k, double host_us, bool next_has_reference, bool next_reference_kept,
                                         bool last) {
  LoopFrame& f = frames_.at(k);
  f.host_start = std::max(f.at_host, host_free_);
  f.host_end = f.host_start + static_cast<Ps>(std::floor(host_us * 1e6 + 0.5));
  host_free_ = f.host_end;
  if (!last)
    command(k + 1, command_before_host_work(k, p_.decision_lag) ? f.host_start : f.host_end, next_has_reference,
            next_reference_kept);
  return f;
}

}  // namespace uwme::timing
