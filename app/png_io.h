#pragma once
// PNG files written and read with libpng itself, byte for byte and pixel for pixel as
// OpenCV 4.6's cv::imwrite and cv::imread(file, IMREAD_UNCHANGED) write and read them
// (the same libpng calls in the same order; tests/app/test_png_io.cpp compares both).
// OpenCV's image codecs link about 140 shared libraries (GDAL, GDCM, ...): a program
// that links them takes 50-80 ms to start (docs/performance.md "Start-up"), and uwme-sim
// only ever writes PNG, its frame decoder mostly reads PNG.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace uwme::app {

// cv::imwrite's PNG settings when given no parameters: filter "sub", zlib level 1, RLE.
inline constexpr int kPngOpenCvDefault = -1;

// Writes `image` (8- or 16-bit; 1 channel, 3 (BGR) or 4 (BGRA)) as cv::imwrite(file,
// image) does, or with `compression_level` 0-9 as cv::imwrite(file, image,
// {cv::IMWRITE_PNG_COMPRESSION, compression_level}). False if the file cannot be
// written; std::invalid_argument for an image PNG cannot hold (cv::imwrite would convert
// it or fail an assertion; no caller writes such a picture).
bool write_png(const std::string& file, const cv::Mat& image, int compression_level = kPngOpenCvDefault);

// Whether the file starts with PNG's 8-byte signature: then cv::imread picks its PNG
// decoder (no decoder OpenCV asks before it accepts that signature).
bool has_png_signature(const std::string& file);

// A decoded image as the frame decoder holds it: `rows` rows of `cols` pixels of the
// cv::Mat type `type`, row after row. Not a cv::Mat: the decoder reads PNG without
// loading OpenCV's core library either (app/png_read.cpp uses none of it).
struct RawImage {
  int rows = 0, cols = 0, type = 0;
  std::vector<unsigned char> pixels;
  bool empty() const { return pixels.empty(); }
};

struct PngDecoded {
  // This reader cannot promise cv::imread's answer for the file (an eXIf chunk, whose
  // parsing OpenCV adds; a limit set in OpenCV's environment variables): ask OpenCV.
  bool ask_opencv = false;
  RawImage image;        // empty where cv::imread returns an empty image
  std::string messages;  // what libpng printed, as its default handlers print it on stderr
};

// Decodes `file` as cv::imread(file, cv::IMREAD_UNCHANGED) does with OpenCV 4.6's PNG
// decoder (call it for a file has_png_signature() accepts). libpng's errors end the
// decoding through setjmp, never the process.
PngDecoded read_png(const std::string& file);

}  // namespace uwme::app
