// Fuzz target: the configuration, as a YAML file (--config) or as --set assignments.
// First byte even: the rest is a YAML file; odd: one assignment per line. Then
// validate(), as uwme-sim does before a run. Only ConfigError may come out.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "app/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  uwme::app::Config cfg;
  try {
    if (data[0] % 2 == 0) {
      cfg.load_yaml_text(text, "fuzz.yaml");
    } else {
      std::istringstream lines(text);
      for (std::string line; std::getline(lines, line);) cfg.set_assignment(line);
    }
    cfg.validate();
    (void)cfg.to_json();
  } catch (const uwme::app::ConfigError&) {
    // bad input, reported as such
  }
  return 0;
}
