#pragma once
// The long run's real-time behaviour (docs/schedule.md, "The long run: latency and
// slack"): each frame's latency and slack from frames.csv, drawn with OpenCV as two
// panels over the frame number, so that a schedule that drifts (the slack shrinking a
// little every frame until frames are dropped, then jumping back: a saw-tooth) shows at
// a glance over a thousand frames.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace uwme::app {

// One frame of frames.csv. Times are simulated µs; latency and slack are NaN for a
// dropped frame (frames.csv leaves those cells empty).
struct RealtimePoint {
  int frame = 0;
  double latency_us = 0;  // end of the field's capture … the host's result for it
  double slack_us = 0;    // the frame's deadline − the time its loop turn was done (< 0: missed)
  bool dropped = false;   // status starts with "dropped"
  bool on_time = true;    // budget_met: the deadline was met (false for a dropped frame)
};

// Reads frames.csv by its header's names: frame, status, budget_met, latency_us and
// slack_us (other columns, in any order, are ignored; cells may be RFC 4180 quoted).
// Throws InputError (app/input.h) as "FILE: why" for a missing file or header, and
// "FILE:LINE: why" for a header without those columns or a bad row: a frame that is not
// a non-negative integer, budget_met not 0 or 1, a latency or slack that is not a finite
// number, or empty on a row that is not dropped. A dropped row's latency and slack are
// NaN whatever its cells hold. Blank lines are skipped.
std::vector<RealtimePoint> read_realtime_csv(const std::filesystem::path& path);

struct RealtimeStyle {
  int width = 1600, height = 600;  // the image; two panels share it
  double period_us = 40000;        // the frame period: a dashed line on the latency panel
  // The frames drawn: first_frame … first_frame + frames − 1. Default: every frame
  // present (first_frame: the first present; frames 0: up to the last present).
  std::optional<int> first_frame;
  int frames = 0;
  std::string title = "Real-time behaviour: latency and slack per frame";
  cv::Scalar background{255, 255, 255};
  cv::Scalar series_colour{178, 114, 0};   // the frames' markers and lines (blue, BGR)
  cv::Scalar missed_colour{0, 159, 230};   // deadline missed, not dropped (orange)
  cv::Scalar dropped_colour{0, 0, 220};    // dropped frames: a red line across both panels
  cv::Scalar period_colour{90, 90, 90};    // the frame period (dashed) and zero lines
};

// Where things are in the picture, so that a test can check pixels against the mapping.
struct RealtimeLayout {
  cv::Size size;
  cv::Rect latency_plot, slack_plot;  // the two panels, the same x extent
  int first_frame = 0, last_frame = 0;  // the window (RealtimeStyle::first_frame, frames)
  // Each panel's value range in µs, bottom … top: the data in the window, 0, and on the
  // latency panel the period, with a margin.
  double latency_lo_us = 0, latency_hi_us = 1, slack_lo_us = 0, slack_hi_us = 1;
  std::vector<std::size_t> shown;  // indices of the points in the window, by frame

  // Pixel column (fractional) of a frame's centre: frames are equal columns.
  double x_of(int frame) const;
  double frame_width() const;  // pixels per frame
  // Pixel row (fractional) of a value on each panel; cvRound gives the drawn row.
  double y_latency(double us) const;
  double y_slack(double us) const;
  // A frame's marker radius in pixels (1 … 3, from the frame width).
  int marker_radius() const;
};

// Throws std::invalid_argument for no points, an image below 400×300, a non-positive
// period, a negative first frame, a negative frame count, or a window with no point in it.
RealtimeLayout layout_realtime(const std::vector<RealtimePoint>& points, const RealtimeStyle& style = {});

// The picture (8-bit BGR, style.width × style.height): above, the latency per frame in
// ms with the dashed period line; below, the slack per frame in ms with the zero line.
// A frame is a marker joined to the next by a line (broken at dropped frames); missed
// deadlines are orange markers, dropped frames red lines across both panels. Frame
// numbers on the shared x axis, ms on each y axis, a title and a line of counts (frames,
// dropped, misses, the least slack and its frame). Throws like layout_realtime.
cv::Mat draw_realtime(const std::vector<RealtimePoint>& points, const RealtimeStyle& style = {});

// Draws every point with `style` into `png` (its folder created). No points: nothing is
// written. Throws std::runtime_error naming the file if it cannot be written, and
// std::invalid_argument like layout_realtime for a bad style.
void write_realtime_png(const std::filesystem::path& png, const std::vector<RealtimePoint>& points,
                        const RealtimeStyle& style = {});

}  // namespace uwme::app
