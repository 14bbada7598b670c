// A uwme-frame-decoder that misbehaves as the environment variable
// UWME_FAKE_DECODER says, on the first request it gets: `abort` (prints a line on stderr
// first, as an assertion does), `segv`, `exit7`, `hang`, `garbage` (an answer out of
// protocol), `close` (closes its socket and exits 0); `serve` (or unset) is the real
// decoder loop. For test_frame_decoder.
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "app/frame_decoder.h"

int main() {
  const char* env = std::getenv("UWME_FAKE_DECODER");
  const std::string mode = env ? env : "serve";
  if (mode == "serve") return uwme::app::serve_frame_decoding(STDIN_FILENO);
  char request[64];
  if (::read(STDIN_FILENO, request, sizeof request) <= 0) return 0;
  if (mode == "abort") {
    std::fprintf(stderr, "fake_frame_decoder: reader.cxx:385: Assertion `is.good()' failed.\n");
    std::abort();
  }
  if (mode == "segv") ::raise(SIGSEGV);
  if (mode == "exit7") ::_exit(7);  // _exit: no leak check at exit to change the status
  if (mode == "hang") {
    for (;;) ::pause();
  }
  if (mode == "garbage") {
    const char junk[48] = "this is no answer of the frame decoder protocol";
    if (::write(STDOUT_FILENO, junk, sizeof junk) < 0) return 1;
    ::pause();
  }
  if (mode == "close") {
    ::close(STDIN_FILENO);
    ::close(STDOUT_FILENO);
    ::_exit(0);
  }
  return 9;
}
