// The reference model against the same work done with OpenCV primitives, on the same
// 420×288 frames, one thread (docs/performance.md): the corner detector of thesis 6.2.1
// plus 100 MNCC matches (15×15 correlation window in a 29×29 search window).
//
//   reference: reference_model/ (integer, bit-accurate)
//   OpenCV:    filter2D Prewitt, products, boxFilter sums, P, dilate for the 3×3
//              non-maximum suppression, sort; then 100 × matchTemplate(TM_CCOEFF_NORMED)
//              + minMaxLoc on the same search windows.
//
// At the end the binary prints the ratios OpenCV / reference.
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "reference_model/accelerator.h"
#include "reference_model/corner_detector.h"
#include "reference_model/mncc.h"
#include "stimuli/generator.h"

namespace {

constexpr int kPoints = 100, kCorr = 15, kSearch = 29, kLambda = 1000;

struct Frames {
  cv::Mat current, reference;
  std::vector<cv::Point> points;  // the reference detector's 100 corners
};

const Frames& frames() {
  static const Frames f = [] {
    uwme::stimuli::SequenceParams p = uwme::stimuli::scene_defaults("mixed");
    p.frames = 2;
    p.seed = 3;
    const auto seq = uwme::stimuli::generate_sequence(p);
    Frames out{seq.frames[1], seq.frames[0], {}};
    uwme::CornerParams cp;
    cp.n_points = kPoints;
    cp.margin = (kSearch - 1) / 2;
    for (const auto& c : uwme::detect_corners(out.current, cp)) out.points.emplace_back(c.x, c.y);
    return out;
  }();
  return f;
}

uwme::CornerParams corner_params() {
  uwme::CornerParams cp;
  cp.n_points = kPoints;
  cp.lambda = kLambda;
  cp.margin = (kSearch - 1) / 2;
  return cp;
}

// --- reference model -----------------------------------------------------------------
void reference_corners(const Frames& f, std::vector<uwme::Corner>& out) { out = uwme::detect_corners(f.current, corner_params()); }

int reference_matches(const Frames& f, const std::vector<cv::Point>& points) {
  uwme::MatchParams mp;
  mp.corr_window = kCorr;
  mp.search_window = kSearch;
  int found = 0;
  for (const auto& pt : points) {
    const auto m = uwme::match_point(f.current, f.reference, pt,
                                     uwme::clamp_search_centre(pt, (kSearch - 1) / 2, f.reference.cols, f.reference.rows), mp);
    found += m.found;
  }
  return found;
}

// --- the same work with OpenCV primitives -----------------------------------------------
// Written as an OpenCV user would for speed: buffers reused across frames, the
// filters in float (exact here: every value is an integer below 2^24), P in double.
std::vector<cv::Point> opencv_corners(const cv::Mat& grey) {
  static const cv::Mat prewitt_h = (cv::Mat_<float>(3, 3) << -1, 0, 1, -1, 0, 1, -1, 0, 1);
  static const cv::Mat prewitt_v = (cv::Mat_<float>(3, 3) << -1, -1, -1, 0, 0, 0, 1, 1, 1);
  thread_local cv::Mat ix, iy, xx, xy, yy, a, b, c, a64, b64, c64, p, bb, keep, pk, dilated;
  cv::filter2D(grey, ix, CV_32F, prewitt_h, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::filter2D(grey, iy, CV_32F, prewitt_v, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::multiply(ix, ix, xx);
  cv::multiply(ix, iy, xy);
  cv::multiply(iy, iy, yy);
  cv::boxFilter(xx, a, CV_32F, cv::Size(3, 3), cv::Point(-1, -1), false);
  cv::boxFilter(xy, b, CV_32F, cv::Size(3, 3), cv::Point(-1, -1), false);
  cv::boxFilter(yy, c, CV_32F, cv::Size(3, 3), cv::Point(-1, -1), false);
  a.convertTo(a64, CV_64F, 1.0, -kLambda);
  c.convertTo(c64, CV_64F, 1.0, -kLambda);
  b.convertTo(b64, CV_64F);
  cv::multiply(a64, c64, p);
  cv::multiply(b64, b64, bb);
  cv::subtract(p, bb, p);
  cv::compare(a64, 0, keep, cv::CMP_GT);  // a > λ
  pk.create(p.size(), CV_64F);
  pk.setTo(0);
  p.copyTo(pk, keep);
  cv::max(pk, 0, pk);  // P > 0
  cv::dilate(pk, dilated, cv::Mat());  // 3×3 maximum for the non-maximum suppression
  const int m = (kSearch - 1) / 2;
  thread_local std::vector<std::pair<double, int>> cand;
  cand.clear();
  for (int y = m; y < grey.rows - m; ++y) {
    const double* pr = pk.ptr<double>(y);
    const double* dr = dilated.ptr<double>(y);
    for (int x = m; x < grey.cols - m; ++x)
      if (pr[x] > 0 && pr[x] >= dr[x]) cand.emplace_back(pr[x], y * grey.cols + x);
  }
  const std::size_t n = std::min<std::size_t>(kPoints, cand.size());
  std::partial_sort(cand.begin(), cand.begin() + static_cast<std::ptrdiff_t>(n), cand.end(),
                    [](const auto& l, const auto& r) { return l.first > r.first || (l.first == r.first && l.second < r.second); });
  std::vector<cv::Point> out;
  for (std::size_t i = 0; i < n; ++i) out.emplace_back(cand[i].second % grey.cols, cand[i].second / grey.cols);
  return out;
}

int opencv_matches(const Frames& f, const std::vector<cv::Point>& points) {
  const int a = (kCorr - 1) / 2, p = (kSearch - 1) / 2;
  cv::Mat result;
  int found = 0;
  for (const auto& pt : points) {
    const cv::Point s = uwme::clamp_search_centre(pt, p, f.reference.cols, f.reference.rows);
    const cv::Mat templ = f.current(cv::Rect(pt.x - a, pt.y - a, kCorr, kCorr));
    const cv::Mat window = f.reference(cv::Rect(s.x - p, s.y - p, kSearch, kSearch));
    cv::matchTemplate(window, templ, result, cv::TM_CCOEFF_NORMED);
    double best;
    cv::Point loc;
    cv::minMaxLoc(result, nullptr, &best, nullptr, &loc);
    found += best > -1;
  }
  return found;
}

// --- benchmarks ---------------------------------------------------------------------
void BM_Reference_CornersAndMatches(benchmark::State& state) {
  const Frames& f = frames();
  std::vector<uwme::Corner> corners;
  std::vector<cv::Point> pts;
  for (auto _ : state) {
    reference_corners(f, corners);
    pts.clear();
    for (const auto& c : corners) pts.emplace_back(c.x, c.y);
    benchmark::DoNotOptimize(reference_matches(f, pts));
  }
}
void BM_OpenCV_CornersAndMatches(benchmark::State& state) {
  const Frames& f = frames();
  for (auto _ : state) benchmark::DoNotOptimize(opencv_matches(f, opencv_corners(f.current)));
}
void BM_Reference_Corners(benchmark::State& state) {
  const Frames& f = frames();
  std::vector<uwme::Corner> corners;
  for (auto _ : state) {
    reference_corners(f, corners);
    benchmark::DoNotOptimize(corners.data());
  }
}
void BM_OpenCV_Corners(benchmark::State& state) {
  const Frames& f = frames();
  for (auto _ : state) benchmark::DoNotOptimize(opencv_corners(f.current));
}
void BM_Reference_Matches100(benchmark::State& state) {
  const Frames& f = frames();
  for (auto _ : state) benchmark::DoNotOptimize(reference_matches(f, f.points));
}
void BM_OpenCV_Matches100(benchmark::State& state) {
  const Frames& f = frames();
  for (auto _ : state) benchmark::DoNotOptimize(opencv_matches(f, f.points));
}
BENCHMARK(BM_Reference_CornersAndMatches)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCV_CornersAndMatches)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Reference_Corners)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCV_Corners)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Reference_Matches100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCV_Matches100)->Unit(benchmark::kMillisecond);

// Console output as usual, plus the times kept for the ratio table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    // Plain runs, or the median when --benchmark_repetitions is used.
    for (const auto& r : runs) {
      if (r.error_occurred) continue;
      if (r.run_type == Run::RT_Iteration || (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median"))
        times[r.run_name.function_name] = r.GetAdjustedRealTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> times;
};

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // one thread, as the reference model
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\nOpenCV time / reference-model time (one thread, same frames):\n");
  for (const char* what : {"CornersAndMatches", "Corners", "Matches100"}) {
    const auto ref = reporter.times.find(std::string("BM_Reference_") + what);
    const auto cv = reporter.times.find(std::string("BM_OpenCV_") + what);
    if (ref != reporter.times.end() && cv != reporter.times.end() && ref->second > 0)
      std::printf("  %-18s %8.3f ms vs %8.3f ms  ratio %.2fx\n", what, cv->second, ref->second, cv->second / ref->second);
  }
  benchmark::Shutdown();
  return 0;
}
