// Shared by the whole-chip tests: a host that sends the previous image as reference
// with a fixed prediction, and the comparison of every frame with the reference model.
#pragma once

// sc_spawn: simulate_until_all_done's process that stops the simulation.
#define SC_INCLUDE_DYNAMIC_PROCESSES
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "reference_model/accelerator.h"
#include "reference_model/timing.h"
#include "testbench/chip_testbench.h"

namespace chip_check {

// The bundled default sequence (420x288), first `frames` images, optionally resized.
inline std::vector<cv::Mat> default_sequence(int frames, cv::Size size = {420, 288}) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(UWME_SOURCE_DIR) / "stimuli/default"))
    if (e.path().extension() == ".png") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<cv::Mat> out;
  for (int i = 0; i < frames && i < static_cast<int>(files.size()); ++i) {
    cv::Mat m = cv::imread(files[static_cast<std::size_t>(i)].string(), cv::IMREAD_GRAYSCALE);
    if (m.size() != size) cv::resize(m, m, size, 0, 0, cv::INTER_AREA);
    out.push_back(m);
  }
  return out;
}

// One chip fed with `frames`; the host answers every frame with that frame's image as
// the next reference and `prediction`.
struct ChipRun {
  std::vector<cv::Mat> frames;
  uwme::FixedHomography prediction;
  std::vector<uwme::tb::ChipFrame> got;
  int next = 0;
  cv::Mat last_image;
  std::unique_ptr<uwme::tb::ChipTestbench> bench;

  ChipRun(const std::string& name, const uwme::tb::ChipTestbenchConfig& cfg, std::vector<cv::Mat> f,
          uwme::FixedHomography pred)
      : frames(std::move(f)), prediction(pred) {
    bench = std::make_unique<uwme::tb::ChipTestbench>(
        name.c_str(), cfg,
        [this](cv::Mat& out) {
          if (next >= static_cast<int>(frames.size())) return false;
          out = frames[static_cast<std::size_t>(next++)];
          return true;
        },
        [this](const uwme::tb::ChipFrame& fr) {
          got.push_back(fr);
          if (!fr.dropped) last_image = fr.image.clone();  // a dropped frame keeps the reference
          uwme::tb::HostReply r;
          r.has_reference = !last_image.empty();
          r.reference = last_image;
          r.prediction = prediction;
          return r;
        });
  }
};

// The configuration of a bench that runs beside its twin in one simulation
// (stop_when_done = false), with N = 60 corners and the margin the matcher needs.
inline uwme::tb::ChipTestbenchConfig twin_config() {
  uwme::tb::ChipTestbenchConfig cfg;
  cfg.stop_when_done = false;
  cfg.accelerator.algorithm.corner.n_points = 60;
  cfg.accelerator.algorithm.corner.margin = uwme::required_corner_margin(cfg.accelerator.algorithm.match);
  return cfg;
}

// Several benches in one simulation (each built with stop_when_done = false): runs until
// every one has had all its frames back. `runs`: a range of pointers to ChipRun.
template <class Runs>
void simulate_until_all_done(Runs& runs) {
  sc_core::sc_spawn([&runs] {
    for (auto& r : runs)
      if (!r->bench->done()) sc_core::wait(r->bench->done_event());
    sc_core::sc_stop();
  });
  sc_core::sc_start();
}

// Every frame that was not dropped: image back over PCI, corners, every kept pair and
// score equal to run_accelerator on the same images (frame k against the last frame
// before it that was not dropped).
inline void expect_equal_to_reference(const ChipRun& run, const uwme::AcceleratorParams& algorithm) {
  int last_ok = -1;
  for (const uwme::tb::ChipFrame& f : run.got) {
    SCOPED_TRACE("frame " + std::to_string(f.frame));
    if (f.dropped) continue;
    const cv::Mat& cur = run.frames[static_cast<std::size_t>(f.frame)];
    EXPECT_EQ(cv::norm(f.image, cur, cv::NORM_INF), 0.0) << "image over PCI differs";
    const cv::Mat ref = last_ok < 0 ? cv::Mat() : run.frames[static_cast<std::size_t>(last_ok)];
    const uwme::AcceleratorFrame ex = uwme::run_accelerator(cur, ref, last_ok < 0 ? nullptr : &run.prediction, algorithm);
    EXPECT_EQ(f.monitor.corners, ex.corners.size());
    std::vector<uwme::tb::ReceivedPair> expected;
    for (std::size_t i = 0; i < ex.matches.size(); ++i) {
      const uwme::MatchResult& m = ex.matches[i];
      if (m.kept) expected.push_back({static_cast<int>(i), m.cx, m.cy, m.rx, m.ry, m.score, std::nullopt});
    }
    EXPECT_EQ(f.pairs.size(), expected.size());
    for (std::size_t i = 0; i < std::min(expected.size(), f.pairs.size()); ++i) {
      const auto& a = f.pairs[i];
      const auto& b = expected[i];
      EXPECT_TRUE(a.point == b.point && a.cx == b.cx && a.cy == b.cy && a.rx == b.rx && a.ry == b.ry &&
                  a.score == b.score)
          << "pair " << i << ": got point " << a.point << " (" << a.cx << "," << a.cy << ")->(" << a.rx << "," << a.ry
          << ") " << a.score << ", expected point " << b.point << " (" << b.cx << "," << b.cy << ")->(" << b.rx << ","
          << b.ry << ") " << b.score;
    }
    last_ok = f.frame;
  }
}

// Every field of two frames' board monitors (twin runs of one design): equal.
inline void expect_same_monitor(const uwme::rtl::FrameMonitor& a, const uwme::rtl::FrameMonitor& b) {
  EXPECT_EQ(a.frame, b.frame);
  EXPECT_EQ(a.dropped, b.dropped);
  EXPECT_EQ(a.drop_reason, b.drop_reason);
  EXPECT_EQ(a.has_reference, b.has_reference);
  EXPECT_EQ(a.corners, b.corners);
  EXPECT_EQ(a.pairs, b.pairs);
  EXPECT_EQ(a.corner_cycles, b.corner_cycles);
  EXPECT_EQ(a.corner_latency, b.corner_latency);
  EXPECT_EQ(a.fetch_cycles, b.fetch_cycles);
  EXPECT_EQ(a.match_cycles, b.match_cycles);
  EXPECT_EQ(a.array_cycles, b.array_cycles);
  EXPECT_EQ(a.stall_cycles, b.stall_cycles);
  for (auto [x, y] : {std::pair{a.capture_start_us, b.capture_start_us}, {a.capture_end_us, b.capture_end_us},
                      {a.corner_end_us, b.corner_end_us}, {a.release_us, b.release_us},
                      {a.first_start_us, b.first_start_us}, {a.last_result_us, b.last_result_us},
                      {a.ref_down_start_us, b.ref_down_start_us}, {a.ref_down_end_us, b.ref_down_end_us},
                      {a.pairs_up_start_us, b.pairs_up_start_us}, {a.pairs_up_end_us, b.pairs_up_end_us},
                      {a.image_up_start_us, b.image_up_start_us}, {a.image_up_end_us, b.image_up_end_us},
                      {a.pci_us, b.pci_us}})
    EXPECT_EQ(x, y);
  EXPECT_EQ(a.array_schedule_cycles, b.array_schedule_cycles);
  EXPECT_EQ(a.texture_cycles, b.texture_cycles);
  EXPECT_EQ(a.texture_fetch_cycles, b.texture_fetch_cycles);
  EXPECT_EQ(a.texture_start_us, b.texture_start_us);
  EXPECT_EQ(a.texture_end_us, b.texture_end_us);
  EXPECT_EQ(a.pci_clocks, b.pci_clocks);
  EXPECT_EQ(a.pci_bytes_down, b.pci_bytes_down);
  EXPECT_EQ(a.pci_bytes_up, b.pci_bytes_up);
}

}  // namespace chip_check
