#pragma once
// Frame sources for `uwme-sim run --input PATH`: a folder of images read in natural order
// (any format OpenCV reads) or a video file. Frames are delivered one at a time as
// 8-bit grey images of the configured size: colour is converted, 16-bit is scaled to
// 8 bits, and a frame of another size is an error unless resizing was asked for. Every
// file is decoded in the decoder process (frame_decoder.h): whatever bytes it holds, a
// bad frame is an InputError naming it.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace uwme::app {

// Bad input: the message names the file (or frame) and why.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FrameNotes {
  bool converted_colour = false;
  bool scaled_depth = false;
  bool resized = false;
  int source_depth = CV_8U;  // the file's pixel depth (CV_16U, CV_32F, ...) when scaled_depth
  std::string source;        // where the frame came from: its file's name, or "clip.mp4 frame K"
};

// What was done to a frame to make it 8-bit grey of the configured size, for the
// `status` column ("converted from 16-bit; colour to grey; resized"); "" if nothing.
// Never holds a comma (frames.csv has no quoting).
std::string frame_note(const FrameNotes& notes);

class FrameSource {
 public:
  // Throws InputError for a missing path, an empty folder or an unopenable video. A size
  // of zero area takes every frame at its own size (`resize` is then ignored).
  FrameSource(const std::filesystem::path& path, cv::Size size, bool resize);

  // The next frame, or nullopt at the end. Throws InputError naming the file/frame if
  // a frame cannot be read or has the wrong size.
  std::optional<cv::Mat> next(FrameNotes* notes = nullptr);
  // Name of the frame last returned (file name, or "frame K" of a video).
  const std::string& current_name() const { return name_; }
  // Frame count if known in advance (folders; videos report what the container says).
  int size_hint() const { return size_hint_; }
  // The frame files in reading order (empty for a video).
  const std::vector<std::filesystem::path>& files() const { return files_; }
  bool is_video() const { return video_; }
  // "folder", "image" (a single image file) or "video"; the path as given.
  const char* kind() const { return video_ ? "video" : folder_ ? "folder" : "image"; }
  const std::filesystem::path& path() const { return path_; }
  // The run reads at most `frames` frames: none past them is asked for ahead (on one
  // core, decoding a frame nobody reads costs a short run its time).
  void read_at_most(long long frames) { read_limit_ = frames > 0 ? static_cast<std::size_t>(frames) : files_.size(); }

 private:
  cv::Mat to_grey(const cv::Mat& raw, const std::string& what, FrameNotes* notes) const;
  std::vector<std::filesystem::path> files_;
  std::size_t next_file_ = 0;
  std::size_t read_limit_ = static_cast<std::size_t>(-1);
  void prefetch_next();
  std::filesystem::path path_;
  bool video_ = false, folder_ = false;
  std::string video_path_;
  int video_index_ = 0;
  cv::Size size_;
  bool resize_;
  std::string name_;
  int size_hint_ = -1;
};

// Image files of a folder in natural order: numbers in the names compare by value, so
// f_2.png comes before f_10.png (non-recursive; files OpenCV can decode by extension
// only, so gt.csv or sequence.yaml beside the frames are ignored).
std::vector<std::filesystem::path> list_image_files(const std::filesystem::path& dir);

// Throws InputError naming `dir` when the order of list_image_files is not the frames'
// order for sure: names in two numbering schemes (left_1, right_1; frame_7 beside
// mosaic.png) or two files of one number (f_1.png and f_01.png, f_1.png and f_1.jpg).
// Names without any number are fine (text order).
void check_frame_numbering(const std::filesystem::path& dir, const std::vector<std::filesystem::path>& files);

}  // namespace uwme::app
