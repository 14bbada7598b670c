#include "systemc_modules/matcher/matcher_lt.h"

#include "reference_model/timing.h"

namespace uwme::tlmv {

MatchFrameLt MatcherLt::match(const cv::Mat& current, const cv::Mat& reference, const std::vector<Corner>& corners,
                              const FixedHomography& prediction) const {
  MatchFrameLt out;
  if (corners.empty()) return out;
  const MatchParams& m = params_.match;
  const int p = search_half(m), a = corr_half(m);
  out.results.reserve(corners.size());
  for (const Corner& c : corners) {
    const cv::Point centre = clamp_search_centre(prediction.project(c.x, c.y), p, reference.cols, reference.rows);
    out.results.push_back(match_point(current, reference, {c.x, c.y}, centre, m));
  }
  const MatchResult& first = out.results.front();
  out.fetch_cycles = window_words(first.cx - a, m.corr_window) + window_words(first.sx - p, m.search_window) +
                     kFetchOverheadCycles;
  const auto t_pe = static_cast<std::uint64_t>(timing::array_cycles_per_point(m.array, m.corr_window, m.search_window));
  const auto points = static_cast<std::uint64_t>(corners.size());
  out.cycles_per_point = t_pe;
  if (m.arrays > 1) {
    std::vector<std::int64_t> words;
    words.reserve(out.results.size());
    for (const MatchResult& r : out.results)
      words.push_back(timing::point_load_words(r.cx, r.sx, m.corr_window, m.search_window));
    const timing::LaneSchedule ls = timing::lane_schedule(words, static_cast<std::int64_t>(t_pe), m.arrays, m.corr_window);
    out.array_cycles = static_cast<std::uint64_t>(ls.array_cycles);
    out.match_cycles = static_cast<std::uint64_t>(ls.match_cycles);
  } else {
    out.array_cycles = (points - 1) * t_pe;
    out.match_cycles = points * t_pe + static_cast<std::uint64_t>(timing::ppe_latency_cycles(m.corr_window)) +
                       static_cast<std::uint64_t>(timing::kPairHandOverCycles);
  }
  return out;
}

}  // namespace uwme::tlmv
