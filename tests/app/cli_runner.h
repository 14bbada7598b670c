#pragma once
// Runs the real uwme-sim executable and captures what a user sees; reads what it wrote.
#include <filesystem>
#include <string>
#include <vector>

namespace uwme::test {

struct CliResult {
  int status = -1;     // exit status
  std::string out;     // stdout
  std::string err;     // stderr
};

// The models of the accelerator this test's build has: the SystemC views only when the
// test target is compiled with UWME_TEST_WITH_SYSTEMC.
inline std::vector<std::string> built_models() {
#ifdef UWME_TEST_WITH_SYSTEMC
  return {"reference", "rtl", "tlm"};
#else
  return {"reference"};
#endif
}

// `args` is appended to the executable's path and run by /bin/sh.
CliResult run_uwme_sim(const std::string& args);

// `--config '<source>/configs/thesis.yaml'`: the thesis as published, for the tests whose
// expected values are the thesis' (its host's table 6.9 times, its texture rejection).
std::string thesis_config();

// A fresh, empty folder for one test's outputs: <tmp>/<prefix>_<pid>/<name>.
std::filesystem::path fresh_dir(const std::string& prefix, const std::string& name);
std::string read_text(const std::filesystem::path& p);
std::vector<std::string> read_lines(const std::filesystem::path& p);
// Comma-separated cells of every line (a trailing comma gives an empty last cell).
std::vector<std::vector<std::string>> read_csv_cells(const std::filesystem::path& p);
// The index of the column named `name` in a CSV header row; -1 if it has none.
int csv_column(const std::vector<std::string>& header, const std::string& name);
// The lines of a CSV file without the column named `column` (empty if it has none).
std::vector<std::string> csv_without_column(const std::filesystem::path& p, const std::string& column);
// The same without several columns (empty if one is missing).
std::vector<std::string> csv_without_columns(const std::filesystem::path& p, const std::vector<std::string>& columns);

// frames.csv's columns of elapsed time: the views agree on frame_us, latency_us and
// slack_us within the first window fetch's spread (docs/timing.md), not to the bit; the
// host's measured time (host_wall_us, wall_clock_frame_columns) is the machine's.
const std::vector<std::string>& timed_frame_columns();
const std::vector<std::string>& wall_clock_frame_columns();
// frames.csv of two runs without timed_frame_columns() are equal, and each timed cell of
// a row is within `tolerance_us` of the other run's (both empty or both numbers).
void expect_frames_equal_but_timing(const std::filesystem::path& a, const std::filesystem::path& b,
                                    double tolerance_us);

}  // namespace uwme::test
