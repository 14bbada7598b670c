#include "app/png_io.h"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "app/png_handlers.h"

namespace uwme::app {

namespace {

using png_detail::little_endian;
using png_detail::on_error;
using png_detail::on_warning;

// The libpng steps of the encoder, under one setjmp (only plain locals here: a longjmp
// skips destructors).
bool encode(png_structp png, png_infop info, const cv::Mat& image, int level, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  // OpenCV 4.6 (PngEncoder::write): no parameter tunes for speed (filter "sub", level 1)
  // with zlib's RLE strategy; IMWRITE_PNG_COMPRESSION sets only the level, with zlib's
  // default strategy and libpng's choice of filters. The strategy is set explicitly in
  // both cases: libpng picks another one when left to itself.
  if (level >= 0) {
    png_set_compression_level(png, level);
    png_set_compression_strategy(png, Z_DEFAULT_STRATEGY);
  } else {
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_compression_level(png, Z_BEST_SPEED);
    png_set_compression_strategy(png, Z_RLE);
  }
  const int channels = image.channels();
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows),
               image.depth() == CV_8U ? 8 : 16,
               channels == 1   ? PNG_COLOR_TYPE_GRAY
               : channels == 3 ? PNG_COLOR_TYPE_RGB
                               : PNG_COLOR_TYPE_RGBA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_bgr(png);                       // OpenCV's BGR(A) to PNG's RGB(A)
  if (little_endian()) png_set_swap(png);  // 16-bit samples are big-endian in PNG
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

std::vector<png_bytep> row_pointers(const cv::Mat& image) {
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y) rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.ptr(y));
  return rows;
}


}  // namespace

bool write_png(const std::string& file, const cv::Mat& image, int compression_level) {
  if (image.empty() || (image.depth() != CV_8U && image.depth() != CV_16U) ||
      (image.channels() != 1 && image.channels() != 3 && image.channels() != 4))
    throw std::invalid_argument(file + ": PNG holds 8- or 16-bit images of 1, 3 or 4 channels");
  if (compression_level > 9) throw std::invalid_argument(file + ": PNG compression levels are 0-9");
  std::string messages;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &messages, on_error, on_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  std::FILE* f = info ? std::fopen(file.c_str(), "wb") : nullptr;
  bool ok = false;
  if (f) {
    std::vector<png_bytep> rows = row_pointers(image);
    png_init_io(png, f);
    ok = encode(png, info, image, compression_level, rows.data());
  }
  png_destroy_write_struct(&png, &info);
  if (f && std::fclose(f) != 0) ok = false;
  return ok;
}

}  // namespace uwme::app
