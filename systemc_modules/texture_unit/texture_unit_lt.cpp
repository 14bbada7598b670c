// The board's texture unit, loosely-timed view: see texture_unit_lt.h.
#include "systemc_modules/texture_unit/texture_unit_lt.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace uwme::tlmv {

namespace {
constexpr const char* kMsg = "uwme/tlm/texture_unit";
}  // namespace

TextureUnitLt::TextureUnitLt(const sc_core::sc_module_name& name, const TextureUnitLtConfig& config)
    : sc_core::sc_module(name),
      config_(config),
      geom_(buildable_texture_unit_geometry(config.texture, config.width, config.height)),
      period_(period_of(config.clock_hz)) {
  // The same poison as the RTL's patch buffer: what was not read shows.
  poison_.create(config_.height, config_.width, CV_8UC1);
  for (int y = 0; y < poison_.rows; ++y)
    for (int x = 0; x < poison_.cols; ++x)
      poison_.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>((x * 37 + y * 101) ^ 0xA5);
  frame.register_b_transport(this, &TextureUnitLt::run_frame);
}

void TextureUnitLt::run_frame(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  TextureFrameLt* f = message<TextureFrameLt>(trans);
  if (f == nullptr) return;
  auto in_image = [&](int x, int y) { return x >= 0 && y >= 0 && x < config_.width && y < config_.height; };
  bool ok = f->pairs != nullptr && f->memory >= 0 && f->memory < static_cast<int>(cur_mem.size());
  for (std::size_t i = 0; ok && i < f->pairs->size(); ++i) {
    const TextureUnitInput& in = (*f->pairs)[i];
    ok = in_image(in.cx, in.cy) && in_image(in.rx, in.ry);
  }
  if (!ok) {  // no pairs, a memory not bound or a point outside the image
    trans.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  cur_ = cur_mem[f->memory];
  const std::vector<TextureUnitInput>& pairs = *f->pairs;
  f->result = TextureUnitFrame{};
  f->result.pairs.resize(pairs.size());
  f->fetch_words = 0;
  f->fetch_time = sc_core::SC_ZERO_TIME;
  qk_.reset();
  qk_.inc(delay);
  f->first_pair = qk_.get_current_time();
  // The time: the RTL's double-buffered schedule, its closed form (which needs only the
  // window check's decisions).
  for (std::size_t i = 0; i < pairs.size(); ++i)
    f->result.pairs[i].outside = texture_outside(pairs[i].predicted, config_.width, config_.height, config_.texture);
  const TextureStageClocks c = texture_stage_clocks(geom_, pairs, f->result, config_.width, config_.height);
  f->compute_cycles = static_cast<std::uint64_t>(c.compute);
  f->first_fetch_cycles = static_cast<std::uint64_t>(c.first_fetch);
  f->transfer_cycles = static_cast<std::uint64_t>(c.other);
  f->stage_cycles = static_cast<std::uint64_t>(c.total());
  // The transfers up to the first pair of the set and its first patch, then pair by pair
  // (the later fetches behind the compute: each pair's rows read at its start), then the
  // threshold and the decision pass.
  advance(c.other + c.first_fetch);
  std::vector<std::int32_t> set;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    TexturePairResult& r = f->result.pairs[i];
    if (r.outside) continue;  // neither fetched nor computed
    run_pair(*f, pairs[i], r);
    set.push_back(r.similarity);
    advance(texture_pair_cycles(geom_));
    if (qk_.need_sync()) {
      qk_.sync();
      ++syncs_;
    }
  }
  // The threshold (one comparator ranks the set, the mean's divider), then the decision
  // pass, one clock per pair.
  const auto in_set = static_cast<std::int64_t>(set.size());
  f->result.in_set = static_cast<int>(in_set);
  f->result.threshold = texture_threshold(set, config_.texture.epsilon_q16);
  for (TexturePairResult& r : f->result.pairs) r.kept = !r.outside && r.similarity >= f->result.threshold;
  advance(c.compute - in_set * texture_pair_cycles(geom_));
  qk_.sync();
  ++syncs_;
  ++frames_;
  delay = sc_core::SC_ZERO_TIME;
}

void TextureUnitLt::run_pair(TextureFrameLt& f, const TextureUnitInput& in, TexturePairResult& r) {
  const std::vector<std::uint64_t> a = read_patch(cur_, "cur_mem", config_.cur_base, {in.cx, in.cy}, f);
  const std::vector<std::uint64_t> b = read_patch(ref_mem[0], "ref_mem", config_.ref_base, {in.rx, in.ry}, f);
  r.similarity = texture_similarity(a, b, &r.zero_variance);
}

void TextureUnitLt::advance(std::int64_t clocks) { qk_.inc(period_ * static_cast<double>(clocks)); }

std::vector<std::uint64_t> TextureUnitLt::read_patch(tlm::tlm_fw_transport_if<>* mem, const char* name,
                                                     std::uint32_t base, cv::Point p, TextureFrameLt& f) {
  const int hp = geom_.patch_half;
  const int y0 = std::max(0, p.y - hp), y1 = std::min(config_.height - 1, p.y + hp);
  const int x0 = std::max(0, p.x - hp), x1 = std::min(config_.width - 1, p.x + hp);
  const std::uint64_t pixels = static_cast<std::uint64_t>(config_.width) * static_cast<std::uint64_t>(config_.height);
  poison_.copyTo(buffer_);
  for (int y = y0; y <= y1; ++y) {
    // The row's words w0 … w1 (eq. 6.11) in one read, their bytes into the patch buffer.
    const std::uint64_t row = base + static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(config_.width);
    const std::uint64_t w0 = (row + static_cast<std::uint64_t>(x0)) >> 2, w1 = (row + static_cast<std::uint64_t>(x1)) >> 2;
    row_.assign(static_cast<std::size_t>(4 * (w1 - w0 + 1)), 0);
    tlm::tlm_generic_payload trans;
    trans.set_command(tlm::TLM_READ_COMMAND);
    trans.set_address(4 * w0);
    trans.set_data_ptr(row_.data());
    trans.set_data_length(static_cast<unsigned int>(row_.size()));
    trans.set_streaming_width(static_cast<unsigned int>(row_.size()));
    trans.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    // Issued at the frame's local time; the annotation is the memory's time for the row,
    // kept in fetch_time, not on the time line (the stage's closed form has the fetch).
    sc_core::sc_time d = qk_.get_local_time();
    const sc_core::sc_time before = d;
    mem->b_transport(trans, d);
    if (trans.is_response_error())
      SC_REPORT_ERROR(kMsg, (std::string(name) + ": " + trans.get_response_string()).c_str());
    f.fetch_time += d - before;
    f.fetch_words += w1 - w0 + 1;
    for (std::size_t k = 0; k < row_.size(); ++k) {
      const std::uint64_t a = 4 * w0 + k;
      if (a < base || a - base >= pixels) continue;
      const std::uint64_t i = a - base;
      buffer_.at<std::uint8_t>(static_cast<int>(i / static_cast<std::uint64_t>(config_.width)),
                               static_cast<int>(i % static_cast<std::uint64_t>(config_.width))) = row_[k];
    }
  }
  return texture_energies_at(buffer_, p, config_.texture);
}

}  // namespace uwme::tlmv
