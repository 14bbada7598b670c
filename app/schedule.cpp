#include "app/schedule.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "app/chart_text.h"
#include "app/input.h"
#include "app/png_io.h"

namespace uwme::app {

namespace fs = std::filesystem;

namespace {

constexpr const char* kHeader = "frame,stage,start_us,end_us";

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = line.find(',', begin);
    cells.push_back(trim(line.substr(begin, comma == std::string_view::npos ? std::string_view::npos : comma - begin)));
    if (comma == std::string_view::npos) return cells;
    begin = comma + 1;
  }
}

// from_chars: locale-independent, and the whole cell must be the number.
template <typename T>
bool parse_number(std::string_view cell, T& value) {
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  return r.ec == std::errc() && r.ptr == cell.data() + cell.size() && !cell.empty();
}

const std::map<std::string, cv::Scalar>& stage_colours() {
  // Okabe–Ito-like hues (BGR), distinguishable with the common colour-vision
  // deficiencies and none of them the budget line's red.
  static const std::map<std::string, cv::Scalar> colours = {
      {"capture", {178, 114, 0}},         // blue
      {"corner", {0, 159, 230}},          // orange
      {"reference_down", {233, 180, 86}}, // sky blue
      {"fetch", {66, 200, 230}},          // yellow
      {"match", {115, 158, 0}},           // bluish green
      {"texture", {64, 64, 64}},          // near black (partition.texture = board)
      {"pairs_up", {167, 121, 204}},      // reddish purple
      {"image_up", {189, 103, 148}},      // purple
      {"host", {75, 86, 140}},            // brown
  };
  return colours;
}

// Font sizes chosen for 1600 px wide pictures viewed scaled down on a page.
constexpr double kLaneFont = 0.55, kSmallFont = 0.45, kFrameFont = 0.5, kTitleFont = 0.8;
constexpr int kTopMargin = 96, kBottomMargin = 64, kRightMargin = 28;

using chart::kFont;
using chart::nice_step;
using chart::put_text;
using chart::text_size;

std::string format_period(double us) { return fmt::format("{:g} ms", us / 1000.0); }

}  // namespace

const std::vector<std::string>& schedule_stages() {
  static const std::vector<std::string> stages = {"capture", "corner",   "reference_down", "fetch", "match",
                                                  "texture", "pairs_up", "image_up",       "host"};
  return stages;
}

cv::Scalar schedule_stage_colour(const std::string& stage) {
  const auto& colours = stage_colours();
  const auto it = colours.find(stage);
  return it == colours.end() ? cv::Scalar(150, 150, 150) : it->second;
}

// ---------------------------------------------------------------------------- CSV

void write_schedule_csv(const fs::path& path, const std::vector<ScheduleEntry>& entries) {
  std::string text = std::string(kHeader) + "\n";
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const ScheduleEntry& e = entries[i];
    if (e.stage.empty() || e.stage.find_first_of(",\"\r\n") != std::string::npos)
      throw std::invalid_argument(fmt::format("schedule entry {} (frame {}): stage '{}' cannot be a CSV cell", i,
                                              e.frame, e.stage));
    // What read_schedule_csv would refuse is refused here, where the writer is known.
    if (e.frame < 0) throw std::invalid_argument(fmt::format("schedule entry {}: negative frame {}", i, e.frame));
    if (!std::isfinite(e.start_us) || !std::isfinite(e.end_us) || e.end_us < e.start_us)
      throw std::invalid_argument(fmt::format("schedule entry {} (frame {}, {}): times {}..{} us", i, e.frame,
                                              e.stage, e.start_us, e.end_us));
    // "{}" is fmt's shortest representation that reads back to the same double, and
    // fmt never uses the locale's decimal separator.
    text += fmt::format("{},{},{},{}\n", e.frame, e.stage, e.start_us, e.end_us);
  }
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(fmt::format("{}: cannot create ({})", path.string(), std::strerror(errno)));
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !written) throw std::runtime_error(fmt::format("{}: write failed", path.string()));
}

std::vector<ScheduleEntry> read_schedule_csv(const fs::path& path) {
  std::ifstream in(path);
  if (!in) {
    std::error_code ec;
    throw InputError(fmt::format("{}: cannot open the schedule{}", path.string(),
                                 fs::exists(path, ec) ? "" : " (no such file)"));
  }
  std::string line;
  if (!std::getline(in, line))
    throw InputError(fmt::format("{}: empty (expected the header '{}')", path.string(), kHeader));
  if (trim(line) != kHeader)
    throw InputError(fmt::format("{}:1: expected the header '{}', got '{}'", path.string(), kHeader, trim(line)));

  std::vector<ScheduleEntry> entries;
  for (int number = 2; std::getline(in, line); ++number) {
    if (trim(line).empty()) continue;
    const auto bad = [&](const std::string& why) {
      return InputError(fmt::format("{}:{}: {} in '{}'", path.string(), number, why, trim(line)));
    };
    const auto cells = split_commas(line);
    if (cells.size() != 4)
      throw bad(fmt::format("expected 4 fields (frame,stage,start_us,end_us), got {}", cells.size()));
    ScheduleEntry e;
    if (!parse_number(cells[0], e.frame) || e.frame < 0)
      throw bad(fmt::format("frame '{}' is not a non-negative integer", cells[0]));
    if (cells[1].empty()) throw bad("empty stage");
    e.stage = std::string(cells[1]);
    if (!parse_number(cells[2], e.start_us) || !std::isfinite(e.start_us))
      throw bad(fmt::format("start_us '{}' is not a number", cells[2]));
    if (!parse_number(cells[3], e.end_us) || !std::isfinite(e.end_us))
      throw bad(fmt::format("end_us '{}' is not a number", cells[3]));
    if (e.end_us < e.start_us) throw bad(fmt::format("end_us {} is before start_us {}", e.end_us, e.start_us));
    entries.push_back(std::move(e));
  }
  if (in.bad()) throw InputError(fmt::format("{}: read error", path.string()));
  return entries;
}

// ------------------------------------------------------------------------- layout

double ScheduleLayout::x_of(double t_us) const {
  return plot.x + (t_us - t0_us) * plot.width / (t1_us - t0_us);
}

int ScheduleLayout::lane_of(const std::string& stage) const {
  const auto it = std::find(lanes.begin(), lanes.end(), stage);
  return it == lanes.end() ? -1 : static_cast<int>(it - lanes.begin());
}

cv::Rect ScheduleLayout::bar_rect(const ScheduleEntry& e) const {
  const int lane = lane_of(e.stage);
  // Visible when it overlaps the window; one that only touches an end is not.
  const bool instant = e.end_us <= e.start_us;
  const bool visible = instant ? e.start_us >= t0_us && e.start_us <= t1_us : e.end_us > t0_us && e.start_us < t1_us;
  if (lane < 0 || !visible) return {};
  const cv::Rect& row = lane_rects[lane];
  int x0 = cvRound(x_of(std::max(e.start_us, t0_us)));
  int x1 = cvRound(x_of(std::min(e.end_us, t1_us)));
  // Short stages (the corner read-out is < 1 % of a frame) stay visible as 2 px.
  if (x1 - x0 < 2) x1 = x0 + 2;
  x1 = std::min(x1, plot.x + plot.width);
  x0 = std::min(x0, x1 - 2);
  // Bars leave a gap above and below so that neighbouring lanes do not touch.
  const int inset = std::max(3, cvRound(row.height * 0.18));
  return {x0, row.y + inset, x1 - x0, row.height - 2 * inset};
}

ScheduleLayout layout_schedule(const std::vector<ScheduleEntry>& entries, const ScheduleStyle& style) {
  if (entries.empty()) throw std::invalid_argument("schedule: no entries to draw");
  if (style.width < 400) throw std::invalid_argument(fmt::format("schedule: width {} is below 400 px", style.width));
  if (style.lane_height < 16)
    throw std::invalid_argument(fmt::format("schedule: lane height {} is below 16 px", style.lane_height));
  if (!(style.period_us > 0)) throw std::invalid_argument("schedule: the frame period must be positive");
  const double period = style.period_us;
  const double budget = style.budget_us > 0 ? style.budget_us : period;

  ScheduleLayout L;
  // Lanes: the known stages in their order, then any other stage in order of appearance.
  for (const auto& stage : schedule_stages())
    if (std::any_of(entries.begin(), entries.end(), [&](const ScheduleEntry& e) { return e.stage == stage; }))
      L.lanes.push_back(stage);
  for (const auto& e : entries)
    if (L.lane_of(e.stage) < 0) L.lanes.push_back(e.stage);

  // Budget: corner, match and PCI must fit in one period after the field's last pixel
  // (the frames.csv budget_met test), so the clock starts at the end of capture; a
  // frame without a capture entry starts it at its earliest entry.
  std::map<int, double> earliest, capture_end;
  for (const auto& e : entries) {
    const auto it = earliest.emplace(e.frame, e.start_us).first;
    it->second = std::min(it->second, e.start_us);
    if (e.stage == "capture") {
      const auto c = capture_end.emplace(e.frame, e.end_us).first;
      c->second = std::max(c->second, e.end_us);
    }
  }
  for (const auto& [frame, start] : earliest) {
    const auto c = capture_end.find(frame);
    L.budgets.push_back({frame, (c == capture_end.end() ? start : c->second) + budget});
  }

  // Window.
  const int min_frame = earliest.begin()->first, max_frame = earliest.rbegin()->first;
  const int first = style.first_frame.value_or(min_frame);
  const int last = style.frames > 0 ? first + style.frames - 1 : std::max(first, max_frame);
  double t0 = first * period, t1 = (last + 1) * period;
  for (const auto& e : entries)
    if (e.frame >= first && e.frame <= last) {
      t0 = std::min(t0, e.start_us);
      t1 = std::max(t1, e.end_us);
    }
  for (const auto& b : L.budgets)
    if (b.frame >= first && b.frame <= last) t1 = std::max(t1, b.end_us);
  L.first_frame = first;
  L.last_frame = last;
  L.t0_us = style.t0_us.value_or(t0);
  L.t1_us = style.t1_us.value_or(t1);
  if (!(L.t1_us > L.t0_us) || !std::isfinite(L.t0_us) || !std::isfinite(L.t1_us))
    throw std::invalid_argument(fmt::format("schedule: empty time window {}..{} us", L.t0_us, L.t1_us));

  // Geometry: the lane names set the left margin.
  int name_width = 0;
  for (const auto& lane : L.lanes) name_width = std::max(name_width, text_size(lane, kLaneFont).width);
  const int left = std::max(100, name_width + 24);
  const int plot_height = static_cast<int>(L.lanes.size()) * style.lane_height;
  L.size = {style.width, kTopMargin + plot_height + kBottomMargin};
  L.plot = {left, kTopMargin, style.width - left - kRightMargin, plot_height};
  for (std::size_t i = 0; i < L.lanes.size(); ++i)
    L.lane_rects.emplace_back(L.plot.x, L.plot.y + static_cast<int>(i) * style.lane_height, L.plot.width,
                              style.lane_height);
  return L;
}

// -------------------------------------------------------------------------- draw

cv::Mat draw_schedule(const std::vector<ScheduleEntry>& entries, const ScheduleStyle& style) {
  const ScheduleLayout L = layout_schedule(entries, style);
  const double period = style.period_us;
  const double budget = style.budget_us > 0 ? style.budget_us : period;
  cv::Mat img(L.size, CV_8UC3, style.background);
  const cv::Scalar text_colour(40, 40, 40), faint_text(100, 100, 100), separator(230, 230, 230);
  const int plot_right = L.plot.x + L.plot.width, plot_bottom = L.plot.y + L.plot.height;

  // Lane rows and names.
  for (std::size_t i = 0; i < L.lanes.size(); ++i) {
    const cv::Rect& row = L.lane_rects[i];
    cv::line(img, {row.x, row.y}, {plot_right - 1, row.y}, separator, 1);
    const cv::Size ts = text_size(L.lanes[i], kLaneFont);
    put_text(img, L.lanes[i], {L.plot.x - 12 - ts.width, row.y + (row.height + ts.height) / 2}, kLaneFont, text_colour);
  }

  // Frame period lines (dashed, behind the bars) and their "frame k" labels.
  const int first_k = static_cast<int>(std::ceil(L.t0_us / period - 1e-9));
  const int last_k = static_cast<int>(std::floor(L.t1_us / period + 1e-9));
  const double period_px = period * L.plot.width / (L.t1_us - L.t0_us);
  const int label_every =
      std::max(1, static_cast<int>(std::ceil((text_size("frame 0000", kFrameFont).width + 8) / period_px)));
  for (int k = first_k; k <= last_k; ++k) {
    const int x = cvRound(L.x_of(k * period));
    for (int y = L.plot.y - 14; y < plot_bottom; y += 10)  // dashes of 6 px, gaps of 4 px
      cv::line(img, {x, y}, {x, std::min(y + 5, plot_bottom - 1)}, style.grid_colour, 1, cv::LINE_8);
    const std::string label = fmt::format("frame {}", k);
    if (k % label_every == 0 && x + 4 + text_size(label, kFrameFont).width <= plot_right)
      put_text(img, label, {x + 4, L.plot.y - 26}, kFrameFont, faint_text);
  }

  // Bars, labelled with their frame number: inside at the left end of a bar more than
  // twice as wide as the label (so that the bar's middle keeps its colour), else, when
  // frames are wide enough not to crowd, just right of the bar if the lane is free
  // there (reference_down k runs in period k-1, so its number matters).
  const bool crowded = period_px < 100;
  std::vector<std::vector<int>> lane_starts(L.lanes.size());
  for (const auto& e : entries) {
    const cv::Rect r = L.bar_rect(e);
    if (!r.empty()) lane_starts[L.lane_of(e.stage)].push_back(r.x);
  }
  for (auto& starts : lane_starts) std::sort(starts.begin(), starts.end());
  for (const auto& e : entries) {
    const cv::Rect r = L.bar_rect(e);
    if (r.empty()) continue;
    const cv::Scalar colour = schedule_stage_colour(e.stage);
    cv::rectangle(img, r, colour, cv::FILLED, cv::LINE_8);
    if (r.width >= 4) cv::rectangle(img, r, colour * 0.65, 1, cv::LINE_8);
    const std::string label = std::to_string(e.frame);
    const cv::Size ts = text_size(label, kSmallFont);
    if (r.height < ts.height + 4) continue;
    const int baseline = r.y + (r.height + ts.height) / 2;
    if (r.width > 2 * ts.width + 10) {
      const double luminance = 0.114 * colour[0] + 0.587 * colour[1] + 0.299 * colour[2];
      put_text(img, label, {r.x + 4, baseline}, kSmallFont,
               luminance < 150 ? cv::Scalar(255, 255, 255) : cv::Scalar(20, 20, 20));
    } else if (!crowded) {
      const auto& starts = lane_starts[L.lane_of(e.stage)];
      const auto next = std::upper_bound(starts.begin(), starts.end(), r.x);
      const int free_until = next == starts.end() ? plot_right : std::min(plot_right, *next);
      if (r.x + r.width + 4 + ts.width + 4 <= free_until)
        put_text(img, label, {r.x + r.width + 4, baseline}, kSmallFont, faint_text);
    }
  }

  // Budget ends, over the bars so that an overrun shows.
  int last_label_right = std::numeric_limits<int>::min();
  for (const auto& b : L.budgets) {
    if (b.end_us < L.t0_us || b.end_us > L.t1_us) continue;
    const int x = cvRound(L.x_of(b.end_us));
    cv::line(img, {x, L.plot.y - 16}, {x, plot_bottom - 1}, style.budget_colour, crowded ? 1 : 2, cv::LINE_8);
    const std::string label = fmt::format("budget {}", b.frame);
    const cv::Size ts = text_size(label, kSmallFont);
    const int lx = x - 5 - ts.width;
    if (lx >= L.plot.x && lx > last_label_right + 6) {
      put_text(img, label, {lx, L.plot.y - 6}, kSmallFont, style.budget_colour);
      last_label_right = x;
    }
  }

  // Time axis in ms. Steps of 1-2-5 ms below half a period divide 40 ms; above, the
  // step is a 1-2-5 multiple of the period so that ticks fall on frame lines.
  const double range_ms = (L.t1_us - L.t0_us) / 1000.0, period_ms = period / 1000.0;
  const double raw_step = range_ms / std::max(2.0, L.plot.width / 90.0);
  const double step = raw_step >= period_ms / 2 ? period_ms * nice_step(raw_step / period_ms) : nice_step(raw_step);
  cv::line(img, {L.plot.x, plot_bottom}, {plot_right, plot_bottom}, text_colour, 1);
  cv::line(img, {L.plot.x, L.plot.y}, {L.plot.x, plot_bottom}, text_colour, 1);
  int last_tick_right = std::numeric_limits<int>::min();
  const long long first_tick = static_cast<long long>(std::ceil(L.t0_us / 1000.0 / step - 1e-9));
  const long long last_tick = static_cast<long long>(std::floor(L.t1_us / 1000.0 / step + 1e-9));
  for (long long i = first_tick; i <= last_tick; ++i) {
    const double t = i * step;  // ms, multiplied rather than summed so that labels stay exact
    const int x = cvRound(L.x_of(t * 1000.0));
    cv::line(img, {x, plot_bottom}, {x, plot_bottom + 6}, text_colour, 1);
    const std::string label = chart::tick_label(t, step);
    const cv::Size ts = text_size(label, kSmallFont);
    if (x - ts.width / 2 > last_tick_right + 8 && x + ts.width / 2 < L.size.width) {
      put_text(img, label, {x - ts.width / 2, plot_bottom + 10 + ts.height + 4}, kSmallFont, text_colour);
      last_tick_right = x + ts.width / 2;
    }
  }
  const std::string caption = "simulated time (ms)";
  put_text(img, caption, {L.plot.x + (L.plot.width - text_size(caption, kLaneFont).width) / 2, L.size.height - 12},
           kLaneFont, text_colour);

  // Title and what the lines mean.
  put_text(img, style.title, {L.plot.x, 30}, kTitleFont, text_colour, 2);
  // The selected frames; for an explicit window, the frames that have a bar in it.
  int shown_first = L.first_frame, shown_last = L.last_frame;
  if (style.t0_us || style.t1_us) {
    shown_first = std::numeric_limits<int>::max();
    shown_last = std::numeric_limits<int>::min();
    for (const auto& e : entries)
      if (!L.bar_rect(e).empty()) {
        shown_first = std::min(shown_first, e.frame);
        shown_last = std::max(shown_last, e.frame);
      }
  }
  const std::string frames = shown_first > shown_last ? "no entries in this window"
                             : shown_first == shown_last ? fmt::format("frame {}", shown_first)
                                                         : fmt::format("frames {}-{}", shown_first, shown_last);
  put_text(img,
           fmt::format("{}; dashed: frame period {}; red: budget end = capture end + {}", frames,
                       format_period(period), format_period(budget)),
           {L.plot.x, 54}, kSmallFont, faint_text);
  return img;
}

void write_schedule_files(const std::filesystem::path& dir, const std::vector<ScheduleEntry>& entries,
                          double period_us, int frames) {
  if (entries.empty()) return;
  write_schedule_csv(dir / "schedule.csv", entries);
  ScheduleStyle style;
  style.period_us = period_us;
  style.first_frame = 0;
  style.frames = std::min(4, frames);
  if (!write_png((dir / "schedule.png").string(), draw_schedule(entries, style)))
    throw std::runtime_error((dir / "schedule.png").string() + ": cannot write");
}

std::vector<ScheduleEntry> loop_schedule_entries(const timing::LoopSchedule& loop, int frames) {
  std::vector<ScheduleEntry> board, host;
  auto add = [](std::vector<ScheduleEntry>& to, int k, const char* stage, timing::Ps t0, timing::Ps t1) {
    if (t0 >= 0 && t1 >= t0) to.push_back({k, stage, timing::us_of(t0), timing::us_of(t1)});
  };
  for (int k = 0; k < frames; ++k) {
    const timing::LoopFrame& f = loop.frame(k);
    add(board, k, "capture", f.capture_start, f.capture_end);
    add(board, k, "corner", f.capture_end, f.corner_end);
    add(board, k, "reference_down", f.ref_down_start, f.ref_down_end);
    if (f.first_start >= 0) {
      add(board, k, "fetch", f.release, f.first_start);
      add(board, k, "match", f.first_start, f.last_result);
      add(board, k, "texture", f.last_result, f.texture_end);  // partition.texture = board
    }
    add(board, k, "pairs_up", f.pairs_up_start, f.pairs_up_end);
    add(board, k, "image_up", f.image_up_start, f.image_up_end);
    add(host, k, "host", f.host_start, f.host_end);
  }
  board.insert(board.end(), host.begin(), host.end());
  return board;
}

}  // namespace uwme::app
