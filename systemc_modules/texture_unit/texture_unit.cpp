// The board's texture unit, RTL view: see texture_unit.h.
#include "systemc_modules/texture_unit/texture_unit.h"

#include <algorithm>
#include <climits>
#include <stdexcept>
#include <string>

namespace uwme::rtl {

namespace {
constexpr const char* kMsg = "uwme/rtl/texture_unit";

TextureUnitGeometry checked_geometry(const TextureUnitConfig& c) {
  TextureUnitGeometry g = buildable_texture_unit_geometry(c.texture, c.width, c.height);
  if (c.max_burst < 1) throw std::invalid_argument("texture unit: max_burst must be >= 1");
  if (c.max_pairs < 1) throw std::invalid_argument("texture unit: max_pairs must be >= 1");
  const std::uint64_t pixels = static_cast<std::uint64_t>(c.width) * static_cast<std::uint64_t>(c.height);
  if (std::max(c.cur_base, c.ref_base) + pixels > (std::uint64_t{1} << 34))
    throw std::invalid_argument("texture unit: image beyond the 32-bit word address space");
  return g;
}
}  // namespace

TextureUnit::TextureUnit(const sc_core::sc_module_name& name, const TextureUnitConfig& config)
    : sc_core::sc_module(name),
      config_(config),
      geom_(checked_geometry(config)),
      dp_(config.texture, geom_, config.width, config.height) {
  // The poison of the patch buffer: a pattern no real fetch leaves behind by chance.
  poison_.create(config_.height, config_.width, CV_8UC1);
  for (int y = 0; y < poison_.rows; ++y)
    for (int x = 0; x < poison_.cols; ++x)
      poison_.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>((x * 37 + y * 101) ^ 0xA5);
  in_ready_ = true;
  in_ready_o.initialize(true);
  cur_mem.we.initialize(false);
  ref_mem.we.initialize(false);
  cur_mem.wdata.initialize(0);
  ref_mem.wdata.initialize(0);
  out_valid_o.initialize(false);
  SC_METHOD(on_clock);
  sensitive << clk_i.pos();
  dont_initialize();
}

void TextureUnit::start_of_simulation() { demand_.attach(clk_i); }

void TextureUnit::on_clock() {
  if (!clocked_) {  // woken by in_valid_i: resume at the next edge
    clocked_ = true;
    demand_.set(true);
    next_trigger(clk_i.posedge_event());
    return;
  }
  ++activations_;
  step();
  drive_outputs();
  // Sleep: between frames, waiting for a pair that is not there (no transfer possible at
  // the next edge).
  if (config_.sleep_when_idle && !in_frame_ && fetch_state_ == FetchState::Take && !in_valid_i.read()) {
    clocked_ = false;
    demand_.set(false);
    next_trigger(in_valid_i.value_changed_event());
  }
}

void TextureUnit::step() {
  const BufferState before[2] = {buffer_state_[0], buffer_state_[1]};
  fetch_engine();
  if (in_frame_) {  // this edge is one of the frame's stage (its first transfer included)
    ++stage_cycles_;
    ++clocks_.stage;
  }
  compute_engine(before);
}

void TextureUnit::check_no_read_data() {
  if (cur_mem.rvalid.read() || ref_mem.rvalid.read()) SC_REPORT_ERROR(kMsg, "unexpected read data");
}

cv::Point TextureUnit::point_of(int k) const {
  const Pair& p = pairs_[static_cast<std::size_t>(set_[static_cast<std::size_t>(k / 2)])];
  return k % 2 == 0 ? p.c : p.r;
}

// ---- Fetch engine ---------------------------------------------------------------------

void TextureUnit::fetch_engine() {
  if (fetch_state_ != FetchState::Fetch) check_no_read_data();
  switch (fetch_state_) {
    case FetchState::Take: accept_input(); break;
    case FetchState::Fetch:
      ++fetch_cycles_;
      fetch_step();
      break;
    case FetchState::WaitBuffer: next_fetch(); break;
    case FetchState::Done: break;
  }
}

void TextureUnit::accept_input() {
  if (!(in_ready_ && in_valid_i.read())) return;
  in_frame_ = true;
  if (in_empty_i.read()) {
    if (!pairs_.empty()) SC_REPORT_ERROR(kMsg, "an empty-frame marker after pairs of the frame");
    empty_frame_ = pairs_.empty();
    frame_ended_ = true;
    fetch_state_ = FetchState::Done;
    return;
  }
  const std::uint32_t cx = in_cx_i.read(), cy = in_cy_i.read(), rx = in_rx_i.read(), ry = in_ry_i.read();
  const auto w = static_cast<std::uint32_t>(config_.width), h = static_cast<std::uint32_t>(config_.height);
  if (cx >= w || cy >= h || rx >= w || ry >= h) {
    SC_REPORT_ERROR(kMsg, "a point outside the image");
    return;
  }
  if (pairs_.size() >= static_cast<std::size_t>(config_.max_pairs)) {
    SC_REPORT_ERROR(kMsg, "more pairs in a frame than the result memory holds (max_pairs)");
    return;
  }
  Pair p;
  p.c = {static_cast<int>(cx), static_cast<int>(cy)};
  p.r = {static_cast<int>(rx), static_cast<int>(ry)};
  p.result.outside = dp_.outside(in_px_i.read(), in_py_i.read());
  if (!p.result.outside) set_.push_back(static_cast<int>(pairs_.size()));  // else: neither fetched nor computed
  pairs_.push_back(p);
  frame_ended_ = in_last_i.read();
  next_fetch();
}

void TextureUnit::next_fetch() {
  if (fetch_patch_ < patches()) {
    if (buffer_state_[fetch_patch_ % 2] == BufferState::Free) plan_fetch();
    else fetch_state_ = FetchState::WaitBuffer;  // the compute engine still on its patch
  } else {
    fetch_state_ = frame_ended_ ? FetchState::Done : FetchState::Take;
  }
}

void TextureUnit::plan_fetch() {
  // The patch rectangle clamped to the image; per row its words w0 … w1 (eq. 6.11), in
  // bursts of at most max_burst words.
  const int side = fetch_patch_ % 2;
  const cv::Point p = point_of(fetch_patch_);
  const std::uint32_t base = side == 0 ? config_.cur_base : config_.ref_base;
  const int hp = geom_.patch_half;
  const int y0 = std::max(0, p.y - hp), y1 = std::min(config_.height - 1, p.y + hp);
  const int x0 = std::max(0, p.x - hp), x1 = std::min(config_.width - 1, p.x + hp);
  const auto max_burst = static_cast<std::uint32_t>(config_.max_burst);
  for (int y = y0; y <= y1; ++y) {
    const std::uint32_t row = base + static_cast<std::uint32_t>(y) * static_cast<std::uint32_t>(config_.width);
    const std::uint32_t w0 = (row + static_cast<std::uint32_t>(x0)) >> 2;
    const std::uint32_t w1 = (row + static_cast<std::uint32_t>(x1)) >> 2;
    for (std::uint32_t w = w0; w <= w1; ++w) pending_.push_back(w);
    for (std::uint32_t w = w0; w <= w1; w += max_burst) bursts_.push_back({w, std::min(max_burst, w1 - w + 1)});
  }
  poison_.copyTo(buffer_[side]);
  buffer_state_[side] = BufferState::Filling;
  req_ = true;  // the first burst, seen by the memory from the next edge on
  fetch_state_ = FetchState::Fetch;
}

void TextureUnit::fetch_step() {
  SdramMasterPorts& mem = memory();
  SdramMasterPorts& other = fetch_patch_ % 2 == 0 ? ref_mem : cur_mem;
  if (other.rvalid.read()) SC_REPORT_ERROR(kMsg, "unexpected read data");
  if (req_ && mem.ack.read()) {  // the request transfer at this edge
    outstanding_ += bursts_.front().len;
    bursts_.pop_front();
    ++requests_;
    req_ = !bursts_.empty();  // the next burst right behind it
  }
  if (mem.rvalid.read()) take_word(mem.rdata.read());
  if (!req_ && outstanding_ == 0) {
    // Every word in: the compute engine may start on it from the next edge on.
    buffer_state_[fetch_patch_ % 2] = BufferState::Full;
    ++fetch_patch_;
    next_fetch();
  }
}

void TextureUnit::take_word(std::uint32_t data) {
  if (outstanding_ == 0 || pending_.empty()) {
    SC_REPORT_ERROR(kMsg, "unexpected read data");
    return;
  }
  const std::uint32_t word = pending_.front();
  pending_.pop_front();
  --outstanding_;
  ++fetch_words_;
  if (fetch_patch_ == 0) ++clocks_.first_fetch_words;
  // Its four lanes into the patch buffer at their image positions (lane 0 = bits 7..0).
  const int side = fetch_patch_ % 2;
  const std::uint32_t base = side == 0 ? config_.cur_base : config_.ref_base;
  const std::uint64_t pixels = static_cast<std::uint64_t>(config_.width) * static_cast<std::uint64_t>(config_.height);
  for (std::uint32_t lane = 0; lane < 4; ++lane) {
    const std::uint64_t a = 4ull * word + lane;
    if (a < base || a - base >= pixels) continue;
    const std::uint64_t i = a - base;
    buffer_[side].at<std::uint8_t>(static_cast<int>(i / static_cast<std::uint64_t>(config_.width)),
                                   static_cast<int>(i % static_cast<std::uint64_t>(config_.width))) =
        static_cast<std::uint8_t>(data >> (8 * lane));
  }
}

// ---- Compute engine -------------------------------------------------------------------

void TextureUnit::compute_engine(const BufferState (&before)[2]) {
  switch (compute_state_) {
    case ComputeState::Wait:
      if (!in_frame_) break;  // between frames: not a stage clock
      // A clock of the stage without compute: waiting for a patch whose fetch was under
      // way at this edge (the one that ends at this edge included), or for a pair.
      if (compute_patch_ < patches() && before[compute_patch_ % 2] == BufferState::Filling) {
        ++fetch_wait_cycles_;
        ++clocks_.fetch_wait;
        if (compute_patch_ == 0) {
          ++first_fetch_cycles_;
          ++clocks_.first_fetch;
        }
      } else {
        ++input_wait_cycles_;
        ++clocks_.input_wait;
      }
      next_compute();
      break;
    case ComputeState::Patch:
      ++compute_cycles_;
      ++clocks_.compute;
      dp_.patch_clock(buffer_[compute_patch_ % 2]);  // F at one position, then the pipeline's stages
      if (--countdown_ == 0) finish_patch();
      break;
    case ComputeState::Similarity:
      ++compute_cycles_;
      ++clocks_.compute;
      dp_.similarity_clock();  // a root bit of √Da and √Db, or a quotient bit
      if (--countdown_ == 0) finish_pair();
      break;
    case ComputeState::Threshold:
      ++compute_cycles_;
      ++clocks_.compute;
      dp_.threshold_clock();  // a rank comparison, or a bit of the mean's quotient
      if (--countdown_ == 0) finish_threshold();
      break;
    case ComputeState::Output: output_step(); break;
  }
}

void TextureUnit::next_compute() {
  if (compute_patch_ < patches()) {
    const int side = compute_patch_ % 2;
    if (buffer_state_[side] != BufferState::Full) {
      compute_state_ = ComputeState::Wait;
      return;
    }
    buffer_state_[side] = BufferState::Busy;
    dp_.begin_patch(side, point_of(compute_patch_));
    countdown_ = texture_patch_cycles(geom_);
    compute_state_ = ComputeState::Patch;  // its first clock is the next edge
  } else if (frame_ended_) {
    begin_threshold();
  } else {
    compute_state_ = ComputeState::Wait;  // the next pair not taken yet
  }
}

void TextureUnit::finish_patch() {
  // The pipeline's last clock was this one: the patch's n energies are in the datapath's
  // sample register (after the reference patch: num, Da, Db too); its buffer is free.
  const int side = compute_patch_ % 2;
  buffer_state_[side] = BufferState::Free;
  ++compute_patch_;
  if (side == 0) {
    next_compute();
  } else {
    countdown_ = geom_.root_bits + kTextureDivideCycles;
    compute_state_ = ComputeState::Similarity;
  }
}

void TextureUnit::finish_pair() {
  const int k = compute_patch_ / 2 - 1;  // the set's pair whose patches were the last two
  TexturePairResult& r = pairs_[static_cast<std::size_t>(set_[static_cast<std::size_t>(k)])].result;
  r.similarity = dp_.similarity();  // the divider's last quotient bit was this clock
  r.zero_variance = dp_.zero_variance();
  next_compute();
}

void TextureUnit::begin_threshold() {
  std::vector<std::int32_t> set;  // the result memory's C of the pairs in the set
  for (const Pair& p : pairs_)
    if (!p.result.outside) set.push_back(p.result.similarity);
  const auto in_set = static_cast<std::int64_t>(set.size());
  dp_.begin_threshold(set);
  countdown_ = in_set * in_set + kTextureMeanCycles;
  compute_state_ = ComputeState::Threshold;
}

void TextureUnit::finish_threshold() {
  threshold_ = dp_.threshold();  // the mean divider's last clock was this one
  out_index_ = 0;
  compute_state_ = ComputeState::Output;
}

void TextureUnit::output_step() {
  if (!out_valid_) return;
  if (!out_ready_i.read()) {
    ++output_stall_cycles_;
    ++clocks_.output_stall;
    return;
  }
  if (!empty_frame_) {  // the decision pass: one clock per pair
    ++compute_cycles_;
    ++clocks_.compute;
  }
  if (empty_frame_ || ++out_index_ == pairs_.size()) finish_frame();
}

void TextureUnit::finish_frame() {
  clocks_.empty = empty_frame_;
  frame_clocks_.push_back(clocks_);
  clocks_ = TextureFrameClocks{};
  ++frames_;
  pairs_.clear();
  set_.clear();
  in_frame_ = frame_ended_ = empty_frame_ = false;
  fetch_patch_ = compute_patch_ = 0;
  fetch_state_ = FetchState::Take;  // the next frame's first pair from the next edge on
  compute_state_ = ComputeState::Wait;
}

void TextureUnit::drive_outputs() {
  in_ready_ = fetch_state_ == FetchState::Take;
  out_valid_ = compute_state_ == ComputeState::Output;
  in_ready_o.write(in_ready_);
  out_valid_o.write(out_valid_);
  if (out_valid_) {
    TexturePairResult r = empty_frame_ ? TexturePairResult{} : pairs_[out_index_].result;
    // The decision pass: one comparator on the result being driven (fig. 4.10).
    r.kept = !empty_frame_ && !r.outside && r.similarity >= threshold_;
    out_similarity_o.write(r.similarity);
    out_kept_o.write(r.kept);
    out_outside_o.write(r.outside);
    out_zero_variance_o.write(r.zero_variance);
    out_last_o.write(empty_frame_ || out_index_ + 1 == pairs_.size());
    out_empty_o.write(empty_frame_);
    threshold_o.write(empty_frame_ ? INT32_MIN : threshold_);
  }
  const bool fetching = fetch_state_ == FetchState::Fetch && req_;
  cur_mem.req.write(fetching && fetch_patch_ % 2 == 0);
  ref_mem.req.write(fetching && fetch_patch_ % 2 == 1);
  if (fetching) {
    memory().addr.write(bursts_.front().word);
    memory().burst.write(bursts_.front().len);
  }
}

}  // namespace uwme::rtl
