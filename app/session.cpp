#include "app/session.h"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "app/params.h"
#include "app/png_io.h"
#include "app/provenance.h"
#include "reference_model/drop_reason.h"
#include "reference_model/bit_widths.h"

namespace uwme::app {

namespace {
// The process's peak resident set so far (the kernel's high-water mark), MB.
double peak_rss_mb() {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0) return 0.0;
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KB on Linux
}
}  // namespace

namespace {

// The CPU model's time of one frame: without outlier rejection when the host does none,
// because the board's texture unit does it (partition.texture = board) or because it is
// off (host.outlier.enabled = false). The estimate keeps table 6.9's time whatever the
// estimator (the thesis timed its DLT; host_wall_us measures the one configured).
host::HostCpuTime host_cpu_time(const Config& cfg, cv::Size size) {
  host::HostCpuTime t = host::HostCpuModel{cfg.get_double("host.cpu_speedup")}.frame_time(size);
  if (texture_on_board(cfg) || !cfg.get_bool("host.outlier.enabled")) t.outlier_us = 0;
  return t;
}

std::array<double, 9> row_major(const host::Homography& h) {
  const host::Homography n = h / h(2, 2);
  return {n(0, 0), n(0, 1), n(0, 2), n(1, 0), n(1, 1), n(1, 2), n(2, 0), n(2, 1), n(2, 2)};
}

}  // namespace

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  // For 8- and 16-bit pixels |a − b| is exact, so the largest is 0 exactly when every byte
  // is equal: a row compare, which stops at the first difference, instead of cv::norm's
  // pass over every pixel. Floating point (−0 = +0, NaN) keeps cv::norm's own answer.
  if (a.depth() > CV_16S) return cv::norm(a, b, cv::NORM_INF) == 0;
  const std::size_t row_bytes = static_cast<std::size_t>(a.cols) * a.elemSize();
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), row_bytes) != 0) return false;
  return true;
}

void add_board_texture_pair(host::BoardTextureDecision& d, std::int32_t similarity_q16, bool kept, bool outside) {
  d.outside.push_back(outside);
  d.kept.push_back(kept);
  d.similarity.push_back(outside ? std::nan("") : static_cast<double>(similarity_q16) / kTextureSimilarityOne);
}

RunSession::RunSession(const Config& cfg, const std::filesystem::path& out_dir, cv::Size size,
                       const std::filesystem::path& input, long long frames_to_run)
    : cfg_(cfg),
      out_(out_dir),
      acc_(accelerator_params(cfg)),
      texture_unit_(texture_unit_params(cfg)),
      host_(host_params(cfg), size),
      period_us_(image_period_us(cfg)),
      predict_(cfg.get_bool("host.predict")),
      keep_reference_(cfg.get_bool("host.keep_reference")),
      decision_lag_(cfg.get_i("host.decision_lag")),
      quality_({cfg.get_double("quality.tolerance_px"), cfg.get_bool("quality.sift")},
               input.empty() ? std::vector<cv::Matx33d>{} : QualityMeter::ground_truth_of(input), size),
      cpu_frame_(host_cpu_time(cfg, size)),
      cpu_speedup_(cfg.get_double("host.cpu_speedup")),
      out_dir_(out_dir) {
  commands_[0] = NextReference{};  // frame 0 has no reference
  // Ground truth for only the first frames would rate those and say nothing of the rest.
  const std::size_t gt = quality_.ground_truth_frames();
  if (gt > 0 && frames_to_run > 0 && gt < static_cast<std::size_t>(frames_to_run))
    throw InputError(fmt::format("{}: ground truth for {} frames, the run has {} (give --frames {} to rate only "
                                 "those)",
                                 QualityMeter::ground_truth_file(input).string(), gt, frames_to_run, gt));
}

void RunSession::begin(const std::vector<std::filesystem::path>& keep) {
  if (out_.is_open()) return;
  begin_keep_ = keep;
  out_.open(keep);
  quality_.open(out_dir_);
}

void RunSession::describe_inputs(const FrameSource& source, const std::string& config_file) {
  inputs_ = {{"path", source.path().string()},
             {"kind", source.kind()},
             {"config_file", config_file.empty() ? nlohmann::json() : nlohmann::json(config_file)},
             {"ground_truth", nullptr}};
  if (quality_.ground_truth_frames() > 0)
    inputs_["ground_truth"] = {{"file", QualityMeter::ground_truth_file(source.path()).string()},
                               {"frames", quality_.ground_truth_frames()}};
}

NextReference RunSession::next_reference() const {
  const auto it = commands_.find(next_frame_);
  return it == commands_.end() ? NextReference{} : it->second;
}

void RunSession::decide_command(int k) {
  // The reference and prediction decided after frame k: for frame k+1 while the decision
  // does not lag yet (k ≤ lag), for frame k+1+lag once it does (from k = lag on; at k = lag
  // both). Search windows centred on rHc(k−1)·c (eq. 4.3) as many frames ahead; without
  // prediction the identity, which projects every point onto itself. A reference equal to
  // the one the board has stays there (thesis 4.2.2): only the prediction goes down.
  std::vector<int> targets;
  if (decision_lag_ == 0 || k <= decision_lag_) targets.push_back(k + 1);
  if (decision_lag_ > 0 && k >= decision_lag_) targets.push_back(k + 1 + decision_lag_);
  for (const int t : targets) {
    NextReference next;
    if (host_started_) {
      next.has_reference = true;
      next.reference = host_.reference();
      next.predicted = host_.prediction(t - k);
      next.image = next.reference.image;
      if (predict_) next.prediction = FixedHomography::from_double(row_major(next.predicted));
      const auto before = commands_.find(t - 1);
      const NextReference none;
      const NextReference& sent = before == commands_.end() ? none : before->second;
      next.keep_reference = keep_reference_ && sent.has_reference && same_pixels(sent.image, next.image);
      // The host may redraw its reference in place: the command keeps a copy of its own.
      // A kept reference has one already, the one sent before (nothing writes into it).
      next.image = next.keep_reference ? sent.image : next.image.clone();
    }
    commands_[t] = next;
  }
}

void RunSession::host_frame(int k, const cv::Mat& image, const AcceleratorOutput& acc, FrameRow& row,
                            std::vector<PairFate>& fates) {
  const auto command = commands_.find(k);
  const host::ReferenceImage& matched = command == commands_.end() ? host_.reference() : command->second.reference;
  const host::Homography predicted = command == commands_.end() ? host_.prediction() : command->second.predicted;
  const host::HostFrameResult hr =
      host_.process(k, image, acc.pairs, matched, predicted, acc.texture ? &*acc.texture : nullptr);
  row.host_wall_us = hr.host_wall_us;
  if (viz_)
    for (std::size_t i = 0; i < acc.pairs.size(); ++i)
      fates.push_back(hr.kept[i] ? PairFate::Kept : hr.outside[i] ? PairFate::OutsideWindow : PairFate::Rejected);
  row.ref_frame = hr.reference.frame;
  row.ref_source = hr.reference.source;
  row.pairs = static_cast<int>(acc.pairs.size());
  row.kept = hr.kept_count;
  row.rHc = hr.update.rHc;
  row.mHc = hr.update.mHc;
  row.status = hr.update.status;
  row.anchor_frame = hr.update.anchor;
  row.anchor_shift_px = hr.update.anchor_shift_px;
  for (std::size_t i = 0; i < acc.pairs.size(); ++i) {
    const host::AcceleratorPair& s = acc.pairs[i];
    PairRow p;
    p.frame = k;
    p.ref_frame = hr.reference.frame;
    p.ref_source = hr.reference.source;
    p.point = s.point;
    p.cx = s.cx;
    p.cy = s.cy;
    p.rx = s.rx;
    p.ry = s.ry;
    p.score_fixed = s.score_fixed;
    p.score = static_cast<double>(s.score_fixed) / static_cast<double>(widths::kScoreOne);
    p.texture_sim = hr.similarity[i];
    p.kept = hr.kept[i];
    out_.write_pair(p);
  }
  quality_.frame(k, image, acc.pairs, hr);
  totals_.outside_window += hr.outside_count;
  totals_.host_wall_us += hr.host_wall_us;
  const host::HostCpuTime& cpu = cpu_frame_;
  totals_.host_cpu.outlier_us += cpu.outlier_us;
  totals_.host_cpu.estimate_us += cpu.estimate_us;
  totals_.host_cpu.mosaic_us += cpu.mosaic_us;
  last_host_cpu_us_ = cpu.total_us();
  totals_.match_points += acc.corners;
  ++totals_.matched_frames;
}

void RunSession::record_frame(int k, const cv::Mat& image, const AcceleratorOutput& acc, const FrameTimingRow& timing,
                              const FrameNotes& notes) {
  begin();
  // The frame before is complete now: this frame's command has arrived.
  complete_pending(timing.ref_ready_us, timing.pci_bytes_down);
  totals_.converted_colour += notes.converted_colour;
  totals_.scaled_depth += notes.scaled_depth;
  totals_.resized += notes.resized;

  FrameRow row;
  row.frame = k;
  std::vector<PairFate> hr_fates;
  last_host_cpu_us_ = 0;
  row.corners = acc.corners;
  if (acc.dropped) {
    row.status = "dropped";
    row.pairs = 0;
  } else if (!host_started_) {
    // The first frame only seeds the mosaic and becomes the first reference.
    host_.first_frame(image);
    host_started_ = true;
    row.status = "initial";
    last_host_cpu_us_ = cpu_frame_.mosaic_us;
  } else {
    host_frame(k, image, acc, row, hr_fates);
  }
  decide_command(k);
  commands_.erase(commands_.begin(), commands_.upper_bound(k));  // frame k's is spent
  next_frame_ = k + 1;
  // What the frame's status word does not say: the input's conversions and a frame
  // without corners (flat or saturated), e.g. "ok (converted from 16-bit)",
  // "few_pairs (no corners)". report.json counts the status words alone.
  const std::string base_status = row.status;
  std::string note = frame_note(notes);
  if (!acc.dropped && acc.corners == 0) note += (note.empty() ? "" : "; ") + std::string("no corners");
  if (acc.dropped && !acc.drop_reason.empty()) note = acc.drop_reason + (note.empty() ? "" : "; ") + note;
  if (!note.empty()) row.status += " (" + note + ")";
  row.corner_cycles = timing.corner_cycles;
  row.match_cycles = timing.match_cycles;
  row.pci_us = timing.pci_us;
  row.frame_us = timing.frame_us;
  row.pci_bytes_down = timing.pci_bytes_down;
  row.pci_bytes_up = timing.pci_bytes_up;
  row.texture_cycles = timing.texture_cycles;
  row.host_cpu_us = last_host_cpu_us_;
  row.source = notes.source;
  sources_.push_back(notes.source);
  if (acc.dropped) {
    realtime_.dropped_by_reason[drop_reason_name(drop_reason_of_text(acc.drop_reason))]++;
  }
  pending_ = PendingRow{row, acc.dropped, timing.corner_end_us,
                        timing.at_host_us < 0 ? -1 : timing.at_host_us + last_host_cpu_us_, timing.capture_end_us};
  out_.flush();
  if (viz_) write_viz(k, image, acc, hr_fates, timing, row.status);
  if (verbose_)
    std::fprintf(stderr, "frame %d: %d corners, %d pairs, %d kept, %s, accelerator %.2f ms, host %.2f ms (model)\n", k,
                 row.corners, row.pairs, row.kept, row.status.c_str(), timing.frame_us / 1000.0,
                 last_host_cpu_us_ / 1000.0);

  ++totals_.frames;
  totals_.corners += row.corners;
  totals_.pairs += row.pairs;
  totals_.kept += row.kept;
  if (!acc.dropped) {  // a broken field's "end of field" is not the detector's read-out
    totals_.corner_us += timing.corner_us;
    ++totals_.corner_frames;
  }
  totals_.match_us += timing.match_us;
  totals_.texture_us += timing.texture_us;
  totals_.texture_cycles += timing.texture_cycles;
  totals_.pci_us += timing.pci_us;
  totals_.frame_us_sum += timing.frame_us;
  totals_.frame_us_max = std::max(totals_.frame_us_max, timing.frame_us);
  totals_.status[base_status]++;
  realtime_.bytes_down += timing.pci_bytes_down;
  realtime_.bytes_up += timing.pci_bytes_up;
}

void RunSession::complete_pending(double next_ref_ready_us, long long next_down_bytes) {
  if (!pending_) return;
  PendingRow& p = *pending_;
  FrameRow& row = p.row;
  // Frame k is on time when the board has the command for frame k+1 by the moment frame
  // k+1's corner list is ready, one period after frame k's, and the host has finished
  // frame k by the moment the command it decides is due: that one, or with a lagging
  // decision a period later (docs/timing.md).
  if (!p.dropped && p.host_end_us >= 0 && p.corner_end_us >= 0) {
    const double host_due = p.host_end_us - decision_lag_ * period_us_;
    const double done = std::max(host_due, next_ref_ready_us);
    const double deadline = p.corner_end_us + period_us_;
    row.latency_us = p.host_end_us - p.capture_end_us;
    row.slack_us = deadline - done;
    row.budget_met = *row.slack_us >= 0;
    realtime_.latency_us.push_back(*row.latency_us);
    realtime_.slack_us.push_back(*row.slack_us);
    if (next_ref_ready_us < 0) realtime_.without_next = row.frame;
    realtime_.next_down_bytes[row.frame] = next_down_bytes;
    if (!row.budget_met) ++realtime_.misses;
  } else {
    row.budget_met = false;
  }
  totals_.frames_budget_met += row.budget_met;
  realtime_.points.push_back({row.frame, row.latency_us.value_or(std::nan("")), row.slack_us.value_or(std::nan("")),
                              p.dropped, row.budget_met});
  out_.write_frame(row);
  out_.flush();
  pending_.reset();
}

namespace {
// Nearest-rank percentile of `v` (0 for none).
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}
// The slack's drift per frame over the run's second half: the least-squares slope over
// the processed frames, and its standard error. A steady loop's slack is not one value:
// a frame whose next command brings the reference image has less than one whose next
// command is the prediction alone, so each kind (the next command's bytes) has its own
// level and the slope is common to all (over few frames the slope is uncertain, and the
// error says by how much).
struct Drift {
  double slope = 0, stderr_ = 0;
};
// The last frame's slack, with no command after it, is not part of the loop's turn:
// `skip` leaves it out.
Drift slack_drift(const std::vector<RealtimePoint>& points, const std::map<int, long long>& next_down_bytes,
                  int offered, int skip) {
  std::vector<const RealtimePoint*> fit;
  std::map<long long, int> kinds;  // the next command's bytes -> its level's column
  for (const RealtimePoint& p : points)
    if (!p.dropped && p.frame >= offered / 2 && p.frame != skip) {
      fit.push_back(&p);
      const auto b = next_down_bytes.find(p.frame);
      kinds.emplace(b == next_down_bytes.end() ? -1 : b->second, 0);
    }
  int column = 1;
  for (auto& [bytes, c] : kinds) c = column++;
  Drift d;
  const auto n = static_cast<Eigen::Index>(fit.size()), m = static_cast<Eigen::Index>(column);
  if (n < m + 2) return d;
  // slack = slope · frame + level(kind); the frame centred for conditioning.
  const double mid = 0.5 * (fit.front()->frame + fit.back()->frame);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(n, m);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const RealtimePoint& p = *fit[static_cast<std::size_t>(i)];
    const auto b = next_down_bytes.find(p.frame);
    X(i, 0) = p.frame - mid;
    X(i, kinds.at(b == next_down_bytes.end() ? -1 : b->second)) = 1.0;
    y(i) = p.slack_us;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  if (qr.rank() < m) return d;  // one frame per kind or all frames equal: no slope to fit
  const Eigen::VectorXd beta = qr.solve(y);
  const double sse = (y - X * beta).squaredNorm();
  const Eigen::MatrixXd cov = (X.transpose() * X).inverse() * (sse / static_cast<double>(n - m));
  d.slope = beta(0);
  d.stderr_ = std::sqrt(std::max(0.0, cov(0, 0)));
  return d;
}
}  // namespace

nlohmann::json RunSession::realtime_json() const {
  const Realtime& rt = realtime_;
  const int offered = totals_.frames;
  int dropped = 0;
  for (const auto& [why, n] : rt.dropped_by_reason) dropped += n;
  const int processed = offered - dropped;
  const int on_time = processed - rt.misses;
  // Steady state: over the run's second half no frame is dropped and the slack does not
  // drift: its slope is within 1 µs per frame (1 ms over 1000 frames) or within twice
  // its standard error of zero. A frame late after a reference switch, whose lateness
  // does not grow, does not break it; a loop falling behind (0.27 ms per frame and more)
  // does, long before it drops.
  bool clean = true;
  for (const RealtimePoint& p : rt.points)
    if (p.frame >= offered / 2) clean = clean && !p.dropped;
  const Drift drift = slack_drift(rt.points, rt.next_down_bytes, offered, rt.without_next);
  const double span_s = offered * period_us_ * 1e-6;
  return {{"period_us", period_us_},
          {"deadline", decision_lag_ == 0
                           ? "the next frame's corner list ready: end of capture + corner read-out + one period"
                           : "the next frame's corner list ready: end of capture + corner read-out + one period; the "
                             "host's work on the frame one period later (host.decision_lag = 1)"},
          {"frames_offered", offered},
          {"frames_processed", processed},
          {"frames_dropped", dropped},
          {"dropped_by_reason", rt.dropped_by_reason},
          {"deadline_misses", rt.misses},
          {"frames_on_time", on_time},
          {"latency_us", {{"p50", percentile(rt.latency_us, 0.50)}, {"p95", percentile(rt.latency_us, 0.95)},
                          {"max", rt.latency_us.empty() ? 0.0 : *std::max_element(rt.latency_us.begin(), rt.latency_us.end())}}},
          {"slack_us", {{"min", rt.slack_us.empty() ? 0.0 : *std::min_element(rt.slack_us.begin(), rt.slack_us.end())},
                        {"p50", percentile(rt.slack_us, 0.50)}}},
          // Frames processed (and on time) per second of the camera's video.
          {"sustained_fps", span_s > 0 ? processed / span_s : 0.0},
          {"on_time_fps", span_s > 0 ? on_time / span_s : 0.0},
          {"slack_slope_us_per_frame", drift.slope},
          {"slack_slope_stderr_us_per_frame", drift.stderr_},
          {"steady_state", offered >= 4 && clean && std::fabs(drift.slope) < std::max(1.0, 2 * drift.stderr_)},
          {"pci_bytes_down_per_frame", offered ? static_cast<double>(rt.bytes_down) / offered : 0.0},
          {"pci_bytes_up_per_frame", offered ? static_cast<double>(rt.bytes_up) / offered : 0.0}};
}

void RunSession::write_viz(int k, const cv::Mat& image, const AcceleratorOutput& acc,
                           const std::vector<PairFate>& fates, const FrameTimingRow& timing,
                           const std::string& status) const {
  const std::filesystem::path dir = out_dir_ / "viz";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  // (Whether the frame met its deadline is known one frame later: frames.csv.)
  const std::string caption = fmt::format("frame {} ({}): accelerator busy {:.2f} ms, host {:.2f} ms (model)", k,
                                          status, timing.frame_us / 1000.0, last_host_cpu_us_ / 1000.0);
  const std::filesystem::path match = dir / fmt::format("match_{:04d}.png", k);
  if (!write_png(match.string(), draw_match_overlay(image, acc.pairs, fates, caption)))
    throw std::runtime_error(match.string() + ": cannot write");
  std::vector<TimelineBar> bars = {{"corner det.", timing.corner_us}, {"matching", timing.match_us},
                                   {"PCI", timing.pci_us}};
  const double waits = timing.frame_us - timing.corner_us - timing.match_us - timing.pci_us;
  if (waits > 0) bars.push_back({"fetch, waits", waits});
  bars.push_back({"host (model)", last_host_cpu_us_});
  const std::filesystem::path tl = dir / fmt::format("timeline_{:04d}.png", k);
  if (!write_png(tl.string(), draw_frame_timeline(bars, period_us_, caption)))
    throw std::runtime_error(tl.string() + ": cannot write");
}

void RunSession::finish(const std::string& model, double wall_s, bool interrupted, const std::string& error,
                        const nlohmann::json& stages, const nlohmann::json& extra) {
  begin(begin_keep_);
  complete_pending(-1, 0);  // the last frame: no command follows it
  const Totals& t = totals_;
  if (t.frames > 0 && host_started_) out_.write_mosaic(host_.controller().mosaic().image());
  nlohmann::json r;
  r["config"] = cfg_.to_json();

  const int matched = std::max(1, t.matched_frames);
  nlohmann::json st = {
      {"corner", {{"us_per_frame", t.corner_frames ? t.corner_us / t.corner_frames : 0.0}}},
      {"match",
       {{"us", t.match_us / matched}, {"points_per_frame", static_cast<double>(t.match_points) / matched}}},
      {"pci", {{"us", t.frames ? t.pci_us / t.frames : 0.0}}},
      {"frame",
       {{"us_mean", t.frames ? t.frame_us_sum / t.frames : 0.0},
        {"us_max", t.frame_us_max},
        {"budget_us", period_us_},
        {"frames_within_budget", t.frames_budget_met}}},
      {"host",
       {{"wall_us_per_frame", t.matched_frames ? t.host_wall_us / t.matched_frames : 0.0},
        // The CPU model (host.cpu_speedup, thesis table 6.9 scaled), per processed frame.
        {"model",
         {{"cpu_speedup_vs_k7_1300", cpu_speedup_},
          {"outlier_us", t.host_cpu.outlier_us / matched},
          {"estimate_us", t.host_cpu.estimate_us / matched},
          {"mosaic_us", t.host_cpu.mosaic_us / matched},
          {"us_per_frame", t.host_cpu.total_us() / matched}}}}}};
  if (texture_on_board(cfg_))
    st["texture"] = {{"where", "board"},
                     {"cycles_per_frame", static_cast<double>(t.texture_cycles) / matched},
                     {"us_per_frame", t.texture_us / matched}};
  if (stages.is_object()) st.merge_patch(stages);  // (a null patch would replace everything)
  r["stages"] = st;
  r["partition"] = {{"texture", cfg_.get_string("partition.texture")}};
  r["sim"] = {{"model", model},
              {"frames", t.frames},
              {"simulated_us", t.frames * period_us_},
              {"wall_s", wall_s},
              {"frames_per_wall_second", wall_s > 0 ? t.frames / wall_s : 0.0},
              {"peak_rss_mb", peak_rss_mb()},
              {"interrupted", interrupted}};
  r["results"] = {{"corners", t.corners},
                  {"pairs", t.pairs},
                  {"outside_window", t.outside_window},  // dropped by host.window_margin
                  {"kept", t.kept},
                  {"status", t.status}};
  // What the run read: the frames (each one's file is also frames.csv's `source`), the
  // ground truth, the config file and a checksum of the resolved configuration; what
  // the frames needed to become 8-bit grey of the configured size.
  nlohmann::json input = inputs_;
  input["frames"] = sources_.size();
  input["files"] = sources_;
  input["config_sha256"] = config_sha256(cfg_);
  input["colour_converted_frames"] = t.converted_colour;
  input["depth_scaled_frames"] = t.scaled_depth;
  input["resized_frames"] = t.resized;
  r["input"] = input;
  if (host_started_ && !host_.controller().mosaic().empty()) {
    const cv::Point off = host_.controller().mosaic().offset();
    const cv::Mat& img = host_.controller().mosaic().image();
    r["mosaic"] = {{"offset", {off.x, off.y}},
                   {"size", {img.cols, img.rows}},
                   {"pixels_written", host_.controller().mosaic().pixels_written()}};
  } else {
    r["mosaic"] = {{"offset", {0, 0}}, {"size", {0, 0}}, {"pixels_written", 0}};
  }
  if (quality_.enabled()) r["quality"] = quality_.summary();
  r["realtime"] = realtime_json();
  if (!realtime_.points.empty()) {  // latency and slack over the whole run
    RealtimeStyle style;
    style.period_us = period_us_;
    write_realtime_png(out_dir_ / "realtime.png", realtime_.points, style);
  }
  try {  // the resource model (docs/resources.md)
    const ResourceInputs ri = resource_inputs(cfg_);
    r["resources"] = resources_json(ri, estimate_resources(ri));
  } catch (const std::invalid_argument& e) {
    r["resources"] = {{"error", e.what()}};
  }
  r["timing_closure"] = timing_closure_json(cfg_);  // the clocks against their maxima (docs/resources.md)
  if (extra.is_object()) r.merge_patch(extra);
  if (!error.empty()) r["error"] = error;
  std::vector<std::string> outputs = out_.written(extra_outputs_);
  outputs.push_back("report.json");
  std::sort(outputs.begin(), outputs.end());
  r["outputs"] = outputs;
  out_.write_report(r);
}

}  // namespace uwme::app
