#include "app/png_io.h"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace uwme::app {

namespace {

// libpng's errors and warnings go into a string in the words of its default handlers
// ("libpng error: ...", "libpng warning: ..."): the frame decoder prints them on its
// stderr once the answer is certain, as OpenCV's decoder would have printed them.
void on_warning(png_structp png, png_const_charp message) {
  auto* messages = static_cast<std::string*>(png_get_error_ptr(png));
  messages->append("libpng warning: ").append(message ? message : "undefined").append("\n");
}

[[noreturn]] void on_error(png_structp png, png_const_charp message) {
  auto* messages = static_cast<std::string*>(png_get_error_ptr(png));
  messages->append("libpng error: ").append(message ? message : "undefined").append("\n");
  png_longjmp(png, 1);  // to the setjmp of the step that called libpng
}

bool little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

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

// OpenCV's limits on a decoded image (imread's validateInputImageSize), defaults of
// OPENCV_IO_MAX_IMAGE_WIDTH / _HEIGHT / _PIXELS.
constexpr std::uint64_t kMaxWidth = std::uint64_t{1} << 20, kMaxHeight = std::uint64_t{1} << 20;
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 30;

struct Header {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0;
  int type = -1;  // the cv::Mat type OpenCV decodes to, -1: none
};

// OpenCV 4.6's PngDecoder::readHeader after opening the file.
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
bool read_pixels(png_structp png, png_infop info, png_infop end, const Header& h, const cv::Mat& image,
                 png_bytepp rows, bool* exif) {
  if (setjmp(png_jmpbuf(png))) return false;
  const bool color = image.channels() > 1;
  if (image.depth() == CV_8U && h.bit_depth == 16)
    png_set_strip_16(png);
  else if (little_endian())
    png_set_swap(png);
  if (image.channels() < 4)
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

std::vector<png_bytep> row_pointers(const cv::Mat& image) {
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y) rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.ptr(y));
  return rows;
}

struct File {
  std::FILE* f;
  ~File() {
    if (f) std::fclose(f);
  }
};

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
  if (ok) {
    try {
      out.image.create(static_cast<int>(h.height), static_cast<int>(h.width), h.type);
    } catch (const cv::Exception&) {  // out of memory: cv::imread throws, no image
      ok = false;
    }
  }
  if (ok) {
    const std::vector<png_bytep> rows = row_pointers(out.image);
    bool exif = false;
    ok = read_pixels(png, info, end, h, out.image, const_cast<png_bytepp>(rows.data()), &exif);
    if (ok && exif) out.ask_opencv = true;
  }
  if (png) png_destroy_read_struct(&png, info ? &info : nullptr, end ? &end : nullptr);
  if (!ok) out.image.release();
  return out;
}

}  // namespace uwme::app
