#pragma once
// The run's output files (SPEC §9). CSV rows are written and flushed frame by frame,
// so an interrupted or failed run leaves complete rows; report.json is written to a
// temporary file and renamed, so it is either the old one or the new one, never half.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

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
  bool budget_met = true;
  std::string status = "ok";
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

// report.json "resources" (SPEC §9): per block and total LE / DSP / memory bits of the
// calibrated model (the thesis' datapath), the device and what our RTL stores.
nlohmann::json resources_json(const ResourceInputs& in, const ResourceEstimate& r);

class RunOutputs {
 public:
  // Creates the folder and the two CSV files with their headers. Throws
  // std::runtime_error naming the path if it cannot.
  explicit RunOutputs(const std::filesystem::path& dir);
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
