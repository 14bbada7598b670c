// read_png and has_png_signature (app/png_io.h). Nothing here calls into OpenCV's
// libraries (only its type macros): uwme-frame-decoder links this and not libopencv_core.
#include <png.h>

#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include "app/png_handlers.h"
#include "app/png_io.h"

namespace uwme::app {

namespace {

using png_detail::little_endian;
using png_detail::on_error;
using png_detail::on_warning;

// OpenCV's limits on a decoded image (imread's validateInputImageSize), defaults of
// OPENCV_IO_MAX_IMAGE_WIDTH / _HEIGHT / _PIXELS.
constexpr std::uint64_t kMaxWidth = std::uint64_t{1} << 20, kMaxHeight = std::uint64_t{1} << 20;
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 30;

struct Header {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0;
  int type = -1;  // the cv::Mat type OpenCV decodes to, -1: none
};

// OpenCV 4.6's PngDecoder::readHeader after opening the file (under one setjmp: only
// plain locals, a longjmp skips destructors).
bool read_header(png_structp png, png_infop info, Header* h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  png_get_IHDR(png, info, &h->width, &h->height, &h->bit_depth, &h->color_type, nullptr, nullptr, nullptr);
  if (h->bit_depth <= 8 || h->bit_depth == 16) {
    int num_trans = 0;
    png_bytep trans = nullptr;
    png_color_16p trans_values = nullptr;
    switch (h->color_type) {
      case PNG_COLOR_TYPE_RGB:
      case PNG_COLOR_TYPE_PALETTE:
        png_get_tRNS(png, info, &trans, &num_trans, &trans_values);
        h->type = num_trans > 0 ? CV_8UC4 : CV_8UC3;
        break;
      case PNG_COLOR_TYPE_GRAY_ALPHA:
      case PNG_COLOR_TYPE_RGB_ALPHA:
        h->type = CV_8UC4;
        break;
      default:
        h->type = CV_8UC1;
    }
    if (h->bit_depth == 16) h->type = CV_MAKETYPE(CV_16U, CV_MAT_CN(h->type));
  }
  return true;
}

// OpenCV 4.6's PngDecoder::readData: the same transformations, in the same order.
bool read_pixels(png_structp png, png_infop info, png_infop end, const Header& h, png_bytepp rows, bool* exif) {
  if (setjmp(png_jmpbuf(png))) return false;
  const int channels = CV_MAT_CN(h.type);
  const bool color = channels > 1;
  if (CV_MAT_DEPTH(h.type) == CV_8U && h.bit_depth == 16)
    png_set_strip_16(png);
  else if (little_endian())
    png_set_swap(png);
  if (channels < 4)
    png_set_strip_alpha(png);
  else
    png_set_tRNS_to_alpha(png);
  if (h.color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((h.color_type & PNG_COLOR_MASK_COLOR) == 0 && h.bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if ((h.color_type & PNG_COLOR_MASK_COLOR) && color)
    png_set_bgr(png);
  else if (color)
    png_set_gray_to_rgb(png);
  else
    png_set_rgb_to_gray(png, 1, 0.299, 0.587);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  png_read_image(png, rows);
  png_read_end(png, end);
  // OpenCV parses an eXIf chunk here; what its parser makes of a malformed one is its own.
  *exif = png_get_valid(png, info, PNG_INFO_eXIf) != 0 || png_get_valid(png, end, PNG_INFO_eXIf) != 0;
  return true;
}

struct File {
  std::FILE* f;
  ~File() {
    if (f) std::fclose(f);
  }
};

}  // namespace

bool has_png_signature(const std::string& file) {
  const File in{std::fopen(file.c_str(), "rb")};
  unsigned char signature[8];
  return in.f && std::fread(signature, 1, sizeof signature, in.f) == sizeof signature &&
         png_sig_cmp(signature, 0, sizeof signature) == 0;
}

PngDecoded read_png(const std::string& file) {
  PngDecoded out;
  // A limit set by the environment: OpenCV reads it, this reader does not.
  for (const char* v : {"OPENCV_IO_MAX_IMAGE_WIDTH", "OPENCV_IO_MAX_IMAGE_HEIGHT", "OPENCV_IO_MAX_IMAGE_PIXELS"})
    if (std::getenv(v)) {
      out.ask_opencv = true;
      return out;
    }
  const File in{std::fopen(file.c_str(), "rb")};
  if (!in.f) return out;  // cv::imread: no decoder for a file it cannot open, an empty image
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &out.messages, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  png_infop end = png ? png_create_info_struct(png) : nullptr;
  Header h;
  bool ok = false;
  if (info && end) {
    png_init_io(png, in.f);
    ok = read_header(png, info, &h);
  }
  if (ok && h.type < 0) ok = false;  // a bit depth PNG does not have: OpenCV's readHeader fails
  if (ok && (h.width == 0 || h.height == 0 || h.width > kMaxWidth || h.height > kMaxHeight ||
             std::uint64_t{h.width} * h.height > kMaxPixels))
    ok = false;  // OpenCV throws from imread, which the frame decoder takes for no image
  std::vector<png_bytep> rows;
  if (ok) {
    const std::size_t row_bytes = std::size_t{h.width} * CV_ELEM_SIZE(h.type);
    try {
      out.image.pixels.resize(row_bytes * h.height);
      rows.resize(h.height);
    } catch (const std::bad_alloc&) {  // cv::imread fails to allocate too: no image
      ok = false;
    }
    for (std::size_t y = 0; ok && y < h.height; ++y) rows[y] = out.image.pixels.data() + y * row_bytes;
  }
  if (ok) {
    out.image.rows = static_cast<int>(h.height);
    out.image.cols = static_cast<int>(h.width);
    out.image.type = h.type;
    bool exif = false;
    ok = read_pixels(png, info, end, h, rows.data(), &exif);
    if (ok && exif) out.ask_opencv = true;
  }
  if (png) png_destroy_read_struct(&png, info ? &info : nullptr, end ? &end : nullptr);
  if (!ok) out.image = RawImage();
  return out;
}

}  // namespace uwme::app
