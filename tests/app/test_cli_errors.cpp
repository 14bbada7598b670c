// Bad input and interruption through the real uwme-sim executable, for every model:
// exit status 2 with one line on stderr naming the file, key or
// frame and why; the frames before a bad one written completely; inputs that are not
// errors (16-bit, colour, flat, saturated) running with a note in `status`; SIGINT and
// SIGTERM giving 130 / 143 with complete CSV rows and report.json "interrupted": true;
// an interrupted sweep resuming with only the missing points.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <cctype>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stimuli/generator.h"
#include "tests/app/cli_runner.h"
#include "tests/app/polyglots.h"

namespace fs = std::filesystem;
using uwme::test::CliResult;
using uwme::test::run_uwme_sim;

namespace {

std::vector<std::string> models() { return uwme::test::built_models(); }

fs::path dir_for(const std::string& name) { return uwme::test::fresh_dir("uwme_cli_errors", name); }

// 8 generated frames (420×288, the default configuration's size), written once.
const fs::path& sequence() {
  static const fs::path dir = [] {
    const fs::path d = dir_for("sequence");
    uwme::stimuli::SequenceParams p = uwme::stimuli::scene_defaults("mixed");
    p.frames = 8;
    p.seed = 11;
    uwme::stimuli::write_sequence(uwme::stimuli::generate_sequence(p), p, d);
    return d;
  }();
  return dir;
}

fs::path frame_file(const fs::path& dir, int k) { return dir / cv::format("frame_%04d.png", k); }
cv::Mat frame(int k) { return cv::imread(frame_file(sequence(), k).string(), cv::IMREAD_UNCHANGED); }

// A folder with the first `n` frames of the sequence (8-bit grey PNGs).
fs::path copy_frames(const std::string& name, int n) {
  const fs::path d = dir_for(name);
  for (int k = 0; k < n; ++k) fs::copy_file(frame_file(sequence(), k), frame_file(d, k));
  return d;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

CliResult run(const std::string& model, const fs::path& input, const fs::path& out, const std::string& extra = "") {
  return run_uwme_sim("run --quiet --model " + model + " --input " + q(input) + " --out " + q(out) + " " + extra);
}

// Exactly one line on stderr, holding every one of `names`.
void expect_one_line_naming(const CliResult& r, const std::vector<std::string>& names, const std::string& what) {
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
  EXPECT_EQ(r.err.back(), '\n') << what << ": " << r.err;
  for (const auto& n : names) EXPECT_NE(r.err.find(n), std::string::npos) << what << ": '" << n << "' in " << r.err;
}

// Every line as many cells as the header, the last one ended by a newline; the number
// of data rows.
std::size_t expect_complete_csv(const fs::path& p) {
  const std::string text = uwme::test::read_text(p);
  EXPECT_FALSE(text.empty()) << p;
  if (text.empty()) return 0;
  EXPECT_EQ(text.back(), '\n') << p << ": the last line is not complete";
  const auto rows = uwme::test::read_csv_cells(p);
  for (std::size_t i = 1; i < rows.size(); ++i)
    EXPECT_EQ(rows[i].size(), rows[0].size()) << p << " line " << i + 1;
  return rows.size() - 1;
}

nlohmann::json report(const fs::path& out) {
  try {
    return nlohmann::json::parse(uwme::test::read_text(out / "report.json"));
  } catch (const std::exception& e) {
    ADD_FAILURE() << out / "report.json" << ": " << e.what();
    return {};
  }
}

int col(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

// frames.csv's `status` and `corners` cells, one per frame.
std::vector<std::string> column_of(const fs::path& out, const std::string& name) {
  const auto rows = uwme::test::read_csv_cells(out / "frames.csv");
  std::vector<std::string> v;
  if (rows.empty()) return v;
  const int c = col(rows[0], name);
  EXPECT_GE(c, 0) << name;
  if (c < 0) return v;
  for (std::size_t i = 1; i < rows.size(); ++i) v.push_back(rows[i][static_cast<std::size_t>(c)]);
  return v;
}

// No temporary file left beside report.json and mosaic.png (they are renamed into place).
void expect_no_temporaries(const fs::path& out) {
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

// A bad frame in the middle of the folder: exit 2, one line naming the file, and the
// frames before it written completely.
void expect_stops_at(const std::string& model, const fs::path& input, const fs::path& out, const std::string& file,
                     const std::string& why, int frames_before, const std::string& extra = "") {
  const std::string what = model + " " + file;
  const CliResult r = run(model, input, out, extra);
  EXPECT_EQ(r.status, 2) << what << ": " << r.err;
  expect_one_line_naming(r, {file, why}, what);
  EXPECT_EQ(expect_complete_csv(out / "frames.csv"), static_cast<std::size_t>(frames_before)) << what;
  expect_complete_csv(out / "pairs.csv");
  const nlohmann::json rep = report(out);
  EXPECT_EQ(rep["sim"]["frames"], frames_before) << what;
  EXPECT_EQ(rep["sim"]["interrupted"], false) << what;
  EXPECT_NE(rep.value("error", "").find(file), std::string::npos) << what;
  EXPECT_TRUE(fs::exists(out / "mosaic.png")) << what;
  // The schedule of the frames done, every model's (the reference model computes it).
  std::set<std::string> scheduled;
  for (const std::string& line : uwme::test::read_lines(out / "schedule.csv"))
    if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0]))) scheduled.insert(line.substr(0, line.find(',')));
  EXPECT_EQ(scheduled.size(), static_cast<std::size_t>(frames_before)) << what;
  const auto frames = column_of(out, "frame");
  for (int k = 0; k < static_cast<int>(frames.size()); ++k) EXPECT_EQ(frames[k], std::to_string(k)) << what;
  expect_no_temporaries(out);
}

}  // namespace

TEST(CliErrors, MissingInputPath) {
  for (const auto& m : models()) {
    const fs::path out = dir_for("missing_" + m) / "out";
    const CliResult r = run(m, "/nonexistent/uwme/frames", out);
    EXPECT_EQ(r.status, 2) << m;
    expect_one_line_naming(r, {"/nonexistent/uwme/frames", "no such file"}, m);
  }
}

TEST(CliErrors, EmptyFolder) {
  for (const auto& m : models()) {
    const fs::path empty = dir_for("empty_" + m);
    std::ofstream(empty / "gt.csv") << "frame\n";  // not an image: the folder still holds none
    const CliResult r = run(m, empty, dir_for("empty_out_" + m));
    EXPECT_EQ(r.status, 2) << m;
    expect_one_line_naming(r, {empty.string(), "no image files"}, m);
  }
}

TEST(CliErrors, UnreadableOrTruncatedImageInTheMiddleOfAFolder) {
  for (const auto& m : models()) {
    // A valid PNG cut in half as frame 3.
    const fs::path cut = copy_frames("truncated_" + m, 6);
    const std::string png = uwme::test::read_text(frame_file(cut, 3));
    std::ofstream(frame_file(cut, 3), std::ios::binary | std::ios::trunc) << png.substr(0, png.size() / 2);
    expect_stops_at(m, cut, dir_for("truncated_out_" + m), "frame_0003.png", "cannot read the image", 3);
    // A text file named .png as frame 2.
    const fs::path text = copy_frames("text_png_" + m, 6);
    std::ofstream(frame_file(text, 2), std::ios::trunc) << "not a picture\n";
    expect_stops_at(m, text, dir_for("text_png_out_" + m), "frame_0002.png", "cannot read the image", 2);
    // Either as the single image given to --input: no frame, the same one line.
    for (const fs::path& single : {frame_file(cut, 3), frame_file(text, 2)}) {
      const CliResult r = run(m, single, dir_for("single_out_" + m));
      EXPECT_EQ(r.status, 2) << m << " " << single;
      expect_one_line_naming(r, {single.string(), "cannot read the image"}, m + " " + single.string());
    }
  }
}

// A malformed DICOM file (preamble, "DICM" at byte 128, broken elements): OpenCV picks
// its decoder by content, and Debian's GDCM reader asserted on this one, aborting
// uwme-sim with its message swallowed (found by fuzz_image_loader; the bytes are its
// input). A file that starts like no frame format is refused as such before any decoder
// sees it: named .png in a folder it is a bad frame like any other; as a numbered file of
// another name (OpenCV's image-sequence video backend would cv::imread it) it is no video
// either, FFmpeg being the only video backend.
TEST(CliErrors, AFileInAnotherFormatIsABadFrameNotACrash) {
  static const unsigned char kDicom[] = {
        0x4f, 0x44, 0x4c, 0x5f, 0x56, 0x45, 0x52, 0x53, 0x49, 0x4f, 0x4e, 0x5f,
        0x49, 0x44, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x6b,
        0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
        0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
        0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
        0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0xf8, 0x49, 0x48, 0x44,
        0x52, 0x00, 0x00, 0x00, 0x28, 0x00, 0x44, 0x49, 0x43, 0x4d, 0x00, 0x00,
        0x1e, 0x08, 0x00, 0x00, 0x00, 0x00, 0x7b, 0xb6, 0x03, 0x01, 0x00, 0x00,
        0x01, 0x38, 0x49, 0x99, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
        0xff, 0xff, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0xf8, 0x49,
        0x48, 0x44, 0x52, 0x00, 0x00, 0x00, 0x28, 0x00, 0x44, 0x49, 0x43, 0x4d,
        0x00
  };
  const std::string dicom(reinterpret_cast<const char*>(kDicom), sizeof kDicom);
  ASSERT_EQ(dicom.substr(128, 4), "DICM");
  for (const auto& m : models()) {
    const fs::path dir = copy_frames("dicom_" + m, 5);
    std::ofstream(frame_file(dir, 2), std::ios::binary | std::ios::trunc) << dicom;
    expect_stops_at(m, dir, dir_for("dicom_out_" + m), "frame_0002.png", "cannot read the image (not PNG, JPEG", 2);
    const fs::path single = dir_for("dicom_single_" + m) / "scan_0001.dcm";
    std::ofstream(single, std::ios::binary) << dicom;
    const CliResult r = run(m, single, dir_for("dicom_single_out_" + m));
    EXPECT_EQ(r.status, 2) << m << ": " << r.err;
    expect_one_line_naming(r, {single.string(), "nor a video FFmpeg reads"}, m + " " + single.string());
  }
}

// A file that looks like JPEG 2000 and DICOM at once (fuzz_image_loader's find): OpenCV
// hands it to GDCM, which aborts. The decoder runs in uwme-frame-decoder, so under every
// name the loader reads as a frame it is a bad frame: exit 2, one line naming it and the
// decoder's end, frame 0 written completely.
TEST(CliErrors, APolyglotThatAbortsItsDecoderIsABadFrameUnderEveryFrameExtension) {
  const std::string polyglot = uwme::test::jp2_dicom_polyglot();
  for (const auto& m : models()) {
    for (const std::string& ext : uwme::test::frame_extensions()) {
      const std::string name = "frame_0001" + ext;
      const fs::path dir = copy_frames("polyglot_" + m + ext, 1);
      std::ofstream(dir / name, std::ios::binary) << polyglot;
      expect_stops_at(m, dir, dir_for("polyglot_out_" + m + ext), name, "cannot read the image", 1);
      // Given alone to --input, the same one line.
      const CliResult r = run(m, dir / name, dir_for("polyglot_single_out_" + m + ext));
      EXPECT_EQ(r.status, 2) << m << " " << name << ": " << r.err;
      expect_one_line_naming(r, {(dir / name).string(), "cannot read the image"}, m + " single " + name);
    }
    // Alone and named like no image, it starts like JPEG 2000: read as one, the same line.
    const fs::path bare = dir_for("polyglot_bare_" + m) / "frame_0001";
    std::ofstream(bare, std::ios::binary) << polyglot;
    const CliResult b = run(m, bare, dir_for("polyglot_bare_out_" + m));
    EXPECT_EQ(b.status, 2) << m << ": " << b.err;
    expect_one_line_naming(b, {bare.string(), "cannot read the image"}, m + " bare");
    // The decoder's own words come through: GDCM's assertion, and how the decoder ended.
    const fs::path dir = copy_frames("polyglot_words_" + m, 1);
    std::ofstream(dir / "frame_0001.jp2", std::ios::binary) << polyglot;
    const CliResult r = run(m, dir, dir_for("polyglot_words_out_" + m));
    EXPECT_EQ(r.status, 2) << m;
    expect_one_line_naming(r, {"frame_0001.jp2", "the decoder died of SIGABRT", "is.good()"}, m);
  }
}

// Every frame format's signature with DICOM's mark at byte 128: whichever decoder takes
// it, a bad frame and never a crash, in every model.
TEST(CliErrors, EveryFormatMadeAPolyglotWithDicomIsABadFrame) {
  for (const auto& m : models()) {
    for (const auto& [format, bytes] : uwme::test::dicom_polyglots()) {
      SCOPED_TRACE(m + ": " + format);
      const fs::path dir = copy_frames("dicom_polyglot_" + m, 1);
      std::ofstream(dir / "frame_0001.png", std::ios::binary) << bytes;
      expect_stops_at(m, dir, dir_for("dicom_polyglot_out_" + m), "frame_0001.png", "cannot read the image", 1);
    }
  }
}

TEST(CliErrors, FrameOfTheWrongSizeUnlessResizeIsSet) {
  for (const auto& m : models()) {
    const fs::path dir = copy_frames("wrong_size_" + m, 5);
    cv::Mat small;
    cv::resize(frame(2), small, cv::Size(210, 144), 0, 0, cv::INTER_AREA);
    cv::imwrite(frame_file(dir, 2).string(), small);
    expect_stops_at(m, dir, dir_for("wrong_size_out_" + m), "frame_0002.png", "video.resize", 2);
    // With video.resize=true it runs, and the frame's status says it was resized.
    const fs::path out = dir_for("wrong_size_resized_" + m);
    const CliResult r = run(m, dir, out, "--set video.resize=true");
    EXPECT_EQ(r.status, 0) << m << ": " << r.err;
    const auto status = column_of(out, "status");
    ASSERT_EQ(status.size(), 5u) << m;
    EXPECT_NE(status[2].find("(resized)"), std::string::npos) << m << ": " << status[2];
    EXPECT_EQ(status[1], "ok") << m;
    EXPECT_EQ(report(out)["input"]["resized_frames"], 1) << m;
  }
}

TEST(CliErrors, ConfigurationErrorsNameTheKeyAndWriteNothing) {
  const fs::path dir = dir_for("config");
  const fs::path unknown = dir / "unknown.yaml", nan = dir / "nan.yaml", malformed = dir / "malformed.yaml";
  std::ofstream(unknown) << "match:\n  corr_window: 7\n  serch_window: 13\n";
  std::ofstream(nan) << "corner:\n  n_points: many\n";
  std::ofstream(malformed) << "match:\n  corr_window: 7\n  search_window: [13\n";
  struct Case {
    std::string args;
    std::vector<std::string> names;
  };
  const std::vector<Case> cases = {
      {"--set match.corr_windw=7", {"unknown config key 'match.corr_windw'"}},
      {"--config " + q(unknown), {"unknown.yaml:3", "unknown config key 'match.serch_window'"}},
      {"--set match.clock_mhz=fast", {"match.clock_mhz", "expects a number", "fast"}},
      {"--config " + q(nan), {"nan.yaml:2", "corner.n_points", "expects an integer", "many"}},
      {"--config " + q(malformed), {"malformed.yaml:3", "malformed YAML"}},
      {"--config " + q(dir / "nosuch.yaml"), {"nosuch.yaml", "cannot read"}},
      {"--set match.corr_window=14", {"match.corr_window", "must be odd"}},
      {"--set match.search_window=20", {"match.search_window", "must be odd"}},
      {"--set match.corr_window=1", {"match.corr_window", "out of range [3, 25]"}},
      {"--set match.corr_window=27 --set match.search_window=61", {"match.corr_window", "out of range [3, 25]"}},
      {"--set match.search_window=15", {"match.search_window", "larger than match.corr_window"}},
      {"--set match.corr_window=7 --set match.search_window=5", {"match.search_window", "larger than match.corr_window"}},
      {"--set corner.n_points=0", {"corner.n_points", "out of range [1, 1024]"}},
      {"--set corner.n_points=-5", {"corner.n_points", "out of range [1, 1024]"}},
      {"--set corner.n_points=1025", {"corner.n_points", "out of range [1, 1024]"}},
  };
  for (const auto& m : models()) {
    for (const Case& c : cases) {
      const fs::path out = dir / ("out_" + m);
      const CliResult r = run(m, sequence(), out, "--frames 2 " + c.args);
      EXPECT_EQ(r.status, 2) << m << " " << c.args;
      expect_one_line_naming(r, c.names, m + " " + c.args);
      EXPECT_FALSE(fs::exists(out / "frames.csv")) << m << " " << c.args << ": nothing is written";
    }
    // N at the limit (the board's 1024-entry corner list) is fine.
    const CliResult ok = run(m, sequence(), dir / ("n1024_" + m), "--frames 2 --set corner.n_points=1024");
    EXPECT_EQ(ok.status, 0) << m << ": " << ok.err;
  }
}

// The hardware views keep the thesis' 64-bit PPE (n ≤ 15, table 6.6); the reference
// model takes chapter 4's 25×25 in 61×61 (thesis 4.4.2).
TEST(CliErrors, HardwareViewsRefuseCorrelationWindowsAbove15) {
  const fs::path dir = dir_for("wide_window");
  for (const auto& m : models()) {
    for (const char* n : {"17", "25"}) {
      const fs::path out = dir / ("out_" + m + "_" + n);
      const CliResult r =
          run(m, sequence(), out, std::string("--frames 2 --set match.corr_window=") + n + " --set match.search_window=61");
      if (m == "reference") {
        EXPECT_EQ(r.status, 0) << n << ": " << r.err;
        EXPECT_TRUE(fs::exists(out / "pairs.csv"));
        continue;
      }
      EXPECT_EQ(r.status, 2) << m << " n=" << n;
      expect_one_line_naming(r, {"config key 'match.corr_window'", std::string(n) + " is beyond the " + m,
                                 "n ≤ 15", "--model reference"},
                             m + " n=" + n);
      EXPECT_FALSE(fs::exists(out / "frames.csv")) << m << ": nothing is written";
    }
    const CliResult ok = run(m, sequence(), dir / ("n15_" + m), "--frames 2 --set match.corr_window=15");
    EXPECT_EQ(ok.status, 0) << m << ": " << ok.err;
  }
  // A sweep refuses such a point before anything runs.
  const fs::path sweep = dir / "sweep.yaml";
  std::ofstream(sweep) << "input: " << sequence().string() << "\nmodel: tlm\nframes: 1\nsweep:\n  - match.corr_window: [15, 25]\n"
                       << "set: {match.search_window: 61}\n";
  const CliResult s = run_uwme_sim("sweep --config " + q(sweep) + " --out " + q(dir / "sweep_out"));
  EXPECT_EQ(s.status, 2) << s.err;
  expect_one_line_naming(s, {"point 1", "match.corr_window", "n ≤ 15"}, "sweep");
}

TEST(CliErrors, PixelClockTooLowForThePixelRate) {
  for (const auto& m : models()) {
    // 6 MHz: 384 samples in the 64 µs PAL line, fewer than the 420 active pixels.
    for (const char* mhz : {"1", "6"}) {
      const fs::path out = dir_for(std::string("slow_clock_") + mhz + "_" + m);
      const CliResult r = run(m, sequence(), out, std::string("--frames 2 --set video.pixel_clock_mhz=") + mhz);
      EXPECT_EQ(r.status, 2) << m << " " << mhz;
      // Every model names the clock (the RTL/TLM testbench's camera: app/chip_run.cpp).
      EXPECT_NE(r.err.find("config key 'video.pixel_clock_mhz'"), std::string::npos) << m << ": " << r.err;
      expect_one_line_naming(r, {"420", std::string(mhz) + " MHz"}, m);
      EXPECT_FALSE(fs::exists(out / "frames.csv")) << m;
    }
    // 7 MHz: 448 samples, room for 420 pixels, the porch and the sync.
    const CliResult ok = run(m, sequence(), dir_for("clock7_" + m), "--frames 2 --set video.pixel_clock_mhz=7");
    EXPECT_EQ(ok.status, 0) << m << ": " << ok.err;
  }
}

TEST(CliErrors, OutputPathThatCannotBeCreated) {
  const fs::path blocked = dir_for("blocked") / "a_file";
  std::ofstream(blocked) << "x";
  for (const auto& m : models()) {
    const CliResult r = run(m, sequence(), blocked / "out", "--frames 2");
    EXPECT_EQ(r.status, 2) << m;
    expect_one_line_naming(r, {(blocked / "out").string(), "cannot create"}, m);
  }
#ifdef UWME_TEST_WITH_SYSTEMC
  const CliResult vcd = run("rtl", sequence(), dir_for("blocked_vcd"), "--frames 2 --vcd " + q(blocked / "w.vcd"));
  EXPECT_EQ(vcd.status, 2);
  expect_one_line_naming(vcd, {"--vcd", (blocked / "w.vcd").string()}, "vcd");
#endif
}

TEST(CliErrors, SixteenBitAndColourFramesRunWithANoteInStatus) {
  const int n = 4;
  const fs::path deep = dir_for("deep"), colour = dir_for("colour");
  for (int k = 0; k < n; ++k) {
    cv::Mat d16, bgr;
    frame(k).convertTo(d16, CV_16U, 257.0);  // 16-bit, exactly 257 × the 8-bit value
    ASSERT_TRUE(cv::imwrite(frame_file(deep, k).string(), d16));
    cv::cvtColor(frame(k), bgr, cv::COLOR_GRAY2BGR);
    ASSERT_TRUE(cv::imwrite(frame_file(colour, k).string(), bgr));
  }
  ASSERT_EQ(cv::imread(frame_file(deep, 0).string(), cv::IMREAD_UNCHANGED).depth(), CV_16U);
  ASSERT_EQ(cv::imread(frame_file(colour, 0).string(), cv::IMREAD_UNCHANGED).channels(), 3);
  for (const auto& m : models()) {
    const fs::path grey_out = dir_for("grey_out_" + m);
    ASSERT_EQ(run(m, sequence(), grey_out, "--frames 4").status, 0) << m;
    struct Case {
      fs::path input;
      std::string note, report_key;
    };
    for (const Case& c : {Case{deep, "converted from 16-bit", "depth_scaled_frames"},
                          Case{colour, "colour converted to grey", "colour_converted_frames"}}) {
      const fs::path out = dir_for("converted_out_" + m + "_" + c.input.filename().string());
      const CliResult r = run(m, c.input, out);
      ASSERT_EQ(r.status, 0) << m << " " << c.note << ": " << r.err;
      EXPECT_TRUE(r.err.empty()) << r.err;
      const auto status = column_of(out, "status");
      ASSERT_EQ(status.size(), static_cast<std::size_t>(n));
      EXPECT_EQ(status[0], "initial (" + c.note + ")") << m;
      for (int k = 1; k < n; ++k) EXPECT_EQ(status[k], "ok (" + c.note + ")") << m << " frame " << k;
      EXPECT_EQ(report(out)["input"][c.report_key], n) << m;
      EXPECT_EQ(report(out)["results"]["status"]["ok"], n - 1) << m;
      // The conversions are exact here: the same pairs as the 8-bit grey frames.
      EXPECT_EQ(uwme::test::read_text(out / "pairs.csv"), uwme::test::read_text(grey_out / "pairs.csv")) << m;
      expect_complete_csv(out / "frames.csv");
    }
  }
}

TEST(CliErrors, FlatAndSaturatedFramesRunWithNoCorners) {
  const fs::path flat = dir_for("flat"), saturated = dir_for("saturated");
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(cv::imwrite(frame_file(flat, k).string(), cv::Mat(288, 420, CV_8UC1, cv::Scalar(128))));
    ASSERT_TRUE(cv::imwrite(frame_file(saturated, k).string(), cv::Mat(288, 420, CV_8UC1, cv::Scalar(255))));
  }
  for (const auto& m : models()) {
    for (const fs::path& input : {flat, saturated}) {
      const std::string what = m + " " + input.filename().string();
      const fs::path out = dir_for("nocorners_" + m + "_" + input.filename().string());
      const CliResult r = run(m, input, out);
      ASSERT_EQ(r.status, 0) << what << ": " << r.err;
      EXPECT_TRUE(r.err.empty()) << what << ": " << r.err;
      EXPECT_EQ(expect_complete_csv(out / "frames.csv"), 3u) << what;
      EXPECT_EQ(expect_complete_csv(out / "pairs.csv"), 0u) << what;
      const auto status = column_of(out, "status"), corners = column_of(out, "corners");
      ASSERT_EQ(status.size(), 3u);
      EXPECT_EQ(status[0], "initial (no corners)") << what;
      for (int k = 1; k < 3; ++k) {
        EXPECT_EQ(corners[k], "0") << what;
        EXPECT_EQ(status[k], "few_pairs (no corners)") << what;
      }
      const nlohmann::json rep = report(out);
      EXPECT_EQ(rep["results"]["corners"], 0) << what;
      EXPECT_EQ(rep["results"]["status"]["few_pairs"], 2) << what;
    }
  }
}

namespace {

// Starts uwme-sim with `args` (no shell), stdout and stderr into files.
pid_t start(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      ::dup2(::fileno(f), 1);
      ::dup2(::fileno(f), 2);
    }
    std::vector<char*> argv;
    std::string exe = UWME_SIM_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

// Data rows of a CSV file being written (0 while it does not exist).
std::size_t rows_now(const fs::path& p) {
  const std::string t = uwme::test::read_text(p);
  const auto lines = static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n'));
  return lines > 0 ? lines - 1 : 0;
}

bool wait_for(const std::function<bool()>& ready, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

int wait_exit(pid_t pid) {
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

// A long input without copying pixels: hard links to the sequence's frames.
const fs::path& long_input() {
  static const fs::path dir = [] {
    const fs::path d = dir_for("long");
    for (int k = 0; k < 600; ++k) fs::create_hard_link(frame_file(sequence(), k % 8), frame_file(d, k));
    return d;
  }();
  return dir;
}

}  // namespace

TEST(CliErrors, SigintAndSigtermFinishTheFrameFlushAndReportInterrupted) {
  for (const auto& m : models()) {
    for (const int sig : {SIGINT, SIGTERM}) {
      const std::string what = m + (sig == SIGINT ? " SIGINT" : " SIGTERM");
      const fs::path out = dir_for(std::string("signal_") + m + "_" + std::to_string(sig));
      const pid_t pid = start({"run", "--quiet", "--model", m, "--input", long_input().string(), "--out",
                               out.string()},
                              out.parent_path() / (out.filename().string() + ".log"));
      ASSERT_GT(pid, 0);
      const bool running = wait_for([&] { return rows_now(out / "frames.csv") >= 3; }, 120);
      ::kill(pid, sig);
      const int code = wait_exit(pid);
      ASSERT_TRUE(running) << what << ": no frames written";
      EXPECT_EQ(code, 128 + sig) << what;
      const std::size_t rows = expect_complete_csv(out / "frames.csv");
      expect_complete_csv(out / "pairs.csv");
      EXPECT_GE(rows, 3u) << what;
      EXPECT_LT(rows, 600u) << what << ": the run was not interrupted";
      const nlohmann::json rep = report(out);
      EXPECT_EQ(rep["sim"]["interrupted"], true) << what;
      EXPECT_EQ(rep["sim"]["frames"], rows) << what;
      EXPECT_TRUE(rep.contains("config") && rep.contains("stages") && rep.contains("resources")) << what;
      const auto frames = column_of(out, "frame");
      for (std::size_t k = 0; k < frames.size(); ++k) EXPECT_EQ(frames[k], std::to_string(k)) << what;
      expect_no_temporaries(out);
    }
  }
}

TEST(CliErrors, InterruptedSweepResumesOnlyTheMissingPoints) {
  const fs::path dir = dir_for("sweep");
  const fs::path file = dir / "sweep.yaml", out = dir / "out";
  std::ofstream(file) << "input: " << long_input().string() << "\nframes: 150\nmodel: reference\n"
                      << "sweep:\n  - match.clock_mhz: [10, 15, 20, 25, 30, 35]\n";
  const pid_t pid = start({"sweep", "--config", file.string(), "--out", out.string(), "--jobs", "2"}, dir / "log1");
  ASSERT_GT(pid, 0);
  // Stop it while its first points are running.
  const bool running = wait_for([&] { return rows_now(out / "points" / "0000" / "frames.csv") >= 3; }, 120);
  ::kill(pid, SIGINT);
  const int code = wait_exit(pid);
  ASSERT_TRUE(running);
  EXPECT_EQ(code, 130) << uwme::test::read_text(dir / "log1");
  int done = 0, stopped = 0;
  for (int i = 0; i < 6; ++i) {
    const fs::path p = out / "points" / cv::format("%04d", i);
    if (!fs::exists(p / "report.json")) continue;
    const nlohmann::json rep = report(p);
    if (rep["sim"]["interrupted"] == false) {
      ++done;
    } else {
      ++stopped;
      expect_complete_csv(p / "frames.csv");  // a stopped point: complete rows too
    }
  }
  EXPECT_LT(done, 6) << "the sweep was not interrupted";
  // The points running were stopped too (the signal went to the sweep process alone).
  EXPECT_GE(stopped, 1) << uwme::test::read_text(dir / "log1");
  const CliResult again = run_uwme_sim("sweep --config " + q(file) + " --out " + q(out) + " --jobs 2");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("6 points, " + std::to_string(6 - done) + " to run"), std::string::npos) << again.err;
  for (int i = 0; i < 6; ++i) {
    const fs::path p = out / "points" / cv::format("%04d", i);
    EXPECT_EQ(report(p)["sim"]["interrupted"], false) << i;
    EXPECT_EQ(expect_complete_csv(p / "frames.csv"), 150u) << i;
  }
  EXPECT_EQ(uwme::test::read_csv_cells(out / "sweep.csv").size(), 7u);
}

// A sequence whose trajectory needs a seabed larger than the generator makes is the
// user's parameter, not an internal error: one line naming it, exit status 2.
TEST(CliErrors, AStimuliTrajectoryTooLongForTheSeabedIsAParameterError) {
  const auto out = uwme::test::fresh_dir("uwme_cli_errors", "stimuli_too_long");
  const CliResult r = run_uwme_sim("stimuli --out '" + out.string() + "' --frames 1000 --seed 1 --scene sand");
  EXPECT_EQ(r.status, 2) << r.err;
  expect_one_line_naming(r, {"frames", "too large a seabed"}, "stimuli --frames 1000");
  EXPECT_FALSE(std::filesystem::exists(out / "frame_0000.png"));
}
