#pragma once
// Frame decoding in processes of their own (uwme-frame-decoder, uwme-video-decoder), so
// that no decoder can end uwme-sim.
//
// OpenCV picks a decoder by a file's content and Debian's OpenCV links a dozen codec
// libraries (libpng, libjpeg, libtiff, OpenJPEG, OpenEXR, GDCM, FFmpeg, ...). Not all of
// them fail cleanly on a malformed file: GDCM's DICOM reader asserts and aborts on a
// file that starts like JPEG 2000 and carries "DICM" at byte 128. No check of the first
// bytes can know which decoder OpenCV will prefer for every file, so every cv::imread and
// cv::VideoCapture of the frame input runs in a helper process: an abort, a crash or a
// hang there becomes a DecoderError here, with what the decoder printed on its stderr.
//
// One helper serves the whole process for images (shared(): uwme-frame-decoder), one for
// a video input (shared_video(): uwme-video-decoder), each started once and started again
// after it failed. Requests and answers cross a socket, the decoded pixels a memory file
// that both processes hold (docs/performance.md: what it costs per frame).
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

#include "app/png_io.h"

namespace uwme::app {

// The helper could not give an answer: it died (by a signal or an exit), did not answer
// within the timeout, answered out of protocol, or could not be started. what() says
// which, with the last line the decoder printed on stderr (an assertion's text, a
// sanitizer's summary), one line; no file name: the caller adds it.
class DecoderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One decode: the image (empty when the decoder returned nothing) and what the decoder
// libraries printed on stderr while decoding it (one line; libjpeg's "Premature end of
// JPEG file" for a cut JPEG that still decodes, libpng's "Read Error", FFmpeg's).
struct Decoded {
  cv::Mat image;
  std::string diagnostics;
};

class FrameDecoder {
 public:
  // How long one answer may take: a file declaring a huge image takes 1-5 s to reject
  // under AddressSanitizer on a loaded machine; a minute is a hang.
  static constexpr std::chrono::milliseconds kDefaultTimeout{60'000};

  // `helper`: the uwme-frame-decoder executable (default_helper()); started on the first
  // request.
  explicit FrameDecoder(std::filesystem::path helper = default_helper(),
                        std::chrono::milliseconds timeout = kDefaultTimeout);
  ~FrameDecoder();
  FrameDecoder(const FrameDecoder&) = delete;
  FrameDecoder& operator=(const FrameDecoder&) = delete;

  // cv::imread(file, IMREAD_UNCHANGED) in the helper. Throws DecoderError.
  Decoded read_image(const std::filesystem::path& file);
  // Asks for `file` now and returns at once: the helper decodes it while the caller
  // simulates the frame before, and the next read_image(file) only collects it. Whatever
  // happens to the helper meanwhile is said by that read_image. Any other request first
  // collects the prefetched answer and drops it.
  void prefetch_image(const std::filesystem::path& file);
  // Opens a video in the helper (uwme-video-decoder: FFmpeg): false if it cannot (the
  // image helper opens none); `frame_count` gets what the container says (or -1).
  // Throws DecoderError.
  bool open_video(const std::filesystem::path& file, int* frame_count);
  // The next frame of the open video, nullopt at its end. Throws DecoderError.
  std::optional<Decoded> next_video_frame();

  // Starts the helper now (the first request would); throws DecoderError if it cannot.
  void start();
  // The helper's process id while it runs, else -1.
  pid_t helper_pid() const { return pid_; }

  // The decoders the frame input of this process uses: for images (uwme-frame-decoder,
  // OpenCV's image codecs only: it starts in half the time) and for videos
  // (uwme-video-decoder, with OpenCV's video I/O and FFmpeg).
  static FrameDecoder& shared();
  static FrameDecoder& shared_video();
  // The helpers beside the running executable, else the ones this build made.
  static std::filesystem::path default_helper();
  static std::filesystem::path default_video_helper();

 private:
  struct Reply;
  Reply request(std::uint32_t op, const std::string& argument);
  void send_request(std::uint32_t op, const std::string& argument);
  Reply receive_reply();
  void drop_prefetched();
  void receive(void* data, std::size_t size);  // all of it, or fail()
  [[noreturn]] void fail(const std::string& why);
  int end_helper(bool let_it_exit);  // its wait status
  void stop();
  void close_files();
  std::string take_stderr();

  std::filesystem::path helper_;
  std::chrono::milliseconds timeout_;
  pid_t pid_ = -1;
  int socket_ = -1;   // our end of the request/answer socket
  int stderr_ = -1;   // the helper's stderr, a memory file we read back
  int pixels_ = -1;   // a memory file the helper writes each decoded image into
  std::optional<std::string> prefetched_;  // the file of the request in flight, if one is
};

// Where the helper finds the pixel file.
inline constexpr int kPixelsFd = 3;

// A video as the helper reads it; the video helper opens them with FFmpeg. Neither the
// reader nor the opener throws (the helper's loop calls nothing of OpenCV's: an OpenCV
// exception is caught where OpenCV is called).
class VideoReader {
 public:
  virtual ~VideoReader() = default;
  virtual bool read(RawImage& frame) = 0;
  virtual int frame_count() const = 0;  // what the container says, or -1
};
using VideoOpener = std::unique_ptr<VideoReader> (*)(const std::string& path);  // nullptr: cannot

// `image`'s pixels as a RawImage (a copy, rows packed; inline: the helpers' loop must not
// need OpenCV's core library).
inline RawImage raw_image(const cv::Mat& image) {
  RawImage r;
  if (image.empty()) return r;
  r.rows = image.rows;
  r.cols = image.cols;
  r.type = image.type();
  const std::size_t row = static_cast<std::size_t>(image.cols) * image.elemSize();
  r.pixels.resize(row * static_cast<std::size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y) std::memcpy(r.pixels.data() + row * static_cast<std::size_t>(y), image.ptr(y), row);
  return r;
}

// The helper's side (frame_decoder_server.cpp, library uwme_frame_decoder_server): answers
// requests on `fd` until it closes, writing decoded pixels into `pixels`; videos through
// `open_video` (none if nullptr). Images as cv::imread(file, IMREAD_UNCHANGED) reads them:
// PNG with libpng (read_png), anything else by OpenCV's codecs in a module loaded then.
int serve_frame_decoding(int fd, int pixels = kPixelsFd, VideoOpener open_video = nullptr);
// A helper's main: checks it was started by FrameDecoder, sets its signals and
// descriptors up, serves.
int decoder_helper_main(int argc, char** argv, VideoOpener open_video);

}  // namespace uwme::app
