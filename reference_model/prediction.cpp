#include "reference_model/prediction.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uwme {

FixedHomography FixedHomography::identity() {
  FixedHomography f;
  f.q = {1ll << kFractionBits, 0, 0, 0, 1ll << kFractionBits, 0, 0, 0, 1ll << kFractionBits};
  return f;
}

FixedHomography FixedHomography::from_double(const std::array<double, 9>& h) {
  if (!(std::abs(h[8]) > 0) || !std::isfinite(h[8]))
    throw std::invalid_argument("prediction homography has h33 = 0");
  FixedHomography f;
  for (int i = 0; i < 9; ++i) {
    const double v = h[i] / h[8] * static_cast<double>(1ll << kFractionBits);
    if (!std::isfinite(v) || std::abs(v) > 9.0e18) throw std::invalid_argument("prediction homography out of range");
    f.q[i] = std::llround(v);
  }
  return f;
}

bool FixedHomography::is_identity() const { return q == identity().q; }

namespace {
// round(num / den) for den > 0, halves away from zero, as the address generator's divider.
std::int64_t divide_rounded(std::int64_t num, std::int64_t den) {
  const std::int64_t mag = num < 0 ? -num : num;
  const std::int64_t r = (2 * mag + den) / (2 * den);
  return num < 0 ? -r : r;
}
}  // namespace

cv::Point FixedHomography::project(int x, int y) const {
  const std::int64_t X = q[0] * x + q[1] * y + q[2];
  const std::int64_t Y = q[3] * x + q[4] * y + q[5];
  const std::int64_t W = q[6] * x + q[7] * y + q[8];
  if (W <= 0) return {x, y};
  // Far-off projections are clamped later to the image anyway; keep them in int range.
  constexpr std::int64_t kLimit = 1 << 24;
  return {static_cast<int>(std::clamp(divide_rounded(X, W), -kLimit, kLimit)),
          static_cast<int>(std::clamp(divide_rounded(Y, W), -kLimit, kLimit))};
}

}  // namespace uwme
