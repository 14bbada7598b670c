#include "app/frame_decoder.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "app/png_io.h"

extern char** environ;

namespace uwme::app {

namespace fs = std::filesystem;

namespace {

// The transport (sockets, signals, waiting for a process) runs its loops and branches as
// the scheduler has it: a signal interrupts a receive, a helper takes a moment longer to
// exit. libFuzzer must not take that for the input's doing (fuzz_image_loader would not
// give the same statistics twice), so these functions carry no coverage instrumentation.
#if defined(__clang__) && __clang_major__ >= 13
#define UWME_TRANSPORT __attribute__((no_sanitize("coverage"), noinline))
#else
#define UWME_TRANSPORT
#endif

// The wire protocol between FrameDecoder and serve_frame_decoding: a fixed header, then
// `length` bytes (the path of a request, the pixels of a reply, row after row).
constexpr std::uint32_t kMagic = 0x75774644;  // "uwFD"
enum Op : std::uint32_t { kReadImage = 1, kOpenVideo = 2, kNextVideoFrame = 3 };
enum Status : std::int32_t { kImage = 0, kVideoOpened = 1, kNoImage = 2 };

struct RequestHeader {
  std::uint32_t magic = kMagic;
  std::uint32_t op = 0;
  std::uint64_t length = 0;
};

struct ReplyHeader {
  std::uint32_t magic = kMagic;
  std::int32_t status = kNoImage;
  std::int32_t rows = 0, cols = 0, type = 0;
  std::int32_t frame_count = -1;  // of an opened video
  std::uint64_t length = 0;
};

// The largest image a reply may carry: OpenCV's own limit on decoded pixels (2^30, its
// OPENCV_IO_MAX_IMAGE_PIXELS default) times the widest pixel (4 channels of 64 bits).
constexpr std::uint64_t kMaxImageBytes = (std::uint64_t{1} << 30) * 32;

// Sends all of `size` bytes; false if the peer is gone. MSG_NOSIGNAL: a closed peer is an
// error here, not a SIGPIPE that ends the process.
UWME_TRANSPORT bool send_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::send(fd, p, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

enum class Received { kAll, kClosed, kTimedOut, kFailed };

// Receives exactly `size` bytes: one call while nothing interrupts it (MSG_WAITALL), the
// socket's receive timeout bounding the wait.
UWME_TRANSPORT Received recv_all(int fd, void* data, std::size_t size) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::recv(fd, p, size, MSG_WAITALL);
    if (n == 0 || (n < 0 && errno == ECONNRESET)) return Received::kClosed;  // the peer is gone
    if (n < 0) {
      if (errno == EINTR) continue;  // a signal for uwme-sim's handler (SIGINT): go on
      return errno == EAGAIN || errno == EWOULDBLOCK ? Received::kTimedOut : Received::kFailed;
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return Received::kAll;
}

// A decoder's stderr as one line: newlines folded, trailing blanks cut, at most about
// 500 characters (a decoder may print a page). Of a longer text the start and the end are
// kept: a library warns first and states why it gives up (an assertion) last.
std::string one_line(std::string text) {
  constexpr std::size_t kHead = 150, kTail = 350;
  if (text.size() > kHead + kTail + 5) text = text.substr(0, kHead) + " ... " + text.substr(text.size() - kTail);
  for (char& c : text)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

// What a decoder said last before it died: its last line (an assertion), or a
// sanitizer's SUMMARY line when it printed a report; the rest is what led there.
std::string last_line(const std::string& text) {
  const std::size_t summary = text.rfind("SUMMARY: ");
  const std::size_t end = text.find_last_not_of(" \t\r\n");
  if (end == std::string::npos) return "";
  std::size_t start = summary;
  if (start == std::string::npos) {
    const std::size_t newline = text.rfind('\n', end);
    start = newline == std::string::npos ? 0 : newline + 1;
  }
  const std::size_t stop = std::min(text.find('\n', start), end + 1);
  return one_line(text.substr(start, stop - start));
}

std::string describe_exit(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* abbrev = ::sigabbrev_np(sig);
    return fmt::format("the decoder died of {}{} ({})", abbrev ? "SIG" : "signal ", abbrev ? abbrev : std::to_string(sig),
                       ::strsignal(sig));
  }
  if (WIFEXITED(status)) return fmt::format("the decoder exited with status {}", WEXITSTATUS(status));
  return "the decoder ended";
}

}  // namespace

struct FrameDecoder::Reply {
  ReplyHeader header;
  cv::Mat image;
  std::string diagnostics;
};

FrameDecoder::FrameDecoder(fs::path helper, std::chrono::milliseconds timeout)
    : helper_(std::move(helper)), timeout_(timeout) {}

FrameDecoder::~FrameDecoder() { stop(); }

FrameDecoder& FrameDecoder::shared() {
  static FrameDecoder decoder;
  return decoder;
}

FrameDecoder& FrameDecoder::shared_video() {
  static FrameDecoder decoder(default_video_helper());
  return decoder;
}

namespace {

// `name` beside the running executable, else where this build put it.
fs::path helper_named(const char* name, const char* built) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = self.parent_path() / name;
    if (::access(beside.c_str(), X_OK) == 0) return beside;
  }
  return built;
}

}  // namespace

fs::path FrameDecoder::default_helper() { return helper_named("uwme-frame-decoder", UWME_FRAME_DECODER_BUILT); }

fs::path FrameDecoder::default_video_helper() {
  return helper_named("uwme-video-decoder", UWME_VIDEO_DECODER_BUILT);
}

UWME_TRANSPORT void FrameDecoder::start() {
  if (pid_ >= 0) return;
  int pair[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, pair) != 0)
    throw DecoderError(fmt::format("cannot start the frame decoder: socketpair: {}", std::strerror(errno)));
  // The helper's stderr is a memory file we read back after each request: what a
  // decoder printed before it crashed survives the crash.
  // The decoded pixels come through another: one copy in, one copy out (through the
  // socket, a frame took two to three times as long as decoding it).
  const int err = ::memfd_create("uwme-frame-decoder-stderr", MFD_CLOEXEC);
  const int pixels = ::memfd_create("uwme-frame-decoder-pixels", MFD_CLOEXEC);
  if (err < 0 || pixels < 0 || ::fcntl(err, F_SETFL, O_APPEND) != 0) {
    const int e = errno;
    for (const int fd : {pair[0], pair[1], err, pixels})
      if (fd >= 0) ::close(fd);
    throw DecoderError(fmt::format("cannot start the frame decoder: memfd_create: {}", std::strerror(e)));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, pair[1], STDIN_FILENO);   // requests in, replies out:
  posix_spawn_file_actions_adddup2(&fa, pair[1], STDOUT_FILENO);  // one bidirectional socket
  posix_spawn_file_actions_adddup2(&fa, err, STDERR_FILENO);
  posix_spawn_file_actions_adddup2(&fa, pixels, kPixelsFd);
  posix_spawn_file_actions_addclosefrom_np(&fa, kPixelsFd + 1);
  const std::string helper = helper_.string();
  char parent[24];  // snprintf, not std::to_string: how many digits a pid has is no input's doing
  std::snprintf(parent, sizeof parent, "%ld", static_cast<long>(::getpid()));
  std::vector<char*> argv = {const_cast<char*>(helper.c_str()), const_cast<char*>("--parent"), parent, nullptr};
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, helper.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(pair[1]);
  if (rc != 0) {
    ::close(pair[0]);
    ::close(err);
    ::close(pixels);
    throw DecoderError(fmt::format("cannot start the frame decoder {}: {}", helper, std::strerror(rc)));
  }
  const long ms = static_cast<long>(timeout_.count());
  const timeval tv{ms / 1000, (ms % 1000) * 1000};
  ::setsockopt(pair[0], SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::setsockopt(pair[0], SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  pid_ = pid;
  socket_ = pair[0];
  stderr_ = err;
  pixels_ = pixels;
}

UWME_TRANSPORT int FrameDecoder::end_helper(bool let_it_exit) {
  ::close(socket_);  // a helper that is well reads the end of its requests and exits
  socket_ = -1;
  // Wait for that a moment, by its pidfd (one poll, no sleeping loop); else end it.
  bool exited = false;
  if (let_it_exit) {
    const int pidfd = static_cast<int>(::syscall(SYS_pidfd_open, pid_, 0));
    if (pidfd >= 0) {
      pollfd p{pidfd, POLLIN, 0};
      exited = ::poll(&p, 1, 2000) == 1;
      ::close(pidfd);
    }
  }
  if (!exited) ::kill(pid_, SIGKILL);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  return status;
}

void FrameDecoder::stop() {
  if (pid_ < 0) return;
  end_helper(!prefetched_);  // a frame asked for ahead and not wanted is not waited for
  prefetched_.reset();
  close_files();
}

void FrameDecoder::close_files() {
  for (int* fd : {&stderr_, &pixels_}) {
    if (*fd >= 0) ::close(*fd);
    *fd = -1;
  }
}

std::string FrameDecoder::take_stderr() {
  struct stat st {};
  if (stderr_ < 0 || ::fstat(stderr_, &st) != 0 || st.st_size <= 0) return {};
  // The last 64 KiB: what a decoder says last matters most.
  const off_t from = std::max<off_t>(0, st.st_size - 64 * 1024);
  std::string text(static_cast<std::size_t>(st.st_size - from), '\0');
  const ssize_t n = ::pread(stderr_, text.data(), text.size(), from);
  text.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  if (::ftruncate(stderr_, 0) != 0) {
    // a full memory file only costs memory; the next text is appended to it
  }
  return text;
}

void FrameDecoder::fail(const std::string& why) {
  // Dead (it closed its end: `why` is empty, how it ended says the rest), stuck or out of
  // protocol (killed).
  std::string how = why;
  if (pid_ >= 0) {
    const int status = end_helper(why.empty());
    if (why.empty()) how = describe_exit(status);
  }
  const std::string text = last_line(take_stderr());
  close_files();
  throw DecoderError(text.empty() ? how : how + ": " + text);
}

void FrameDecoder::receive(void* data, std::size_t size) {
  switch (recv_all(socket_, data, size)) {
    case Received::kAll: return;
    case Received::kClosed: fail("");
    case Received::kTimedOut:
      fail(fmt::format("the decoder gave no answer in {} s (stopped)", timeout_.count() / 1000.0));
    case Received::kFailed: fail(fmt::format("reading the decoder's answer: {}", std::strerror(errno)));
  }
}

void FrameDecoder::send_request(std::uint32_t op, const std::string& argument) {
  start();
  take_stderr();  // what an earlier request left: not this one's
  RequestHeader rq;
  rq.op = op;
  rq.length = argument.size();
  // One send: the helper wakes once per request.
  std::string message(reinterpret_cast<const char*>(&rq), sizeof rq);
  message += argument;
  if (!send_all(socket_, message.data(), message.size())) fail("");
}

FrameDecoder::Reply FrameDecoder::request(std::uint32_t op, const std::string& argument) {
  drop_prefetched();
  send_request(op, argument);
  return receive_reply();
}

FrameDecoder::Reply FrameDecoder::receive_reply() {
  Reply reply;
  receive(&reply.header, sizeof reply.header);
  const ReplyHeader& h = reply.header;
  const bool image = h.status == kImage && h.length > 0;
  if (h.magic != kMagic || (h.status != kImage && h.status != kVideoOpened && h.status != kNoImage) ||
      h.length > kMaxImageBytes || (!image && h.length != 0) ||
      (image && (h.rows <= 0 || h.cols <= 0 ||
                 static_cast<std::uint64_t>(h.rows) * static_cast<std::uint64_t>(h.cols) *
                         CV_ELEM_SIZE(h.type) != h.length)))
    fail("the decoder's answer is out of protocol");
  if (image) {
    reply.image.create(h.rows, h.cols, h.type);
    struct stat st {};
    if (::fstat(pixels_, &st) != 0 || static_cast<std::uint64_t>(st.st_size) < h.length ||
        ::pread(pixels_, reply.image.data, h.length, 0) != static_cast<ssize_t>(h.length))
      fail("the decoder's answer is out of protocol (its pixels are missing)");
  }
  reply.diagnostics = one_line(take_stderr());
  return reply;
}

Decoded FrameDecoder::read_image(const fs::path& file) {
  Reply r;
  if (prefetched_ && *prefetched_ == file.string()) {
    prefetched_.reset();  // asked for already: its answer is on the way, or there
    r = receive_reply();
  } else {
    r = request(kReadImage, file.string());
  }
  return {std::move(r.image), std::move(r.diagnostics)};
}

void FrameDecoder::prefetch_image(const fs::path& file) {
  drop_prefetched();
  try {
    send_request(kReadImage, file.string());
    prefetched_ = file.string();
  } catch (const DecoderError&) {
    // the helper is gone: read_image of this file starts a new one and says what it finds
  }
}

void FrameDecoder::drop_prefetched() {
  if (!prefetched_) return;
  // Another request comes first: collect that answer and forget it (if the helper died on
  // it, the next request starts a new one).
  prefetched_.reset();
  try {
    receive_reply();
  } catch (const DecoderError&) {
  }
}

bool FrameDecoder::open_video(const fs::path& file, int* frame_count) {
  const Reply r = request(kOpenVideo, file.string());
  if (frame_count) *frame_count = r.header.frame_count;
  return r.header.status == kVideoOpened;
}

std::optional<Decoded> FrameDecoder::next_video_frame() {
  Reply r = request(kNextVideoFrame, "");
  if (r.image.empty()) return std::nullopt;
  return Decoded{std::move(r.image), std::move(r.diagnostics)};
}

// ---------------------------------------------------------------------------------------
// The helper's side.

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
bool reply(int fd, int pixels, Status status, const cv::Mat& image = cv::Mat(), int frame_count = -1) {
  std::fflush(stderr);  // the decoder's complaints reach the memory file before the answer
  const cv::Mat m = image.empty() || image.isContinuous() ? image : image.clone();
  ReplyHeader h;
  h.status = status;
  if (!m.empty()) {
    h.rows = m.rows;
    h.cols = m.cols;
    h.type = m.type();
    h.length = m.total() * m.elemSize();
  }
  h.frame_count = frame_count;
  if (h.length > 0) {
    struct stat st {};
    if (::fstat(pixels, &st) != 0) return false;
    if (static_cast<std::uint64_t>(st.st_size) < h.length && ::ftruncate(pixels, static_cast<off_t>(h.length)) != 0)
      return false;
    if (!write_all_at_start(pixels, m.data, h.length)) return false;
  }
  return send_all(fd, &h, sizeof h);
}

using OpenCvImread = void (*)(const char* file, cv::Mat* image);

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
cv::Mat decode_image(const std::string& file) {
  if (has_png_signature(file)) {
    PngDecoded png = read_png(file);
    if (!png.ask_opencv) {
      std::fputs(png.messages.c_str(), stderr);
      return std::move(png.image);
    }
  }
  cv::Mat image;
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
    cv::Mat image;
    switch (rq.op) {
      case kReadImage:
        image = decode_image(argument);
        sent = reply(fd, pixels, image.empty() ? kNoImage : kImage, image);
        break;
      case kOpenVideo:
        try {
          video = open_video ? open_video(argument) : nullptr;
        } catch (const cv::Exception&) {
          video.reset();
        }
        sent = reply(fd, pixels, video ? kVideoOpened : kNoImage, cv::Mat(), video ? video->frame_count() : -1);
        break;
      case kNextVideoFrame:
        try {
          if (!video || !video->read(image)) image.release();
        } catch (const cv::Exception&) {
          image.release();
        }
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
