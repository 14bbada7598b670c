// The long run's latency and slack (docs/schedule.md, "The long run: latency and slack"):
// frames.csv read by its header's names, bad cells named by file and line, the
// picture's markers checked against the layout's mapping, dropped frames and missed
// deadlines marked, the frame window, and `uwme-sim schedule --realtime` as a user runs it.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "app/input.h"
#include "app/realtime_plot.h"
#include "tests/app/cli_runner.h"

namespace fs = std::filesystem;
using uwme::app::draw_realtime;
using uwme::app::layout_realtime;
using uwme::app::read_realtime_csv;
using uwme::app::RealtimeLayout;
using uwme::app::RealtimePoint;
using uwme::app::RealtimeStyle;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("uwme_realtime_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

cv::Vec3b bgr(const cv::Scalar& s) {
  return {static_cast<uchar>(s[0]), static_cast<uchar>(s[1]), static_cast<uchar>(s[2])};
}

cv::Vec3b pixel(const cv::Mat& img, double x, double y) { return img.at<cv::Vec3b>(cvRound(y), cvRound(x)); }

int count_colour(const cv::Mat& img, const cv::Scalar& colour) {
  const cv::Vec3b c = bgr(colour);
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) n += img.at<cv::Vec3b>(y, x) == c;
  return n;
}

// Pixels of `colour` in column x between rows y0 and y1 (exclusive).
int column_count(const cv::Mat& img, int x, int y0, int y1, const cv::Scalar& colour) {
  int n = 0;
  for (int y = y0; y < y1; ++y) n += img.at<cv::Vec3b>(y, x) == bgr(colour);
  return n;
}

constexpr double kPeriod = 40000;

// A drifting schedule: 60 frames in turns of 20. In each turn the slack falls 600 µs per
// frame from 8 ms (below zero from the 14th frame on: missed), and the turn's last
// frame (19, 39, 59) is dropped; the next frame starts again at 8 ms, a saw-tooth.
constexpr int kFrames = 60, kTurn = 20;
bool is_dropped(int frame) { return frame % kTurn == kTurn - 1; }
double slack_of(int frame) { return 8000 - 600.0 * (frame % kTurn); }
double latency_of(int frame) { return 30000 + 600.0 * (frame % kTurn); }

std::vector<RealtimePoint> drifting() {
  std::vector<RealtimePoint> points;
  for (int k = 0; k < kFrames; ++k) {
    if (is_dropped(k)) {
      points.push_back({k, NAN, NAN, true, false});
    } else {
      points.push_back({k, latency_of(k), slack_of(k), false, slack_of(k) >= 0});
    }
  }
  return points;
}

// frames.csv as a run writes it (docs/outputs.md), with the four columns at the end.
const std::string kHeader =
    "frame,ref_frame,ref_source,corners,pairs,kept,h11,h12,h13,h21,h22,h23,h31,h32,h33,m11,m12,m13,m21,m22,m23,"
    "m31,m32,m33,corner_cycles,match_cycles,pci_us,frame_us,budget_met,status,source,latency_us,slack_us,"
    "pci_bytes_down,pci_bytes_up";

std::string csv_row(const RealtimePoint& p) {
  const std::string h = "1,0,0,0,1,0,0,0,1";
  const std::string status = p.dropped ? "dropped (frame memory still in use (accelerator behind))" : "ok";
  const std::string times = p.dropped ? "," : fmt::format("{},{}", p.latency_us, p.slack_us);
  // The source is quoted as csv_cell quotes a name with a comma.
  return fmt::format("{},{},frame,100,{},{},{},{},110,76000,7468.2,30110.5,{},{},\"f_{},a.png\",{},3796,8200",
                     p.frame, p.frame - 1, p.dropped ? 0 : 90, p.dropped ? 0 : 80, h, h, p.on_time ? 1 : 0, status,
                     p.frame, times);
}

std::string frames_csv(const std::vector<RealtimePoint>& points) {
  std::string text = kHeader + "\n";
  for (const auto& p : points) text += csv_row(p) + "\n";
  return text;
}

}  // namespace

// ------------------------------------------------------------------------ reading

TEST(RealtimeCsv, ReadsTheColumnsByName) {
  const fs::path file = temp_dir("read") / "frames.csv";
  const auto points = drifting();
  write_text(file, frames_csv(points) + "\n");  // a blank line at the end is skipped
  const auto back = read_realtime_csv(file);
  ASSERT_EQ(back.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(back[i].frame, points[i].frame);
    EXPECT_EQ(back[i].dropped, points[i].dropped);
    EXPECT_EQ(back[i].on_time, points[i].on_time);
    if (points[i].dropped) {
      EXPECT_TRUE(std::isnan(back[i].latency_us));
      EXPECT_TRUE(std::isnan(back[i].slack_us));
    } else {
      EXPECT_EQ(back[i].latency_us, points[i].latency_us);
      EXPECT_EQ(back[i].slack_us, points[i].slack_us);
    }
  }
  // Column order does not matter: the names do.
  write_text(file, "slack_us,status,latency_us,budget_met,frame\n-12.5,ok,41000,0,7\n");
  const auto moved = read_realtime_csv(file);
  ASSERT_EQ(moved.size(), 1u);
  EXPECT_EQ(moved[0].frame, 7);
  EXPECT_EQ(moved[0].slack_us, -12.5);
  EXPECT_EQ(moved[0].latency_us, 41000);
  EXPECT_FALSE(moved[0].on_time);
}

TEST(RealtimeCsv, MissingFileOrColumnIsNamed) {
  const fs::path dir = temp_dir("columns");
  try {
    read_realtime_csv(dir / "none.csv");
    FAIL() << "no error";
  } catch (const uwme::app::InputError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "none.csv").string()), std::string::npos) << e.what();
  }
  // frames.csv as it was before latency_us and slack_us.
  const fs::path old = dir / "frames.csv";
  write_text(old, "frame,budget_met,status,source\n0,1,initial,f_0.png\n");
  try {
    read_realtime_csv(old);
    FAIL() << "no error";
  } catch (const uwme::app::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(old.string() + ":1:"), std::string::npos) << what;
    EXPECT_NE(what.find("latency_us"), std::string::npos) << what;
    EXPECT_NE(what.find("slack_us"), std::string::npos) << what;
  }
}

struct BadRow {
  std::string row;  // a frames.csv row; line 4, after a good row and a blank line
  std::string why;  // a word of the message
};

void PrintTo(const BadRow& b, std::ostream* os) { *os << "'" << b.row << "'"; }

class RealtimeBadRow : public ::testing::TestWithParam<BadRow> {};

TEST_P(RealtimeBadRow, IsNamedByFileAndLine) {
  const fs::path file = temp_dir("bad_row") / "frames.csv";
  write_text(file, "frame,status,budget_met,latency_us,slack_us\n0,initial,1,19000,21000\n\n" + GetParam().row +
                       "\n5,ok,1,1,2\n");
  try {
    read_realtime_csv(file);
    FAIL() << "accepted '" << GetParam().row << "'";
  } catch (const uwme::app::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(file.string() + ":4: ", 0), 0u) << what;
    EXPECT_NE(what.find(GetParam().why), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Rows, RealtimeBadRow,
                         ::testing::Values(BadRow{"1,ok,1,30000", "fields"},              // too few fields
                                           BadRow{"x,ok,1,30000,1000", "frame"},          // frame not a number
                                           BadRow{"-1,ok,1,30000,1000", "frame"},         // negative frame
                                           BadRow{"1,ok,yes,30000,1000", "budget_met"},   // not 0 or 1
                                           BadRow{"1,ok,1,30ms,1000", "latency_us"},      // trailing junk
                                           BadRow{"1,ok,1,30000,nan", "slack_us"},        // not finite
                                           BadRow{"1,ok,1,,1000", "not dropped"},         // empty, not dropped
                                           BadRow{"1,few_pairs,0,30000,", "not dropped"},  // empty, not dropped
                                           BadRow{"1,\"ok,1,30000,1000", "quoted"}));     // unclosed quote

TEST(RealtimeCsv, EmptyTimesAreAllowedOnDroppedRows) {
  const fs::path file = temp_dir("dropped") / "frames.csv";
  write_text(file, "frame,status,budget_met,latency_us,slack_us\n3,dropped (no frame memory),0,,\n4,ok,1,1.5,2\n");
  const auto points = read_realtime_csv(file);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_TRUE(points[0].dropped);
  EXPECT_FALSE(points[0].on_time);
  EXPECT_TRUE(std::isnan(points[0].latency_us));
  EXPECT_FALSE(points[1].dropped);
  EXPECT_EQ(points[1].slack_us, 2);
}

// ------------------------------------------------------------------------ layout

TEST(RealtimeLayout, FramesAreEqualColumnsAndRangesHoldZeroAndThePeriod) {
  const auto points = drifting();
  const RealtimeLayout L = layout_realtime(points);
  EXPECT_EQ(L.size, cv::Size(1600, 600));
  EXPECT_EQ(L.first_frame, 0);
  EXPECT_EQ(L.last_frame, kFrames - 1);
  EXPECT_EQ(L.shown.size(), points.size());
  EXPECT_EQ(L.latency_plot.x, L.slack_plot.x);
  EXPECT_EQ(L.latency_plot.width, L.slack_plot.width);
  EXPECT_LT(L.latency_plot.y + L.latency_plot.height, L.slack_plot.y);  // latency above
  EXPECT_DOUBLE_EQ(L.frame_width(), L.latency_plot.width / double(kFrames));
  EXPECT_DOUBLE_EQ(L.x_of(0), L.latency_plot.x + L.frame_width() / 2);
  EXPECT_DOUBLE_EQ(L.x_of(kFrames - 1), L.latency_plot.x + L.latency_plot.width - L.frame_width() / 2);
  // Latency: 30 … 40.8 ms of data, but 0 and the 40 ms period are always in the range.
  EXPECT_LT(L.latency_lo_us, 0);
  EXPECT_GT(L.latency_hi_us, kPeriod);
  EXPECT_DOUBLE_EQ(L.y_latency(L.latency_lo_us), L.latency_plot.y + L.latency_plot.height);
  EXPECT_DOUBLE_EQ(L.y_latency(L.latency_hi_us), L.latency_plot.y);
  // Slack: −2.8 … 8 ms, 0 inside.
  EXPECT_LT(L.slack_lo_us, slack_of(18));
  EXPECT_GT(L.slack_hi_us, slack_of(0));
  EXPECT_GT(L.y_slack(0), L.slack_plot.y);
  EXPECT_LT(L.y_slack(0), L.slack_plot.y + L.slack_plot.height);

  // Data beyond the period widens the range; slack all positive still shows 0.
  std::vector<RealtimePoint> late = {{0, 60000, 5000, false, true}, {1, 61000, 6000, false, true}};
  const RealtimeLayout wide = layout_realtime(late);
  EXPECT_GT(wide.latency_hi_us, 61000);
  EXPECT_LE(wide.latency_lo_us, 0);
  EXPECT_LE(wide.slack_lo_us, 0);
}

TEST(RealtimeLayout, WindowSelectsFrames) {
  const auto points = drifting();
  RealtimeStyle style;
  style.first_frame = 20;
  style.frames = 10;
  const RealtimeLayout L = layout_realtime(points, style);
  EXPECT_EQ(L.first_frame, 20);
  EXPECT_EQ(L.last_frame, 29);
  ASSERT_EQ(L.shown.size(), 10u);
  for (std::size_t i = 0; i < L.shown.size(); ++i) EXPECT_EQ(points[L.shown[i]].frame, 20 + int(i));
  EXPECT_DOUBLE_EQ(L.frame_width(), L.latency_plot.width / 10.0);
  EXPECT_DOUBLE_EQ(L.x_of(20), L.latency_plot.x + L.frame_width() / 2);
  // The range follows the window's data: frames 20-29 have slack 8 … 2.6 ms, no misses.
  EXPECT_GT(L.slack_lo_us, slack_of(18));
  EXPECT_LE(L.slack_lo_us, 0);
  EXPECT_EQ(L.marker_radius(), 3);

  style.first_frame = 50;
  style.frames = 0;  // to the last present
  EXPECT_EQ(layout_realtime(points, style).last_frame, kFrames - 1);
  // Points given out of order are shown by frame.
  std::vector<RealtimePoint> shuffled = {{2, 1, 1, false, true}, {0, 1, 1, false, true}, {1, 1, 1, false, true}};
  const RealtimeLayout s = layout_realtime(shuffled);
  EXPECT_EQ(s.shown, (std::vector<std::size_t>{1, 2, 0}));
}

TEST(RealtimeLayout, NothingToDrawIsAnError) {
  EXPECT_THROW(layout_realtime({}), std::invalid_argument);
  RealtimeStyle style;
  style.first_frame = 100;
  EXPECT_THROW(layout_realtime(drifting(), style), std::invalid_argument);
  style = {};
  style.period_us = 0;
  EXPECT_THROW(layout_realtime(drifting(), style), std::invalid_argument);
  style = {};
  style.height = 100;
  EXPECT_THROW(draw_realtime(drifting(), style), std::invalid_argument);
}

// ----------------------------------------------------------------------- picture

TEST(RealtimePicture, MarkersAreAtTheLayoutsCoordinates) {
  const auto points = drifting();
  const RealtimeStyle style;
  const RealtimeLayout L = layout_realtime(points, style);
  const cv::Mat img = draw_realtime(points, style);
  ASSERT_EQ(img.type(), CV_8UC3);
  ASSERT_EQ(img.size(), L.size);
  for (const auto& p : points) {
    if (p.dropped) continue;
    SCOPED_TRACE(testing::Message() << "frame " << p.frame);
    const cv::Scalar colour = p.on_time ? style.series_colour : style.missed_colour;
    const double x = L.x_of(p.frame);
    // The marker is centred there: its colour at the centre and r − 1 above and below
    // (the line through it runs across, not up).
    const int r = L.marker_radius();
    ASSERT_GE(r, 2);
    for (const int dy : {0, -(r - 1), r - 1}) {
      EXPECT_EQ(pixel(img, x, L.y_latency(p.latency_us) + dy), bgr(colour)) << dy;
      EXPECT_EQ(pixel(img, x, L.y_slack(p.slack_us) + dy), bgr(colour)) << dy;
    }
    // 15 px above and below, in the same column, there is no marker.
    for (const double dy : {-15.0, 15.0}) {
      EXPECT_NE(pixel(img, x, L.y_slack(p.slack_us) + dy), bgr(style.series_colour));
      EXPECT_NE(pixel(img, x, L.y_slack(p.slack_us) + dy), bgr(style.missed_colour));
    }
  }
}

TEST(RealtimePicture, DroppedFramesAreRedAcrossBothPanels) {
  const auto points = drifting();
  const RealtimeStyle style;
  const RealtimeLayout L = layout_realtime(points, style);
  const cv::Mat img = draw_realtime(points, style);
  // The frames whose column is red near the top of the slack panel are the dropped ones.
  std::set<int> red, expected;
  for (const auto& p : points) {
    if (p.dropped) expected.insert(p.frame);
    if (pixel(img, L.x_of(p.frame), L.slack_plot.y + 3) == bgr(style.dropped_colour)) red.insert(p.frame);
  }
  EXPECT_EQ(red, expected);
  for (const int k : expected) {
    SCOPED_TRACE(k);
    const int x = cvRound(L.x_of(k));
    EXPECT_GT(column_count(img, x, L.latency_plot.y, L.latency_plot.y + L.latency_plot.height, style.dropped_colour),
              L.latency_plot.height * 3 / 4);
    EXPECT_GT(column_count(img, x, L.slack_plot.y, L.slack_plot.y + L.slack_plot.height, style.dropped_colour),
              L.slack_plot.height * 3 / 4);
  }
}

TEST(RealtimePicture, TheLineBreaksAtDroppedFrames) {
  const auto points = drifting();
  const RealtimeStyle style;
  const RealtimeLayout L = layout_realtime(points, style);
  const cv::Mat img = draw_realtime(points, style);
  const int y0 = L.latency_plot.y + 1, y1 = L.latency_plot.y + L.latency_plot.height - 1;
  // Halfway between frames 5 and 6 the line joins them; a third of the way from frame
  // 18 to dropped frame 19, past 18's marker and before 19's red band, nothing.
  EXPECT_GT(column_count(img, cvRound(L.x_of(5) + L.frame_width() / 2), y0, y1, style.series_colour), 0);
  const int gap = cvRound(L.x_of(18) + L.frame_width() / 3);
  EXPECT_EQ(column_count(img, gap, y0, y1, style.series_colour), 0);
  EXPECT_EQ(column_count(img, gap, y0, y1, style.missed_colour), 0);
}

TEST(RealtimePicture, MissesAreMarkedOnlyWhenThereAreAny) {
  auto points = drifting();
  const RealtimeStyle style;
  const RealtimeLayout L = layout_realtime(points, style);
  // In the panels (the legend above them has a swatch of every colour).
  const auto in_panels = [&](const cv::Mat& img, const cv::Scalar& colour) {
    return count_colour(img(L.latency_plot), colour) + count_colour(img(L.slack_plot), colour);
  };
  const cv::Mat img = draw_realtime(points, style);
  EXPECT_GT(in_panels(img, style.missed_colour), 0);
  EXPECT_GT(in_panels(img, style.dropped_colour), 0);
  for (auto& p : points) {
    p.on_time = true;
    p.dropped = false;
    if (std::isnan(p.slack_us)) p.latency_us = p.slack_us = 1000;
  }
  const cv::Mat clean = draw_realtime(points, style);
  EXPECT_EQ(in_panels(clean, style.missed_colour), 0);
  EXPECT_EQ(in_panels(clean, style.dropped_colour), 0);
}

TEST(RealtimePicture, WriteRealtimePng) {
  const fs::path dir = temp_dir("write");
  uwme::app::write_realtime_png(dir / "sub" / "realtime.png", drifting());
  const cv::Mat img = cv::imread((dir / "sub" / "realtime.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.size(), cv::Size(1600, 600));
  uwme::app::write_realtime_png(dir / "empty.png", {});
  EXPECT_FALSE(fs::exists(dir / "empty.png"));
  EXPECT_THROW(uwme::app::write_realtime_png(dir / "sub" / "realtime.png" / "x.png", drifting()), std::runtime_error);
}

// ------------------------------------------------------- uwme-sim schedule --realtime

namespace {
bool one_line(const std::string& s) { return !s.empty() && std::count(s.begin(), s.end(), '\n') == 1; }
}  // namespace

TEST(RealtimeCli, DrawsThePictureOfARunsFolder) {
  const fs::path dir = temp_dir("cli");
  write_text(dir / "frames.csv", frames_csv(drifting()));
  const fs::path png = dir / "pic" / "realtime.png";
  const auto r = uwme::test::run_uwme_sim("schedule --realtime --input '" + dir.string() + "' --out '" +
                                          png.string() + "' --from-frame 10 --frames 30");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("frames 10-39"), std::string::npos) << r.out;
  const cv::Mat img = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.size(), cv::Size(1600, 600));
  // The same picture as draw_realtime's of the same window.
  RealtimeStyle style;
  style.first_frame = 10;
  style.frames = 30;
  const cv::Mat expected = draw_realtime(read_realtime_csv(dir / "frames.csv"), style);
  EXPECT_EQ(cv::norm(img, expected, cv::NORM_INF), 0);
  EXPECT_GT(count_colour(img, style.dropped_colour), 0);
}

TEST(RealtimeCli, ErrorsAreOneLineWithStatus2) {
  const fs::path dir = temp_dir("cli_errors");
  const std::string csv = (dir / "frames.csv").string(), png = (dir / "out.png").string();
  write_text(csv, frames_csv(drifting()));
  std::string bad = kHeader + "\n" + csv_row(drifting()[0]) + "\n" + csv_row(drifting()[1]) + "\n";
  bad.replace(bad.rfind(",7400,"), 6, ",7k4,");  // frame 1's slack, line 3
  write_text(dir / "bad.csv", bad);
  write_text(dir / "old.csv", "frame,budget_met,status\n0,1,initial\n");
  const struct {
    std::string args, names;
  } cases[] = {
      {"--input '" + (dir / "bad.csv").string() + "'", (dir / "bad.csv").string() + ":3:"},
      {"--input '" + (dir / "old.csv").string() + "'", (dir / "old.csv").string() + ":1:"},
      {"--input '" + (dir / "none.csv").string() + "'", "none.csv"},
      {"--input '" + csv + "' --frames 0", "--frames"},
      {"--input '" + csv + "' --from-frame 100", "frames 0-59"},
      {"--input '" + csv + "' --period-us 0", "--period-us"},
  };
  for (const auto& c : cases) {
    const auto r = uwme::test::run_uwme_sim("schedule --realtime " + c.args + " --out '" + png + "'");
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(png));
  const auto unwritable = uwme::test::run_uwme_sim("schedule --realtime --input '" + csv + "' --out '" + csv +
                                                   "/out.png'");  // a file as folder
  EXPECT_EQ(unwritable.status, 2);
  EXPECT_TRUE(one_line(unwritable.err)) << unwritable.err;
  EXPECT_NE(unwritable.err.find("out.png"), std::string::npos) << unwritable.err;
}
