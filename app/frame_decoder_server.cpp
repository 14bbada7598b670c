// The helpers' side of the frame decoding (app/frame_decoder.h): the request loop and the
// decoders. Nothing here calls into OpenCV's libraries: uwme-frame-decoder links this,
// libpng and none of OpenCV (its core library alone is 17 shared libraries more to load at
// every start); OpenCV's image codecs come in a module loaded on first use.
#include <dlfcn.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "app/frame_decoder.h"
#include "app/frame_decoder_protocol.h"
#include "app/png_io.h"

namespace uwme::app {

namespace fs = std::filesystem;
using namespace decoding;

namespace {

// Writes all of `size` bytes at offset 0 of `fd`.
UWME_TRANSPORT bool write_all_at_start(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  off_t at = 0;
  while (size > 0) {
    const ssize_t n = ::pwrite(fd, p, size, at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    at += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// The answer: the pixels into the pixel file first, then the header on the socket.
bool reply(int fd, int pixels, Status status, const RawImage& image = RawImage(), int frame_count = -1) {
  std::fflush(stderr);  // the decoder's complaints reach the memory file before the answer
  ReplyHeader h;
  h.status = status;
  if (!image.empty()) {
    h.rows = image.rows;
    h.cols = image.cols;
    h.type = image.type;
    h.length = image.pixels.size();
  }
  h.frame_count = frame_count;
  if (h.length > 0) {
    struct stat st {};
    if (::fstat(pixels, &st) != 0) return false;
    if (static_cast<std::uint64_t>(st.st_size) < h.length && ::ftruncate(pixels, static_cast<off_t>(h.length)) != 0)
      return false;
    if (!write_all_at_start(pixels, image.pixels.data(), h.length)) return false;
  }
  return send_all(fd, &h, sizeof h);
}

using OpenCvImread = void (*)(const char* file, RawImage* image);

// OpenCV's image codecs, loaded the first time a frame needs them (app/opencv_imread_module.cpp):
// a run of PNG frames never pays for linking them. Beside the running helper, else where
// this build put the module.
OpenCvImread opencv_imread() {
  static OpenCvImread imread = [] {
    const fs::path module = helper_named("libuwme_opencv_imread.so", UWME_OPENCV_IMREAD_BUILT);
    void* handle = ::dlopen(module.c_str(), RTLD_NOW | RTLD_LOCAL);
    void* symbol = handle ? ::dlsym(handle, "uwme_opencv_imread") : nullptr;
    if (!symbol) {
      // The helper's exit status and this line become the frame's error in uwme-sim.
      std::fprintf(stderr, "uwme-frame-decoder: cannot load OpenCV's image codecs: %s\n", ::dlerror());
      std::fflush(stderr);
      std::_Exit(4);
    }
    return reinterpret_cast<OpenCvImread>(symbol);
  }();
  return imread;
}

// cv::imread(file, IMREAD_UNCHANGED): a PNG by libpng here (read_png gives the same image
// and says the same on stderr), anything else, and a PNG it cannot promise that for, by
// OpenCV.
RawImage decode_image(const std::string& file) {
  if (has_png_signature(file)) {
    PngDecoded png = read_png(file);
    if (!png.ask_opencv) {
      std::fputs(png.messages.c_str(), stderr);
      return std::move(png.image);
    }
  }
  RawImage image;
  opencv_imread()(file.c_str(), &image);
  return image;
}

}  // namespace

int serve_frame_decoding(int fd, int pixels, VideoOpener open_video) {
  std::unique_ptr<VideoReader> video;
  for (;;) {
    RequestHeader rq;
    if (recv_all(fd, &rq, sizeof rq) != Received::kAll) return 0;  // uwme-sim closed: done
    if (rq.magic != kMagic || rq.length > 64 * 1024) return 3;
    std::string argument(rq.length, '\0');
    if (rq.length > 0 && recv_all(fd, argument.data(), argument.size()) != Received::kAll) return 0;
    bool sent = false;
    RawImage image;
    switch (rq.op) {
      case kReadImage:
        image = decode_image(argument);
        sent = reply(fd, pixels, image.empty() ? kNoImage : kImage, image);
        break;
      case kOpenVideo:
        video = open_video ? open_video(argument) : nullptr;
        sent = reply(fd, pixels, video ? kVideoOpened : kNoImage, RawImage(), video ? video->frame_count() : -1);
        break;
      case kNextVideoFrame:
        if (!video || !video->read(image)) image = RawImage();
        sent = reply(fd, pixels, image.empty() ? kNoImage : kImage, image);
        break;
      default:
        return 3;
    }
    if (!sent) return 0;
  }
}

int decoder_helper_main(int argc, char** argv, VideoOpener open_video) {
  if (argc != 3 || std::strcmp(argv[1], "--parent") != 0) {
    std::fprintf(stderr, "%s: started by uwme-sim, not by hand\n", argc > 0 ? argv[0] : "uwme-frame-decoder");
    return 2;
  }
  // Ends with uwme-sim, also when uwme-sim is killed while a decoder hangs here.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != static_cast<pid_t>(std::atol(argv[2]))) return 0;  // it ended already
  // Ctrl-C and SIGTERM are for uwme-sim, which finishes its outputs and then closes our
  // socket; a frame half decoded here must not turn that into a decoder error.
  ::signal(SIGINT, SIG_IGN);
  ::signal(SIGTERM, SIG_IGN);
  // The socket moves off stdin and stdout: a library that prints on stdout writes to our
  // stderr, not into an answer.
  const int socket = ::dup(STDIN_FILENO);
  const int null = ::open("/dev/null", O_RDONLY);
  if (socket < 0 || null < 0 || ::dup2(null, STDIN_FILENO) < 0 || ::dup2(STDERR_FILENO, STDOUT_FILENO) < 0) return 3;
  ::close(null);
  return serve_frame_decoding(socket, kPixelsFd, open_video);
}

}  // namespace uwme::app
