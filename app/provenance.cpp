#include "app/provenance.h"

#include <openssl/evp.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/input.h"
#include "app/quality.h"

namespace uwme::app {

namespace fs = std::filesystem;

namespace {

// A running SHA-256 (OpenSSL's EVP digest API).
class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new(), &EVP_MD_CTX_free) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1)
      throw std::runtime_error("SHA-256: OpenSSL cannot set up the digest");
  }
  void update(const void* data, std::size_t size) {
    if (EVP_DigestUpdate(ctx_.get(), data, size) != 1)
      throw std::runtime_error("SHA-256: OpenSSL digest update failed");
  }
  void update(std::string_view s) { update(s.data(), s.size()); }
  std::string hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int n = 0;
    if (EVP_DigestFinal_ex(ctx_.get(), md, &n) != 1) throw std::runtime_error("SHA-256: OpenSSL digest final failed");
    std::string out;
    for (unsigned int i = 0; i < n; ++i) out += fmt::format("{:02x}", md[i]);
    return out;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx_;
};

// One file into the hash as name, NUL, size, NUL, contents; returns its size. Read in
// chunks: a video may be gigabytes.
std::uint64_t hash_file(Sha256& h, const fs::path& file) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) throw InputError(fmt::format("{}: cannot read ({})", file.string(), ec.message()));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read ({})", file.string(), std::strerror(errno)));
  h.update(file.filename().string());
  h.update(std::string_view("\0", 1));
  h.update(std::to_string(size));
  h.update(std::string_view("\0", 1));
  std::vector<char> buffer(1 << 20);
  std::uint64_t read = 0;
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize got = in.gcount();
    if (got <= 0) break;
    h.update(buffer.data(), static_cast<std::size_t>(got));
    read += static_cast<std::uint64_t>(got);
  }
  if (in.bad() || read != size)
    throw InputError(fmt::format("{}: cannot read (got {} of {} bytes)", file.string(), read, size));
  return read;
}

}  // namespace

std::string sha256_hex(std::string_view data) {
  Sha256 h;
  h.update(data);
  return h.hex();
}

std::string config_sha256(const Config& cfg) { return sha256_hex(cfg.to_yaml()); }

InputIdentity identify_input(const fs::path& input) {
  std::error_code ec;
  if (!fs::exists(input, ec)) throw InputError(fmt::format("{}: no such file or folder", input.string()));
  InputIdentity id;
  id.path = fs::canonical(input, ec);
  if (ec) throw InputError(fmt::format("{}: {}", input.string(), ec.message()));
  std::vector<fs::path> frames;
  if (fs::is_directory(id.path, ec)) {
    id.kind = "folder";
    frames = list_image_files(id.path);
    if (frames.empty()) throw InputError(fmt::format("{}: folder holds no image files", input.string()));
    check_frame_numbering(input, frames);  // a folder without one frame order is refused before any point runs
  } else {
    // A file is read as one image when a folder listing would take it for a frame (by its
    // extension, as FrameSource does), else as a video.
    const std::vector<fs::path> beside = list_image_files(id.path.parent_path());
    const bool image = std::any_of(beside.begin(), beside.end(),
                                   [&](const fs::path& f) { return f.filename() == id.path.filename(); });
    id.kind = image ? "image" : "video";
    frames.push_back(id.path);
  }
  Sha256 h;
  for (const fs::path& f : frames) {
    id.files.push_back(f.filename().string());
    id.bytes += hash_file(h, f);
  }
  // Only a folder's gt.csv is read (the quality measurement, docs/quality.md).
  if (id.kind == "folder" && fs::is_regular_file(QualityMeter::ground_truth_file(id.path), ec)) {
    id.ground_truth = true;
    hash_file(h, QualityMeter::ground_truth_file(id.path));
  }
  id.sha256 = h.hex();
  return id;
}

nlohmann::json to_json(const InputIdentity& id) {
  return {{"path", id.path.string()},      {"kind", id.kind},   {"files", id.files},
          {"count", id.files.size()},      {"bytes", id.bytes}, {"ground_truth", id.ground_truth},
          {"sha256", id.sha256}};
}

}  // namespace uwme::app
