// Files of a sequence: frame_NNNN.png, objects_NNNN.png, gt.csv, sequence.yaml.
#include <charconv>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <yaml-cpp/yaml.h>

#include "app/png_io.h"
#include "stimuli/generator.h"

namespace uwme::stimuli {
namespace detail {
std::vector<std::pair<std::string, std::string>> param_values(const SequenceParams& p);
}  // namespace detail

namespace {

// The object masks go to a subfolder so that a reader taking every image of the sequence
// folder in name order (uwme-sim run --input DIR) sees only the frames.
constexpr const char* kObjectsFolder = "objects";

std::string indexed(const char* stem, std::size_t k) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%04zu.png", stem, k);
  return buf;
}

std::string full_precision(double v) {  // like %.17g, independent of the C locale
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  return std::string(buf, r.ptr);
}

// A sequence written earlier into the same folder may have had more frames: remove its
// numbered images so a folder reader does not pick up stale frames.
void remove_numbered_images(const std::filesystem::path& dir) {
  static const std::regex pattern(R"((frame|objects)_[0-9]{4,}\.png)");
  std::vector<std::filesystem::path> stale;
  for (const auto& folder : {dir, dir / kObjectsFolder}) {
    if (!std::filesystem::is_directory(folder)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(folder))
      if (entry.is_regular_file() && std::regex_match(entry.path().filename().string(), pattern))
        stale.push_back(entry.path());
  }
  for (const auto& p : stale) std::filesystem::remove(p);
  std::error_code ec;
  if (std::filesystem::is_empty(dir / kObjectsFolder, ec)) std::filesystem::remove(dir / kObjectsFolder, ec);
}

void write_png(const std::filesystem::path& file, const cv::Mat& img) {
  // cv::imwrite(file, img, {cv::IMWRITE_PNG_COMPRESSION, 9})'s bytes.
  bool ok = false;
  try {
    ok = uwme::app::write_png(file.string(), img, 9);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(file.string() + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(file.string() + ": cannot write PNG");
}

std::string yaml_quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

void write_sequence(const Sequence& seq, const SequenceParams& params, const std::filesystem::path& dir) {
  if (seq.frames.size() != seq.frame_to_frame0.size())
    throw std::invalid_argument("write_sequence: " + std::to_string(seq.frames.size()) + " frames but " +
                                std::to_string(seq.frame_to_frame0.size()) + " homographies");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create folder: " + ec.message());
  remove_numbered_images(dir);

  const bool with_objects = params.moving_objects > 0;
  if (with_objects) {
    std::filesystem::create_directories(dir / kObjectsFolder, ec);
    if (ec) throw std::runtime_error((dir / kObjectsFolder).string() + ": cannot create folder: " + ec.message());
  }
  for (std::size_t k = 0; k < seq.frames.size(); ++k) {
    write_png(dir / indexed("frame", k), seq.frames[k]);
    if (with_objects && k < seq.object_masks.size())
      write_png(dir / kObjectsFolder / indexed("objects", k), seq.object_masks[k]);
  }

  {
    const auto file = dir / "gt.csv";
    std::ofstream out(file, std::ios::binary);
    if (!out) throw std::runtime_error(file.string() + ": cannot open for writing");
    out << "frame,h11,h12,h13,h21,h22,h23,h31,h32,h33\n";
    for (std::size_t k = 0; k < seq.frame_to_frame0.size(); ++k) {
      const cv::Matx33d& h = seq.frame_to_frame0[k];
      out << k;
      for (int i = 0; i < 9; ++i) out << ',' << full_precision(h.val[i]);
      out << '\n';
    }
    if (!out) throw std::runtime_error(file.string() + ": write failed");
  }

  {
    const auto file = dir / "sequence.yaml";
    std::ofstream out(file, std::ios::binary);
    if (!out) throw std::runtime_error(file.string() + ": cannot open for writing");
    out << "# Synthetic underwater sequence made by uwme-vp's stimuli generator (docs/stimuli.md).\n"
           "# Regenerate it with the same parameters, e.g.\n"
           "#   uwme-sim stimuli --out DIR --frames " << params.frames << " --seed " << params.seed
        << " --scene " << params.scene << "\n"
           "# (other parameters than frames/seed/scene must be given as listed here).\n"
           "generator: uwme_stimuli\n"
           "generator_version: 1\n";
    for (const auto& [key, value] : detail::param_values(params))
      out << key << ": " << (key == "scene" || key == "trajectory" ? yaml_quoted(value) : value) << '\n';
    if (revisit_frame(params) >= 0)
      out << "revisit_frame: " << revisit_frame(params) << "  # pose equal to frame 0's (output only)\n";
    out << "files:\n"
           "  frames: \"frame_%04d.png\"\n"
        << "  objects: " << (with_objects ? "\"objects/objects_%04d.png\"" : "null") << '\n'
        << "  ground_truth: \"gt.csv\"\n"
           "ground_truth_convention: >-\n"
           "  gt.csv row k holds H_k row-major (h11..h33, h33 = 1): it maps pixel coordinates of\n"
           "  frame k to frame 0; pixels, x right, y down, (0,0) the centre of the top-left pixel.\n";
    if (!out) throw std::runtime_error(file.string() + ": write failed");
  }
}

std::vector<cv::Matx33d> read_gt_csv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  std::string line;
  std::size_t lineno = 0;
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error(file.string() + ":" + std::to_string(lineno) + ": " + why);
  };
  ++lineno;
  if (!std::getline(in, line)) fail("empty file");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != "frame,h11,h12,h13,h21,h22,h23,h31,h32,h33") fail("unexpected header '" + line + "'");
  std::vector<cv::Matx33d> out;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (cells.size() != 10) fail("expected 10 fields, found " + std::to_string(cells.size()));
    std::size_t frame = 0;
    {
      const auto r = std::from_chars(cells[0].data(), cells[0].data() + cells[0].size(), frame);
      if (r.ec != std::errc() || r.ptr != cells[0].data() + cells[0].size()) fail("bad frame index '" + cells[0] + "'");
    }
    if (frame != out.size()) fail("frame " + std::to_string(frame) + " out of order, expected " + std::to_string(out.size()));
    cv::Matx33d h;
    for (int i = 0; i < 9; ++i) {
      const std::string& c = cells[static_cast<std::size_t>(i) + 1];
      const auto r = std::from_chars(c.data(), c.data() + c.size(), h.val[i]);
      if (r.ec != std::errc() || r.ptr != c.data() + c.size()) fail("bad number '" + c + "'");
    }
    out.push_back(h);
  }
  return out;
}

SequenceParams read_sequence_params(const std::filesystem::path& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  if (!root.IsMap()) throw std::runtime_error(file.string() + ": not a YAML map");
  std::string scene = "mixed";
  if (root["scene"]) scene = root["scene"].as<std::string>();
  SequenceParams p;
  try {
    p = scene_defaults(scene);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(file.string() + ": scene: " + e.what());
  }
  for (const std::string& key : param_names()) {
    const YAML::Node n = root[key];
    if (!n) continue;
    if (!n.IsScalar()) throw std::runtime_error(file.string() + ": " + key + ": not a scalar");
    try {
      set_param(p, key, n.Scalar());
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(file.string() + ": " + e.what());
    }
  }
  return p;
}

}  // namespace uwme::stimuli
