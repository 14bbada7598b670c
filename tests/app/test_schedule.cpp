// The frame schedule (docs/schedule.md): schedule.csv written and read back exactly,
// bad rows named by file and line, the Gantt chart's pixels checked against the
// layout's time mapping, and `uwme-sim schedule` as a user runs it.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "app/input.h"
#include "app/schedule.h"
#include "tests/app/cli_runner.h"

namespace fs = std::filesystem;
using uwme::app::draw_schedule;
using uwme::app::layout_schedule;
using uwme::app::read_schedule_csv;
using uwme::app::schedule_stage_colour;
using uwme::app::ScheduleEntry;
using uwme::app::ScheduleLayout;
using uwme::app::ScheduleStyle;
using uwme::app::write_schedule_csv;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("uwme_schedule_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

cv::Vec3b bgr(const cv::Scalar& s) {
  return {static_cast<uchar>(s[0]), static_cast<uchar>(s[1]), static_cast<uchar>(s[2])};
}

cv::Vec3b pixel(const cv::Mat& img, double x, int y) { return img.at<cv::Vec3b>(y, cvRound(x)); }

int count_colour(const cv::Mat& img, const cv::Scalar& colour) {
  const cv::Vec3b c = bgr(colour);
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) n += img.at<cv::Vec3b>(y, x) == c;
  return n;
}

constexpr double kPeriod = 40000;

// Three frames with three stages, given out of lane order. Bars stay clear of the frame
// lines (k · period) so that those can be checked where no bar covers them.
std::vector<ScheduleEntry> synthetic_schedule() {
  std::vector<ScheduleEntry> entries;
  for (int k = 0; k < 3; ++k) {
    const double t = k * kPeriod;
    entries.push_back({k, "host", t + 31000, t + 36000});
    entries.push_back({k, "match", t + 20000, t + 30000});
    entries.push_back({k, "capture", t, t + 15000});
  }
  return entries;
}

// Budget ends 38 ms after capture: inside the next frame's capture bar, away from its
// middle and its ends.
ScheduleStyle synthetic_style() {
  ScheduleStyle style;
  style.budget_us = 38000;
  return style;
}

}  // namespace

// ------------------------------------------------------------------------------ CSV

TEST(ScheduleCsv, RoundTripIsExact) {
  const fs::path file = temp_dir("roundtrip") / "schedule.csv";
  // Times that a fixed number of digits would not reproduce, and a stage of the RTL's
  // own that has no lane of its own yet.
  const std::vector<ScheduleEntry> entries = {
      {0, "capture", 0, 18432},
      {0, "corner", 18432, 18432 + 2634 / 8.0},
      {1, "match", 58851.123456789012, 58851.123456789012 + 22600.0 / 3},
      {1, "pairs_up", 0.1 + 0.2, 0.1 + 0.2 + 1e-9},
      {12345, "dma_extra", 3.6e9, 3.6e9 + 1},
  };
  write_schedule_csv(file, entries);
  std::ifstream in(file);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "frame,stage,start_us,end_us");

  const auto back = read_schedule_csv(file);
  ASSERT_EQ(back.size(), entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    EXPECT_EQ(back[i].frame, entries[i].frame) << i;
    EXPECT_EQ(back[i].stage, entries[i].stage) << i;
    EXPECT_EQ(back[i].start_us, entries[i].start_us) << i;
    EXPECT_EQ(back[i].end_us, entries[i].end_us) << i;
  }
}

TEST(ScheduleCsv, EmptyScheduleIsJustTheHeader) {
  const fs::path file = temp_dir("empty") / "schedule.csv";
  write_schedule_csv(file, {});
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "frame,stage,start_us,end_us\n");
  EXPECT_TRUE(read_schedule_csv(file).empty());
}

TEST(ScheduleCsv, UnwritableFileIsNamed) {
  const fs::path file = temp_dir("unwritable") / "no_such_folder" / "schedule.csv";
  try {
    write_schedule_csv(file, {{0, "capture", 0, 1}});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

TEST(ScheduleCsv, EntriesThatCannotBeRowsAreRefused) {
  const fs::path file = temp_dir("refused") / "schedule.csv";
  EXPECT_THROW(write_schedule_csv(file, {{0, "a,b", 0, 1}}), std::invalid_argument);
  EXPECT_THROW(write_schedule_csv(file, {{0, "", 0, 1}}), std::invalid_argument);
  EXPECT_THROW(write_schedule_csv(file, {{0, "host", 0, std::numeric_limits<double>::infinity()}}),
               std::invalid_argument);
  EXPECT_THROW(write_schedule_csv(file, {{-1, "host", 0, 1}}), std::invalid_argument);
  EXPECT_THROW(write_schedule_csv(file, {{0, "host", 2, 1}}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(file));  // nothing half-written
}

TEST(ScheduleCsv, MissingFileIsNamed) {
  const fs::path file = temp_dir("missing") / "schedule.csv";
  try {
    read_schedule_csv(file);
    FAIL() << "no error";
  } catch (const uwme::app::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

TEST(ScheduleCsv, WrongHeaderIsLine1) {
  const fs::path file = temp_dir("header") / "schedule.csv";
  write_text(file, "frame,stage,start,end\n0,capture,0,1\n");
  try {
    read_schedule_csv(file);
    FAIL() << "no error";
  } catch (const uwme::app::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string() + ":1:"), std::string::npos) << e.what();
  }
}

class ScheduleBadRow : public ::testing::TestWithParam<const char*> {};

// The bad row is on line 4, after a good row and a blank line (blank lines count).
TEST_P(ScheduleBadRow, IsNamedByFileAndLine) {
  const fs::path file = temp_dir("bad_row") / "schedule.csv";
  write_text(file, std::string("frame,stage,start_us,end_us\n0,capture,0,18432\n\n") + GetParam() + "\n1,host,1,2\n");
  try {
    read_schedule_csv(file);
    FAIL() << "accepted '" << GetParam() << "'";
  } catch (const uwme::app::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string() + ":4:"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Rows, ScheduleBadRow,
                         ::testing::Values("0,capture,0",              // too few fields
                                           "0,capture,0,1,2",          // too many
                                           "x,capture,0,1",            // frame not a number
                                           "-1,capture,0,1",           // negative frame
                                           "1.5,capture,0,1",          // frame not an integer
                                           "0,,0,1",                   // no stage
                                           "0,capture,abc,1",          // start not a number
                                           "0,capture,0,1ms",          // trailing junk
                                           "0,capture,0,nan",          // not finite
                                           "0,capture,0,inf",          // not finite
                                           "0,capture,0,1e999",        // out of range
                                           "0,capture,100,50"));       // ends before it starts

// ----------------------------------------------------------------------- the chart

TEST(ScheduleChart, LanesFollowTheStageOrderAndAbsentStagesHaveNone) {
  const auto entries = synthetic_schedule();
  const ScheduleLayout layout = layout_schedule(entries, synthetic_style());
  EXPECT_EQ(layout.lanes, (std::vector<std::string>{"capture", "match", "host"}));
  ASSERT_EQ(layout.lane_rects.size(), 3u);
  EXPECT_LT(layout.lane_rects[0].y, layout.lane_rects[1].y);
  EXPECT_LT(layout.lane_rects[1].y, layout.lane_rects[2].y);
  EXPECT_EQ(layout.lane_of("corner"), -1);

  const cv::Mat img = draw_schedule(entries, synthetic_style());
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.size(), layout.size);
  for (const char* absent : {"corner", "reference_down", "fetch", "pairs_up", "image_up"})
    EXPECT_EQ(count_colour(img, schedule_stage_colour(absent)), 0) << absent;
  // Fewer lanes, shorter picture: all nine stages (texture with the unit on the board)
  // take 9 lanes, 6 more than these 3.
  std::vector<ScheduleEntry> all;
  for (const auto& stage : uwme::app::schedule_stages()) all.push_back({0, stage, 0, 1000});
  const ScheduleLayout full = layout_schedule(all, {});
  EXPECT_EQ(full.lanes, uwme::app::schedule_stages());
  EXPECT_EQ(full.size.height - layout.size.height, 6 * ScheduleStyle{}.lane_height);
}

TEST(ScheduleChart, BarsHaveTheirStageColourAndBackgroundAroundThem) {
  const auto entries = synthetic_schedule();
  const ScheduleStyle style = synthetic_style();
  const ScheduleLayout layout = layout_schedule(entries, style);
  const cv::Mat img = draw_schedule(entries, style);
  const cv::Vec3b background = bgr(style.background);
  ASSERT_NE(bgr(schedule_stage_colour("capture")), background);
  for (const auto& e : entries) {
    const int lane = layout.lane_of(e.stage);
    ASSERT_GE(lane, 0) << e.stage;
    const cv::Rect& row = layout.lane_rects[lane];
    const int cy = row.y + row.height / 2;
    const double x0 = layout.x_of(e.start_us), x1 = layout.x_of(e.end_us);
    SCOPED_TRACE(testing::Message() << "frame " << e.frame << " " << e.stage);
    EXPECT_EQ(pixel(img, (x0 + x1) / 2, cy), bgr(schedule_stage_colour(e.stage)));
    EXPECT_EQ(pixel(img, x1 + 2, cy), background);  // right of the bar
    if (e.start_us > layout.t0_us) {  // left of the bar, unless that is the axis
      EXPECT_EQ(pixel(img, x0 - 2, cy), background);
    }
    EXPECT_EQ(pixel(img, (x0 + x1) / 2, row.y + 2), background);  // above, still in the lane
    EXPECT_EQ(pixel(img, (x0 + x1) / 2, row.y + row.height - 2), background);  // below
  }
}

TEST(ScheduleChart, TimeMapsLinearlyOntoThePlot) {
  const auto entries = synthetic_schedule();
  const ScheduleLayout layout = layout_schedule(entries, synthetic_style());
  // Default window: from frame 0's start to past the last entry and the last budget end.
  EXPECT_EQ(layout.t0_us, 0.0);
  EXPECT_EQ(layout.t1_us, 2 * kPeriod + 15000 + 38000);
  EXPECT_DOUBLE_EQ(layout.x_of(layout.t0_us), layout.plot.x);
  EXPECT_DOUBLE_EQ(layout.x_of(layout.t1_us), layout.plot.x + layout.plot.width);
  EXPECT_DOUBLE_EQ(layout.x_of((layout.t0_us + layout.t1_us) / 2), layout.plot.x + layout.plot.width / 2.0);
  EXPECT_GT(layout.plot.width, 1200);  // most of the 1600 px are time
}

TEST(ScheduleChart, FrameLinesAreAtMultiplesOfThePeriod) {
  const auto entries = synthetic_schedule();
  const ScheduleStyle style = synthetic_style();
  const ScheduleLayout layout = layout_schedule(entries, style);
  const cv::Mat img = draw_schedule(entries, style);
  // The match and host lanes are free at k · period; count the dashed line's pixels there.
  const int y0 = layout.lane_rects[1].y + 1, y1 = layout.lane_rects[2].y + layout.lane_rects[2].height;
  const auto grid_pixels = [&](int x) {
    int n = 0;
    for (int y = y0; y < y1; ++y) n += img.at<cv::Vec3b>(y, x) == bgr(style.grid_colour);
    return n;
  };
  for (int k = 1; k <= 3; ++k) {  // k = 0 is the plot's left edge, drawn over by the axis
    const int x = cvRound(layout.x_of(k * kPeriod));
    SCOPED_TRACE(k);
    EXPECT_GT(grid_pixels(x), (y1 - y0) / 3);  // dashed: about half the rows
    EXPECT_EQ(grid_pixels(x - 3), 0);
    EXPECT_EQ(grid_pixels(x + 3), 0);
  }
  EXPECT_EQ(grid_pixels(cvRound(layout.x_of(kPeriod / 2))), 0);
}

TEST(ScheduleChart, BudgetEndsAreRedLinesOverTheBars) {
  const auto entries = synthetic_schedule();
  const ScheduleStyle style = synthetic_style();
  const ScheduleLayout layout = layout_schedule(entries, style);
  const cv::Mat img = draw_schedule(entries, style);
  ASSERT_EQ(layout.budgets.size(), 3u);
  for (const auto& b : layout.budgets) EXPECT_EQ(b.end_us, b.frame * kPeriod + 15000 + 38000);
  // Frame 0's budget ends inside frame 1's capture bar: the red line crosses it.
  const cv::Rect& capture = layout.lane_rects[0];
  const double x = layout.x_of(layout.budgets[0].end_us);
  EXPECT_EQ(pixel(img, x, capture.y + capture.height / 2), bgr(style.budget_colour));
  EXPECT_EQ(pixel(img, x, layout.lane_rects[2].y + 2), bgr(style.budget_colour));
  EXPECT_EQ(pixel(img, x - 4, capture.y + capture.height / 2), bgr(schedule_stage_colour("capture")));
}

TEST(ScheduleChart, FrameSelectionSetsTheWindow) {
  const auto entries = synthetic_schedule();
  ScheduleStyle style = synthetic_style();
  style.first_frame = 1;
  style.frames = 1;
  const ScheduleLayout layout = layout_schedule(entries, style);
  EXPECT_EQ(layout.t0_us, kPeriod);
  EXPECT_EQ(layout.t1_us, kPeriod + 15000 + 38000);  // frame 1's budget end
  EXPECT_EQ(layout.lanes.size(), 3u);                // lanes come from every entry
  EXPECT_TRUE(layout.bar_rect({0, "host", 31000, 36000}).empty());
  // Frame 2's capture overlaps the window's end: drawn, clipped to the plot.
  const cv::Rect clipped = layout.bar_rect({2, "capture", 2 * kPeriod, 2 * kPeriod + 15000});
  ASSERT_FALSE(clipped.empty());
  EXPECT_EQ(clipped.x + clipped.width, layout.plot.x + layout.plot.width);
  // An entry that only touches the window's start is outside it.
  EXPECT_TRUE(layout.bar_rect({0, "capture", 0, kPeriod}).empty());

  style.t0_us = 50000;
  style.t1_us = 60000;
  const ScheduleLayout fixed = layout_schedule(entries, style);
  EXPECT_EQ(fixed.t0_us, 50000.0);
  EXPECT_EQ(fixed.t1_us, 60000.0);
  EXPECT_DOUBLE_EQ(fixed.x_of(55000), fixed.plot.x + fixed.plot.width / 2.0);
}

TEST(ScheduleChart, ShortStagesStayVisible) {
  // The corner read-out (~0.33 ms) in a long window is under a pixel wide.
  std::vector<ScheduleEntry> entries = {{0, "capture", 0, 18432}, {0, "corner", 18432, 18432.5}};
  for (int k = 1; k < 30; ++k) entries.push_back({k, "capture", k * kPeriod, k * kPeriod + 18432});
  const ScheduleLayout layout = layout_schedule(entries, {});
  const cv::Rect r = layout.bar_rect(entries[1]);
  EXPECT_EQ(r.width, 2);
  const cv::Mat img = draw_schedule(entries, {});
  EXPECT_EQ(img.at<cv::Vec3b>(r.y + r.height / 2, r.x), bgr(schedule_stage_colour("corner")));
}

TEST(ScheduleChart, NothingToDrawIsAnError) {
  EXPECT_THROW(draw_schedule({}, {}), std::invalid_argument);
  ScheduleStyle style;
  style.t0_us = 10;
  style.t1_us = 10;
  EXPECT_THROW(draw_schedule(synthetic_schedule(), style), std::invalid_argument);
  style = {};
  style.period_us = 0;
  EXPECT_THROW(draw_schedule(synthetic_schedule(), style), std::invalid_argument);
}

// -------------------------------------------------------------- uwme-sim schedule

namespace {
bool one_line(const std::string& s) { return !s.empty() && std::count(s.begin(), s.end(), '\n') == 1; }
}  // namespace

TEST(ScheduleCli, DrawsThePicture) {
  const fs::path dir = temp_dir("cli");
  write_schedule_csv(dir / "schedule.csv", synthetic_schedule());
  // The run's output folder is accepted for the file in it.
  const auto r = uwme::test::run_uwme_sim("schedule --input '" + dir.string() + "' --out '" +
                                          (dir / "pic" / "schedule.png").string() + "' --from-frame 1 --frames 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const cv::Mat img = cv::imread((dir / "pic" / "schedule.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1600);
  EXPECT_GT(count_colour(img, schedule_stage_colour("match")), 1000);
}

TEST(ScheduleCli, ErrorsAreOneLineWithStatus2) {
  const fs::path dir = temp_dir("cli_errors");
  const std::string csv = (dir / "schedule.csv").string(), png = (dir / "out.png").string();
  write_text(csv, "frame,stage,start_us,end_us\n0,capture,0,1\n0,match,x,2\n");
  const struct {
    std::string args, names;
  } cases[] = {
      {"--input '" + csv + "' --out '" + png + "'", csv + ":3:"},                            // bad row
      {"--input '" + (dir / "none.csv").string() + "' --out '" + png + "'", "none.csv"},     // missing file
      {"--input '" + csv + "' --out '" + png + "' --frames 0", "--frames"},                   // bad option
  };
  for (const auto& c : cases) {
    const auto r = uwme::test::run_uwme_sim("schedule " + c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
  }

  write_schedule_csv(csv, synthetic_schedule());
  const auto past = uwme::test::run_uwme_sim("schedule --input '" + csv + "' --out '" + png + "' --from-frame 9");
  EXPECT_EQ(past.status, 2);
  EXPECT_TRUE(one_line(past.err)) << past.err;
  EXPECT_NE(past.err.find("frames 0-2"), std::string::npos) << past.err;

  const auto unwritable =
      uwme::test::run_uwme_sim("schedule --input '" + csv + "' --out '" + csv + "/out.png'");  // a file as folder
  EXPECT_EQ(unwritable.status, 2);
  EXPECT_TRUE(one_line(unwritable.err)) << unwritable.err;
  EXPECT_NE(unwritable.err.find("out.png"), std::string::npos) << unwritable.err;
}
