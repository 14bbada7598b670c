#pragma once
// Which linear PE array computes the five MNCC sums (thesis 6.2.3, fig. 6.6/6.7,
// table 5.2). The sums — hence scores and pairs — are the same for all three; the
// cycles per point, PE count and memory ports differ (reference_model/timing.h).
#include <optional>
#include <string_view>

namespace uwme {

enum class ArrayKind {
  Yang,  // fig. 6.7: (2p+1)−2α PEs, one search bus per PE pair s1/s2 (eq. 6.14)
  AB1,   // fig. 6.6 a: n PEs, partial sums moving PE to PE, accumulation after the array
  AS1,   // fig. 6.6 b: (2p+1)−2α accumulating PEs, the correlation window moving PE to PE
};

constexpr const char* array_kind_name(ArrayKind a) {
  switch (a) {
    case ArrayKind::Yang: return "yang";
    case ArrayKind::AB1: return "ab1";
    case ArrayKind::AS1: return "as1";
  }
  return "?";
}

inline std::optional<ArrayKind> parse_array_kind(std::string_view s) {
  if (s == "yang") return ArrayKind::Yang;
  if (s == "ab1") return ArrayKind::AB1;
  if (s == "as1") return ArrayKind::AS1;
  return std::nullopt;
}

}  // namespace uwme
