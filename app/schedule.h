#pragma once
// The frame schedule (thesis fig. 6.15, "Task scheduling for solving the correspondence
// problem"): when each stage of each frame ran, in simulated time, as schedule.csv and
// as a Gantt chart drawn with OpenCV (docs/schedule.md).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "reference_model/loop_schedule.h"

namespace uwme::app {

struct ScheduleEntry {
  int frame = 0;
  std::string stage;  // one of schedule_stages(), or any other name (drawn after them)
  double start_us = 0, end_us = 0;  // simulated time
};

// The stages in lane order, top to bottom: capture, corner, reference_down, fetch,
// match, pairs_up, image_up, host.
const std::vector<std::string>& schedule_stages();

// A stage's bar colour (BGR). Stages not in schedule_stages() are grey.
cv::Scalar schedule_stage_colour(const std::string& stage);

// Header `frame,stage,start_us,end_us`, one row per entry, numbers in the C locale and
// in the shortest form that reads back exactly. Throws std::invalid_argument for an
// entry read_schedule_csv would refuse (empty stage or one with a comma, quote or
// newline, negative frame, non-finite time, end before start) and std::runtime_error
// naming the file if it cannot be written.
void write_schedule_csv(const std::filesystem::path& path, const std::vector<ScheduleEntry>& entries);

// Reads what write_schedule_csv wrote. Throws InputError (app/input.h) as "FILE: why"
// for a missing file or header, and "FILE:LINE: why" for a bad row (field count,
// non-numeric or negative frame, non-numeric or non-finite time, end before start).
// Blank lines are skipped.
std::vector<ScheduleEntry> read_schedule_csv(const std::filesystem::path& path);

// A run's schedule.csv and schedule.png (its first four frames) in `dir`; nothing when
// `entries` is empty. Throws std::runtime_error naming a file that cannot be written.
void write_schedule_files(const std::filesystem::path& dir, const std::vector<ScheduleEntry>& entries,
                          double period_us, int frames);

// The reference model's schedule (reference_model/loop_schedule.h) of frames 0 … frames−1
// as the SystemC views record theirs (docs/schedule.md).
std::vector<ScheduleEntry> loop_schedule_entries(const timing::LoopSchedule& loop, int frames);

struct ScheduleStyle {
  int width = 1600;       // image width; the height follows from the lane count
  int lane_height = 44;   // 8 lanes: 1600 × 500
  double period_us = 40000;  // frame period: grid lines at k · period_us, frame k from k · period_us
  double budget_us = 0;      // 0: period_us. Frame k's budget ends budget_us after its capture ends
  // The time window. Default: every frame present. first_frame / frames select frames
  // (frames 0: up to the last present) and the window spans their periods and their
  // entries; t0_us / t1_us each set that end exactly. Entries of other frames inside
  // the window are drawn too (clipped), as they share the hardware.
  std::optional<int> first_frame;
  int frames = 0;
  std::optional<double> t0_us, t1_us;
  std::string title = "Task scheduling for solving the correspondence problem";
  cv::Scalar background{255, 255, 255};
  cv::Scalar grid_colour{190, 190, 190};    // frame period lines (dashed)
  cv::Scalar budget_colour{0, 0, 220};      // budget end lines (red, BGR)
};

// Where things are in the picture, so that a test can check pixels against the mapping.
struct ScheduleLayout {
  cv::Size size;                    // image size
  cv::Rect plot;                    // the lanes' area
  double t0_us = 0, t1_us = 1;      // the time window, plot.x .. plot.x + plot.width
  int first_frame = 0, last_frame = 0;  // the frames selected (ScheduleStyle::first_frame, frames)
  std::vector<std::string> lanes;   // stage of each lane, top to bottom
  std::vector<cv::Rect> lane_rects; // full rows of plot, one per lane
  struct Budget {
    int frame;
    double end_us;
  };
  std::vector<Budget> budgets;      // one per frame with entries (the red lines)

  // Pixel column (fractional) of simulated time t_us; cvRound gives the drawn column.
  double x_of(double t_us) const;
  // Lane index of a stage, -1 when it has no lane.
  int lane_of(const std::string& stage) const;
  // The bar of an entry, clipped to the plot (empty when outside the window).
  cv::Rect bar_rect(const ScheduleEntry& e) const;
};

// Throws std::invalid_argument for no entries, a non-positive width, lane height or
// period, or an empty window.
ScheduleLayout layout_schedule(const std::vector<ScheduleEntry>& entries, const ScheduleStyle& style);

// The Gantt chart (8-bit BGR): one lane per stage present in `entries`, bars labelled
// with their frame number when wide enough, dashed lines every frame period labelled
// "frame k", a red line at each frame's budget end, a time axis in ms, lane names and
// a title. Throws like layout_schedule.
cv::Mat draw_schedule(const std::vector<ScheduleEntry>& entries, const ScheduleStyle& style = {});

}  // namespace uwme::app
