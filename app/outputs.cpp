#include "app/outputs.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "app/png_io.h"

namespace uwme::app {

namespace fs = std::filesystem;

namespace {

std::FILE* open_csv(const fs::path& path, const char* header) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(fmt::format("{}: cannot create ({})", path.string(), std::strerror(errno)));
  std::fputs(header, f);
  std::fputc('\n', f);
  return f;
}

// Numbers in the C locale whatever the user's locale is: fmt never localises.
std::string num(double v) {
  if (std::isnan(v)) return "nan";
  return fmt::format("{:.12g}", v);
}

std::string matrix(const host::Homography& h) {
  std::string s;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) s += "," + num(h(r, c));
  return s;
}

}  // namespace

std::string csv_cell(const std::string& v) {
  if (v.find_first_of(",\"\r\n") == std::string::npos) return v;
  std::string q = "\"";
  for (const char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

const std::vector<std::string>& run_output_names() {
  static const std::vector<std::string> names = {"frames.csv",   "pairs.csv",    "quality.csv",
                                                 "report.json",  "mosaic.png",   "schedule.csv",
                                                 "schedule.png", "realtime.png", "report.json.tmp", "mosaic.tmp.png"};
  return names;
}

bool is_viz_output(const fs::path& relative) {
  // viz/match_NNNN.png and viz/timeline_NNNN.png (RunSession::write_viz).
  if (relative.parent_path() != "viz" || relative.extension() != ".png") return false;
  const std::string stem = relative.stem().string();
  for (const std::string prefix : {"match_", "timeline_"})
    if (stem.size() > prefix.size() && stem.compare(0, prefix.size(), prefix) == 0 &&
        stem.find_first_not_of("0123456789", prefix.size()) == std::string::npos)
      return true;
  return false;
}

namespace {

// `p` relative to `dir` when it lies inside it ("waves.vcd"), else "".
fs::path inside(const fs::path& dir, const fs::path& p) {
  std::error_code ec;
  const fs::path rel = fs::weakly_canonical(p, ec).lexically_relative(fs::weakly_canonical(dir, ec));
  if (ec || rel.empty() || *rel.begin() == "..") return {};
  return rel;
}

// What the report.json in `dir` says its run wrote inside `dir`; empty when there is
// none or it cannot be read (then the fixed names are all there is to go by).
std::vector<fs::path> earlier_outputs(const fs::path& dir) {
  std::vector<fs::path> listed;
  std::ifstream in(dir / "report.json");
  if (!in) return listed;
  try {
    const nlohmann::json r = nlohmann::json::parse(in);
    if (!r.contains("outputs") || !r["outputs"].is_array()) return listed;
    for (const auto& o : r["outputs"])
      if (o.is_string()) {
        const fs::path rel = fs::path(o.get<std::string>()).lexically_normal();
        // Only names inside the folder: a report cannot make a run delete anything else.
        if (!rel.empty() && rel.is_relative() && *rel.begin() != "..") listed.push_back(rel);
      }
  } catch (const std::exception&) {
  }
  return listed;
}

}  // namespace

RunOutputs::RunOutputs(const fs::path& dir) : dir_(dir) {}

void RunOutputs::open(const std::vector<fs::path>& keep) {
  if (is_open()) return;
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_))
    throw std::runtime_error(fmt::format("{}: cannot create the output folder ({})", dir_.string(),
                                         ec ? ec.message() : "not a folder"));
  // An earlier run's outputs go, so that nothing in the folder belongs to another run.
  std::vector<fs::path> stale = earlier_outputs(dir_);
  for (const std::string& n : run_output_names()) stale.emplace_back(n);
  if (fs::is_directory(dir_ / "viz", ec))
    for (const auto& e : fs::directory_iterator(dir_ / "viz", ec))
      if (is_viz_output(fs::path("viz") / e.path().filename())) stale.push_back(fs::path("viz") / e.path().filename());
  std::vector<fs::path> kept;
  for (const fs::path& k : keep) kept.push_back(inside(dir_, k));
  for (const fs::path& rel : stale) {
    if (std::find(kept.begin(), kept.end(), rel) != kept.end()) continue;
    const fs::path p = dir_ / rel;
    const fs::file_status st = fs::symlink_status(p, ec);
    if (!fs::is_regular_file(st) && !fs::is_symlink(st)) continue;  // absent, or a folder of the user's
    if (!fs::remove(p, ec) && ec)
      throw std::runtime_error(fmt::format("{}: cannot remove the earlier run's output ({})", p.string(), ec.message()));
  }
  if (fs::is_directory(dir_ / "viz", ec) && fs::is_empty(dir_ / "viz", ec)) fs::remove(dir_ / "viz", ec);
  frames_ = open_csv(dir_ / "frames.csv",
                     "frame,ref_frame,ref_source,corners,pairs,kept,h11,h12,h13,h21,h22,h23,h31,h32,h33,"
                     "m11,m12,m13,m21,m22,m23,m31,m32,m33,corner_cycles,match_cycles,pci_us,frame_us,budget_met,status,"
                     "source,latency_us,slack_us,pci_bytes_down,pci_bytes_up,texture_cycles,host_cpu_us,host_wall_us,"
                     "anchor_frame,anchor_shift_px");
  pairs_ = open_csv(dir_ / "pairs.csv", "frame,ref_frame,ref_source,point,cx,cy,rx,ry,score,score_fixed,texture_sim,kept");
}

std::vector<std::string> RunOutputs::written(const std::vector<fs::path>& extra) const {
  std::vector<std::string> out;
  std::error_code ec;
  for (const std::string& n : run_output_names())
    if (n.find(".tmp") == std::string::npos && fs::is_regular_file(dir_ / n, ec)) out.push_back(n);
  std::vector<std::string> viz;
  if (fs::is_directory(dir_ / "viz", ec))
    for (const auto& e : fs::directory_iterator(dir_ / "viz", ec))
      if (is_viz_output(fs::path("viz") / e.path().filename())) viz.push_back("viz/" + e.path().filename().string());
  std::sort(viz.begin(), viz.end());
  out.insert(out.end(), viz.begin(), viz.end());
  for (const fs::path& p : extra) {
    if (!fs::exists(p, ec)) continue;
    const fs::path rel = inside(dir_, p);
    out.push_back(rel.empty() ? fs::absolute(p, ec).lexically_normal().string() : rel.string());
  }
  return out;
}

RunOutputs::~RunOutputs() {
  if (frames_) std::fclose(frames_);
  if (pairs_) std::fclose(pairs_);
}

void RunOutputs::write_frame(const FrameRow& r) {
  // A dropped frame has no latency or slack: empty cells.
  auto optional = [](const std::optional<double>& v) { return v ? num(*v) : std::string(); };
  const std::string line = fmt::format("{},{},{},{},{},{}{}{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.frame,
                                       r.ref_frame, r.ref_source, r.corners, r.pairs, r.kept, matrix(r.rHc),
                                       matrix(r.mHc), r.corner_cycles, r.match_cycles, num(r.pci_us),
                                       num(r.frame_us), r.budget_met ? 1 : 0, r.status, csv_cell(r.source),
                                       optional(r.latency_us), optional(r.slack_us), r.pci_bytes_down, r.pci_bytes_up,
                                       r.texture_cycles, num(r.host_cpu_us), num(r.host_wall_us), r.anchor_frame,
                                       num(r.anchor_shift_px));
  std::fputs(line.c_str(), frames_);
}

void RunOutputs::write_pair(const PairRow& r) {
  const std::string line = fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", r.frame, r.ref_frame, r.ref_source,
                                       r.point, r.cx, r.cy, r.rx, r.ry, num(r.score), r.score_fixed,
                                       num(r.texture_sim), r.kept ? 1 : 0);
  std::fputs(line.c_str(), pairs_);
}

void RunOutputs::flush() {
  std::fflush(pairs_);
  std::fflush(frames_);
}

void write_file_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) throw std::runtime_error(fmt::format("{}: cannot create ({})", tmp.string(), std::strerror(errno)));
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error(fmt::format("{}: write failed", tmp.string()));
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot rename to {} ({})", tmp.string(), path.string(), ec.message()));
}

void RunOutputs::write_report(const nlohmann::json& report) {
  write_file_atomically(dir_ / "report.json", report.dump(2) + "\n");
}

void RunOutputs::write_mosaic(const cv::Mat& mosaic) {
  if (mosaic.empty()) return;
  const fs::path path = dir_ / "mosaic.png";
  const fs::path tmp = dir_ / "mosaic.tmp.png";
  if (!write_png(tmp.string(), mosaic)) throw std::runtime_error(fmt::format("{}: cannot write", tmp.string()));
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot write ({})", path.string(), ec.message()));
}

nlohmann::json resources_json(const ResourceInputs& in, const ResourceEstimate& r) {
  auto block = [](const BlockResources& b) {
    return nlohmann::json{{"le", b.le}, {"dsp", b.dsp}, {"memory_bits", b.memory_bits}};
  };
  const DeviceCapacity& d = kEp1s25;
  nlohmann::json out = {{"total", block(r.total)},
          {"corner_detector", block(r.corner_detector)},
          {"spe_array", block(r.spe_array)},
          {"pe_array", block(r.pe_array)},
          {"ppe", block(r.ppe)},
          {"buffers", block(r.buffers)},
          // Everything that is not a block, in one object.
          {"model",
           {{"datapath", "thesis, calibrated on tables 6.11, 6.12, 6.14, 6.15 (docs/resources.md)"},
            {"dsp_unit", "Stratix 9-bit multiplier element (8 per DSP block)"},
            {"pes_per_array", r.pes_per_array},
            {"multipliers_in_le", r.multipliers_in_le},
            {"device",
             {{"name", d.name},
              {"le", d.le},
              {"dsp", d.dsp},
              {"memory_bits", d.memory_bits},
              {"dsp_available_to_the_model", in.dsp_elements_available},
              {"fits", r.total.le <= d.le && r.total.dsp <= d.dsp && r.total.memory_bits <= d.memory_bits}}},
            {"rtl_memory_bits",
             {{"corner_line_fifos", r.rtl_memory_bits.corner_line_fifos},
              {"window_buffers", r.rtl_memory_bits.window_buffers},
              {"total", r.rtl_memory_bits.total}}}}}};
  if (in.texture_on_board) {  // partition.texture = board: the texture unit is a block of the board
    out["texture_unit"] = block(r.texture_unit);
    out["model"]["texture_multipliers_in_le"] = r.texture_multipliers_in_le;
  }
  return out;
}

}  // namespace uwme::app
