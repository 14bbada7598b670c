#include "reference_model/prefilter.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace uwme {

cv::Mat gaussian_prefilter(const cv::Mat& grey) {
  if (grey.type() != CV_8UC1) throw std::invalid_argument("gaussian_prefilter: expects an 8-bit grey image");
  const int w = grey.cols, h = grey.rows;
  cv::Mat out(h, w, CV_8UC1);
  if (w == 0 || h == 0) return out;
  // Separable: [1 2 1] along the row (borders replicated), then [1 2 1] down the column.
  std::vector<std::uint16_t> horiz(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* s = grey.ptr<std::uint8_t>(y);
    std::uint16_t* d = &horiz[static_cast<std::size_t>(y) * w];
    for (int x = 0; x < w; ++x) {
      const int l = s[std::max(x - 1, 0)], r = s[std::min(x + 1, w - 1)];
      d[x] = static_cast<std::uint16_t>(l + 2 * s[x] + r);
    }
  }
  for (int y = 0; y < h; ++y) {
    const std::uint16_t* up = &horiz[static_cast<std::size_t>(std::max(y - 1, 0)) * w];
    const std::uint16_t* mid = &horiz[static_cast<std::size_t>(y) * w];
    const std::uint16_t* dn = &horiz[static_cast<std::size_t>(std::min(y + 1, h - 1)) * w];
    std::uint8_t* d = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) d[x] = static_cast<std::uint8_t>((up[x] + 2 * mid[x] + dn[x] + 8) >> 4);
  }
  return out;
}

}  // namespace uwme
