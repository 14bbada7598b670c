#pragma once
// One `uwme-sim run`: the host software, the output files and the running totals,
// shared by every model of the accelerator (reference, rtl, later tlm). A model hands
// each frame's accelerator results to record_frame(); the session runs the host
// (texture rejection, homography, mosaic, next reference), writes the frame's CSV rows
// at once, and tells the model the reference for the next frame.
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "app/config.h"
#include "app/input.h"
#include "app/outputs.h"
#include "app/quality.h"
#include "app/realtime_plot.h"
#include "app/viz.h"
#include "host_model/cpu_model.h"
#include "host_model/host_software.h"
#include "reference_model/accelerator.h"
#include "reference_model/loop_schedule.h"
#include "reference_model/texture_unit.h"
#include "reference_model/prediction.h"
#include "reference_model/timing.h"

namespace uwme::app {

// The accelerator's timing of one frame, as a model measured or computed it, and the
// moments of its schedule the deadline is measured from (docs/timing.md; simulated µs,
// -1 when unknown).
struct FrameTimingRow {
  long long corner_cycles = 0, match_cycles = 0;
  double corner_us = 0, match_us = 0, pci_us = 0, frame_us = 0;
  double capture_end_us = -1;  // the field's last active pixel
  double corner_end_us = -1;   // its corner list ready
  double ref_ready_us = -1;    // the command for this frame complete on the board
  double at_host_us = -1;      // the frame's results (or its drop) told to the host
  long long pci_bytes_down = 0, pci_bytes_up = 0;
  long long texture_cycles = 0;  // the texture unit's compute clocks (partition.texture = board)
  double texture_us = 0;         // its time, fetches included
};

// What the accelerator sent for one frame.
struct AcceleratorOutput {
  int corners = 0;
  std::vector<host::AcceleratorPair> pairs;  // kept pairs, point order
  // partition.texture = board: the texture unit's decision on every pair.
  std::optional<host::BoardTextureDecision> texture;
  bool dropped = false;                      // no results: status dropped
  std::string drop_reason;                   // why (the board's words, no comma): "video timing (…)"
};

// One pair of the board texture unit's decision as the host takes it: C (Q1.16) as a
// fraction, NaN for a pair outside the window check.
// cv::norm(a, b, cv::NORM_INF) == 0 for images of one size and type (false otherwise):
// whether the host's reference is the one the board already has.
bool same_pixels(const cv::Mat& a, const cv::Mat& b);

void add_board_texture_pair(host::BoardTextureDecision& d, std::int32_t similarity_q16, bool kept, bool outside);

// The reference for a frame, as the host sends it.
struct NextReference {
  bool has_reference = false;
  cv::Mat image;
  FixedHomography prediction = FixedHomography::identity();
  // The same image as the reference sent before: the board keeps it, only the prediction
  // goes down (thesis 4.2.2).
  bool keep_reference = false;
  // What the host remembers of it, for the frame's own host work: the reference with
  // its pose, and the prediction in floating point (the window check's).
  host::ReferenceImage reference;
  host::Homography predicted = host::Homography::Identity();
};

class RunSession {
 public:
  // input: the frames' folder or video (its gt.csv, if any, is the ground truth of
  // quality.csv). Nothing is written until begin(). Throws InputError when gt.csv has
  // fewer rows than the `frames_to_run` (known in advance for a folder; -1: not known).
  RunSession(const Config& cfg, const std::filesystem::path& out_dir, cv::Size size,
             const std::filesystem::path& input = {}, long long frames_to_run = -1);

  // Claims the output folder once every check of the run is done (RunOutputs::open):
  // an earlier run's outputs are removed, the CSV files created. `keep`: files of this
  // run that already exist (the VCD). record_frame() and finish() begin if not yet done.
  void begin(const std::vector<std::filesystem::path>& keep = {});
  // For report.json's "input": the frames' path and kind, the config file.
  void describe_inputs(const FrameSource& source, const std::string& config_file);
  void add_output(const std::filesystem::path& file) { extra_outputs_.push_back(file); }

  // The reference and prediction the next frame (the one after the frame record_frame()
  // last handled) is matched against (frame 0: none), as the host decided it: after the
  // frame before (host.decision_lag = 0) or the one before that (1, from frame 3 on;
  // timing::command_before_host_work).
  NextReference next_reference() const;
  // The host sends the next frame's command as soon as the last recorded frame's results
  // are read, before its work on them, or after it.
  bool command_before_host_work() const { return timing::command_before_host_work(next_frame_ - 1, decision_lag_); }
  // Frame k's results: host work, CSV rows (pairs.csv now; frames.csv's row once its
  // deadline is known: at the next frame's record_frame(), which brings that frame's
  // ref_ready_us, or at finish()).
  void record_frame(int k, const cv::Mat& image, const AcceleratorOutput& acc, const FrameTimingRow& timing,
                    const FrameNotes& notes);
  int frames() const { return totals_.frames; }
  int dropped() const {
    const auto it = totals_.status.find("dropped");
    return it == totals_.status.end() ? 0 : it->second;
  }
  // --viz: per-frame pictures in OUT/viz (app/viz.h).
  void enable_viz() { viz_ = true; }
  // --verbose: one line per frame on stderr.
  void enable_verbose() { verbose_ = true; }
  // The modelled host CPU time of the frame record_frame() last handled (host.cpu_speedup;
  // 0 for a dropped frame, only the mosaic for the first): how long after the frame's
  // results the host's reply goes down in a timed model.
  double last_host_cpu_us() const { return last_host_cpu_us_; }

  // The report (and mosaic) at the end; `sim` is merged into report.json's "sim" block,
  // `stages` into "stages".
  void finish(const std::string& model, double wall_s, bool interrupted, const std::string& error,
              const nlohmann::json& stages, const nlohmann::json& extra);

  const Config& config() const { return cfg_; }
  const AcceleratorParams& accelerator() const { return acc_; }
  // The board's texture unit (partition.texture = board).
  const TextureUnitParams& texture_unit() const { return texture_unit_; }
  double period_us() const { return period_us_; }

 private:
  // What the real-time verdicts are made of (report.json "realtime").
  struct Realtime {
    std::vector<double> latency_us, slack_us;  // processed frames, in order
    std::map<std::string, int> dropped_by_reason;
    int misses = 0;
    long long bytes_down = 0, bytes_up = 0;
    std::vector<RealtimePoint> points;  // every frame, in order (realtime.png)
    int without_next = -1;  // the last frame, no command after it: its slack is the host's alone
    std::map<int, long long> next_down_bytes;  // processed frame -> its next frame's command bytes
  };
  struct PendingRow {
    FrameRow row;
    bool dropped = false;
    double corner_end_us = -1, host_end_us = -1, capture_end_us = -1;
  };
  struct Totals {
    int frames = 0, frames_budget_met = 0, corner_frames = 0;
    long long corners = 0, pairs = 0, kept = 0, outside_window = 0;
    double corner_us = 0, match_us = 0, pci_us = 0, frame_us_sum = 0, frame_us_max = 0, host_wall_us = 0;
    double texture_us = 0;
    long long texture_cycles = 0;
    host::HostCpuTime host_cpu;  // modelled, summed over the frames the host processed
    long long match_points = 0;
    int matched_frames = 0;
    int converted_colour = 0, scaled_depth = 0, resized = 0;
    std::map<std::string, int> status;
  };

  void host_frame(int k, const cv::Mat& image, const AcceleratorOutput& acc, FrameRow& row,
                  std::vector<PairFate>& fates);
  void decide_command(int k);
  // Frame k's row once the next command's arrival (-1: none comes) is known.
  // next_down_bytes: the next frame's command on PCI (the slack's level, see slack_drift).
  void complete_pending(double next_ref_ready_us, long long next_down_bytes);
  nlohmann::json realtime_json() const;
  void write_viz(int k, const cv::Mat& image, const AcceleratorOutput& acc, const std::vector<PairFate>& fates,
                 const FrameTimingRow& timing, const std::string& status) const;

  const Config& cfg_;
  RunOutputs out_;
  AcceleratorParams acc_;
  TextureUnitParams texture_unit_;
  host::HostSoftware host_;
  double period_us_;
  bool predict_;
  bool keep_reference_;  // host.keep_reference
  int decision_lag_;     // host.decision_lag
  bool host_started_ = false;
  Totals totals_;
  Realtime realtime_;
  std::optional<PendingRow> pending_;
  // The host's commands by the frame they are for: the next frame's and (with a lagging
  // decision) the one after; the frame being recorded's until it is done.
  std::map<int, NextReference> commands_;
  int next_frame_ = 0;  // the frame after the one record_frame() last handled
  QualityMeter quality_;
  host::HostCpuTime cpu_frame_;  // the CPU model's time of one frame (the same for every frame)
  double cpu_speedup_;
  double last_host_cpu_us_ = 0;
  bool viz_ = false, verbose_ = false;
  std::filesystem::path out_dir_;
  std::vector<std::filesystem::path> begin_keep_, extra_outputs_;
  nlohmann::json inputs_ = nlohmann::json::object();
  std::vector<std::string> sources_;  // every frame's source, in order (report.json "inputs")
};

}  // namespace uwme::app
