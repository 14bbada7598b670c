// Similarity criteria of thesis 4.3.2 in double precision (eq. 4.11–4.18), and a full
// search with any of them. These are the software baselines the accelerator's MNCC is
// compared with; nothing here is bit-accurate hardware.
#include "reference_model/criteria.h"

#include <cmath>
#include <cstdint>

namespace uwme {

namespace {

// The n×n window centred at (x, y) must lie inside the image.
void check_window(const cv::Mat& img, int x, int y, int n) {
  CV_Assert(img.type() == CV_8UC1);
  CV_Assert(n >= 1 && n % 2 == 1);
  const int a = (n - 1) / 2;
  CV_Assert(x - a >= 0 && y - a >= 0 && x + a < img.cols && y + a < img.rows);
}

// The raw sums every criterion is built from, exact in 64-bit integers
// (the five sums of eq. 6.6 plus Σ|Ic − Ir| and Σ(Ic − Ir)²).
struct Sums {
  std::int64_t sad = 0;   // Σ |Ic − Ir|        (eq. 4.11)
  std::int64_t ssd = 0;   // Σ (Ic − Ir)²       (eq. 4.12)
  std::int64_t cc = 0;    // Σ Ic·Ir            (eq. 4.13, sum3)
  std::int64_t sc = 0;    // Σ Ic               (sum1)
  std::int64_t sc2 = 0;   // Σ Ic²              (sum2)
  std::int64_t sr = 0;    // Σ Ir               (sum5)
  std::int64_t sr2 = 0;   // Σ Ir²              (sum4)
};

Sums window_stats(const cv::Mat& cur, int cx, int cy, const cv::Mat& ref, int rx, int ry, int n) {
  const int a = (n - 1) / 2;
  Sums s;
  for (int j = -a; j <= a; ++j) {
    const std::uint8_t* pc = cur.ptr<std::uint8_t>(cy + j);
    const std::uint8_t* pr = ref.ptr<std::uint8_t>(ry + j);
    for (int i = -a; i <= a; ++i) {
      const std::int64_t ic = pc[cx + i], ir = pr[rx + i];
      const std::int64_t d = ic - ir;
      s.sad += d < 0 ? -d : d;
      s.ssd += d * d;
      s.cc += ic * ir;
      s.sc += ic;
      s.sc2 += ic * ic;
      s.sr += ir;
      s.sr2 += ir * ir;
    }
  }
  return s;
}

// Eq. 4.14: NCC = Σ Ic·Ir / sqrt(Σ Ic² · Σ Ir²). `defined` is false for an all-zero
// window (denominator 0); the value is then 0.
double ncc_of(const Sums& s, bool* defined) {
  const double den = std::sqrt(static_cast<double>(s.sc2) * static_cast<double>(s.sr2));
  if (defined) *defined = den > 0;
  return den > 0 ? static_cast<double>(s.cc) / den : 0.0;
}

// Eq. 4.18 with the means of eq. 4.17 and the variances of eq. 4.16:
//
//   C = Σ (Ic − Īc)(Ir − Īr) / (n² · sqrt(σ²(Ic) · σ²(Ir)))
//
// Multiplying numerator and denominator by n⁴ gives the integer form of eq. 6.7,
//   C = (n²·Σ Ic·Ir − Σ Ic·Σ Ir) / sqrt((n²·Σ Ic² − (Σ Ic)²)·(n²·Σ Ir² − (Σ Ir)²)),
// whose numerator and each variance factor are exact integers here (no cancellation
// error); only the final product, root and quotient are rounded. A flat window
// (σ² = 0) leaves C undefined: `defined` is false and the value 0, as in the PPE.
double mncc_of(const Sums& s, int n, bool* defined) {
  const std::int64_t n2 = static_cast<std::int64_t>(n) * n;
  const std::int64_t num = n2 * s.cc - s.sc * s.sr;
  const std::int64_t var_c = n2 * s.sc2 - s.sc * s.sc;  // n⁴·σ²(Ic)
  const std::int64_t var_r = n2 * s.sr2 - s.sr * s.sr;  // n⁴·σ²(Ir)
  const bool ok = var_c > 0 && var_r > 0;
  if (defined) *defined = ok;
  if (!ok) return 0.0;
  return static_cast<double>(num) / std::sqrt(static_cast<double>(var_c) * static_cast<double>(var_r));
}

double value_of(Criterion c, const Sums& s, int n, bool* defined) {
  if (defined) *defined = true;
  switch (c) {
    case Criterion::SAD: return static_cast<double>(s.sad);
    case Criterion::SSD: return static_cast<double>(s.ssd);
    case Criterion::CC: return static_cast<double>(s.cc);
    case Criterion::NCC: return ncc_of(s, defined);
    case Criterion::MNCC: return mncc_of(s, n, defined);
  }
  CV_Error(cv::Error::StsBadArg, "unknown criterion");
}

}  // namespace

const char* criterion_name(Criterion c) {
  switch (c) {
    case Criterion::SAD: return "SAD";
    case Criterion::SSD: return "SSD";
    case Criterion::CC: return "CC";
    case Criterion::NCC: return "NCC";
    case Criterion::MNCC: return "MNCC";
  }
  return "?";
}

bool criterion_minimises(Criterion c) { return c == Criterion::SAD || c == Criterion::SSD; }

double criterion_value(Criterion c, const cv::Mat& current, int cx, int cy, const cv::Mat& reference, int rx,
                       int ry, int n) {
  check_window(current, cx, cy, n);
  check_window(reference, rx, ry, n);
  return value_of(c, window_stats(current, cx, cy, reference, rx, ry, n), n, nullptr);
}

// The search window of (2p+1)² pixels holds the correlation windows of
// [(2p+1) − 2α]² candidates (thesis 6.2.2): candidate centres within ±(p − α) of the
// search centre. Scan order: rows top to bottom, columns left to right; only a strictly
// better value replaces the best so far, so ties go to the first candidate. Candidates
// whose value is undefined (NCC of an all-zero window, MNCC of a flat window) are
// skipped, like the PPE's zero-variance flag.
CriterionMatch criterion_search(Criterion c, const cv::Mat& current, cv::Point point, const cv::Mat& reference,
                                cv::Point search_centre, int corr_window, int search_window) {
  CV_Assert(corr_window >= 1 && corr_window % 2 == 1);
  CV_Assert(search_window >= corr_window && search_window % 2 == 1);
  const int n = corr_window;
  const int alpha = (corr_window - 1) / 2;
  const int p = (search_window - 1) / 2;
  const int reach = p - alpha;
  check_window(current, point.x, point.y, n);
  // The whole search window must be inside the reference image.
  CV_Assert(reference.type() == CV_8UC1);
  CV_Assert(search_centre.x - p >= 0 && search_centre.y - p >= 0 && search_centre.x + p < reference.cols &&
            search_centre.y + p < reference.rows);

  const bool minimise = criterion_minimises(c);
  CriterionMatch best;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const int rx = search_centre.x + dx, ry = search_centre.y + dy;
      bool defined = true;
      const double v =
          value_of(c, window_stats(current, point.x, point.y, reference, rx, ry, n), n, &defined);
      if (!defined) continue;
      const bool better = !best.found || (minimise ? v < best.value : v > best.value);
      if (better) {
        best.rx = rx;
        best.ry = ry;
        best.value = v;
        best.found = true;
      }
    }
  }
  return best;
}

}  // namespace uwme
