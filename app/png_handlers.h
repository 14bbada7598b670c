#pragma once
// What app/png_io.cpp and app/png_read.cpp hand libpng for its errors and warnings: the
// messages go into a string in the words of libpng's default handlers ("libpng error:
// ...", "libpng warning: ..."; the frame decoder prints them on its stderr once its answer
// is certain, as OpenCV's decoder would have printed them), and an error ends the step
// through its setjmp, never the process.
#include <png.h>

#include <cstdint>
#include <cstring>
#include <string>

namespace uwme::app::png_detail {

inline void on_warning(png_structp png, png_const_charp message) {
  auto* messages = static_cast<std::string*>(png_get_error_ptr(png));
  messages->append("libpng warning: ").append(message ? message : "undefined").append("\n");
}

[[noreturn]] inline void on_error(png_structp png, png_const_charp message) {
  auto* messages = static_cast<std::string*>(png_get_error_ptr(png));
  messages->append("libpng error: ").append(message ? message : "undefined").append("\n");
  png_longjmp(png, 1);  // to the setjmp of the step that called libpng
}

inline bool little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace uwme::app::png_detail
