// video.fields = 2 (thesis 6.3.2: every field processed, 50 fields/s) through the real
// executable, in every view the build has: the fields arrive 313 and 312 PAL lines apart
// (the camera's field timing, derived here from the 64 µs line and the 8 MHz pixel
// clock), the image period is 20 ms, the views agree on the schedule, drops and
// deadline misses, and at the default clocks the design does not keep up: matching
// alone (100 points of eq. 6.14 at 15 MHz, 22.6 ms) is longer than a field, so every
// matched field misses its deadline and the field two after it finds its frame memory
// still in use. video.fields = 3 is a configuration error.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "app/schedule.h"
#include "tests/app/cli_runner.h"
#include "tests/app/realtime_checks.h"

namespace fs = std::filesystem;

namespace {

using uwme::test::RealtimeRun;
using Schedule = std::map<std::pair<int, std::string>, std::pair<double, double>>;

const fs::path kDefault = fs::path(UWME_SOURCE_DIR) / "stimuli/default";
constexpr int kFields = 20;

// The PAL camera of the testbench (testbench/pal_source.h) at the default configuration.
constexpr double kLineUs = 1e6 / (25.0 * 625);                // 64 µs
constexpr double kPixelUs = 1.0 / 8.0;                        // 8 MHz pixel clock
constexpr int kSamplesPerLine = 512;                          // 64 µs · 8 MHz
constexpr int kActiveStart = kSamplesPerLine - 420 - 13;      // sync + back porch: N − W − round(1.65 µs · 8 MHz)
constexpr int kField1Lines = 313, kField2Lines = 312;         // ⌈625 / 2⌉, ⌊625 / 2⌋
constexpr int kFirstActiveLine = 23;
// Matching of one field: 100 points of eq. 6.14 (3389 fc clocks at 15×15 in 29×29, the
// PPE's 37 clocks once) at fc = 15 MHz.
constexpr double kMatchUs = (100 * 3389 + 37 - 1) / 15.0;

// Field k's start (its vsync line's first sample) from the first field's.
double field_start_us(int k) {
  return (k / 2) * (kField1Lines + kField2Lines) * kLineUs + (k % 2 == 1 ? kField1Lines * kLineUs : 0.0);
}

Schedule schedule_of(const fs::path& out) {
  Schedule at;
  for (const auto& e : uwme::app::read_schedule_csv(out / "schedule.csv")) at[{e.frame, e.stage}] = {e.start_us, e.end_us};
  return at;
}

// The two schedules have the same rows; every time within `tolerance_us` (stages in
// `only`, when given).
void expect_schedules_near(const Schedule& a, const Schedule& b, double tolerance_us, const std::string& what,
                           const std::set<std::string>& only = {}) {
  ASSERT_EQ(a.size(), b.size()) << what;
  double worst = 0;
  for (const auto& [key, t] : a) {
    ASSERT_TRUE(b.count(key)) << what << ": frame " << key.first << " " << key.second;
    if (!only.empty() && !only.count(key.second)) continue;
    const auto& u = b.at(key);
    worst = std::max({worst, std::fabs(t.first - u.first), std::fabs(t.second - u.second)});
    EXPECT_NEAR(t.first, u.first, tolerance_us) << what << ": frame " << key.first << " " << key.second;
    EXPECT_NEAR(t.second, u.second, tolerance_us) << what << ": frame " << key.first << " " << key.second;
  }
  ::testing::Test::RecordProperty(what + "_max_us", std::to_string(worst));
}

std::string column(const RealtimeRun& run, std::size_t k, const std::string& name) { return run.frames[k].at(name); }

// What one run must show, from the camera's timing and the clocks alone.
void expect_every_field_and_behind(const RealtimeRun& run) {
  ASSERT_EQ(run.frames.size(), static_cast<std::size_t>(kFields));
  uwme::test::expect_verdicts_follow_the_schedule(run);
  EXPECT_DOUBLE_EQ(run.report["realtime"]["period_us"].get<double>(), 20000.0);  // 1e6 / (25 · 2)
  const Schedule at = schedule_of(run.out);
  // Every field is an image: capture from the field's first sample (sampled one pixel
  // clock after the field starts) to its last active pixel, field starts 313 · 64 and
  // 312 · 64 µs apart, in turn.
  const double first = at.at({0, "capture"}).first;
  EXPECT_NEAR(first, kPixelUs, 1e-6);
  const double capture_us = ((kFirstActiveLine + 287) * kSamplesPerLine + kActiveStart + 420 - 1) * kPixelUs;
  for (int k = 0; k < kFields; ++k) {
    const auto& c = at.at({k, "capture"});
    EXPECT_NEAR(c.first - first, field_start_us(k), 1e-6) << "field " << k;
    EXPECT_NEAR(c.second - c.first, capture_us, 1e-6) << "field " << k;
    if (k > 0) {
      const double gap = c.first - at.at({k - 1, "capture"}).first;
      EXPECT_NEAR(gap, (k % 2 == 1 ? kField1Lines : kField2Lines) * kLineUs, 1e-6) << "field " << k;
    }
  }
  // Matching alone is longer than the 20 ms period: every matched field misses its
  // deadline (its corner list + one period); frame 0 (no reference) is not matched.
  ASSERT_GT(kMatchUs, 20000.0);
  std::set<int> matched;
  for (int k = 0; k < kFields; ++k)
    if (at.count({k, "match"})) matched.insert(k);
  EXPECT_FALSE(matched.count(0));
  EXPECT_GE(matched.size(), 5u);
  EXPECT_EQ(matched, run.missed) << "the matched fields are the late ones";
  EXPECT_FALSE(run.missed.count(0));
  // A matched field's image goes up after its matching: later than the first pixel of
  // the field two after it (the same frame memory), which is then dropped for it.
  const double next_first_pixel =
      field_start_us(2) + (kFirstActiveLine * kSamplesPerLine + kActiveStart + 1) * kPixelUs;
  ASSERT_LT(next_first_pixel - (kPixelUs + capture_us), kMatchUs);  // from field 0's capture end
  int memory_drops = 0;
  for (const int k : matched) {
    if (k + 2 >= kFields) continue;
    ++memory_drops;
    EXPECT_TRUE(run.dropped.count(k + 2)) << "field " << k << " is matched, field " << k + 2 << " should be dropped";
    EXPECT_EQ(column(run, static_cast<std::size_t>(k + 2), "status"),
              "dropped (frame memory still in use (accelerator behind))")
        << "field " << k + 2;
  }
  // The fields that are neither matched nor frame 0 are dropped because the accelerator
  // is behind: their frame memory still in use, or both corner-list banks still held by
  // fields waiting for the matcher (the simulation shows both).
  EXPECT_EQ(matched.size() + run.dropped.size() + 1, static_cast<std::size_t>(kFields));
  const auto by_reason = run.report["realtime"]["dropped_by_reason"].get<std::map<std::string, int>>();
  for (const auto& [reason, n] : by_reason)
    EXPECT_TRUE(reason == "frame_memory_busy" || reason == "corner_list_full") << reason << ": " << n;
  ASSERT_TRUE(by_reason.count("frame_memory_busy"));
  EXPECT_GE(by_reason.at("frame_memory_busy"), memory_drops);
  // Of fields k and k + 2 one at most is matched: under 25 images/s of 50.
  EXPECT_LE(matched.size(), static_cast<std::size_t>(kFields / 2));
  EXPECT_LT(run.report["realtime"]["sustained_fps"].get<double>(), 50.0);
  EXPECT_FALSE(run.report["realtime"]["steady_state"].get<bool>());
}

TEST(CliFields, EveryFieldInEveryViewFallsBehindTheSameWay) {
  std::map<std::string, RealtimeRun> runs;
  for (const std::string& model : uwme::test::built_models()) {
    SCOPED_TRACE(model);
    runs[model] = uwme::test::run_realtime(model, kDefault, kFields, "--set video.fields=2", "fields2");
    expect_every_field_and_behind(runs[model]);
  }
  const RealtimeRun& ref = runs.at("reference");
  for (const auto& [model, run] : runs) {
    SCOPED_TRACE(model);
    EXPECT_EQ(run.dropped, ref.dropped) << model << " drops other fields than the reference model";
    EXPECT_EQ(run.missed, ref.missed) << model << " misses other deadlines than the reference model";
    for (std::size_t k = 0; k < run.frames.size(); ++k) {
      EXPECT_EQ(column(run, k, "status"), column(ref, k, "status")) << "field " << k;
      EXPECT_EQ(column(run, k, "budget_met"), column(ref, k, "budget_met")) << "field " << k;
    }
    EXPECT_EQ(uwme::test::read_text(run.out / "pairs.csv"), uwme::test::read_text(ref.out / "pairs.csv"));
  }
  if (runs.count("tlm") == 0) return;
  // The reference model's recurrence of the loop is the TLM's schedule to its rounding;
  // the RTL's capture and corner times are the TLM's, its later stages hold the first
  // window fetch from SDRAM (a few fc clocks per frame).
  const Schedule tlm = schedule_of(runs.at("tlm").out);
  expect_schedules_near(schedule_of(ref.out), tlm, 1e-6, "reference_vs_tlm");
  const Schedule rtl = schedule_of(runs.at("rtl").out);
  expect_schedules_near(rtl, tlm, 1e-6, "rtl_vs_tlm_capture", {"capture", "corner"});
  expect_schedules_near(rtl, tlm, 50.0, "rtl_vs_tlm");
  uwme::test::expect_frames_equal_but_timing(runs.at("tlm").out / "frames.csv", runs.at("rtl").out / "frames.csv",
                                             50.0);
}

// 50 fields/s sustained: fewer points (40) at the matcher's 19 MHz (under the EP1S25's
// 19.47 MHz at 15×15, report.json timing_closure) and 4 bytes per PCI clock. The loop of
// a field from its corner list to the next field's reference on the board, from the
// clocks: the first window fetch (≤ 316 fc clocks), matching, pairs and image up, the
// host's modelled CPU time, the prediction and (on a reference switch) the reference
// image down, each PCI block 4 clocks per 256-byte burst: 19.27 ms, under the 20 ms period.
TEST(CliFields, FortyPointsAtNineteenMegahertzAndAWiderPciKeepUpWithEveryField) {
  const std::string set = "--set video.fields=2 --set match.clock_mhz=19 --set corner.n_points=40 "
                          "--set pci.bytes_per_clock=4";
  constexpr int kRun = 30;
  // A block: its registered start, then per 256-byte burst 4 clocks and the data at 4 bytes per clock.
  auto pci_us = [](long long bytes) { return (1.0 + bytes / 4.0 + 4.0 * ((bytes + 255) / 256)) / 33.0; };
  const long long image = 420 * 288;
  const double match_us = (40 * 3389 + 37 - 1) / 19.0, fetch_us = 316 / 19.0;
  std::map<std::string, RealtimeRun> runs;
  for (const std::string& model : uwme::test::built_models()) {
    SCOPED_TRACE(model);
    runs[model] = uwme::test::run_realtime(model, kDefault, kRun, set, "fields2_fast");
    const RealtimeRun& run = runs[model];
    ASSERT_EQ(run.frames.size(), static_cast<std::size_t>(kRun));
    uwme::test::expect_verdicts_follow_the_schedule(run);
    EXPECT_TRUE(run.report["timing_closure"]["met"].get<bool>());
    const double host_us = run.report["stages"]["host"]["model"]["us_per_frame"].get<double>();
    const double loop_us = fetch_us + match_us + pci_us(4 + 12 * 40) + pci_us(image) + 1 / 33.0 + host_us +
                           pci_us(72) + pci_us(image);
    ASSERT_LT(loop_us, 20000.0);
    EXPECT_TRUE(run.dropped.empty());
    EXPECT_TRUE(run.missed.empty());
    EXPECT_DOUBLE_EQ(run.report["realtime"]["sustained_fps"].get<double>(), 50.0);
    // The tightest frames are those before a reference switch: their slack is what the
    // loop leaves of the period (the PCI jobs' waits for a clock edge aside).
    EXPECT_NEAR(run.report["realtime"]["slack_us"]["min"].get<double>(), 20000.0 - loop_us, 10.0);
  }
  for (const auto& [model, run] : runs)
    for (std::size_t k = 0; k < run.frames.size(); ++k)
      EXPECT_EQ(column(run, k, "status"), column(runs.at("reference"), k, "status")) << model << " field " << k;
}

// video.fields takes 1 or 2 only: one line naming the key, exit status 2, in every view.
TEST(CliFields, ThreeFieldsIsAConfigError) {
  for (const std::string& model : uwme::test::built_models()) {
    const fs::path out = uwme::test::fresh_dir("uwme_cli_fields", "three_" + model);
    const auto r = uwme::test::run_uwme_sim("run --model " + model + " --input '" + kDefault.string() +
                                            "' --frames 2 --set video.fields=3 --quiet --out '" + out.string() + "'");
    EXPECT_EQ(r.status, 2) << model;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << model << ": " << r.err;
    EXPECT_NE(r.err.find("video.fields"), std::string::npos) << model << ": " << r.err;
  }
}

}  // namespace
