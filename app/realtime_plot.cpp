#include "app/realtime_plot.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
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

// ---------------------------------------------------------------------------- CSV

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// The cells of one RFC 4180 record (csv_cell quotes a cell holding a comma, a quote or
// a line break). `open` is set when the record's last quoted cell is not closed: the
// record goes on on the next line.
std::vector<std::string> split_record(std::string_view record, bool& open) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < record.size(); ++i) {
    const char c = record[i];
    if (quoted) {
      if (c != '"') cells.back() += c;
      else if (i + 1 < record.size() && record[i + 1] == '"') cells.back() += record[++i];
      else quoted = false;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  open = quoted;
  for (auto& cell : cells) cell = std::string(trim(cell));
  return cells;
}

bool parse_int(std::string_view cell, int& value) {
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  return !cell.empty() && r.ec == std::errc() && r.ptr == cell.data() + cell.size();
}

bool parse_finite(std::string_view cell, double& value) {
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  return !cell.empty() && r.ec == std::errc() && r.ptr == cell.data() + cell.size() && std::isfinite(value);
}

constexpr const char* kColumns[] = {"frame", "status", "budget_met", "latency_us", "slack_us"};
enum Column { kFrame, kStatus, kBudgetMet, kLatency, kSlack, kColumnCount };

// The index of each needed column in the header; throws naming the missing ones.
std::array<std::size_t, kColumnCount> find_columns(const std::vector<std::string>& header, const fs::path& path) {
  std::array<std::size_t, kColumnCount> index{};
  std::string missing;
  for (int c = 0; c < kColumnCount; ++c) {
    const auto it = std::find(header.begin(), header.end(), kColumns[c]);
    if (it == header.end()) missing += fmt::format("{}{}", missing.empty() ? "" : ", ", kColumns[c]);
    index[c] = static_cast<std::size_t>(it - header.begin());
  }
  if (!missing.empty())
    throw InputError(fmt::format("{}:1: the header has no column {} (frames.csv of a run: docs/outputs.md)",
                                 path.string(), missing));
  return index;
}

RealtimePoint parse_row(const std::vector<std::string>& cells, const std::array<std::size_t, kColumnCount>& index,
                        const std::string& where) {
  const auto bad = [&](const std::string& why) { return InputError(where + ": " + why); };
  const auto& cell = [&](Column c) -> const std::string& { return cells[index[c]]; };
  RealtimePoint p;
  if (!parse_int(cell(kFrame), p.frame) || p.frame < 0)
    throw bad(fmt::format("frame '{}' is not a non-negative integer", cell(kFrame)));
  if (cell(kBudgetMet) != "0" && cell(kBudgetMet) != "1")
    throw bad(fmt::format("budget_met '{}' is not 0 or 1", cell(kBudgetMet)));
  p.dropped = cell(kStatus).rfind("dropped", 0) == 0;
  p.on_time = !p.dropped && cell(kBudgetMet) == "1";
  if (p.dropped) {
    p.latency_us = p.slack_us = std::numeric_limits<double>::quiet_NaN();
    return p;
  }
  for (const Column c : {kLatency, kSlack}) {
    double& value = c == kLatency ? p.latency_us : p.slack_us;
    if (cell(c).empty()) throw bad(fmt::format("empty {} on a frame that is not dropped", kColumns[c]));
    if (!parse_finite(cell(c), value)) throw bad(fmt::format("{} '{}' is not a finite number", kColumns[c], cell(c)));
  }
  return p;
}

// ------------------------------------------------------------------------ drawing

constexpr double kAxisFont = 0.45, kLabelFont = 0.55, kTitleFont = 0.8;
constexpr int kTop = 96, kGap = 44, kBottom = 52, kLeft = 84, kRight = 28;

using chart::kFont;
using chart::nice_step;
using chart::put_text;
using chart::text_size;

// lo … hi holding the values, `always` and a margin of 6 % of the span on either side.
std::pair<double, double> value_range(const std::vector<double>& values, std::initializer_list<double> always) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const double v : values) lo = std::min(lo, v), hi = std::max(hi, v);
  for (const double v : always) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(hi > lo)) hi = lo + 1000;
  const double margin = 0.06 * (hi - lo);
  return {lo - margin, hi + margin};
}

const cv::Scalar kText(40, 40, 40), kFaint(100, 100, 100), kGrid(235, 235, 235);

// One panel's frame, horizontal grid and ms ticks on the left, and its name above it.
void draw_panel_axes(cv::Mat& img, const cv::Rect& plot, double lo_us, double hi_us, const std::string& name) {
  const auto y_of = [&](double us) { return plot.y + plot.height - (us - lo_us) * plot.height / (hi_us - lo_us); };
  const double step = nice_step((hi_us - lo_us) / 1000.0 / std::max(2.0, plot.height / 30.0));
  const long long first = static_cast<long long>(std::ceil(lo_us / 1000.0 / step - 1e-9));
  const long long last = static_cast<long long>(std::floor(hi_us / 1000.0 / step + 1e-9));
  for (long long i = first; i <= last; ++i) {
    const double ms = i * step;
    const int y = cvRound(y_of(ms * 1000.0));
    cv::line(img, {plot.x + 1, y}, {plot.x + plot.width - 1, y}, kGrid, 1);
    cv::line(img, {plot.x - 6, y}, {plot.x, y}, kText, 1);
    const std::string label = chart::tick_label(ms, step);
    const cv::Size ts = text_size(label, kAxisFont);
    put_text(img, label, {plot.x - 10 - ts.width, y + ts.height / 2}, kAxisFont, kText);
  }
  cv::rectangle(img, plot, kText, 1);
  put_text(img, name, {plot.x, plot.y - 9}, kLabelFont, kText);
}

// Frame numbers under the lower panel, ticks under both.
void draw_frame_axis(cv::Mat& img, const RealtimeLayout& L) {
  const int count = L.last_frame - L.first_frame + 1;
  const double step = std::max(1.0, nice_step(count / std::max(2.0, L.slack_plot.width / 80.0)));
  const long long first = static_cast<long long>(std::ceil(L.first_frame / step - 1e-9));
  for (long long i = first; i * step <= L.last_frame; ++i) {
    const int frame = static_cast<int>(i * step), x = cvRound(L.x_of(frame));
    for (const cv::Rect* plot : {&L.latency_plot, &L.slack_plot}) {
      const int bottom = plot->y + plot->height;
      cv::line(img, {x, bottom}, {x, bottom + 5}, kText, 1);
    }
    const std::string label = std::to_string(frame);
    const cv::Size ts = text_size(label, kAxisFont);
    put_text(img, label, {x - ts.width / 2, L.slack_plot.y + L.slack_plot.height + 10 + ts.height}, kAxisFont,
             kText);
  }
  const std::string caption = "frame";
  const cv::Size ts = text_size(caption, kLabelFont);
  put_text(img, caption, {L.slack_plot.x + (L.slack_plot.width - ts.width) / 2, L.size.height - 8}, kLabelFont,
           kText);
}

void dashed_hline(cv::Mat& img, const cv::Rect& plot, int y, const cv::Scalar& colour) {
  for (int x = plot.x + 1; x < plot.x + plot.width - 1; x += 10)
    cv::line(img, {x, y}, {std::min(x + 5, plot.x + plot.width - 2), y}, colour, 1, cv::LINE_8);
}

// One panel's series: lines between consecutive frames that are not dropped, then a
// marker per frame (orange when the deadline was missed), over the lines.
void draw_series(cv::Mat& img, const std::vector<RealtimePoint>& points, const RealtimeLayout& L,
                 const RealtimeStyle& style, bool latency) {
  const auto y_of = [&](const RealtimePoint& p) { return latency ? L.y_latency(p.latency_us) : L.y_slack(p.slack_us); };
  const RealtimePoint* previous = nullptr;
  for (const std::size_t i : L.shown) {
    const RealtimePoint& p = points[i];
    if (p.dropped) {
      previous = nullptr;
      continue;
    }
    if (previous && p.frame == previous->frame + 1)
      cv::line(img, {cvRound(L.x_of(previous->frame)), cvRound(y_of(*previous))},
               {cvRound(L.x_of(p.frame)), cvRound(y_of(p))}, style.series_colour, 1, cv::LINE_8);
    previous = &p;
  }
  const int r = L.marker_radius();
  for (const bool missed : {false, true})  // misses last, on top
    for (const std::size_t i : L.shown) {
      const RealtimePoint& p = points[i];
      if (p.dropped || (!p.on_time) != missed) continue;
      const cv::Point centre(cvRound(L.x_of(p.frame)), cvRound(y_of(p)));
      cv::circle(img, centre, missed ? r + 1 : r, missed ? style.missed_colour : style.series_colour, cv::FILLED,
                 cv::LINE_8);
    }
}

struct Counts {
  int frames = 0, dropped = 0, missed = 0, min_slack_frame = -1;
  double min_slack_us = std::numeric_limits<double>::infinity();
};

Counts count_window(const std::vector<RealtimePoint>& points, const RealtimeLayout& L) {
  Counts c;
  for (const std::size_t i : L.shown) {
    const RealtimePoint& p = points[i];
    ++c.frames;
    if (p.dropped) {
      ++c.dropped;
      continue;
    }
    if (!p.on_time) ++c.missed;
    if (p.slack_us < c.min_slack_us) c.min_slack_us = p.slack_us, c.min_slack_frame = p.frame;
  }
  return c;
}

void draw_title(cv::Mat& img, const std::vector<RealtimePoint>& points, const RealtimeLayout& L,
                const RealtimeStyle& style) {
  const Counts c = count_window(points, L);
  put_text(img, style.title, {L.latency_plot.x, 30}, kTitleFont, kText, 2);
  const std::string window = L.first_frame == L.last_frame ? fmt::format("frame {}", L.first_frame)
                                                           : fmt::format("frames {}-{}", L.first_frame, L.last_frame);
  const std::string least = c.min_slack_frame < 0 ? "no frame matched"
                                                  : fmt::format("min slack {:.2f} ms (frame {})",
                                                                c.min_slack_us / 1000.0, c.min_slack_frame);
  std::string line = fmt::format("{}: {} frames, {} dropped, {} missed deadlines, {}", window, c.frames, c.dropped,
                                 c.missed, least);
  cv::Point at(L.latency_plot.x, 58);
  put_text(img, line, at, kAxisFont, kFaint);
  // The legend, right-aligned on the same line.
  struct Item {
    cv::Scalar colour;
    std::string text;
  };
  const Item items[] = {{style.series_colour, "frame"}, {style.missed_colour, "deadline missed"},
                        {style.dropped_colour, "dropped"}, {style.period_colour, "period / zero"}};
  int x = L.latency_plot.x + L.latency_plot.width;
  for (auto it = std::rbegin(items); it != std::rend(items); ++it) {
    x -= text_size(it->text, kAxisFont).width;
    put_text(img, it->text, {x, at.y}, kAxisFont, kText);
    x -= 22;
    cv::rectangle(img, cv::Rect(x, at.y - 10, 14, 10), it->colour, cv::FILLED);
    x -= 18;
  }
}

}  // namespace

std::vector<RealtimePoint> read_realtime_csv(const fs::path& path) {
  std::ifstream in(path);
  if (!in) {
    std::error_code ec;
    throw InputError(fmt::format("{}: cannot open frames.csv{}", path.string(),
                                 fs::exists(path, ec) ? "" : " (no such file)"));
  }
  std::string line;
  if (!std::getline(in, line)) throw InputError(fmt::format("{}: empty (expected frames.csv's header)", path.string()));
  bool open = false;
  const auto header = split_record(line, open);
  const auto index = find_columns(header, path);

  std::vector<RealtimePoint> points;
  for (int number = 2; std::getline(in, line); ++number) {
    if (trim(line).empty()) continue;
    const int first_line = number;
    std::string record = line;
    auto cells = split_record(record, open);
    while (open && std::getline(in, line)) {  // a quoted line break: the record goes on
      ++number;
      record += "\n" + line;
      cells = split_record(record, open);
    }
    const std::string where = fmt::format("{}:{}", path.string(), first_line);
    if (open) throw InputError(where + ": a quoted cell is not closed");
    if (cells.size() != header.size())
      throw InputError(fmt::format("{}: expected {} fields as in the header, got {}", where, header.size(),
                                   cells.size()));
    points.push_back(parse_row(cells, index, where));
  }
  if (in.bad()) throw InputError(fmt::format("{}: read error", path.string()));
  return points;
}

// ------------------------------------------------------------------------- layout

double RealtimeLayout::frame_width() const {
  return static_cast<double>(latency_plot.width) / (last_frame - first_frame + 1);
}

double RealtimeLayout::x_of(int frame) const { return latency_plot.x + (frame - first_frame + 0.5) * frame_width(); }

double RealtimeLayout::y_latency(double us) const {
  const cv::Rect& p = latency_plot;
  return p.y + p.height - (us - latency_lo_us) * p.height / (latency_hi_us - latency_lo_us);
}

double RealtimeLayout::y_slack(double us) const {
  const cv::Rect& p = slack_plot;
  return p.y + p.height - (us - slack_lo_us) * p.height / (slack_hi_us - slack_lo_us);
}

int RealtimeLayout::marker_radius() const {
  const double w = frame_width();
  return w >= 10 ? 3 : w >= 4 ? 2 : 1;
}

RealtimeLayout layout_realtime(const std::vector<RealtimePoint>& points, const RealtimeStyle& style) {
  if (points.empty()) throw std::invalid_argument("realtime: no frames to draw");
  if (style.width < 400 || style.height < 300)
    throw std::invalid_argument(fmt::format("realtime: image {}×{} is below 400×300", style.width, style.height));
  if (!(style.period_us > 0) || !std::isfinite(style.period_us))
    throw std::invalid_argument("realtime: the frame period must be positive");
  if (style.first_frame && *style.first_frame < 0)
    throw std::invalid_argument(fmt::format("realtime: first frame {} is negative", *style.first_frame));
  if (style.frames < 0) throw std::invalid_argument(fmt::format("realtime: {} frames", style.frames));

  RealtimeLayout L;
  const auto [min_it, max_it] = std::minmax_element(
      points.begin(), points.end(), [](const RealtimePoint& a, const RealtimePoint& b) { return a.frame < b.frame; });
  L.first_frame = style.first_frame.value_or(min_it->frame);
  L.last_frame = style.frames > 0 ? L.first_frame + style.frames - 1 : std::max(L.first_frame, max_it->frame);
  std::vector<double> latency, slack;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const RealtimePoint& p = points[i];
    if (p.frame < L.first_frame || p.frame > L.last_frame) continue;
    L.shown.push_back(i);
    if (!p.dropped && std::isfinite(p.latency_us)) latency.push_back(p.latency_us);
    if (!p.dropped && std::isfinite(p.slack_us)) slack.push_back(p.slack_us);
  }
  if (L.shown.empty())
    throw std::invalid_argument(fmt::format("realtime: no frame in the window {}-{}", L.first_frame, L.last_frame));
  std::stable_sort(L.shown.begin(), L.shown.end(),
                   [&](std::size_t a, std::size_t b) { return points[a].frame < points[b].frame; });
  std::tie(L.latency_lo_us, L.latency_hi_us) = value_range(latency, {0.0, style.period_us});
  std::tie(L.slack_lo_us, L.slack_hi_us) = value_range(slack, {0.0});

  L.size = {style.width, style.height};
  const int panel_height = (style.height - kTop - kGap - kBottom) / 2;
  L.latency_plot = {kLeft, kTop, style.width - kLeft - kRight, panel_height};
  L.slack_plot = {kLeft, kTop + panel_height + kGap, style.width - kLeft - kRight, panel_height};
  return L;
}

// -------------------------------------------------------------------------- draw

cv::Mat draw_realtime(const std::vector<RealtimePoint>& points, const RealtimeStyle& style) {
  const RealtimeLayout L = layout_realtime(points, style);
  cv::Mat img(L.size, CV_8UC3, style.background);
  draw_panel_axes(img, L.latency_plot, L.latency_lo_us, L.latency_hi_us,
                  fmt::format("latency (ms): end of the field's capture to the host's result; dashed: the frame "
                              "period, {:g} ms", style.period_us / 1000.0));
  draw_panel_axes(img, L.slack_plot, L.slack_lo_us, L.slack_hi_us,
                  "slack (ms): deadline minus the time the frame's loop turn was done (below 0: missed)");
  draw_frame_axis(img, L);
  // Dropped frames: a red line across both panels, 2 … 6 px wide, behind the data.
  const int drop_width = std::clamp(cvRound(L.frame_width() * 0.6), 2, 6);
  for (const std::size_t i : L.shown) {
    if (!points[i].dropped) continue;
    const int x = cvRound(L.x_of(points[i].frame)) - drop_width / 2;
    for (const cv::Rect* plot : {&L.latency_plot, &L.slack_plot})
      cv::rectangle(img, cv::Rect(x, plot->y + 1, drop_width, plot->height - 2) & cv::Rect(plot->x + 1, plot->y,
                    plot->width - 2, plot->height), style.dropped_colour, cv::FILLED);
  }
  dashed_hline(img, L.latency_plot, cvRound(L.y_latency(style.period_us)), style.period_colour);
  cv::line(img, {L.slack_plot.x + 1, cvRound(L.y_slack(0))}, {L.slack_plot.x + L.slack_plot.width - 2,
           cvRound(L.y_slack(0))}, style.period_colour, 1, cv::LINE_8);
  draw_series(img, points, L, style, true);
  draw_series(img, points, L, style, false);
  draw_title(img, points, L, style);
  return img;
}

void write_realtime_png(const fs::path& png, const std::vector<RealtimePoint>& points, const RealtimeStyle& style) {
  if (points.empty()) return;
  const cv::Mat picture = draw_realtime(points, style);
  if (png.has_parent_path()) {
    std::error_code ec;  // imwrite reports a folder that cannot be made
    fs::create_directories(png.parent_path(), ec);
  }
  if (png.extension() != ".png")
    throw std::runtime_error(fmt::format("{}: cannot write the picture (PNG only: a name ending in .png)", png.string()));
  if (!write_png(png.string(), picture)) throw std::runtime_error(fmt::format("{}: cannot write the picture", png.string()));
}

}  // namespace uwme::app
