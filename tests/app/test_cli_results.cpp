// Every result belongs to the run that reports it, through the real uwme-sim executable:
// a re-used output folder holds only the last run's outputs (and report.json lists them),
// frames are read in natural order with each frame's file named in frames.csv, every run
// ends with one summary line on stderr, and options a model cannot honour are refused by
// every such model before anything is written.
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "tests/app/cli_runner.h"

namespace fs = std::filesystem;
using uwme::test::CliResult;
using uwme::test::run_uwme_sim;

namespace {

const fs::path kDefault = fs::path(UWME_SOURCE_DIR) / "stimuli/default";

std::vector<std::string> models() { return uwme::test::built_models(); }

fs::path dir_for(const std::string& name) { return uwme::test::fresh_dir("uwme_cli_results", name); }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
fs::path default_frame(int k) { return kDefault / cv::format("frame_%04d.png", k); }

CliResult run(const std::string& model, const fs::path& input, const fs::path& out, const std::string& extra = "") {
  return run_uwme_sim("run --model " + model + " --input " + q(input) + " --out " + q(out) + " " + extra);
}

nlohmann::json report(const fs::path& out) { return nlohmann::json::parse(uwme::test::read_text(out / "report.json")); }

// Every file below `dir`, relative to it ("viz/match_0001.png").
std::set<std::string> files_below(const fs::path& dir) {
  std::set<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.insert(e.path().lexically_relative(dir).string());
  return files;
}

std::vector<std::string> column(const fs::path& csv, const std::string& name) {
  const auto rows = uwme::test::read_csv_cells(csv);
  std::vector<std::string> v;
  if (rows.empty()) return v;
  const auto c = static_cast<std::size_t>(std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin());
  EXPECT_LT(c, rows[0].size()) << csv << " has no column " << name;
  if (c >= rows[0].size()) return v;
  for (std::size_t i = 1; i < rows.size(); ++i) v.push_back(rows[i].at(c));
  return v;
}

// The outputs report.json says the run wrote are exactly the files in the folder, but
// for `foreign` (files of the user's that the run must leave alone).
void expect_folder_is_the_runs(const fs::path& out, const std::set<std::string>& foreign, const std::string& what) {
  std::set<std::string> listed;
  const nlohmann::json r = report(out);
  for (const auto& o : r["outputs"]) listed.insert(o.get<std::string>());
  std::set<std::string> present = files_below(out);
  for (const std::string& f : foreign) {
    EXPECT_EQ(present.count(f), 1u) << what << ": the user's " << f << " is gone";
    present.erase(f);
  }
  EXPECT_EQ(present, listed) << what;
}

// A 6-frame MJPG video of the default sequence's first frames.
fs::path write_video(const fs::path& dir) {
  const fs::path video = dir / "clip.avi";
  cv::VideoWriter w(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, cv::Size(420, 288), true);
  EXPECT_TRUE(w.isOpened());
  for (int k = 0; k < 6; ++k) {
    cv::Mat colour;
    cv::cvtColor(cv::imread(default_frame(k).string(), cv::IMREAD_GRAYSCALE), colour, cv::COLOR_GRAY2BGR);
    w.write(colour);
  }
  return video;
}

// `cmd` run with a terminal as its stdout and stderr (util-linux script(1)); `out` is
// what the terminal showed, both streams.
CliResult on_a_terminal(const std::string& cmd) {
  CliResult r;
  const std::string line = "script -qec \"" + cmd + "\" /dev/null </dev/null";
  std::FILE* p = ::popen(line.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace

TEST(CliResults, AReusedOutputFolderHoldsOnlyTheLastRunsOutputs) {
  const fs::path dir = dir_for("reused");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  std::ofstream(out / "notes.txt") << "the user's own file\n";
  const std::string first = models().size() > 1 ? "tlm" : "reference";

  // 1. A run with --viz on a sequence with ground truth: schedule,
  //    quality.csv, six frames of viz/.
  CliResult r = run(first, kDefault, out, "--quiet --frames 6 --viz");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "quality.csv"));
  EXPECT_TRUE(fs::exists(out / "viz" / "match_0005.png"));
  expect_folder_is_the_runs(out, {"notes.txt"}, first + " --viz");

  // 2. The reference model on 2 frames without ground truth: nothing of run 1 is left.
  const fs::path plain = dir / "plain";
  fs::create_directories(plain);
  for (int k = 0; k < 2; ++k) fs::copy_file(default_frame(k), plain / default_frame(k).filename());
  r = run("reference", plain, out, "--quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(files_below(out), (std::set<std::string>{"frames.csv", "pairs.csv", "report.json", "mosaic.png",
                                                      "schedule.csv", "schedule.png", "realtime.png", "notes.txt"}));
  expect_folder_is_the_runs(out, {"notes.txt"}, "reference after " + first);
  EXPECT_EQ(column(out / "frames.csv", "frame").size(), 2u);

  // 3. A video into the same folder: its frames named by the video and their index.
  const fs::path video = write_video(dir);
  r = run("reference", video, out, "--quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  expect_folder_is_the_runs(out, {"notes.txt"}, "video");
  const std::vector<std::string> sources = column(out / "frames.csv", "source");
  ASSERT_EQ(sources.size(), 6u);
  for (std::size_t k = 0; k < sources.size(); ++k) EXPECT_EQ(sources[k], "clip.avi frame " + std::to_string(k));
  const nlohmann::json input = report(out)["input"];
  EXPECT_EQ(input["kind"], "video");
  EXPECT_EQ(input["frames"], 6);
  EXPECT_EQ(input["files"].get<std::vector<std::string>>(), sources);
  EXPECT_EQ(input["path"], video.string());
  EXPECT_TRUE(input["ground_truth"].is_null());
  EXPECT_EQ(input["config_sha256"].get<std::string>().size(), 64u);
}

#ifdef UWME_TEST_WITH_SYSTEMC
TEST(CliResults, AnEarlierRunsWaveformsInsideTheFolderGoToo) {
  const fs::path out = dir_for("waves") / "out";
  CliResult r = run("rtl", kDefault, out,
                    "--quiet --frames 2 --vcd " + q(out / "waves.vcd") + " --set trace.scopes=tb.accelerator.matcher");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(out / "waves.vcd"));
  ASSERT_TRUE(fs::exists(out / "waves.gtkw"));
  expect_folder_is_the_runs(out, {}, "rtl --vcd");
  // A trace.scopes that selects nothing is refused before any file is touched.
  const auto vcd_size = fs::file_size(out / "waves.vcd");
  const std::string frames_before = uwme::test::read_text(out / "frames.csv");
  r = run("rtl", kDefault, out, "--quiet --frames 2 --vcd " + q(out / "waves.vcd") + " --set trace.scopes=tb.nothing");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(fs::file_size(out / "waves.vcd"), vcd_size);
  EXPECT_EQ(uwme::test::read_text(out / "frames.csv"), frames_before);
  // Without --vcd the old waveform and save file go with the rest.
  r = run("tlm", kDefault, out, "--quiet --frames 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "waves.vcd"));
  EXPECT_FALSE(fs::exists(out / "waves.gtkw"));
  expect_folder_is_the_runs(out, {}, "tlm after rtl --vcd");
}
#endif

TEST(CliResults, UnpaddedFrameNumbersAreReadInNumericOrder) {
  const fs::path dir = dir_for("unpadded");
  // The same 12 frames as f_1 … f_12 and as zero-padded names, whose text order is their
  // numeric order: the two runs must see the same sequence.
  const fs::path unpadded = dir / "unpadded", padded = dir / "padded";
  fs::create_directories(unpadded);
  fs::create_directories(padded);
  std::vector<std::string> expected;
  for (int k = 0; k < 12; ++k) {
    fs::copy_file(default_frame(k), unpadded / ("f_" + std::to_string(k + 1) + ".png"));
    fs::copy_file(default_frame(k), padded / cv::format("f_%03d.png", k + 1));
    expected.push_back("f_" + std::to_string(k + 1) + ".png");
  }
  const CliResult a = run("reference", unpadded, dir / "out_unpadded", "--quiet");
  const CliResult b = run("reference", padded, dir / "out_padded", "--quiet");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(column(dir / "out_unpadded" / "frames.csv", "source"), expected);
  EXPECT_EQ(uwme::test::read_text(dir / "out_unpadded" / "pairs.csv"),
            uwme::test::read_text(dir / "out_padded" / "pairs.csv"));
  EXPECT_EQ(column(dir / "out_unpadded" / "frames.csv", "kept"), column(dir / "out_padded" / "frames.csv", "kept"));
  EXPECT_EQ(report(dir / "out_unpadded")["input"]["files"].get<std::vector<std::string>>(), expected);
  // The configuration's checksum: equal for equal settings, not for others.
  EXPECT_EQ(report(dir / "out_unpadded")["input"]["config_sha256"], report(dir / "out_padded")["input"]["config_sha256"]);
  ASSERT_EQ(run("reference", padded, dir / "out_n50", "--quiet --set corner.n_points=50").status, 0);
  EXPECT_NE(report(dir / "out_n50")["input"]["config_sha256"], report(dir / "out_padded")["input"]["config_sha256"]);

  // Names with no order a program can know: one line naming both files, nothing written.
  struct Case {
    std::string extra_file;
    std::vector<std::string> named;
  };
  for (const Case& c : {Case{"f_01.png", {"f_01.png", "f_1.png", "same frame number"}},
                        Case{"f_1.jpg", {"f_1.jpg", "f_1.png", "same frame number"}},
                        Case{"mosaic.png", {"mosaic.png", "numbering schemes"}},
                        Case{"g_1.png", {"g_1.png", "f_1.png", "numbering schemes"}}}) {
    fs::copy_file(default_frame(0), unpadded / c.extra_file);
    const fs::path out = dir / ("out_" + c.extra_file);
    const CliResult r = run("reference", unpadded, out, "--quiet");
    EXPECT_EQ(r.status, 2) << c.extra_file << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const std::string& n : c.named) EXPECT_NE(r.err.find(n), std::string::npos) << n << " in " << r.err;
    EXPECT_NE(r.err.find(unpadded.string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.extra_file << ": nothing is written";
    fs::remove(unpadded / c.extra_file);
  }

  // Names without numbers have one order (text); a name with a comma is quoted.
  const fs::path named = dir / "named";
  fs::create_directories(named);
  fs::copy_file(default_frame(0), named / "seabed, first.png");
  fs::copy_file(default_frame(1), named / "seabed, second.png");
  const CliResult r = run("reference", named, dir / "out_named", "--quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> lines = uwme::test::read_lines(dir / "out_named" / "frames.csv");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_NE(lines[0].rfind(",status,source"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].rfind(",\"seabed, first.png\""), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].rfind(",\"seabed, second.png\""), std::string::npos) << lines[2];
}

TEST(CliResults, EveryRunEndsWithOneSummaryLineOnStderr) {
  const fs::path dir = dir_for("summary");
  const fs::path three = dir / "three";
  fs::create_directories(three);
  for (int k = 0; k < 3; ++k) fs::copy_file(default_frame(k), three / default_frame(k).filename());
  for (const auto& m : models()) {
    // Off a terminal (the test's pipe): one line saying what was done and where it is.
    const fs::path out = dir / ("out_" + m);
    CliResult r = run(m, three, out);
    ASSERT_EQ(r.status, 0) << m << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << m << ": " << r.err;
    EXPECT_EQ(r.err.rfind("uwme-sim: " + m + " model: 3 frames, 0 dropped in ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("; outputs in " + out.string() + "\n"), std::string::npos) << r.err;
    // --quiet: nothing.
    r = run(m, three, out, "--quiet");
    EXPECT_EQ(r.status, 0);
    EXPECT_EQ(r.err, "");
    // More frames asked for than the input has: said at the start and in the summary.
    r = run(m, three, out, "--frames 50");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(column(out / "frames.csv", "frame").size(), 3u);
    const std::vector<std::string> lines = [&] {
      std::vector<std::string> v;
      std::string line;
      for (const char c : r.err) {
        if (c != '\n') line += c;
        else v.push_back(line), line.clear();
      }
      return v;
    }();
    ASSERT_EQ(lines.size(), 2u) << r.err;
    EXPECT_NE(lines[0].find("sim.frames = 50, but " + three.string() + " has 3 frames"), std::string::npos) << r.err;
    EXPECT_NE(lines[1].find("3 frames, 0 dropped (the input ended before sim.frames = 50)"), std::string::npos)
        << r.err;
  }
}

TEST(CliResults, OnATerminalProgressCountsAsFramesCsvAgainstTheFramesThatRun) {
  // util-linux script(1) gives the run a terminal; its output is what the user saw.
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "no script(1)";
  const fs::path out = dir_for("progress") / "out";
  const std::string cmd = std::string(UWME_SIM_EXE) + " run --model reference --input " + q(kDefault) + " --out " +
                          q(out) + " --frames 4";
  const CliResult r = on_a_terminal(cmd);
  ASSERT_EQ(r.status, 0) << r.out;
  // The last progress update: frames.csv's last frame (3), 4 of the 4 that run (not of
  // the input's 30).
  EXPECT_NE(r.out.find("uwme-sim: frame 3, 4 of 4 done"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("of 30"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("uwme-sim: frame 0, 1 of 4 done"), std::string::npos) << r.out;
}

TEST(CliResults, OptionsAModelCannotHonourAreRefusedByEveryModelBeforeWriting) {
  const fs::path dir = dir_for("options");
  // A folder with an earlier run's outputs: a refused run must leave them as they were.
  const fs::path out = dir / "out";
  ASSERT_EQ(run("reference", kDefault, out, "--quiet --frames 2").status, 0);
  const std::string frames_before = uwme::test::read_text(out / "frames.csv");
  const std::set<std::string> files_before = files_below(out);

  // gt.csv with fewer rows than the frames that run.
  const fs::path short_gt = dir / "short_gt";
  fs::create_directories(short_gt);
  for (int k = 0; k < 4; ++k) fs::copy_file(default_frame(k), short_gt / default_frame(k).filename());
  {
    const std::vector<std::string> gt = uwme::test::read_lines(kDefault / "gt.csv");
    std::ofstream f(short_gt / "gt.csv");
    for (std::size_t i = 0; i < 3; ++i) f << gt.at(i) << "\n";  // header and frames 0, 1
  }
  struct Case {
    std::string args;
    std::vector<std::string> named;
    bool rtl_refuses;
    fs::path input = kDefault;
  };
  const std::vector<Case> cases = {
      {"--frames 2 --vcd " + q(dir / "w.vcd"), {"--vcd", "no signals to trace", "--model rtl"}, false},
      {"--frames 2 --set testbench.fault=short_line", {"testbench.fault", "short_line", "--model rtl"}, false},
      {"--frames -1", {"--frames", "sim.frames", "-1"}, true},
      {"--set sim.frames=-1", {"sim.frames", "-1"}, true},
      {"--frames 4", {(short_gt / "gt.csv").string(), "ground truth for 2 frames", "the run has 4"}, true, short_gt},
      {"--frames 4", {"--out", "input folder"}, true, short_gt},  // --out is the input
  };
  for (const auto& m : models()) {
    for (const Case& c : cases) {
      if (m == "rtl" && !c.rtl_refuses) continue;  // the RTL honours these (test_cli_rtl, test_cli_faults)
      const bool out_is_input = c.named.front() == "--out";
      const std::string what = m + " " + c.args + (out_is_input ? " --out = --input" : "");
      const CliResult r = run(m, c.input, out_is_input ? c.input : out, c.args);
      EXPECT_EQ(r.status, 2) << what << ": " << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
      for (const std::string& n : c.named) EXPECT_NE(r.err.find(n), std::string::npos) << what << ": " << n;
      EXPECT_EQ(files_below(out), files_before) << what;
      EXPECT_EQ(uwme::test::read_text(out / "frames.csv"), frames_before) << what << ": the earlier run is untouched";
      EXPECT_FALSE(fs::exists(dir / "w.vcd")) << what;
    }
    // The frames the ground truth covers run.
    const CliResult ok = run(m, short_gt, dir / ("covered_" + m), "--quiet --frames 2");
    EXPECT_EQ(ok.status, 0) << m << ": " << ok.err;
  }
}

namespace {

// report.json's key paths as docs/outputs.md names them: "stages.match.us",
// "results.status.<status>", "memory.<memory>.row_hits", "dropped[].frame".
void key_paths(const nlohmann::json& j, const std::string& path, std::set<std::string>& out) {
  const auto named = [&path](const std::string& key) {
    static const std::vector<std::pair<std::string, std::string>> kVarying = {
        {"results.status", "<status>"}, {"memory", "<memory>"}, {"sim.activations", "<block>"},
        {"sim.clock_edges", "<domain>"}};
    for (const auto& [parent, placeholder] : kVarying)
      if (path == parent) return parent + "." + placeholder;
    if (path == "resources" && key != "model" && key != "error") return std::string("resources.<block>");
    return path.empty() ? key : path + "." + key;
  };
  if (j.is_object() && !j.empty()) {
    for (const auto& [key, value] : j.items()) key_paths(value, named(key), out);
  } else if (j.is_array() && !j.empty() && j.front().is_object()) {
    for (const auto& e : j) key_paths(e, path + "[]", out);
  } else {
    out.insert(path);
  }
}

}  // namespace

TEST(CliResults, TheContractIsWhatTheProgramWrites) {
  // docs/outputs.md gives each CSV's header as one code span, and every report.json key
  // in its table: both must be what runs of every model write.
  const fs::path dir = dir_for("contract");
  struct Run {
    std::string model, args, name;
  };
  std::vector<Run> runs = {{"reference", "--set quality.sift=true", "reference"},
                           {"reference", uwme::test::thesis_config() + " --set partition.texture=board", "texture_board"}};
#ifdef UWME_TEST_WITH_SYSTEMC
  runs.push_back({"tlm", "", "tlm"});
  runs.push_back({"rtl", "--vcd " + q(dir / "rtl" / "w.vcd") +
                             " --set trace.scopes=tb.accelerator.matcher --set testbench.fault=short_line "
                             "--set testbench.fault_frame=1", "rtl"});
#endif
  const std::string doc = uwme::test::read_text(fs::path(UWME_SOURCE_DIR) / "docs" / "outputs.md");
  for (const Run& r : runs) {
    const fs::path out = dir / r.name;
    const CliResult c = run(r.model, kDefault, out, "--quiet --frames 3 " + r.args);
    ASSERT_EQ(c.status, 0) << r.model << ": " << c.err;
    for (const char* csv : {"frames.csv", "pairs.csv", "quality.csv", "schedule.csv"}) {
      if (!fs::exists(out / csv)) continue;
      const std::vector<std::string> lines = uwme::test::read_lines(out / csv);
      ASSERT_FALSE(lines.empty()) << csv;
      EXPECT_NE(doc.find("`" + lines[0] + "`"), std::string::npos)
          << "docs/outputs.md lacks " << csv << "'s header " << lines[0];
    }
    std::set<std::string> keys;
    nlohmann::json rep = report(out);
    rep.erase("config");  // docs/config.md's keys
    key_paths(rep, "", keys);
    EXPECT_GT(keys.size(), 60u);
    for (const std::string& k : keys)
      EXPECT_NE(doc.find("`" + k + "`"), std::string::npos) << r.model << ": docs/outputs.md lacks report.json's " << k;
  }
}
