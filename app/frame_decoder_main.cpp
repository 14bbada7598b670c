// uwme-frame-decoder: the process in which uwme-sim's frame input is decoded
// (app/frame_decoder.h). Started by FrameDecoder with a socket as its stdin and stdout
// and a memory file as its stderr; not meant to be run by hand.
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "app/frame_decoder.h"

int main(int argc, char** argv) {
  if (argc != 3 || std::strcmp(argv[1], "--parent") != 0) {
    std::fprintf(stderr, "uwme-frame-decoder: started by uwme-sim, not by hand\n");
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
  return uwme::app::serve_frame_decoding(socket);
}
