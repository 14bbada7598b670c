// PNG with libpng itself (app/png_io.h) against OpenCV's codecs, the independent side:
// write_png's bytes equal cv::imwrite's, read_png's image and libpng messages equal
// cv::imread(IMREAD_UNCHANGED)'s and what it prints on stderr, for every kind of PNG
// (made here with libpng: every colour type and bit depth, palette, tRNS, interlace,
// gamma and other ancillary chunks), the opencv-doc pictures, the fuzz corpus, and cut
// or corrupted files. Then the frame decoder's answers against cv::imread.
#include <fcntl.h>
#include <png.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/frame_decoder.h"
#include "app/png_io.h"

namespace fs = std::filesystem;
using uwme::app::read_png;
using uwme::app::write_png;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("uwme_test_png_io_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put_bytes(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
}

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty()) return a.empty() && b.empty();
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  return true;
}

// cv::imread(file, IMREAD_UNCHANGED) and what it printed on stderr meanwhile.
struct OpenCvRead {
  cv::Mat image;
  std::string stderr_text;
};
OpenCvRead opencv_read(const fs::path& file) {
  std::fflush(stderr);
  const fs::path capture = scratch("stderr.txt");
  const int saved = ::dup(STDERR_FILENO);
  const int fd = ::open(capture.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(fd, STDERR_FILENO);
  ::close(fd);
  OpenCvRead r;
  try {
    r.image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    r.image.release();  // as the frame decoder takes it
  }
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  r.stderr_text = bytes_of(capture);
  return r;
}

// A header over read_png's pixels (no copy).
cv::Mat as_mat(const uwme::app::RawImage& r) {
  return r.empty() ? cv::Mat() : cv::Mat(r.rows, r.cols, r.type, const_cast<unsigned char*>(r.pixels.data()));
}

// Compares read_png with OpenCV on one file; false when the file is not read_png's (no
// PNG signature: the frame decoder hands it to OpenCV) or read_png sent it to OpenCV.
bool expect_same_as_opencv(const fs::path& file, const std::string& what) {
  if (!uwme::app::has_png_signature(file.string())) return false;
  const uwme::app::PngDecoded mine = read_png(file.string());
  if (mine.ask_opencv) return false;
  const OpenCvRead cv = opencv_read(file);
  const cv::Mat image = as_mat(mine.image);
  EXPECT_TRUE(same_pixels(image, cv.image))
      << what << ": " << image.size() << " type " << image.type() << " vs " << cv.image.size() << " type "
      << cv.image.type();
  EXPECT_EQ(mine.messages, cv.stderr_text) << what;
  return true;
}

cv::Mat random_image(int rows, int cols, int type, unsigned seed) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  if (CV_MAT_DEPTH(type) == CV_8U)
    rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  else
    rng.fill(m, cv::RNG::UNIFORM, 0, 65536);
  return m;
}

// A smooth picture with flat runs: what the filters and RLE see in the program's charts.
cv::Mat smooth_image(int rows, int cols, int type) {
  cv::Mat m(rows, cols, type, cv::Scalar::all(0));
  const double top = CV_MAT_DEPTH(type) == CV_8U ? 255 : 65535;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      cv::Scalar v(top * x / cols, top * y / rows, top * ((x / 7 + y / 5) % 2), top);
      if (x > cols / 2 && y > rows / 3) v = cv::Scalar::all(top / 3);
      cv::Mat(1, 1, type, v).copyTo(m(cv::Rect(x, y, 1, 1)));
    }
  return m;
}

// ---- Writing ---------------------------------------------------------------------------

TEST(PngIo, WritesTheBytesOfCvImwrite) {
  const std::vector<int> types = {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4};
  const std::vector<cv::Size> sizes = {{1, 1}, {7, 3}, {420, 288}, {33, 65}};
  unsigned seed = 1;
  for (const int type : types)
    for (const cv::Size size : sizes)
      for (const bool smooth : {false, true}) {
        const cv::Mat image = smooth ? smooth_image(size.height, size.width, type)
                                     : random_image(size.height, size.width, type, seed++);
        for (const int level : {uwme::app::kPngOpenCvDefault, 0, 1, 5, 9}) {
          const fs::path mine = scratch("mine.png"), theirs = scratch("theirs.png");
          ASSERT_TRUE(write_png(mine.string(), image, level));
          if (level < 0)
            ASSERT_TRUE(cv::imwrite(theirs.string(), image));
          else
            ASSERT_TRUE(cv::imwrite(theirs.string(), image, {cv::IMWRITE_PNG_COMPRESSION, level}));
          EXPECT_EQ(bytes_of(mine), bytes_of(theirs))
              << "type " << type << " " << size << " smooth " << smooth << " level " << level;
        }
      }
}

TEST(PngIo, WritesAnImageThatIsPartOfAnother) {
  const cv::Mat big = smooth_image(60, 80, CV_8UC3);
  const cv::Mat part = big(cv::Rect(5, 7, 31, 20));
  ASSERT_FALSE(part.isContinuous());
  const fs::path mine = scratch("part_mine.png"), theirs = scratch("part_theirs.png");
  ASSERT_TRUE(write_png(mine.string(), part));
  ASSERT_TRUE(cv::imwrite(theirs.string(), part));
  EXPECT_EQ(bytes_of(mine), bytes_of(theirs));
}

TEST(PngIo, RefusesWhatPngCannotHoldAndSaysWhenItCannotWrite) {
  EXPECT_THROW(write_png(scratch("f.png").string(), cv::Mat(4, 4, CV_32FC1)), std::invalid_argument);
  EXPECT_THROW(write_png(scratch("f.png").string(), cv::Mat(4, 4, CV_8UC2)), std::invalid_argument);
  EXPECT_THROW(write_png(scratch("f.png").string(), cv::Mat()), std::invalid_argument);
  EXPECT_FALSE(write_png((scratch("no_such_folder") / "f.png").string(), cv::Mat(4, 4, CV_8UC1)));
}

// ---- Reading ---------------------------------------------------------------------------

// One PNG made with libpng directly: what cv::imwrite cannot make.
struct Kind {
  std::string name;
  int color_type, bit_depth;
  bool interlaced = false, trns = false, gamma = false, extras = false, exif = false;
};

void make_png(const fs::path& file, const Kind& k, int width, int height, unsigned seed) {
  std::FILE* f = std::fopen(file.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  ASSERT_EQ(setjmp(png_jmpbuf(png)), 0);
  png_init_io(png, f);
  png_set_IHDR(png, info, width, height, k.bit_depth, k.color_type,
               k.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  std::mt19937 rng(seed);
  const int max_sample = (1 << k.bit_depth) - 1;
  std::vector<png_color> palette;
  if (k.color_type == PNG_COLOR_TYPE_PALETTE) {
    for (int i = 0; i <= max_sample; ++i)
      palette.push_back({static_cast<png_byte>(rng()), static_cast<png_byte>(rng()), static_cast<png_byte>(rng())});
    png_set_PLTE(png, info, palette.data(), static_cast<int>(palette.size()));
  }
  std::vector<png_byte> alphas;
  png_color_16 trans_colour{};
  if (k.trns) {
    if (k.color_type == PNG_COLOR_TYPE_PALETTE) {
      for (int i = 0; i < std::min<int>(palette.size(), 5); ++i) alphas.push_back(static_cast<png_byte>(40 * i));
      png_set_tRNS(png, info, alphas.data(), static_cast<int>(alphas.size()), nullptr);
    } else {
      trans_colour.gray = trans_colour.red = static_cast<png_uint_16>(max_sample / 2);
      trans_colour.green = trans_colour.blue = static_cast<png_uint_16>(max_sample / 3);
      png_set_tRNS(png, info, nullptr, 0, &trans_colour);
    }
  }
  if (k.gamma) {
    png_set_gAMA(png, info, 1.0 / 2.2);
    png_set_cHRM(png, info, 0.3127, 0.329, 0.64, 0.33, 0.3, 0.6, 0.15, 0.06);
  }
  if (k.extras) {
    png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_text text{};
    text.compression = PNG_TEXT_COMPRESSION_NONE;
    text.key = const_cast<char*>("Comment");
    text.text = const_cast<char*>("made by test_png_io");
    png_set_text(png, info, &text, 1);
    png_set_pHYs(png, info, 2835, 2835, PNG_RESOLUTION_METER);
    png_color_16 background{};
    png_set_bKGD(png, info, &background);
  }
  png_byte exif_data[] = {'M', 'M', 0, 42, 0, 0, 0, 8, 0, 1, 1, 18, 0, 3, 0, 0, 0, 1, 0, 6, 0, 0, 0, 0, 0, 0};
  if (k.exif) png_set_eXIf_1(png, info, sizeof exif_data, exif_data);
  png_write_info(png, info);
  const int channels = png_get_channels(png, info);
  const std::size_t row_bytes = (static_cast<std::size_t>(width) * channels * k.bit_depth + 7) / 8;
  std::vector<png_byte> data(row_bytes * height);
  // Samples within the bit depth, with runs of the tRNS colour.
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<png_byte>(i % 11 == 0 ? 0x77 : rng());
  std::vector<png_bytep> rows(height);
  for (int y = 0; y < height; ++y) rows[y] = data.data() + y * row_bytes;
  png_write_image(png, rows.data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

std::vector<Kind> battery() {
  std::vector<Kind> kinds;
  const struct {
    int type;
    std::vector<int> depths;
    const char* name;
  } types[] = {{PNG_COLOR_TYPE_GRAY, {1, 2, 4, 8, 16}, "grey"},
               {PNG_COLOR_TYPE_GRAY_ALPHA, {8, 16}, "grey_alpha"},
               {PNG_COLOR_TYPE_RGB, {8, 16}, "rgb"},
               {PNG_COLOR_TYPE_RGB_ALPHA, {8, 16}, "rgba"},
               {PNG_COLOR_TYPE_PALETTE, {1, 2, 4, 8}, "palette"}};
  for (const auto& t : types)
    for (const int depth : t.depths)
      for (int variant = 0; variant < 5; ++variant) {
        Kind k{std::string(t.name) + std::to_string(depth) + "_v" + std::to_string(variant), t.type, depth};
        k.interlaced = variant == 1 || variant == 4;
        k.trns = variant >= 2 && (t.type & PNG_COLOR_MASK_ALPHA) == 0;
        k.gamma = variant == 3 || variant == 4;
        k.extras = variant == 4;
        kinds.push_back(k);
      }
  return kinds;
}

TEST(PngIo, ReadsEveryKindOfPngAsCvImread) {
  unsigned seed = 7;
  for (const Kind& k : battery())
    for (const cv::Size size : {cv::Size(1, 1), cv::Size(13, 9), cv::Size(64, 31)}) {
      const fs::path file = scratch(k.name + ".png");
      make_png(file, k, size.width, size.height, seed++);
      EXPECT_TRUE(expect_same_as_opencv(file, k.name)) << k.name << ": sent to OpenCV";
    }
}

TEST(PngIo, ReadsWhatCvImwriteWrote) {
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
    const fs::path file = scratch("imwrite.png");
    ASSERT_TRUE(cv::imwrite(file.string(), random_image(29, 41, type, 3)));
    EXPECT_TRUE(expect_same_as_opencv(file, "type " + std::to_string(type)));
  }
}

TEST(PngIo, SendsAnExifChunkToOpenCv) {
  Kind k{"exif", PNG_COLOR_TYPE_RGB, 8};
  k.exif = true;
  const fs::path file = scratch("exif.png");
  make_png(file, k, 8, 8, 1);
  EXPECT_TRUE(read_png(file.string()).ask_opencv);
}

// Cut at many places and with flipped bytes: the same image (or none) and the same
// libpng messages as OpenCV, never a crash.
TEST(PngIo, ReadsCutAndCorruptedFilesAsCvImread) {
  std::vector<std::string> originals;
  for (const Kind& k : {Kind{"g8", PNG_COLOR_TYPE_GRAY, 8}, Kind{"p4", PNG_COLOR_TYPE_PALETTE, 4, false, true},
                        Kind{"rgb16i", PNG_COLOR_TYPE_RGB, 16, true, true, true, true}}) {
    const fs::path file = scratch("orig.png");
    make_png(file, k, 40, 30, 5);
    originals.push_back(bytes_of(file));
  }
  std::mt19937 rng(11);
  int compared = 0;
  for (const std::string& original : originals) {
    for (std::size_t cut = 0; cut < original.size(); cut += 1 + cut / 8) {
      const fs::path file = scratch("cut.png");
      put_bytes(file, original.substr(0, cut));
      if (expect_same_as_opencv(file, "cut at " + std::to_string(cut))) ++compared;
    }
    for (int trial = 0; trial < 150; ++trial) {
      std::string bytes = original;
      for (int flips = 1 + trial % 3; flips > 0; --flips)
        bytes[8 + rng() % (bytes.size() - 8)] ^= static_cast<char>(1 + rng() % 255);
      const fs::path file = scratch("flipped.png");
      put_bytes(file, bytes);
      if (expect_same_as_opencv(file, "flipped, trial " + std::to_string(trial))) ++compared;
    }
  }
  EXPECT_GT(compared, 500);
}

TEST(PngIo, ReadsTheOpenCvSamplesAndTheFuzzCorpusAsCvImread) {
  int compared = 0;
  const fs::path samples = UWME_OPENCV_SAMPLES_DIR;
  if (fs::is_directory(samples))
    for (const auto& e : fs::directory_iterator(samples))
      if (e.path().extension() == ".png" && expect_same_as_opencv(e.path(), e.path().string())) ++compared;
  // The loader's corpus: the first byte picks the extension, the rest is the file.
  for (const auto& e : fs::directory_iterator(fs::path(UWME_SOURCE_DIR) / "fuzz/corpus/fuzz_image_loader")) {
    const std::string bytes = bytes_of(e.path());
    if (bytes.size() < 2) continue;
    const fs::path file = scratch("corpus.png");
    put_bytes(file, bytes.substr(1));
    if (expect_same_as_opencv(file, e.path().string())) ++compared;
  }
  EXPECT_GT(compared, 5);
}

TEST(PngIo, KnowsThePngSignature) {
  const fs::path file = scratch("sig.png");
  put_bytes(file, "\x89PNG\r\n\x1a\n");
  EXPECT_TRUE(uwme::app::has_png_signature(file.string()));
  put_bytes(file, "\x89PNG\r\n\x1a");
  EXPECT_FALSE(uwme::app::has_png_signature(file.string()));
  put_bytes(file, "BM\x89PNG\r\n\x1a\n");
  EXPECT_FALSE(uwme::app::has_png_signature(file.string()));
  EXPECT_FALSE(uwme::app::has_png_signature(scratch("none.png").string()));
}

// ---- Through the frame decoder ----------------------------------------------------------

// PNG (libpng in the helper) and every other format (OpenCV's codecs, loaded there on
// demand) come back as cv::imread reads them here.
TEST(PngIo, TheFrameDecoderAnswersAsCvImread) {
  uwme::app::FrameDecoder decoder{fs::path(UWME_FRAME_DECODER)};
  const cv::Mat colour = smooth_image(30, 40, CV_8UC3);
  for (const std::string ext : {".png", ".jpg", ".bmp", ".tif", ".pgm", ".webp"}) {
    const fs::path file = scratch("frame" + ext);
    ASSERT_TRUE(cv::imwrite(file.string(), ext == ".pgm" ? smooth_image(30, 40, CV_8UC1) : colour)) << ext;
    const uwme::app::Decoded d = decoder.read_image(file);
    EXPECT_TRUE(same_pixels(d.image, cv::imread(file.string(), cv::IMREAD_UNCHANGED))) << ext;
  }
  // A cut PNG: no image, and libpng's complaint as the diagnostics.
  const fs::path whole = scratch("whole.png"), cut = scratch("cut_frame.png");
  ASSERT_TRUE(cv::imwrite(whole.string(), random_image(30, 40, CV_8UC1, 2)));
  put_bytes(cut, bytes_of(whole).substr(0, 200));
  const OpenCvRead expected = opencv_read(cut);
  const uwme::app::Decoded d = decoder.read_image(cut);
  EXPECT_TRUE(d.image.empty());
  ASSERT_FALSE(expected.stderr_text.empty());
  std::string line = expected.stderr_text;
  for (char& c : line)
    if (c == '\n') c = ' ';
  while (!line.empty() && line.back() == ' ') line.pop_back();
  EXPECT_EQ(d.diagnostics, line);
}

}  // namespace
