#include "app/plot_script.h"

#include <cstdio>
#include <string>

#include <fmt/format.h>

namespace uwme::app {

void run_plot_script(const char* script, const std::filesystem::path& argument, const char* command) {
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = fmt::format("'{}' '{}' '{}' 2>&1", python, script, argument.string());
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return;
  char buf[512];
  std::string said;
  while (std::fgets(buf, sizeof buf, p)) said += buf;
  const int rc = ::pclose(p);
  if (rc != 0 || !said.empty())
    std::fprintf(stderr, "uwme-sim %s: plots: %s", command, said.empty() ? "failed\n" : said.c_str());
}

}  // namespace uwme::app
