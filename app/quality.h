#pragma once
// Quality of a run against a truth that does not come from the run (docs/quality.md):
//
// - Ground truth: when the input folder holds gt.csv (H_k: frame k -> frame-0 pixels, as
//   `uwme-sim stimuli` writes it). A pair (c, r) of frame k is right when r lies within
//   quality.tolerance_px of the true position of c in the reference image: H_j^-1·H_k·c
//   for the raw image of frame j, mHr^-1·H_k·c for a reference cut from the mosaic at
//   the pose mHr (mosaic coordinates taken as frame-0 coordinates, so the mosaic's own
//   drift counts against the pair). Precision = right kept / kept, recall = right kept /
//   right. The pose error of frame k is the mean distance of mHc(k) and H_k over a 5×5
//   grid of the image (host::mean_corner_error); the drift is that of the last frame,
//   also as a percentage of the path length (the sum of the true frame-to-frame motions
//   of the image centre).
// - SIFT + RANSAC (quality.sift = true, for real footage without ground truth): per frame,
//   OpenCV SIFT on the current and the reference image, Lowe's ratio test, RANSAC
//   homography (1.5 px) refined on its inliers; a kept pair agrees when the estimate maps
//   c to within quality.tolerance_px of r. Frames where SIFT finds fewer than 20 inliers
//   are not rated.
//
// Per frame one row of quality.csv; the totals go to report.json "quality".
#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "host_model/host_software.h"

namespace uwme::app {

struct QualityParams {
  double tolerance_px = 2.0;
  bool sift = false;
};

class QualityMeter {
 public:
  // gt: H_k per frame (empty: no ground truth). Nothing is written until open().
  QualityMeter(const QualityParams& params, std::vector<cv::Matx33d> gt, cv::Size frame_size);
  // Creates out_dir/quality.csv with its header, only when there is something to measure
  // (enabled()). Throws std::runtime_error naming the file if it cannot.
  void open(const std::filesystem::path& out_dir);
  // Frames of ground truth (gt.csv's rows; 0 without).
  std::size_t ground_truth_frames() const { return gt_.size(); }
  ~QualityMeter();
  QualityMeter(const QualityMeter&) = delete;
  QualityMeter& operator=(const QualityMeter&) = delete;

  bool enabled() const { return !gt_.empty() || params_.sift; }

  // Frame k after the host: its pairs (point order, all the accelerator sent), the host's
  // decisions, and the reference image and pose it was matched against.
  void frame(int k, const cv::Mat& current, const std::vector<host::AcceleratorPair>& pairs,
             const host::HostFrameResult& host);

  // The report block (null when not enabled()).
  nlohmann::json summary() const;

  // Ground truth beside an input folder (gt.csv), or none. Throws std::runtime_error
  // naming the file when it exists but cannot be read.
  static std::vector<cv::Matx33d> ground_truth_of(const std::filesystem::path& input);
  // Where that ground truth lies: gt.csv in the input folder (`uwme-sim stimuli` writes it).
  static std::filesystem::path ground_truth_file(const std::filesystem::path& input);

 private:
  QualityParams params_;
  std::vector<cv::Matx33d> gt_;
  cv::Size size_;
  std::FILE* csv_ = nullptr;

  long long pairs_ = 0, right_ = 0, kept_ = 0, kept_right_ = 0;
  long long sift_frames_ = 0, sift_unrated_ = 0, sift_kept_ = 0, sift_agree_ = 0;
  double pose_error_sum_ = 0, pose_error_max_ = 0;
  int pose_frames_ = 0, last_frame_ = -1;
  double last_pose_error_ = 0;
};

}  // namespace uwme::app
