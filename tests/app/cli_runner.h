#pragma once
// Runs the real uwme-sim executable and captures what a user sees.
#include <string>

namespace uwme::test {

struct CliResult {
  int status = -1;     // exit status
  std::string out;     // stdout
  std::string err;     // stderr
};

// `args` is appended to the executable's path and run by /bin/sh.
CliResult run_uwme_sim(const std::string& args);

}  // namespace uwme::test
