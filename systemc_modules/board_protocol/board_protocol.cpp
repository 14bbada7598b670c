// The board's host protocol: see board_protocol.h.
#include "systemc_modules/board_protocol/board_protocol.h"

namespace uwme::board {

PredictionBytes encode_prediction(const FixedHomography& h) {
  PredictionBytes bytes{};
  for (std::size_t i = 0; i < kPredictionWords; ++i) {
    const auto v = static_cast<std::uint64_t>(h.q[i]);
    for (std::size_t b = 0; b < 8; ++b) bytes[8 * i + b] = static_cast<std::uint8_t>(v >> (8 * b));
  }
  return bytes;
}

FixedHomography decode_prediction(const PredictionWords& words) {
  FixedHomography h;
  for (std::size_t i = 0; i < kPredictionWords; ++i)
    h.q[i] = static_cast<std::int64_t>(static_cast<std::uint64_t>(words[2 * i]) |
                                       (static_cast<std::uint64_t>(words[2 * i + 1]) << 32));
  return h;
}

FixedHomography decode_prediction(const std::uint8_t* bytes) {
  PredictionWords words{};
  for (std::size_t j = 0; j < words.size(); ++j) words[j] = load_word(bytes + 4 * j);
  return decode_prediction(words);
}

}  // namespace uwme::board
