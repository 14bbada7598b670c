#include "tests/app/cli_runner.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace uwme::test {

std::filesystem::path fresh_dir(const std::string& prefix, const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> read_lines(const std::filesystem::path& p) {
  std::vector<std::string> out;
  std::ifstream in(p);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::vector<std::string>> read_csv_cells(const std::filesystem::path& p) {
  std::vector<std::vector<std::string>> rows;
  for (const std::string& line : read_lines(p)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

int csv_column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> csv_without_column(const std::filesystem::path& p, const std::string& column) {
  return csv_without_columns(p, {column});
}

std::vector<std::string> csv_without_columns(const std::filesystem::path& p, const std::vector<std::string>& columns) {
  const auto rows = read_csv_cells(p);
  if (rows.empty()) return {};
  std::vector<bool> drop(rows[0].size(), false);
  for (const std::string& c : columns) {
    const int i = csv_column(rows[0], c);
    if (i < 0) return {};
    drop[static_cast<std::size_t>(i)] = true;
  }
  std::vector<std::string> out;
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t i = 0; i < r.size(); ++i)
      if (i >= drop.size() || !drop[i]) line += r[i] + ",";
    out.push_back(line);
  }
  return out;
}

const std::vector<std::string>& timed_frame_columns() {
  static const std::vector<std::string> columns = {"frame_us", "latency_us", "slack_us", "host_wall_us"};
  return columns;
}

const std::vector<std::string>& wall_clock_frame_columns() {
  static const std::vector<std::string> columns = {"host_wall_us"};
  return columns;
}

void expect_frames_equal_but_timing(const std::filesystem::path& a, const std::filesystem::path& b,
                                    double tolerance_us) {
  const auto fa = csv_without_columns(a, timed_frame_columns());
  ASSERT_GT(fa.size(), 1u) << a;
  EXPECT_EQ(fa, csv_without_columns(b, timed_frame_columns())) << a << " vs " << b;
  const auto ca = read_csv_cells(a), cb = read_csv_cells(b);
  ASSERT_EQ(ca.size(), cb.size());
  for (const std::string& name : timed_frame_columns()) {
    const auto& wall = wall_clock_frame_columns();
    if (std::find(wall.begin(), wall.end(), name) != wall.end()) continue;
    const int c = csv_column(ca[0], name);
    ASSERT_GE(c, 0) << name;
    for (std::size_t k = 1; k < ca.size(); ++k) {
      const std::string& x = ca[k][static_cast<std::size_t>(c)];
      const std::string& y = cb[k][static_cast<std::size_t>(c)];
      ASSERT_EQ(x.empty(), y.empty()) << name << ", frame " << k - 1;
      if (!x.empty()) {
        EXPECT_NEAR(std::stod(x), std::stod(y), tolerance_us) << name << ", frame " << k - 1 << ": " << a << " vs " << b;
      }
    }
  }
}

std::string thesis_config() {
  return "--config '" + (std::filesystem::path(UWME_SOURCE_DIR) / "configs" / "thesis.yaml").string() + "'";
}

CliResult run_uwme_sim(const std::string& args) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path() / ("uwme_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto out = dir / ("out" + std::to_string(counter) + ".txt");
  const auto err = dir / ("err" + std::to_string(counter++) + ".txt");
  const std::string cmd = std::string("'") + UWME_SIM_EXE + "' " + args + " >'" + out.string() + "' 2>'" +
                          err.string() + "' </dev/null";
  const int raw = std::system(cmd.c_str());
  CliResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

}  // namespace uwme::test
