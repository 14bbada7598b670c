#pragma once
// The run's output files (docs/outputs.md). CSV rows are written and flushed frame by
// frame, so an interrupted or failed run leaves complete rows; report.json is written to
// a temporary file and renamed, so it is either the old one or the new one, never half.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "host_model/homography.h"
#include "reference_model/resources.h"

namespace uwme::app {

struct FrameRow {
  int frame = 0;
  int ref_frame = -1;
  std::string ref_source = "none";
  int corners = 0, pairs = 0, kept = 0;
  host::Homography rHc = host::Homography::Identity();
  host::Homography mHc = host::Homography::Identity();
  long long corner_cycles = 0, match_cycles = 0;
  double pci_us = 0, frame_us = 0;
  bool budget_met = true;  // the frame's deadline was met (docs/timing.md); 0 for a dropped frame
  std::string status = "ok";
  std::string source;  // the frame's file (or "clip.mp4 frame K")
  // From the schedule (docs/timing.md): end of capture → the host's result, and the
  // deadline minus the loop turn's end; none for a dropped frame. PCI bytes of the frame.
  std::optional<double> latency_us, slack_us;
  long long pci_bytes_down = 0, pci_bytes_up = 0;
  // The board's texture unit (partition.texture = board; 0 otherwise): its compute clocks
  // (memory clock). The host's time for the frame: the CPU model's and the measured one.
  long long texture_cycles = 0;
  double host_cpu_us = 0, host_wall_us = 0;
  // The anchor frame the host re-acquired this frame against (−1: none) and the
  // correction's length (host.reanchor).
  int anchor_frame = -1;
  double anchor_shift_px = 0;
};

struct PairRow {
  int frame = 0, ref_frame = 0;
  std::string ref_source;
  int point = 0, cx = 0, cy = 0, rx = 0, ry = 0;
  double score = 0;
  int score_fixed = 0;
  double texture_sim = 0;  // NaN when texture rejection is off
  bool kept = false;
};

// One CSV cell as RFC 4180 writes it: quoted, its quotes doubled, when it holds a comma,
// a quote, CR or LF (a file name, a sweep's value); as it is otherwise.
std::string csv_cell(const std::string& v);

// report.json "resources" (docs/resources.md): per block and total LE / DSP / memory
// bits of the calibrated model (the thesis' datapath), the device and what our RTL stores.
nlohmann::json resources_json(const ResourceInputs& in, const ResourceEstimate& r);

// The files a run may write into its output folder, by name relative to it (the output
// contract, docs/outputs.md), and the per-frame pictures of --viz; a VCD and its GTKWave
// save file go where --vcd says, so an earlier run's are known from its report.json.
const std::vector<std::string>& run_output_names();
bool is_viz_output(const std::filesystem::path& relative);

class RunOutputs {
 public:
  // Nothing is written until open().
  explicit RunOutputs(const std::filesystem::path& dir);
  // Claims the folder for this run: creates it, removes the outputs an earlier run left
  // there (run_output_names(), viz/, and whatever its report.json's "outputs" lists inside
  // the folder, except `keep`: files this run already started, its VCD), then creates the
  // two CSV files with their headers. Throws std::runtime_error naming the path if it
  // cannot.
  void open(const std::vector<std::filesystem::path>& keep = {});
  bool is_open() const { return frames_ != nullptr; }
  // What the run wrote into the folder (names relative to it) and `extra` files it wrote
  // elsewhere or under other names (relative when inside): report.json's "outputs".
  std::vector<std::string> written(const std::vector<std::filesystem::path>& extra) const;
  ~RunOutputs();
  RunOutputs(const RunOutputs&) = delete;
  RunOutputs& operator=(const RunOutputs&) = delete;

  void write_frame(const FrameRow& row);
  void write_pair(const PairRow& row);
  void flush();  // end of a frame
  void write_report(const nlohmann::json& report);
  void write_mosaic(const cv::Mat& mosaic);
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::FILE* frames_ = nullptr;
  std::FILE* pairs_ = nullptr;
};

// Write `text` to `path` atomically (temporary file in the same folder, then rename).
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace uwme::app
