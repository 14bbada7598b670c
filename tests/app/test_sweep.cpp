// `uwme-sim sweep` through the real executable: the product of zipped and plain lists,
// one process per point, sweep.csv with the swept keys and what each point measured,
// resume, single points and --merge (what a Slurm job array does), the Slurm script,
// and bad sweep files as one-line errors naming the file and the key.
#include <sys/stat.h>

#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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

}  // namespace
