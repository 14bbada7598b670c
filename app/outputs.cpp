#include "app/outputs.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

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

RunOutputs::RunOutputs(const fs::path& dir) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error(fmt::format("{}: cannot create the output folder ({})", dir.string(),
                                         ec ? ec.message() : "not a folder"));
  frames_ = open_csv(dir / "frames.csv",
                     "frame,ref_frame,ref_source,corners,pairs,kept,h11,h12,h13,h21,h22,h23,h31,h32,h33,"
                     "m11,m12,m13,m21,m22,m23,m31,m32,m33,corner_cycles,match_cycles,pci_us,frame_us,budget_met,status");
  pairs_ = open_csv(dir / "pairs.csv", "frame,ref_frame,ref_source,point,cx,cy,rx,ry,score,score_fixed,texture_sim,kept");
}

RunOutputs::~RunOutputs() {
  if (frames_) std::fclose(frames_);
  if (pairs_) std::fclose(pairs_);
}

void RunOutputs::write_frame(const FrameRow& r) {
  const std::string line = fmt::format("{},{},{},{},{},{}{}{},{},{},{},{},{},{}\n", r.frame, r.ref_frame, r.ref_source,
                                       r.corners, r.pairs, r.kept, matrix(r.rHc), matrix(r.mHc), r.corner_cycles,
                                       r.match_cycles, num(r.pci_us), num(r.frame_us), r.budget_met ? 1 : 0, r.status);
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
  if (!cv::imwrite(tmp.string(), mosaic)) throw std::runtime_error(fmt::format("{}: cannot write", tmp.string()));
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot write ({})", path.string(), ec.message()));
}

nlohmann::json resources_json(const ResourceInputs& in, const ResourceEstimate& r) {
  auto block = [](const BlockResources& b) {
    return nlohmann::json{{"le", b.le}, {"dsp", b.dsp}, {"memory_bits", b.memory_bits}};
  };
  const DeviceCapacity& d = kEp1s25;
  return {{"total", block(r.total)},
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
}

}  // namespace uwme::app
