#include "app/viz.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

namespace uwme::app {

namespace {
const cv::Scalar kGreen(60, 200, 60), kRed(50, 50, 230), kOrange(0, 150, 255), kWhite(255, 255, 255),
    kBlack(0, 0, 0), kGrey(110, 110, 110);

void caption_bar(cv::Mat& img, const std::string& text) {
  cv::rectangle(img, {0, 0}, {img.cols, 22}, kBlack, cv::FILLED);
  cv::putText(img, text, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kWhite, 1, cv::LINE_AA);
}
}  // namespace

cv::Mat draw_match_overlay(const cv::Mat& current, const std::vector<host::AcceleratorPair>& pairs,
                           const std::vector<PairFate>& fate, const std::string& caption) {
  constexpr int kScale = 2;  // vectors of a few pixels need room
  cv::Mat grey, bgr;
  if (current.channels() == 1) grey = current;
  else cv::cvtColor(current, grey, cv::COLOR_BGR2GRAY);
  if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);
  cv::resize(grey, grey, {}, kScale, kScale, cv::INTER_NEAREST);
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  cv::Mat out(bgr.rows + 22, bgr.cols, CV_8UC3, kBlack);
  bgr.copyTo(out(cv::Rect(0, 22, bgr.cols, bgr.rows)));
  const auto at = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(x * kScale + kScale / 2.0)),
                     static_cast<int>(std::lround(y * kScale + kScale / 2.0)) + 22);
  };
  int kept = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const PairFate f = i < fate.size() ? fate[i] : PairFate::Rejected;
    const cv::Scalar colour = f == PairFate::Kept ? kGreen : f == PairFate::Rejected ? kRed : kOrange;
    kept += f == PairFate::Kept;
    const auto& p = pairs[i];
    cv::circle(out, at(p.cx, p.cy), 3, colour, 1, cv::LINE_AA);
    cv::arrowedLine(out, at(p.cx, p.cy), at(p.rx, p.ry), colour, 1, cv::LINE_AA, 0, 0.25);
  }
  caption_bar(out, fmt::format("{}  |  {} pairs: {} kept (green), rejected (red), outside window (orange)", caption,
                               pairs.size(), kept));
  return out;
}

cv::Mat draw_frame_timeline(const std::vector<TimelineBar>& bars, double period_us, const std::string& caption) {
  constexpr int kW = 720, kLabel = 120, kRow = 22, kTop = 30;
  double total = 0;
  for (const auto& b : bars) total += std::max(0.0, b.us);
  const double span = std::max(period_us, total) * 1.05;
  const int h = kTop + kRow * static_cast<int>(bars.size()) + 30;
  cv::Mat img(h, kW, CV_8UC3, kWhite);
  const auto x_of = [&](double us) { return kLabel + static_cast<int>((kW - kLabel - 10) * us / span); };
  double t = 0;
  const cv::Scalar colours[] = {{180, 120, 60}, {60, 160, 60}, {40, 140, 220}, {140, 86, 75}, {160, 60, 160}};
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const int y = kTop + kRow * static_cast<int>(i);
    cv::putText(img, bars[i].stage, {6, y + 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kBlack, 1, cv::LINE_AA);
    const double d = std::max(0.0, bars[i].us);
    cv::rectangle(img, {x_of(t), y + 3}, {std::max(x_of(t + d), x_of(t) + 1), y + kRow - 3},
                  colours[i % std::size(colours)], cv::FILLED);
    const std::string label = fmt::format("{:.2f} ms", d / 1000.0);
    const bool inside = x_of(t + d) + 70 > kW;  // no room on the right: inside the bar, in white
    cv::putText(img, label, {inside ? std::max(x_of(t) + 4, x_of(t + d) - 64) : x_of(t + d) + 4, y + 15},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, inside ? kWhite : kGrey, 1, cv::LINE_AA);
    t += d;
  }
  const int xb = x_of(period_us);
  cv::line(img, {xb, kTop - 4}, {xb, h - 22}, kRed, 2);
  cv::putText(img, fmt::format("{:.0f} ms frame period", period_us / 1000.0), {std::max(kLabel, xb - 130), h - 8},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, kRed, 1, cv::LINE_AA);
  cv::putText(img, fmt::format("sum {:.2f} ms", total / 1000.0), {kLabel, h - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              kBlack, 1, cv::LINE_AA);
  caption_bar(img, caption);
  return img;
}

}  // namespace uwme::app
