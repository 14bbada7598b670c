#pragma once
// What the two sides of the frame decoding (frame_decoder.cpp in uwme-sim,
// frame_decoder_server.cpp in the helpers) share: the wire protocol and the transport.
// Internal to app/.
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <system_error>

namespace uwme::app::decoding {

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
inline UWME_TRANSPORT bool send_all(int fd, const void* data, std::size_t size) {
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
inline UWME_TRANSPORT Received recv_all(int fd, void* data, std::size_t size) {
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

// `name` beside the running executable, else where this build put it.
inline std::filesystem::path helper_named(const char* name, const char* built) {
  std::error_code ec;
  namespace fs = std::filesystem;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = self.parent_path() / name;
    if (::access(beside.c_str(), X_OK) == 0) return beside;
  }
  return built;
}

}  // namespace uwme::app::decoding
