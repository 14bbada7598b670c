#include "systemc_modules/matcher/pe_array.h"

#include <stdexcept>

#include "systemc_modules/matcher/ab1_array.h"
#include "systemc_modules/matcher/as1_array.h"
#include "systemc_modules/matcher/yang_array.h"

namespace uwme::rtl {

PeArray::PeArray(int corr_window, int search_window)
    : n_(corr_window),
      p_((search_window - 1) / 2),
      a_((corr_window - 1) / 2),
      k_(search_window - (corr_window - 1)),
      side_(search_window) {
  if (n_ < 3 || n_ % 2 == 0 || n_ > 15) throw std::invalid_argument("PE array: correlation window must be odd, 3…15");
  if (side_ <= n_ || side_ % 2 == 0) throw std::invalid_argument("PE array: search window must be odd and > n");
  if (k_ > 255 || side_ > 255) throw std::invalid_argument("PE array: window too large for 8-bit indices");
}

void PeArray::reset() {
  busy_ = false;
  g_ = 0;
  out_ = ArrayResult{};
  clear();
}

void PeArray::start(const std::uint8_t* corr, const std::uint8_t* search, const PointContext& ctx) {
  const ArrayResult keep = out_;  // the previous point's last result, written this clock
  reset();
  out_ = keep;
  corr_ = corr;
  search_ = search;
  ctx_ = ctx;
  busy_ = true;
}

std::unique_ptr<PeArray> make_pe_array(ArrayKind kind, int corr_window, int search_window) {
  switch (kind) {
    case ArrayKind::AB1: return std::make_unique<Ab1Array>(corr_window, search_window);
    case ArrayKind::AS1: return std::make_unique<As1Array>(corr_window, search_window);
    case ArrayKind::Yang: break;
  }
  return std::make_unique<YangArray>(corr_window, search_window);
}

}  // namespace uwme::rtl
