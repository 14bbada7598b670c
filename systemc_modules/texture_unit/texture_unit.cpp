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
  // Sleep: waiting for a pair that is not there (no transfer possible at the next edge).
  if (config_.sleep_when_idle && state_ == State::Idle && !in_valid_i.read()) {
    clocked_ = false;
    demand_.set(false);
    next_trigger(in_valid_i.value_changed_event());
  }
}

void TextureUnit::step() {
  if (state_ != State::Fetch) check_no_read_data();
  switch (state_) {
    case State::Idle: accept_input(); break;
    case State::Fetch:
      ++stall_cycles_;
      ++fetch_cycles_;
      fetch_step();
      break;
    case State::Compute:
      ++compute_cycles_;
      dp_.patch_clock(buffer_);  // F at one position, then the pipeline's stages
      if (--countdown_ == 0) finish_patch();
      break;
    case State::Similarity:
      ++compute_cycles_;
      dp_.similarity_clock();  // a root bit of √Da and √Db, or a quotient bit
      if (--countdown_ == 0) finish_pair();
      break;
    case State::Threshold:
      ++compute_cycles_;
      dp_.threshold_clock();  // a rank comparison, or a bit of the mean's quotient
      if (--countdown_ == 0) finish_threshold();
      break;
    case State::Output: output_step(); break;
  }
}

void TextureUnit::check_no_read_data() {
  if (cur_mem.rvalid.read() || ref_mem.rvalid.read()) SC_REPORT_ERROR(kMsg, "unexpected read data");
}

void TextureUnit::accept_input() {
  if (!(in_ready_ && in_valid_i.read())) return;
  if (in_empty_i.read()) {
    if (!pairs_.empty()) SC_REPORT_ERROR(kMsg, "an empty-frame marker after pairs of the frame");
    empty_frame_ = pairs_.empty();
    begin_threshold();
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
  pairs_.push_back(p);
  last_ = in_last_i.read();
  if (!p.result.outside) plan_fetch(0);  // else: neither fetched nor computed
  else if (last_) begin_threshold();
}

void TextureUnit::plan_fetch(int patch) {
  // The patch rectangle clamped to the image; per row its words w0 … w1 (eq. 6.11), in
  // bursts of at most max_burst words.
  patch_ = patch;
  const cv::Point p = patch == 0 ? pairs_.back().c : pairs_.back().r;
  const std::uint32_t base = patch == 0 ? config_.cur_base : config_.ref_base;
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
  poison_.copyTo(buffer_);
  req_ = true;  // the first burst, seen by the memory from the next edge on
  state_ = State::Fetch;
}

void TextureUnit::fetch_step() {
  SdramMasterPorts& mem = memory();
  SdramMasterPorts& other = patch_ == 0 ? ref_mem : cur_mem;
  if (other.rvalid.read()) SC_REPORT_ERROR(kMsg, "unexpected read data");
  if (req_ && mem.ack.read()) {  // the request transfer at this edge
    outstanding_ += bursts_.front().len;
    bursts_.pop_front();
    ++requests_;
    req_ = !bursts_.empty();  // the next burst right behind it
  }
  if (mem.rvalid.read()) take_word(mem.rdata.read());
  if (!req_ && outstanding_ == 0) {
    // Every word in: compute on the patch buffer from the next edge on.
    dp_.begin_patch(patch_, patch_ == 0 ? pairs_.back().c : pairs_.back().r);
    countdown_ = texture_patch_cycles(geom_);
    state_ = State::Compute;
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
  // Its four lanes into the patch buffer at their image positions (lane 0 = bits 7..0).
  const std::uint32_t base = patch_ == 0 ? config_.cur_base : config_.ref_base;
  const std::uint64_t pixels = static_cast<std::uint64_t>(config_.width) * static_cast<std::uint64_t>(config_.height);
  for (std::uint32_t lane = 0; lane < 4; ++lane) {
    const std::uint64_t a = 4ull * word + lane;
    if (a < base || a - base >= pixels) continue;
    const std::uint64_t i = a - base;
    buffer_.at<std::uint8_t>(static_cast<int>(i / static_cast<std::uint64_t>(config_.width)),
                             static_cast<int>(i % static_cast<std::uint64_t>(config_.width))) =
        static_cast<std::uint8_t>(data >> (8 * lane));
  }
}

void TextureUnit::finish_patch() {
  // The pipeline's last clock was this one: the patch's n energies are in the datapath's
  // sample register (after the reference patch: num, Da, Db too).
  if (patch_ == 0) {
    plan_fetch(1);
  } else {
    countdown_ = geom_.root_bits + kTextureDivideCycles;
    state_ = State::Similarity;
  }
}

void TextureUnit::finish_pair() {
  TexturePairResult& r = pairs_.back().result;
  r.similarity = dp_.similarity();  // the divider's last quotient bit was this clock
  r.zero_variance = dp_.zero_variance();
  if (last_) begin_threshold();
  else state_ = State::Idle;
}

void TextureUnit::begin_threshold() {
  std::vector<std::int32_t> set;  // the result memory's C of the pairs in the set
  for (const Pair& p : pairs_)
    if (!p.result.outside) set.push_back(p.result.similarity);
  const auto in_set = static_cast<std::int64_t>(set.size());
  dp_.begin_threshold(set);
  countdown_ = in_set * in_set + kTextureMeanCycles;
  state_ = State::Threshold;
}

void TextureUnit::finish_threshold() {
  threshold_ = dp_.threshold();  // the mean divider's last clock was this one
  out_index_ = 0;
  state_ = State::Output;
}

void TextureUnit::output_step() {
  if (!out_valid_) return;
  if (!out_ready_i.read()) {
    ++stall_cycles_;
    return;
  }
  if (!empty_frame_) ++compute_cycles_;  // the decision pass: one clock per pair
  if (empty_frame_ || ++out_index_ == pairs_.size()) {
    ++frames_;
    pairs_.clear();
    empty_frame_ = false;
    state_ = State::Idle;
  }
}

void TextureUnit::drive_outputs() {
  in_ready_ = state_ == State::Idle;
  out_valid_ = state_ == State::Output;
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
  const bool fetching = state_ == State::Fetch && req_;
  cur_mem.req.write(fetching && patch_ == 0);
  ref_mem.req.write(fetching && patch_ == 1);
  if (fetching) {
    memory().addr.write(bursts_.front().word);
    memory().burst.write(bursts_.front().len);
  }
}

}  // namespace uwme::rtl
