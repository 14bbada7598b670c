#include "app/input.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <map>
#include <string_view>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "app/frame_decoder.h"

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
// decoders check); the name of the format, or nullptr. A file that starts like none of
// them is refused with that said. This is for the message, not for safety: OpenCV picks a
// decoder by content and a file can look like two formats at once (a JPEG 2000 signature
// with DICOM's "DICM" at byte 128 goes to GDCM, which aborts on it); what keeps such a
// file from ending uwme-sim is that every decoder runs in uwme-frame-decoder.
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

bool has_image_extension(const fs::path& file) {
  static const std::vector<std::string> kImageExtensions = {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp",
                                                            ".pgm", ".ppm", ".pbm", ".pnm", ".webp", ".exr",
                                                            ".jp2", ".hdr", ".pfm", ".sr",  ".ras", ".pxm"};
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return std::find(kImageExtensions.begin(), kImageExtensions.end(), ext) != kImageExtensions.end();
}

}  // namespace

namespace {

// A name cut into runs of digits and of other characters: "f_12.png" → "f_", 12, ".png".
struct NameRun {
  bool digits;
  std::string text;
};
std::vector<NameRun> name_runs(const std::string& name) {
  std::vector<NameRun> runs;
  for (const char c : name) {
    const bool d = std::isdigit(static_cast<unsigned char>(c)) != 0;
    if (runs.empty() || runs.back().digits != d) runs.push_back({d, ""});
    runs.back().text += c;
  }
  return runs;
}

// Numbers of any length compared by value ("007" = "7" < "10").
int compare_numbers(const std::string& a, const std::string& b) {
  const auto first = [](const std::string& s) { return std::min(s.find_first_not_of('0'), s.size()); };
  const std::string_view x = std::string_view(a).substr(first(a)), y = std::string_view(b).substr(first(b));
  if (x.size() != y.size()) return x.size() < y.size() ? -1 : 1;
  return x.compare(y) < 0 ? -1 : x.compare(y) > 0 ? 1 : 0;
}

// Natural order: the digit runs by value, the rest as text; 0 when the names differ only
// in zero padding ("f_1" and "f_01").
int compare_natural(const std::string& a, const std::string& b) {
  const std::vector<NameRun> x = name_runs(a), y = name_runs(b);
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    const int c = x[i].digits && y[i].digits ? compare_numbers(x[i].text, y[i].text) : x[i].text.compare(y[i].text);
    if (c != 0) return c < 0 ? -1 : 1;
  }
  return x.size() == y.size() ? 0 : x.size() < y.size() ? -1 : 1;
}

// A frame's numbering scheme: its name without the extension, every number replaced by
// '#' ("frame_0012.png" → "frame_#"); "" for a name without a number.
std::string numbering_scheme(const fs::path& file) {
  std::string scheme;
  bool numbered = false;
  for (const NameRun& r : name_runs(file.stem().string())) {
    scheme += r.digits ? "#" : r.text;
    numbered = numbered || r.digits;
  }
  return numbered ? scheme : "";
}

}  // namespace

std::vector<fs::path> list_image_files(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    if (has_image_extension(entry.path())) files.push_back(entry.path());
  }
  // Natural order, so that f_2 comes before f_10; names equal in it (f_1.png, f_01.png,
  // f_1.jpg) side by side, for check_frame_numbering to refuse.
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    if (const int c = compare_natural(a.stem().string(), b.stem().string())) return c < 0;
    if (const int c = compare_natural(a.filename().string(), b.filename().string())) return c < 0;
    return a.filename() < b.filename();
  });
  return files;
}

void check_frame_numbering(const fs::path& dir, const std::vector<fs::path>& files) {
  // Frames numbered in one scheme (every name the same but for its numbers) have one
  // order; two schemes in one folder (left_#, right_#, or frame_# beside mosaic.png) or
  // two files of one number (f_1.png and f_01.png) have none a program could know.
  std::map<std::string, std::vector<std::string>> schemes;  // scheme → its files' names
  bool numbered = false;
  for (const fs::path& f : files) {
    const std::string s = numbering_scheme(f);
    numbered = numbered || !s.empty();
    schemes[s.empty() ? f.stem().string() : s].push_back(f.filename().string());
  }
  if (numbered && schemes.size() > 1) {
    std::vector<std::pair<std::string, std::vector<std::string>>> by_size(schemes.begin(), schemes.end());
    std::stable_sort(by_size.begin(), by_size.end(), [](const auto& a, const auto& b) { return a.second.size() > b.second.size(); });
    std::string list;
    for (std::size_t i = 0; i < std::min<std::size_t>(by_size.size(), 3); ++i) {
      const auto& [scheme, names] = by_size[i];
      list += fmt::format("{}{} ({} file{}, e.g. {})", i ? ", " : "", scheme, names.size(), names.size() == 1 ? "" : "s",
                          names.front());
    }
    if (by_size.size() > 3) list += fmt::format(" and {} more", by_size.size() - 3);
    throw InputError(fmt::format("{}: the frames' names follow {} numbering schemes, {}: no clear frame order (keep "
                                 "one sequence per folder)",
                                 dir.string(), by_size.size(), list));
  }
  for (std::size_t i = 1; i < files.size(); ++i)
    if (compare_natural(files[i - 1].stem().string(), files[i].stem().string()) == 0)
      throw InputError(fmt::format("{}: {} and {} carry the same frame number: no clear frame order (keep one file "
                                   "per frame)",
                                   dir.string(), files[i - 1].filename().string(), files[i].filename().string()));
}

// The next frame decodes in the helper while this one is simulated (the first while the
// run is set up, the helper starting meanwhile).
void FrameSource::prefetch_next() {
  if (next_file_ < files_.size() && next_file_ < read_limit_ && frame_format(files_[next_file_]))
    FrameDecoder::shared().prefetch_image(files_[next_file_]);
}

FrameSource::FrameSource(const fs::path& path, cv::Size size, bool resize) : path_(path), size_(size), resize_(resize) {
  // The decoder process starts now, from the thread that sets the run up (the helper lives
  // as long as that thread: PR_SET_PDEATHSIG), not from whichever thread reads a frame.
  const auto start = [&path](FrameDecoder& d) {
    try {
      d.start();
    } catch (const DecoderError& e) {
      throw InputError(fmt::format("{}: {}", path.string(), e.what()));
    }
  };
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(fmt::format("{}: no such file or folder", path.string()));
  if (fs::is_directory(path, ec)) {
    files_ = list_image_files(path);
    if (files_.empty()) throw InputError(fmt::format("{}: folder holds no image files", path.string()));
    check_frame_numbering(path, files_);
    folder_ = true;
    size_hint_ = static_cast<int>(files_.size());
    start(FrameDecoder::shared());
    prefetch_next();
    return;
  }
  if (has_image_extension(path) || frame_format(path)) {
    // A single image is a one-frame sequence, read (and its errors reported) like a
    // folder's frames, not probed as a video (FFmpeg would print its own complaints).
    files_.push_back(path);
    size_hint_ = 1;
    start(FrameDecoder::shared());
    prefetch_next();
    return;
  }
  // Anything else is a video, for FFmpeg (in the decoder process too).
  video_path_ = path.string();
  bool opened = false;
  int count = -1;
  start(FrameDecoder::shared_video());
  try {
    opened = FrameDecoder::shared_video().open_video(path, &count);
  } catch (const DecoderError& e) {
    throw InputError(fmt::format("{}: cannot read the video ({})", video_path_, e.what()));
  }
  if (!opened)
    throw InputError(fmt::format("{}: neither an image folder, an image ({}) nor a video FFmpeg reads", video_path_,
                                 kFrameFormats));
  video_ = true;
  size_hint_ = count;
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
  if (size_.area() > 0 && img.size() != size_) {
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
    std::optional<Decoded> frame;
    try {
      frame = FrameDecoder::shared_video().next_video_frame();
    } catch (const DecoderError& e) {
      throw InputError(fmt::format("{} frame {}: cannot read the frame ({})", video_path_, video_index_, e.what()));
    }
    if (!frame) return std::nullopt;
    name_ = fmt::format("{} frame {}", video_path_, video_index_);
    cv::Mat grey = to_grey(frame->image, name_, notes);
    if (notes) notes->source = fmt::format("{} frame {}", fs::path(video_path_).filename().string(), video_index_);
    ++video_index_;
    return grey;
  }
  if (next_file_ >= files_.size()) return std::nullopt;
  const fs::path& file = files_[next_file_++];
  name_ = file.filename().string();
  if (!frame_format(file))
    throw InputError(fmt::format("{}: cannot read the image (not {})", file.string(), kFrameFormats));
  Decoded d;
  try {
    d = FrameDecoder::shared().read_image(file);
  } catch (const DecoderError& e) {
    throw InputError(fmt::format("{}: cannot read the image ({})", file.string(), e.what()));
  }
  prefetch_next();
  if (d.image.empty())
    throw InputError(fmt::format("{}: cannot read the image (unreadable or truncated{})", file.string(),
                                 d.diagnostics.empty() ? "" : ": " + d.diagnostics));
  // libjpeg decodes a cut file with grey fill and only a warning: still a truncated image.
  if (d.diagnostics.find("Premature end") != std::string::npos || d.diagnostics.find("Corrupt") != std::string::npos)
    throw InputError(fmt::format("{}: cannot read the image (truncated: {})", file.string(), d.diagnostics));
  cv::Mat grey = to_grey(d.image, file.string(), notes);
  if (notes) notes->source = file.filename().string();
  return grey;
}

}  // namespace uwme::app
