#include "app/input.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <string_view>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace uwme::app {

namespace fs = std::filesystem;

std::string frame_note(const FrameNotes& n) {
  std::string s;
  auto add = [&s](const std::string& what) { s += (s.empty() ? "" : "; ") + what; };
  if (n.scaled_depth)
    add(n.source_depth == CV_16U || n.source_depth == CV_16S ? "converted from 16-bit"
        : n.source_depth == CV_32F || n.source_depth == CV_64F ? "converted from floating point"
                                                               : "converted to 8-bit");
  if (n.converted_colour) add("colour converted to grey");
  if (n.resized) add("resized");
  return s;
}

namespace {

// The formats a frame may be in, known by their first bytes (the signatures OpenCV's
// decoders check). OpenCV picks a decoder by a file's content, not its name, and not
// every decoder Debian's OpenCV links fails cleanly on a malformed file: GDCM's DICOM
// reader asserts and aborts the process (found by fuzz_image_loader). So a file reaches
// cv::imread only when it starts like one of these; the name of the format, or nullptr.
const char* frame_format(const fs::path& file) {
  std::array<char, 12> head{};
  std::ifstream in(file, std::ios::binary);
  in.read(head.data(), head.size());
  const std::string_view h(head.data(), static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  const auto starts = [&h](std::string_view magic) { return h.substr(0, magic.size()) == magic; };
  using namespace std::string_view_literals;
  if (starts("\x89PNG\r\n\x1a\n"sv)) return "PNG";
  if (starts("\xff\xd8\xff"sv)) return "JPEG";
  if (starts("II*\0"sv) || starts("MM\0*"sv) || starts("II+\0"sv) || starts("MM\0+"sv)) return "TIFF";
  if (starts("BM"sv)) return "BMP";
  if (h.size() >= 2 && h[0] == 'P' && ((h[1] >= '1' && h[1] <= '7') || h[1] == 'F' || h[1] == 'f'))
    return h[1] == 'F' || h[1] == 'f' ? "PFM" : "PNM";
  if (starts("RIFF"sv) && h.size() >= 12 && h.substr(8, 4) == "WEBP"sv) return "WebP";
  if (starts("\x76\x2f\x31\x01"sv)) return "OpenEXR";
  if (starts("\0\0\0\x0cjP  \r\n\x87\n"sv) || starts("\xff\x4f\xff\x51"sv)) return "JPEG 2000";
  if (starts("#?RGBE"sv) || starts("#?RADIANCE"sv)) return "Radiance HDR";
  if (starts("\x59\xa6\x6a\x95"sv)) return "Sun raster";
  return nullptr;
}
constexpr const char* kFrameFormats = "PNG, JPEG, TIFF, BMP, PNM, PFM, WebP, OpenEXR, JPEG 2000, Radiance HDR or Sun raster";

// Runs `decode` with what the decoder libraries print on stderr (libpng's "Read Error",
// libjpeg's "Premature end of JPEG file", FFmpeg's and GStreamer's complaints) caught
// instead of printed, so a bad file is the run's one error line. `diagnostics` gets the
// text, one line.
template <class Decode>
void with_stderr_captured(std::string& diagnostics, Decode&& decode) {
  std::fflush(stderr);
  std::FILE* capture = std::tmpfile();
  const int saved = capture ? ::dup(STDERR_FILENO) : -1;
  const bool redirected = saved >= 0 && ::dup2(::fileno(capture), STDERR_FILENO) >= 0;
  try {
    decode();
  } catch (const cv::Exception&) {
    // the decoder's failure: the caller finds nothing decoded
  }
  if (redirected) {
    std::fflush(stderr);
    ::dup2(saved, STDERR_FILENO);
  }
  if (saved >= 0) ::close(saved);
  if (capture) {
    std::rewind(capture);
    char buf[512];
    std::size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, capture)) > 0 && diagnostics.size() < 400)
      diagnostics.append(buf, got);
    std::fclose(capture);
  }
  for (char& c : diagnostics)
    if (c == '\n' || c == '\r') c = ' ';
  while (!diagnostics.empty() && diagnostics.back() == ' ') diagnostics.pop_back();
}

// cv::imread of a file that frame_format has let through (empty if it cannot be decoded).
cv::Mat read_image(const fs::path& file, std::string& diagnostics) {
  cv::Mat raw;
  with_stderr_captured(diagnostics, [&] { raw = cv::imread(file.string(), cv::IMREAD_UNCHANGED); });
  return raw;
}

}  // namespace

namespace {

bool has_image_extension(const fs::path& file) {
  static const std::vector<std::string> kImageExtensions = {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp",
                                                            ".pgm", ".ppm", ".pbm", ".pnm", ".webp", ".exr",
                                                            ".jp2", ".hdr", ".pfm", ".sr",  ".ras", ".pxm"};
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return std::find(kImageExtensions.begin(), kImageExtensions.end(), ext) != kImageExtensions.end();
}

}  // namespace

std::vector<fs::path> list_image_files(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    if (has_image_extension(entry.path())) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

FrameSource::FrameSource(const fs::path& path, cv::Size size, bool resize) : size_(size), resize_(resize) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(fmt::format("{}: no such file or folder", path.string()));
  if (fs::is_directory(path, ec)) {
    files_ = list_image_files(path);
    if (files_.empty()) throw InputError(fmt::format("{}: folder holds no image files", path.string()));
    size_hint_ = static_cast<int>(files_.size());
    return;
  }
  if (has_image_extension(path) || frame_format(path)) {
    // A single image is a one-frame sequence, read (and its errors reported) like a
    // folder's frames, not probed as a video (FFmpeg would print its own complaints).
    files_.push_back(path);
    size_hint_ = 1;
    return;
  }
  // Anything else is a video, for FFmpeg only: OpenCV's other backends include one that
  // reads a numbered file name as an image sequence with cv::imread, which would hand
  // the file to whichever decoder its content names (see frame_format).
  video_path_ = path.string();
  std::string diagnostics;
  with_stderr_captured(diagnostics, [&] { video_ = std::make_unique<cv::VideoCapture>(video_path_, cv::CAP_FFMPEG); });
  if (!video_ || !video_->isOpened())
    throw InputError(fmt::format("{}: neither an image folder, an image ({}) nor a video FFmpeg reads", video_path_,
                                 kFrameFormats));
  const double count = video_->get(cv::CAP_PROP_FRAME_COUNT);
  size_hint_ = count > 0 ? static_cast<int>(count) : -1;
}

cv::Mat FrameSource::to_grey(const cv::Mat& raw, const std::string& what, FrameNotes* notes) const {
  cv::Mat img = raw;
  FrameNotes local;
  if (img.depth() != CV_8U) {
    // 16-bit (or float) images keep their most significant 8 bits of dynamic range.
    double scale = 1.0;
    if (img.depth() == CV_16U) scale = 1.0 / 257.0;
    else if (img.depth() == CV_16S) scale = 1.0 / 128.0;
    else if (img.depth() == CV_32F || img.depth() == CV_64F) scale = 255.0;
    cv::Mat converted;
    img.convertTo(converted, CV_8U, scale);
    img = converted;
    local.scaled_depth = true;
    local.source_depth = raw.depth();
  }
  if (img.channels() == 3 || img.channels() == 4) {
    cv::Mat grey;
    cv::cvtColor(img, grey, img.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
    img = grey;
    local.converted_colour = true;
  } else if (img.channels() != 1) {
    throw InputError(fmt::format("{}: unsupported image with {} channels", what, img.channels()));
  }
  if (img.size() != size_) {
    if (!resize_)
      throw InputError(fmt::format("{}: frame is {}×{}, the configuration expects {}×{} (set video.resize=true to "
                                   "resize)",
                                   what, img.cols, img.rows, size_.width, size_.height));
    cv::Mat resized;
    cv::resize(img, resized, size_, 0, 0, cv::INTER_AREA);
    img = resized;
    local.resized = true;
  }
  if (notes) *notes = local;
  return img.isContinuous() ? img : img.clone();
}

std::optional<cv::Mat> FrameSource::next(FrameNotes* notes) {
  if (video_) {
    cv::Mat raw;
    if (!video_->read(raw) || raw.empty()) return std::nullopt;
    name_ = fmt::format("{} frame {}", video_path_, video_index_++);
    return to_grey(raw, name_, notes);
  }
  if (next_file_ >= files_.size()) return std::nullopt;
  const fs::path& file = files_[next_file_++];
  name_ = file.filename().string();
  std::string diagnostics;
  if (!frame_format(file))
    throw InputError(fmt::format("{}: cannot read the image (not {})", file.string(), kFrameFormats));
  const cv::Mat raw = read_image(file, diagnostics);
  if (raw.empty())
    throw InputError(fmt::format("{}: cannot read the image (unreadable or truncated{})", file.string(),
                                 diagnostics.empty() ? "" : ": " + diagnostics));
  // libjpeg decodes a cut file with grey fill and only a warning: still a truncated image.
  if (diagnostics.find("Premature end") != std::string::npos || diagnostics.find("Corrupt") != std::string::npos)
    throw InputError(fmt::format("{}: cannot read the image (truncated: {})", file.string(), diagnostics));
  return to_grey(raw, file.string(), notes);
}

}  // namespace uwme::app
