// `uwme-sim sweep` through the real executable: the product of zipped and plain lists,
// one process per point, sweep.csv with the swept keys and what each point measured,
// resume, single points and --merge (what a Slurm job array does), the Slurm script,
// bad sweep files as one-line errors naming the file and the key, and a point folder
// that ran with other settings or on another input refused instead of resumed.
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "app/input.h"
#include "app/provenance.h"
#include "reference_model/timing.h"
#include "tests/app/cli_runner.h"

namespace fs = std::filesystem;
using uwme::test::run_uwme_sim;

namespace {

const fs::path kDefault = fs::path(UWME_SOURCE_DIR) / "stimuli/default";

fs::path write_sweep(const fs::path& dir, const std::string& body) {
  const fs::path f = dir / "sweep.yaml";
  std::ofstream(f) << "input: " << kDefault.string() << "\n" << body;
  return f;
}

const std::string kSweep =
    "frames: 2\n"
    "model: reference\n"
    "sweep:\n"
    "  - zip: {match.corr_window: [7, 11], match.search_window: [13, 21]}\n"
    "  - match.clock_mhz: [15, 30]\n";

int column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

TEST(Sweep, ProductOfZippedListsOneRowPerPointAndResume) {
  const fs::path dir = uwme::test::fresh_dir("uwme_sweep", "product");
  const fs::path file = write_sweep(dir, kSweep), out = dir / "out";
  const auto r = run_uwme_sim("sweep --config '" + file.string() + "' --out '" + out.string() + "' --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = uwme::test::read_csv_cells(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 5u);  // header + 2 × 2 points
  const auto& h = rows[0];
  const int n = column(h, "match.corr_window"), p = column(h, "match.search_window"), f = column(h, "match.clock_mhz");
  ASSERT_GE(n, 0);
  ASSERT_GE(p, 0);
  ASSERT_GE(f, 0);
  for (const char* c : {"status", "cycles_per_point", "frame_us", "budget_met", "fps_max", "precision"})
    EXPECT_GE(column(h, c), 0) << c;
  // First entry slowest, zipped values together.
  const std::string expect[4][3] = {{"7", "13", "15"}, {"7", "13", "30"}, {"11", "21", "15"}, {"11", "21", "30"}};
  for (int i = 0; i < 4; ++i) {
    const auto& row = rows[static_cast<std::size_t>(i + 1)];
    EXPECT_EQ(row[static_cast<std::size_t>(n)], expect[i][0]);
    EXPECT_EQ(row[static_cast<std::size_t>(p)], expect[i][1]);
    EXPECT_EQ(row[static_cast<std::size_t>(f)], expect[i][2]);
    EXPECT_EQ(row[static_cast<std::size_t>(column(h, "status"))], "ok");
    // Eq. 6.14 for the point's windows, computed here.
    const int a = (std::stoi(expect[i][0]) - 1) / 2, q = (std::stoi(expect[i][1]) - 1) / 2;
    EXPECT_EQ(std::stod(row[static_cast<std::size_t>(column(h, "cycles_per_point"))]),
              (2 * a + 1) * (q + 1) * (2 * q + 1 - 2 * a) + 2 * a);
    EXPECT_EQ(row[static_cast<std::size_t>(column(h, "budget_met"))], "1");
    EXPECT_TRUE(fs::exists(out / "points" / ("000" + std::to_string(i)) / "frames.csv"));
  }
  // Twice the fc clock, less matching time.
  EXPECT_LT(std::stod(rows[2][static_cast<std::size_t>(column(h, "frame_us"))]),
            std::stod(rows[1][static_cast<std::size_t>(column(h, "frame_us"))]));

  // The resource model's totals: le, dsp, memory_bits are what each point's report.json
  // says (resources.total); a larger correlation window costs more LEs and DSP elements,
  // the clock costs nothing.
  const int le = column(h, "le"), dsp = column(h, "dsp"), mem = column(h, "memory_bits");
  ASSERT_GE(le, 0);
  ASSERT_GE(dsp, 0);
  ASSERT_GE(mem, 0);
  for (int i = 0; i < 4; ++i) {
    const auto& row = rows[static_cast<std::size_t>(i + 1)];
    ASSERT_EQ(row.size(), h.size());
    const nlohmann::json report = nlohmann::json::parse(
        uwme::test::read_text(out / "points" / ("000" + std::to_string(i)) / "report.json"));
    const nlohmann::json& total = report.at("resources").at("total");
    EXPECT_EQ(std::stoll(row[static_cast<std::size_t>(le)]), total.at("le").get<long long>());
    EXPECT_EQ(std::stoll(row[static_cast<std::size_t>(dsp)]), total.at("dsp").get<long long>());
    EXPECT_EQ(std::stoll(row[static_cast<std::size_t>(mem)]), total.at("memory_bits").get<long long>());
    EXPECT_GT(total.at("le").get<long long>(), 0);
  }
  EXPECT_LT(std::stoll(rows[1][static_cast<std::size_t>(le)]), std::stoll(rows[3][static_cast<std::size_t>(le)]));
  EXPECT_LT(std::stoll(rows[1][static_cast<std::size_t>(dsp)]), std::stoll(rows[3][static_cast<std::size_t>(dsp)]));
  EXPECT_EQ(rows[1][static_cast<std::size_t>(le)], rows[2][static_cast<std::size_t>(le)]);

  // Timing closure (docs/resources.md): the matcher's maximum is 19.47 MHz at 15×15
  // (thesis §6.3.3) and a little more for these smaller windows (model: 22.16 MHz at 7×7,
  // 20.73 at 11×11), so fc = 15 MHz (table 6.13) closes and fc = 30 MHz (§6.3.4) does not;
  // the 8 MHz pixel clock is far below the corner detector's 87.07 MHz.
  const int tc = column(h, "timing_closure");
  ASSERT_EQ(tc, column(h, "fits_device") + 1);
  const double matcher_max[4] = {22.156, 22.156, 20.726, 20.726};
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(i);
    const auto& row = rows[static_cast<std::size_t>(i + 1)];
    const bool slow = expect[i][2] == "15";
    EXPECT_EQ(row[static_cast<std::size_t>(tc)], slow ? "1" : "0");
    const nlohmann::json report = nlohmann::json::parse(
        uwme::test::read_text(out / "points" / ("000" + std::to_string(i)) / "report.json"));
    const nlohmann::json& t = report.at("timing_closure");
    EXPECT_EQ(t.at("met").get<bool>(), slow);
    EXPECT_EQ(t.at("matcher").at("met").get<bool>(), slow);
    EXPECT_DOUBLE_EQ(t.at("matcher").at("clock_mhz").get<double>(), std::stod(expect[i][2]));
    EXPECT_NEAR(t.at("matcher").at("max_mhz").get<double>(), matcher_max[i], 0.001);
    EXPECT_TRUE(t.at("corner_detector").at("met").get<bool>());
    EXPECT_DOUBLE_EQ(t.at("corner_detector").at("clock_mhz").get<double>(), 8.0);
    EXPECT_DOUBLE_EQ(t.at("corner_detector").at("max_mhz").get<double>(), 87.07);
    // The schedule's verdicts are the point's own (report.json "realtime"), and
    // budget_met says that no frame of the point missed its deadline or was dropped.
    const nlohmann::json& rt = report.at("realtime");
    const int misses = column(h, "deadline_misses"), fps = column(h, "sustained_fps"), steady = column(h, "steady_state");
    ASSERT_GE(misses, 0);
    ASSERT_GE(fps, 0);
    ASSERT_GE(steady, 0);
    EXPECT_EQ(row[static_cast<std::size_t>(misses)], std::to_string(rt.at("deadline_misses").get<int>()));
    EXPECT_DOUBLE_EQ(std::stod(row[static_cast<std::size_t>(fps)]), rt.at("sustained_fps").get<double>());
    EXPECT_EQ(row[static_cast<std::size_t>(steady)], rt.at("steady_state").get<bool>() ? "1" : "0");
    const bool all_on_time = rt.at("deadline_misses").get<int>() == 0 && rt.at("frames_dropped").get<int>() == 0;
    EXPECT_EQ(row[static_cast<std::size_t>(column(h, "budget_met"))], all_on_time ? "1" : "0");
  }
  // The plots, when Debian's matplotlib is there to draw them.
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0) {
    for (const char* png : {"frame_time.png", "resources.png", "pareto.png"})
      EXPECT_GT(fs::exists(out / png) ? fs::file_size(out / png) : 0u, 1000u) << png;
  }

  // Resume: nothing runs again; a point without its report.json runs again.
  const auto again = run_uwme_sim("sweep --config '" + file.string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("4 points, 0 to run"), std::string::npos) << again.err;
  fs::remove(out / "points" / "0002" / "report.json");
  const auto one = run_uwme_sim("sweep --config '" + file.string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_NE(one.err.find("4 points, 1 to run"), std::string::npos) << one.err;
  EXPECT_TRUE(fs::exists(out / "points" / "0002" / "report.json"));
}

TEST(Sweep, SinglePointsMergeAndTheSlurmScript) {
  const fs::path dir = uwme::test::fresh_dir("uwme_sweep", "slurm");
  const fs::path file = write_sweep(dir, kSweep), out = dir / "out";
  const std::string base = "sweep --config '" + file.string() + "' --out '" + out.string() + "'";
  const auto emit = run_uwme_sim(base + " --emit slurm");
  ASSERT_EQ(emit.status, 0) << emit.err;
  const std::string script = uwme::test::read_text(out / "sweep.slurm");
  EXPECT_NE(script.find("#SBATCH --array=0-3"), std::string::npos) << script;
  EXPECT_NE(script.find("--point \"$SLURM_ARRAY_TASK_ID\""), std::string::npos) << script;
  EXPECT_EQ(std::system(("bash -n '" + (out / "sweep.slurm").string() + "'").c_str()), 0);
  EXPECT_FALSE(fs::exists(out / "points" / "0000" / "report.json")) << "--emit does not run";
  // What array task 1 does, then --merge from what finished.
  const auto task = run_uwme_sim(base + " --point 1");
  ASSERT_EQ(task.status, 0) << task.err;
  const auto merge = run_uwme_sim(base + " --merge");
  ASSERT_EQ(merge.status, 0) << merge.err;
  const auto rows = uwme::test::read_csv_cells(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 5u);
  const int status = column(rows[0], "status");
  EXPECT_EQ(rows[1][static_cast<std::size_t>(status)], "missing");
  EXPECT_EQ(rows[1].size(), rows[0].size()) << "a missing point's row has every column";
  EXPECT_EQ(rows[2][static_cast<std::size_t>(status)], "ok");
  EXPECT_EQ(rows[3][static_cast<std::size_t>(status)], "missing");
  const auto bad = run_uwme_sim(base + " --point 4");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--point 4"), std::string::npos) << bad.err;
}

TEST(Sweep, BadSweepFilesAreOneLineErrorsNamingTheFileAndKey) {
  const fs::path dir = uwme::test::fresh_dir("uwme_sweep", "errors");
  struct Case {
    std::string body, expect;
  } cases[] = {
      {"sweep:\n  - match.corr_windw: [7, 9]\n", "match.corr_windw"},
      {"sweep:\n  - zip: {match.corr_window: [7, 11], match.search_window: [13]}\n", "zip"},
      {"sweep:\n  - match.corr_window: [8]\n", "match.corr_window"},
      {"sweep:\n  - match.corr_window: [7]\n  - match.corr_window: [9]\n", "given twice"},
      {"frames: 2\n", "'sweep'"},
      {"sweep: [\n", "sweep.yaml:"},
  };
  for (const Case& c : cases) {
    const fs::path file = write_sweep(dir, c.body);
    const auto r = run_uwme_sim("sweep --config '" + file.string() + "' --out '" + (dir / "out").string() + "'");
    EXPECT_EQ(r.status, 2) << c.body;
    EXPECT_NE(r.err.find("sweep.yaml"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.body << " -> " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

// --- what a point ran with -----------------------------------------------------------

TEST(SweepProvenance, Sha256OfKnownVectors) {
  // FIPS 180-2, appendix B.1, and the empty message.
  EXPECT_EQ(uwme::app::sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(uwme::app::sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(uwme::app::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  const uwme::app::Config cfg;
  EXPECT_EQ(uwme::app::config_sha256(cfg), uwme::app::sha256_hex(cfg.to_yaml()));
}

TEST(SweepProvenance, InputIdentityOfAFolder) {
  const fs::path dir = uwme::test::fresh_dir("uwme_sweep", "identity");
  fs::create_directories(dir / "seq");
  // Written here, so every byte is known: two frames (numbered out of text order) and gt.csv.
  const std::string a = "frame two", b = "frame ten!", gt = "frame,h\n";
  std::ofstream(dir / "seq" / "f_2.png", std::ios::binary) << a;
  std::ofstream(dir / "seq" / "f_10.png", std::ios::binary) << b;
  std::ofstream(dir / "seq" / "gt.csv", std::ios::binary) << gt;
  std::ofstream(dir / "seq" / "notes.txt") << "not a frame";
  const uwme::app::InputIdentity id = uwme::app::identify_input(dir / "seq" / "." / "");
  EXPECT_EQ(id.path, fs::canonical(dir / "seq"));
  EXPECT_EQ(id.kind, "folder");
  std::vector<std::string> names;
  for (const fs::path& f : uwme::app::list_image_files(dir / "seq")) names.push_back(f.filename().string());
  EXPECT_EQ(id.files, names);  // the order frames are read in
  ASSERT_EQ(id.files.size(), 2u);
  EXPECT_EQ(id.bytes, a.size() + b.size());
  EXPECT_TRUE(id.ground_truth);
  // Name, NUL, size, NUL, contents: per frame in reading order, then gt.csv.
  std::string stream;
  for (const std::string& n : id.files) {
    const std::string body = n == "f_2.png" ? a : b;
    stream += n + std::string(1, '\0') + std::to_string(body.size()) + std::string(1, '\0') + body;
  }
  stream += std::string("gt.csv") + '\0' + std::to_string(gt.size()) + '\0' + gt;
  EXPECT_EQ(id.sha256, uwme::app::sha256_hex(stream));
  const nlohmann::json j = uwme::app::to_json(id);
  EXPECT_EQ(j.at("count"), 2);
  EXPECT_EQ(j.at("sha256"), id.sha256);
  EXPECT_EQ(j.at("files"), nlohmann::json(names));

  // One frame file: itself, no ground truth.
  const uwme::app::InputIdentity one = uwme::app::identify_input(dir / "seq" / "f_2.png");
  EXPECT_EQ(one.kind, "image");
  EXPECT_EQ(one.files, std::vector<std::string>{"f_2.png"});
  EXPECT_FALSE(one.ground_truth);
  EXPECT_EQ(one.sha256, uwme::app::sha256_hex("f_2.png" + std::string(1, '\0') + "9" + std::string(1, '\0') + a));
  EXPECT_EQ(uwme::app::identify_input(dir / "seq" / "notes.txt").kind, "video");  // not an image: FFmpeg's
  EXPECT_THROW(uwme::app::identify_input(dir / "nowhere"), uwme::app::InputError);
}

// A sweep of 2 reference-model points on 2 frames of a copy of stimuli/default, which the
// test changes; every setting the sweep file can give is there to be changed.
struct ResumeCase {
  std::string frames = "2", model = "reference", base = "base.yaml", set = "50", input = "seq";
};
fs::path write_resume_sweep(const fs::path& dir, const ResumeCase& c) {
  const fs::path f = dir / "sweep.yaml";
  std::ofstream(f) << "input: " << c.input << "\nframes: " << c.frames << "\nmodel: " << c.model
                   << "\nbase: " << c.base << "\nset: {corner.n_points: " << c.set << "}\n"
                   << "sweep:\n  - match.corr_window: [7, 11]\n";
  return f;
}

// Every leaf of report.json's "config" as dotted key → its JSON value.
void flatten(const nlohmann::json& j, const std::string& prefix, std::map<std::string, nlohmann::json>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string k = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) flatten(*it, k, out);
    else out[k] = *it;
  }
}

TEST(Sweep, APointThatRanWithOtherSettingsIsRefusedNotResumed) {
  const fs::path dir = uwme::test::fresh_dir("uwme_sweep", "resume_rule");
  fs::copy(kDefault, dir / "seq", fs::copy_options::recursive);
  std::ofstream(dir / "base.yaml") << "host:\n  outlier:\n    epsilon: 0.15\n";
  std::ofstream(dir / "base2.yaml") << "host:\n  outlier:\n    epsilon: 0.2\n";
  const fs::path out = dir / "out", p0 = out / "points" / "0000", p1 = out / "points" / "0001";
  const fs::path file = write_resume_sweep(dir, {});
  const std::string sweep = "sweep --config '" + file.string() + "' --out '" + out.string() + "'";
  const auto first = run_uwme_sim(sweep + " --jobs 2");
  ASSERT_EQ(first.status, 0) << first.err;

  // point.yaml holds every key as the point's run resolved it (its report.json's config)
  // and the input it read.
  for (const fs::path& p : {p0, p1}) {
    const YAML::Node y = YAML::LoadFile((p / "point.yaml").string());
    std::map<std::string, nlohmann::json> ran;
    flatten(nlohmann::json::parse(uwme::test::read_text(p / "report.json")).at("config"), "", ran);
    ASSERT_EQ(y["config"].size(), ran.size());
    for (const auto& [key, value] : ran) {
      ASSERT_TRUE(y["config"][key].IsScalar()) << key;
      const std::string text = y["config"][key].Scalar();
      if (value.is_string()) EXPECT_EQ(text, value.get<std::string>()) << key;
      else if (value.is_boolean()) EXPECT_EQ(text, value.get<bool>() ? "true" : "false") << key;
      else EXPECT_DOUBLE_EQ(std::stod(text), value.get<double>()) << key;
    }
    EXPECT_EQ(y["config"]["sim.frames"].Scalar(), "2");
    EXPECT_EQ(y["config"]["sim.model"].Scalar(), "reference");
    EXPECT_EQ(y["config"]["corner.n_points"].Scalar(), "50");
    EXPECT_EQ(y["config"]["host.outlier.epsilon"].Scalar(), "0.15");
    EXPECT_EQ(y["input"]["path"].Scalar(), fs::canonical(dir / "seq").string());
    EXPECT_EQ(y["input"]["kind"].Scalar(), "folder");
    std::uintmax_t bytes = 0, count = 0;
    for (const auto& e : fs::directory_iterator(dir / "seq"))
      if (e.path().extension() == ".png") bytes += fs::file_size(e.path()), ++count;
    EXPECT_EQ(y["input"]["count"].as<std::uintmax_t>(), count);
    EXPECT_EQ(y["input"]["files"].size(), count);
    EXPECT_EQ(y["input"]["bytes"].as<std::uintmax_t>(), bytes);
    EXPECT_EQ(y["input"]["ground_truth"].Scalar(), "true");
    EXPECT_EQ(y["input"]["sha256"].Scalar().size(), 64u);
  }
  EXPECT_EQ(YAML::LoadFile((p1 / "point.yaml").string())["config"]["match.corr_window"].Scalar(), "11");

  const std::string csv = uwme::test::read_text(out / "sweep.csv");
  const std::string yaml0 = uwme::test::read_text(p0 / "point.yaml");
  const std::string report0 = uwme::test::read_text(p0 / "report.json");
  // Refused: exit 2, one line naming the folder, the key, the old and the new value;
  // nothing run, nothing rewritten.
  const auto refused = [&](const std::string& args, const fs::path& point, const std::string& why) {
    SCOPED_TRACE(why);
    const auto r = run_uwme_sim(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err, "uwme-sim: error: " + point.string() + ": " + why + "; use another --out or remove the folder\n");
    EXPECT_EQ(uwme::test::read_text(out / "sweep.csv"), csv);
    EXPECT_EQ(uwme::test::read_text(p0 / "point.yaml"), yaml0);
    EXPECT_EQ(uwme::test::read_text(p0 / "report.json"), report0);
  };
  {
    ResumeCase c;
    c.frames = "1";
    write_resume_sweep(dir, c);
    refused(sweep, p0, "ran with sim.frames = 2, the sweep file now gives 1");
    refused(sweep + " --merge", p0, "ran with sim.frames = 2, the sweep file now gives 1");
    refused(sweep + " --point 1", p1, "ran with sim.frames = 2, the sweep file now gives 1");
  }
  {
    ResumeCase c;
    c.model = "tlm";
    write_resume_sweep(dir, c);
    refused(sweep, p0, "ran with sim.model = reference, the sweep file now gives tlm");
  }
  {
    ResumeCase c;
    c.set = "60";
    write_resume_sweep(dir, c);
    refused(sweep, p0, "ran with corner.n_points = 50, the sweep file now gives 60");
    refused(sweep + " --merge", p0, "ran with corner.n_points = 50, the sweep file now gives 60");
  }
  {
    ResumeCase c;
    c.base = "base2.yaml";
    write_resume_sweep(dir, c);
    refused(sweep, p0, "ran with host.outlier.epsilon = 0.15, the sweep file now gives 0.2");
  }
  write_resume_sweep(dir, {});
  {
    // The sweep file as it was, its base file edited.
    std::ofstream(dir / "base.yaml") << "host:\n  outlier:\n    epsilon: 0.15\ncorner:\n  lambda: 2000\n";
    refused(sweep, p0, "ran with corner.lambda = 1000, the sweep file now gives 2000");
    std::ofstream(dir / "base.yaml") << "host:\n  outlier:\n    epsilon: 0.15\n";
  }

  // The input: a copy with one frame replaced by another's image.
  fs::copy(dir / "seq", dir / "seq2", fs::copy_options::recursive);
  fs::copy_file(dir / "seq" / "frame_0007.png", dir / "seq2" / "frame_0001.png", fs::copy_options::overwrite_existing);
  {
    ResumeCase c;
    c.input = "seq2";
    write_resume_sweep(dir, c);
    std::uintmax_t before = 0, after = 0;
    for (const auto& e : fs::directory_iterator(dir / "seq"))
      if (e.path().extension() == ".png") before += fs::file_size(e.path());
    for (const auto& e : fs::directory_iterator(dir / "seq2"))
      if (e.path().extension() == ".png") after += fs::file_size(e.path());
    const auto r = run_uwme_sim(sweep);
    EXPECT_EQ(r.status, 2);
    // The image replaced by another's: the total size tells (when it changed), else the hash.
    const std::string key = before != after ? "ran with input.bytes = " + std::to_string(before) +
                                                  ", the input now has " + std::to_string(after)
                                            : std::string("ran with input.sha256 = ");
    EXPECT_EQ(r.err.rfind("uwme-sim: error: " + p0.string() + ": " + key, 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(uwme::test::read_text(out / "sweep.csv"), csv);
  }
  // The same bytes elsewhere: the path differs.
  fs::copy(dir / "seq", dir / "seq3", fs::copy_options::recursive);
  {
    ResumeCase c;
    c.input = "seq3";
    write_resume_sweep(dir, c);
    refused(sweep, p0,
            "ran with input.path = " + fs::canonical(dir / "seq").string() + ", the sweep file now gives " +
                fs::canonical(dir / "seq3").string());
  }
  write_resume_sweep(dir, {});
  const std::string sha = YAML::LoadFile((p0 / "point.yaml").string())["input"]["sha256"].Scalar();
  const auto changed_in_place = [&](const fs::path& f, const std::string& what) {
    SCOPED_TRACE(what);
    const std::string keep = uwme::test::read_text(f);
    std::string edited = keep;
    edited[edited.size() / 2] = static_cast<char>(edited[edited.size() / 2] ^ 0x01);  // same size, other content
    std::ofstream(f, std::ios::binary) << edited;
    const auto r = run_uwme_sim(sweep);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err.rfind("uwme-sim: error: " + p0.string() + ": ran with input.sha256 = " + sha +
                              ", the input now has ",
                          0),
              0u)
        << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(uwme::test::read_text(out / "sweep.csv"), csv);
    std::ofstream(f, std::ios::binary) << keep;
  };
  changed_in_place(dir / "seq" / "frame_0020.png", "a frame the 2-frame points did not even read");
  changed_in_place(dir / "seq" / "gt.csv", "the ground truth");

  // Unchanged: it resumes, nothing to run.
  const auto again = run_uwme_sim(sweep);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("2 points, 0 to run"), std::string::npos) << again.err;
  EXPECT_EQ(uwme::test::read_text(p0 / "report.json"), report0);

  // A folder whose record is of the older format, or that has none, is not known to match.
  std::ofstream(p0 / "point.yaml") << "match.corr_window: 7\n";
  {
    const auto r = run_uwme_sim(sweep);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err, "uwme-sim: error: " + p0.string() +
                         ": point.yaml is of the older format (only the swept keys), so what else it ran with is not "
                         "known; use another --out or remove the folder\n");
    const auto m = run_uwme_sim(sweep + " --merge");
    EXPECT_EQ(m.status, 2);
    EXPECT_EQ(m.err, r.err);
  }
  fs::remove(p0 / "point.yaml");
  {
    const auto r = run_uwme_sim(sweep);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err, "uwme-sim: error: " + p0.string() +
                         ": holds a report.json but no point.yaml, so what it ran with is not known; use another "
                         "--out or remove the folder\n");
  }
  EXPECT_EQ(uwme::test::read_text(out / "sweep.csv"), csv);
}

TEST(Sweep, CsvSaysWhetherAPointDroppedFramesAndFitsTheDevice) {
  const fs::path dir = uwme::test::fresh_dir("uwme_sweep", "columns");
  // AB1 at the thesis' windows takes n·(2p'+1)·(2p'+n) cycles per point, and three Yang
  // arrays need more multipliers than the EP1S25 has DSP elements for.
  const fs::path file = write_sweep(dir,
                                    "frames: 2\nmodel: reference\n"
                                    "set: {match.corr_window: 15, match.search_window: 29}\n"
                                    "sweep:\n  - zip: {match.array: [yang, ab1, yang], match.arrays: [1, 1, 3]}\n");
  const fs::path out = dir / "out";
  const auto r = run_uwme_sim("sweep --config '" + file.string() + "' --out '" + out.string() + "' --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = uwme::test::read_csv_cells(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 4u);
  const auto& h = rows[0];
  const int frames = column(h, "frames"), dropped = column(h, "dropped"), mem = column(h, "memory_bits"),
            fits = column(h, "fits_device");
  ASSERT_GE(dropped, 0);
  ASSERT_GE(fits, 0);
  EXPECT_EQ(dropped, frames + 1);
  EXPECT_EQ(fits, mem + 1);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    const auto& row = rows[static_cast<std::size_t>(i + 1)];
    ASSERT_EQ(row.size(), h.size());
    const nlohmann::json report = nlohmann::json::parse(
        uwme::test::read_text(out / "points" / ("000" + std::to_string(i)) / "report.json"));
    const nlohmann::json& status = report.at("results").at("status");
    EXPECT_EQ(std::stoll(row[static_cast<std::size_t>(dropped)]), status.value("dropped", 0LL));
    // The reference model processes every frame it reads.
    EXPECT_EQ(row[static_cast<std::size_t>(dropped)], "0");
    // Against the EP1S25F672's 25660 LEs, 80 DSP elements (thesis table 6.11) and
    // 1944576 memory bits (Stratix data sheet).
    const nlohmann::json& total = report.at("resources").at("total");
    const bool fit = total.at("le").get<long long>() <= 25660 && total.at("dsp").get<long long>() <= 80 &&
                     total.at("memory_bits").get<long long>() <= 1944576;
    EXPECT_EQ(row[static_cast<std::size_t>(fits)], fit ? "1" : "0");
    EXPECT_EQ(report.at("resources").at("model").at("device").at("fits").get<bool>(), fit);
  }
  // The thesis' design point at its fc = 15 MHz: the maxima of §6.3.3, met, whatever the
  // array kind or count.
  const int tc = column(h, "timing_closure");
  ASSERT_GE(tc, 0);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(rows[static_cast<std::size_t>(i + 1)][static_cast<std::size_t>(tc)], "1");
    const nlohmann::json report = nlohmann::json::parse(
        uwme::test::read_text(out / "points" / ("000" + std::to_string(i)) / "report.json"));
    EXPECT_DOUBLE_EQ(report.at("timing_closure").at("matcher").at("max_mhz").get<double>(), 19.47);
    EXPECT_DOUBLE_EQ(report.at("timing_closure").at("corner_detector").at("max_mhz").get<double>(), 87.07);
  }
  EXPECT_EQ(rows[1][static_cast<std::size_t>(fits)], "1");  // Yang: 13156 LEs (docs/resources.md)
  EXPECT_EQ(rows[2][static_cast<std::size_t>(fits)], "1");  // AB1: 14341 LEs

  // The TLM model (when the build has it) drops a frame whose matching is still running
  // when the next one comes: AB1's 6525 cycles per point at 15 MHz, 100 points, take
  // 43.5 ms of the 40 ms period, so over 12 frames it falls behind; Yang (3389) does not.
  const auto probe = run_uwme_sim("run --model tlm --input '" + (dir / "nowhere").string() + "' --out '" +
                                  (dir / "probe").string() + "'");
  if (probe.err.find("not part of this build") != std::string::npos) return;
  const fs::path tlm = write_sweep(dir,
                                   "frames: 12\nmodel: tlm\n"
                                   "set: {match.corr_window: 15, match.search_window: 29}\n"
                                   "sweep:\n  - match.array: [yang, ab1]\n");
  const auto t = run_uwme_sim("sweep --config '" + tlm.string() + "' --out '" + (dir / "tlm").string() + "' --jobs 2");
  ASSERT_EQ(t.status, 0) << t.err;
  const auto trows = uwme::test::read_csv_cells(dir / "tlm" / "sweep.csv");
  ASSERT_EQ(trows.size(), 3u);
  // Another sweep: other swept keys, so other column numbers.
  const std::size_t tdropped = static_cast<std::size_t>(column(trows[0], "dropped")),
                    tkept = static_cast<std::size_t>(column(trows[0], "kept_pairs")),
                    tfits = static_cast<std::size_t>(column(trows[0], "fits_device"));
  for (int i = 0; i < 2; ++i) {
    // The frames whose status is `dropped` (with its reason) in the point's own frames.csv.
    const fs::path point = dir / "tlm" / "points" / ("000" + std::to_string(i));
    const auto frames_csv = uwme::test::read_csv_cells(point / "frames.csv");
    ASSERT_FALSE(frames_csv.empty());
    const int st = column(frames_csv[0], "status");
    ASSERT_GE(st, 0);
    const auto n = std::count_if(frames_csv.begin() + 1, frames_csv.end(),
                                 [st](const auto& r) { return r[static_cast<std::size_t>(st)].rfind("dropped", 0) == 0; });
    EXPECT_EQ(trows[static_cast<std::size_t>(i + 1)][tdropped], std::to_string(n)) << i;
  }
  EXPECT_EQ(trows[1][tdropped], "0");
  EXPECT_GT(std::stoi(trows[2][tdropped]), 0);
  // Fewer pairs because fewer frames were matched, not because AB1 finds other pairs.
  EXPECT_LT(std::stoll(trows[2][tkept]), std::stoll(trows[1][tkept]));
  EXPECT_EQ(trows[2][tfits], "1");
}

}  // namespace
