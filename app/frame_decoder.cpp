#include "app/frame_decoder.h"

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

#include "app/frame_decoder_protocol.h"

extern char** environ;

namespace uwme::app {

namespace fs = std::filesystem;
using namespace decoding;

namespace {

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

}  // namespace uwme::app
