// `uwme-sim thesis` (app/thesis.h): the page of thesis chapters 5–6 regenerated from the
// model. Every model value is computed (a changed clock changes the model column, not the
// thesis'), every row that differs says why, table 6.13's printed digits come out of the
// measured cycles at 66 ns, eq. 6.8 is the product of its factors, docs/thesis.md is the
// generated page, and bad options are one line and exit 2.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/app/cli_runner.h"

namespace fs = std::filesystem;
using uwme::test::run_uwme_sim;

namespace {

// The view the page in docs/thesis.md was made with: the RTL when the program has it.
std::string page_model() { return uwme::test::built_models().back() == "tlm" ? "rtl" : "reference"; }

// One generation per (model, sets), shared by the tests.
const fs::path& generated(const std::string& model, const std::string& sets = "") {
  static std::map<std::string, fs::path> done;
  const std::string key = model + "|" + sets;
  auto it = done.find(key);
  if (it != done.end()) return it->second;
  const fs::path out = uwme::test::fresh_dir("uwme_thesis", model + std::to_string(done.size()));
  const auto r = run_uwme_sim("thesis --out '" + out.string() + "' --model " + model + " " + sets);
  EXPECT_EQ(r.status, 0) << r.err;
  return done[key] = out;
}

struct CsvRow {
  std::map<std::string, std::string> cell;
  const std::string& operator[](const std::string& k) const { return cell.at(k); }
};
// The command's CSV quotes cells with commas (RFC 4180).
std::vector<std::string> split_quoted(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted && ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      cells.back() += '"';
      ++i;
    } else if (ch == '"') {
      quoted = !quoted;
    } else if (ch == ',' && !quoted) {
      cells.emplace_back();
    } else {
      cells.back() += ch;
    }
  }
  return cells;
}
std::vector<CsvRow> rows(const fs::path& csv) {
  std::vector<std::vector<std::string>> cells;
  for (const auto& line : uwme::test::read_lines(csv))
    if (!line.empty()) cells.push_back(split_quoted(line));
  std::vector<CsvRow> out;
  if (cells.empty()) return out;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    CsvRow r;
    for (std::size_t c = 0; c < cells[0].size() && c < cells[i].size(); ++c) r.cell[cells[0][c]] = cells[i][c];
    out.push_back(r);
  }
  return out;
}
const CsvRow& row(const std::vector<CsvRow>& rs, const std::string& quantity) {
  for (const auto& r : rs)
    if (r["quantity"] == quantity) return r;
  ADD_FAILURE() << "no row " << quantity;
  static const CsvRow none;
  return none;
}

}  // namespace

// The brief's list: every table and equation is there, as CSV and on the page.
TEST(Thesis, WritesEveryTableAndThePage) {
  const fs::path out = generated("reference");
  for (const char* f : {"table_5_2", "table_6_1", "table_6_2", "table_6_4", "table_6_5", "table_6_6", "table_6_7",
                        "table_6_9", "table_6_10", "table_6_11", "table_6_12", "table_6_13", "table_6_14",
                        "table_6_15", "eq_6_8", "eq_6_13", "eq_6_14", "pci_6_3_4", "clocks_6_3_3"}) {
    EXPECT_TRUE(fs::exists(out / (std::string(f) + ".csv"))) << f;
    EXPECT_NE(uwme::test::read_text(out / "thesis.md").find(std::string("(`") + f + ".csv`)"), std::string::npos) << f;
  }
}

// A row whose model value differs from the printed one beyond its digits, or that is not
// modelled, says why.
TEST(Thesis, EveryDifferenceIsExplained) {
  const fs::path out = generated("reference");
  int differing = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    if (e.path().extension() != ".csv") continue;
    for (const auto& r : rows(e.path())) {
      if (r["agrees"] == "1" && !r["model"].empty()) continue;
      ++differing;
      EXPECT_FALSE(r["explanation"].empty()) << e.path().filename() << ": " << r["quantity"];
    }
  }
  EXPECT_GT(differing, 10);  // the page is not trivially "all equal"
}

// Table 6.13: eq. 6.14's cycles, measured, times 66 ns give the printed T_PE of 9×9 to
// 15×15, and (b_SQRT + 3) × 66 ns every T_PPE; the 7×7 T_PE is a misprint.
TEST(Thesis, Table613ReproducesThePrintedDigitsAt66ns) {
  const auto t = rows(generated(page_model()) / "table_6_13.csv");
  const std::map<int, std::string> pe = {{9, "48.64"}, {11, "88.51"}, {13, "145.79"}, {15, "223.67"}};
  for (const auto& [n, digits] : pe) {
    const auto& r = row(t, std::to_string(n) + "×" + std::to_string(n) + " / " + std::to_string(2 * n - 1) + "×" +
                               std::to_string(2 * n - 1) + ": T_PE at 66 ns");
    EXPECT_EQ(r["agrees"], "1") << n;
    EXPECT_EQ(r["model"], digits) << n;  // 88.506 rounds to 88.51, the thesis truncates to 88.50
  }
  const std::map<int, std::string> ppe = {{7, "2.05"}, {9, "2.11"}, {11, "2.18"}, {13, "2.24"}, {15, "2.31"}};
  for (const auto& [n, digits] : ppe) {
    const auto& r = row(t, std::to_string(n) + "×" + std::to_string(n) + " / " + std::to_string(2 * n - 1) + "×" +
                               std::to_string(2 * n - 1) + ": T_PPE at 66 ns");
    EXPECT_EQ(r["model"], digits) << n;
    EXPECT_EQ(r["thesis"], digits) << n;
  }
  EXPECT_EQ(row(t, "7×7 / 13×13: T_PE at 66 ns")["agrees"], "0");
  EXPECT_EQ(row(t, "15×15 / 29×29: T_PE at fc")["model"], "225.93");  // 3389 cycles at 15 MHz
}

// Eq. 6.8: Op is the product of its factors (and about 1.02 GOPS, not the printed 2036).
TEST(Thesis, Eq68IsTheProductOfItsFactors) {
  const auto t = rows(generated("reference") / "eq_6_8.csv");
  const double per = std::stod(row(t, "operations per candidate, (3·2 + 2)·(2α+1)² + 12")["model"]);
  const double cand = std::stod(row(t, "candidates per point, [(2p+1) − 2α]²")["model"]);
  const double np = std::stod(row(t, "points Np")["model"]);
  const double fr = std::stod(row(t, "frame rate fr")["model"]);
  const double op = std::stod(row(t, "Op")["model"]);
  EXPECT_NEAR(op, per * cand * np * fr / 1e9, 1e-4);
  EXPECT_EQ(per, 8.0 * 15 * 15 + 12);
  EXPECT_EQ(cand, 15.0 * 15);
  EXPECT_NEAR(op, 1.02, 0.01);
  EXPECT_EQ(row(t, "Op")["thesis"], "2036");
}

// The model column is computed: twice the matcher's clock halves the times at fc and
// leaves the thesis' column and the 66 ns rows alone; a wider P register changes the
// SPE array's LEs of table 6.15.
TEST(Thesis, TheModelColumnFollowsTheModel) {
  const auto base = rows(generated("reference") / "table_6_13.csv");
  const auto fast = rows(generated("reference", "--set match.clock_mhz=30") / "table_6_13.csv");
  ASSERT_EQ(base.size(), fast.size());
  int at_fc = 0;
  for (std::size_t i = 0; i < base.size(); ++i) {
    EXPECT_EQ(base[i]["thesis"], fast[i]["thesis"]);
    const double a = std::stod(base[i]["model"]), b = std::stod(fast[i]["model"]);
    if (base[i]["quantity"].find("at fc") != std::string::npos) {
      ++at_fc;
      EXPECT_NEAR(b, a / 2, 0.01) << base[i]["quantity"];
    } else {
      EXPECT_EQ(a, b) << base[i]["quantity"];
    }
  }
  EXPECT_EQ(at_fc, 15);
  const auto wide = rows(generated("reference", "--set corner.p_bits=48") / "table_6_15.csv");
  EXPECT_EQ(row(wide, "array of SPE: LE")["model"], "9700");
  EXPECT_EQ(row(rows(generated("reference") / "table_6_15.csv"), "array of SPE: LE")["model"], "6900");
}

// docs/thesis.md is the page the command makes (as docs/config.md is `config --markdown`).
TEST(Thesis, DocsPageIsTheGeneratedPage) {
  EXPECT_EQ(uwme::test::read_text(fs::path(UWME_SOURCE_DIR) / "docs" / "thesis.md"),
            uwme::test::read_text(generated(page_model()) / "thesis.md"))
      << "regenerate with: build/uwme-sim thesis --out out/thesis && cp out/thesis/thesis.md docs/thesis.md";
}

TEST(Thesis, BadOptionsAreOneLineAndExit2) {
  const fs::path file = uwme::test::fresh_dir("uwme_thesis", "bad") / "a_file";
  { std::ofstream(file.string()) << "x"; }
  for (const std::string& args : {"thesis --out '" + file.string() + "/sub'", std::string("thesis --out x --bogus"),
                                  std::string("thesis --out x --model gate"), std::string("thesis --out x --frames 1")}) {
    const auto r = run_uwme_sim(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
  const auto r = run_uwme_sim("thesis --out '" + file.string() + "/sub'");
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_NE(run_uwme_sim("thesis --out x --bogus").err.find("--bogus"), std::string::npos);
}

// The views agree: the reference model's closed forms give the same model column as the
// RTL's measured cycles and times (the page says which view it ran).
TEST(Thesis, ReferenceAndPageViewGiveTheSameNumbers) {
  if (page_model() == "reference") GTEST_SKIP() << "no SystemC view in this build";
  const fs::path a = generated("reference"), b = generated(page_model());
  for (const auto& e : fs::directory_iterator(a)) {
    if (e.path().extension() != ".csv") continue;
    const auto ra = rows(e.path()), rb = rows(b / e.path().filename());
    ASSERT_EQ(ra.size(), rb.size()) << e.path().filename();
    for (std::size_t i = 0; i < ra.size(); ++i) EXPECT_EQ(ra[i]["model"], rb[i]["model"]) << ra[i]["quantity"];
  }
}

// Table 6.2 for any footage (--input): each image's largest P, at its own size and read
// as a run reads it (a colour frame to grey), against P computed here with OpenCV from
// eq. 6.1–6.4 (Prewitt by filter2D, the 3×3 sums by an unnormalised box filter, all
// exact in 64-bit floats), and the bits that value needs.
TEST(Thesis, Table62ForAnyFootage) {
  const fs::path in = uwme::test::fresh_dir("uwme_thesis", "footage");
  cv::Mat grey(150, 200, CV_8UC1), colour(120, 160, CV_8UC3);
  cv::RNG rng(62);
  rng.fill(grey, cv::RNG::UNIFORM, 0, 256);
  rng.fill(colour, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(grey, grey, cv::Size(5, 5), 1.2);  // corners of several strengths
  for (int y = 40; y < 80; ++y)
    for (int x = 60; x < 110; ++x) grey.at<std::uint8_t>(y, x) = (x < 85) == (y < 60) ? 255 : 0;  // a strong one
  ASSERT_TRUE(cv::imwrite((in / "a_grey.png").string(), grey));
  ASSERT_TRUE(cv::imwrite((in / "b_colour.png").string(), colour));
  const int lambda = 1000, reg = 34;
  auto max_p = [&](const cv::Mat& img, std::uint64_t* saturated) {
    cv::Mat g, f, ix, iy;
    if (img.channels() == 3)
      cv::cvtColor(img, g, cv::COLOR_BGR2GRAY);
    else
      g = img;
    g.convertTo(f, CV_64F);
    const cv::Mat kx = (cv::Mat_<double>(3, 3) << -1, 0, 1, -1, 0, 1, -1, 0, 1);
    cv::filter2D(f, ix, CV_64F, kx);
    cv::filter2D(f, iy, CV_64F, kx.t());
    cv::Mat a, b, c;
    cv::boxFilter(ix.mul(ix), a, CV_64F, cv::Size(3, 3), cv::Point(-1, -1), false);
    cv::boxFilter(ix.mul(iy), b, CV_64F, cv::Size(3, 3), cv::Point(-1, -1), false);
    cv::boxFilter(iy.mul(iy), c, CV_64F, cv::Size(3, 3), cv::Point(-1, -1), false);
    std::uint64_t best = 0;
    *saturated = 0;
    for (int y = 2; y + 2 < g.rows; ++y)  // the sums of a whole Prewitt 3×3 (eq. 6.2)
      for (int x = 2; x + 2 < g.cols; ++x) {
        const double av = a.at<double>(y, x), bv = b.at<double>(y, x), cv_ = c.at<double>(y, x);
        if (av <= lambda) continue;  // eq. 6.4
        const double p = (av - lambda) * (cv_ - lambda) - bv * bv;
        if (p <= 0) continue;
        const auto v = static_cast<std::uint64_t>(p);
        best = std::max(best, v);
        if (v >> reg) ++*saturated;
      }
    return best;
  };
  auto bits = [](std::uint64_t v) { return v == 0 ? 1 : 64 - __builtin_clzll(v); };
  const fs::path out = uwme::test::fresh_dir("uwme_thesis", "footage_out");
  const auto r = run_uwme_sim("thesis --model reference --out '" + out.string() + "' --input '" + in.string() +
                              "' --set corner.lambda=1000 --set corner.p_bits=34");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rs = rows(out / "table_6_2_input.csv");
  ASSERT_EQ(rs.size(), 3u);
  std::uint64_t sat_g = 0, sat_c = 0;
  const std::uint64_t pg = max_p(grey, &sat_g), pc = max_p(colour, &sat_c);
  EXPECT_GT(pg >> reg, 0u) << "the test image should need more than the register";
  const auto& g = row(rs, "a_grey.png (200×150): max. P " + std::to_string(pg));
  EXPECT_EQ(g["model"], std::to_string(bits(pg)));
  EXPECT_EQ(g["explanation"], std::to_string(sat_g) + (sat_g == 1 ? " pixel" : " pixels") + " above the 34-bit register");
  const auto& c = row(rs, "b_colour.png (160×120): max. P " + std::to_string(pc));
  EXPECT_EQ(c["model"], std::to_string(bits(pc)));
  const auto& all = row(rs, "largest over the 2 images: max. P " + std::to_string(std::max(pg, pc)));
  EXPECT_EQ(all["model"], std::to_string(bits(std::max(pg, pc))));
  EXPECT_NE(all["explanation"].find("saturates " + std::to_string(sat_g + sat_c) + " pixels"), std::string::npos)
      << all["explanation"];
  EXPECT_NE(uwme::test::read_text(out / "thesis.md").find("(`table_6_2_input.csv`)"), std::string::npos);
  // A missing footage folder: one line naming it, exit 2, before any run.
  const auto bad = run_uwme_sim("thesis --model reference --out '" + out.string() + "' --input /no/such/footage");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_NE(bad.err.find("/no/such/footage"), std::string::npos) << bad.err;
}
