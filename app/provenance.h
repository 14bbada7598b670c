#pragma once
// What a run ran on, so that a result can be told apart from one of other inputs or
// settings: the identity of the input sequence (its files, sizes and a SHA-256 of their
// names and contents) and a SHA-256 of the resolved configuration. `uwme-sim sweep`
// records both in each point's point.yaml (docs/sweep.md); nothing here depends on the
// sweep.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "app/config.h"

namespace uwme::app {

struct InputIdentity {
  std::filesystem::path path;      // canonical (absolute, symbolic links resolved)
  std::string kind;                // "folder", "image" (a single image) or "video"
  std::vector<std::string> files;  // the frame files' names in reading order (list_image_files)
  std::uint64_t bytes = 0;         // the frame files' total size
  bool ground_truth = false;       // a folder's gt.csv, which quality results are measured against
  // SHA-256 (hex) over, for each frame file in reading order and then gt.csv if there is
  // one: its name, a NUL, its size in decimal, a NUL, its contents.
  std::string sha256;
};

// Reads every frame file (and gt.csv) once, in chunks. Throws InputError naming the path
// for a missing path, a folder without image files or a file that cannot be read.
InputIdentity identify_input(const std::filesystem::path& input);

// {"path", "kind", "files", "count", "bytes", "ground_truth", "sha256"}.
nlohmann::json to_json(const InputIdentity& identity);

// Lower-case hex SHA-256 (OpenSSL's EVP API).
std::string sha256_hex(std::string_view data);

// SHA-256 of cfg.to_yaml(): equal for equal resolved configurations.
std::string config_sha256(const Config& cfg);

}  // namespace uwme::app
