// uwme-video-decoder: the process in which uwme-sim reads a video input (and, like
// uwme-frame-decoder, images): FFmpeg through cv::VideoCapture. Started by FrameDecoder;
// not meant to be run by hand.
#include <memory>
#include <string>

#include <opencv2/videoio.hpp>

#include "app/frame_decoder.h"

namespace {

class FfmpegReader : public uwme::app::VideoReader {
 public:
  explicit FfmpegReader(const std::string& path) : capture_(path, cv::CAP_FFMPEG) {}
  bool opened() const { return capture_.isOpened(); }
  bool read(uwme::app::RawImage& frame) override {
    cv::Mat m;
    try {
      if (!capture_.read(m) || m.empty()) return false;
    } catch (const cv::Exception&) {  // the decoder's failure: no frame
      return false;
    }
    frame = uwme::app::raw_image(m);
    return true;
  }
  int frame_count() const override {
    const double n = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    return n > 0 ? static_cast<int>(n) : -1;
  }

 private:
  mutable cv::VideoCapture capture_;
};

// FFmpeg only: OpenCV's other video backends include one that reads a numbered file name
// as an image sequence with cv::imread.
std::unique_ptr<uwme::app::VideoReader> open_with_ffmpeg(const std::string& path) {
  try {
    auto reader = std::make_unique<FfmpegReader>(path);
    if (!reader->opened()) return nullptr;
    return reader;
  } catch (const cv::Exception&) {  // cannot
    return nullptr;
  }
}

}  // namespace

int main(int argc, char** argv) { return uwme::app::decoder_helper_main(argc, argv, &open_with_ffmpeg); }
