// partition.texture = board in the three views through the real executable, on the thesis
// as published (configs/thesis.yaml, whose host does texture rejection): the
// reference model's texture unit (reference_model/texture_unit.h and its closed-form
// clocks), the TLM board's TextureUnitLt and the RTL board's TextureUnit give the same
// pairs.csv byte for byte (the texture decision, `kept`, included) and the same
// frames.csv: the TLM's column for column but the host's wall clock, the RTL's too but
// the elapsed times, which hold its SDRAM's first fetches (as with the texture on the
// host, test_cli_tlm.cpp). texture_cycles, the unit's compute clocks counted edge by edge
// in the RTL, is the closed form's in every frame. On the default sequence and on a
// generated scene whose keyframe reference stays on the board (only predictions go down).
#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/cli_runner.h"

namespace fs = std::filesystem;
using uwme::test::run_uwme_sim;

namespace {

const fs::path kDefault = fs::path(UWME_SOURCE_DIR) / "stimuli/default";
// The RTL's elapsed times hold its first window and patch fetches from the SDRAM (a few
// memory clocks from the closed forms) and where its PCI jobs meet the PCI clock's edges.
constexpr double kTimingToleranceUs = 50.0;

struct ViewRun {
  fs::path out;
  std::vector<std::vector<std::string>> frames;
  nlohmann::json report;
};

ViewRun run_view(const std::string& model, const std::string& name, const fs::path& input,
                 const std::string& options) {
  ViewRun v;
  v.out = uwme::test::fresh_dir("partition_views", name + "_" + model);
  const auto r = run_uwme_sim("run --model " + model + " --quiet --input '" + input.string() + "' --out '" +
                              v.out.string() + "' " + uwme::test::thesis_config() + " --set partition.texture=board " +
                              options);
  EXPECT_EQ(r.status, 0) << model << ": " << r.err;
  EXPECT_TRUE(r.err.empty()) << model << ": " << r.err;
  v.frames = uwme::test::read_csv_cells(v.out / "frames.csv");
  v.report = nlohmann::json::parse(uwme::test::read_text(v.out / "report.json"));
  return v;
}

// Runs the three views and compares them; the reference model's run into *reference.
void expect_views_agree(const std::string& name, const fs::path& input, const std::string& options,
                        ViewRun* reference = nullptr) {
  SCOPED_TRACE(name + ": " + options);
  const ViewRun ref = run_view("reference", name, input, options);
  if (reference != nullptr) *reference = ref;
  const ViewRun tlm = run_view("tlm", name, input, options);
  const ViewRun rtl = run_view("rtl", name, input, options);

  const std::string pairs = uwme::test::read_text(ref.out / "pairs.csv");
  EXPECT_EQ(uwme::test::read_text(tlm.out / "pairs.csv"), pairs) << "TLM pairs.csv";
  EXPECT_EQ(uwme::test::read_text(rtl.out / "pairs.csv"), pairs) << "RTL pairs.csv";
  // The flag is a real decision: some pairs kept, some rejected by texture.
  const auto cells = uwme::test::read_csv_cells(ref.out / "pairs.csv");
  ASSERT_GT(cells.size(), 100u);
  const int kept = uwme::test::csv_column(cells[0], "kept");
  ASSERT_GE(kept, 0);
  std::map<std::string, int> flags;
  for (std::size_t i = 1; i < cells.size(); ++i) ++flags[cells[i][static_cast<std::size_t>(kept)]];
  EXPECT_GT(flags["1"], 0);
  EXPECT_GT(flags["0"], 0);

  // frames.csv: the TLM's every column but the host's wall clock; the RTL's the same but
  // the elapsed times, those within the tolerance.
  const auto& wall = uwme::test::wall_clock_frame_columns();
  EXPECT_EQ(uwme::test::csv_without_columns(tlm.out / "frames.csv", wall),
            uwme::test::csv_without_columns(ref.out / "frames.csv", wall));
  uwme::test::expect_frames_equal_but_timing(ref.out / "frames.csv", rtl.out / "frames.csv", kTimingToleranceUs);

  // The RTL unit's counted compute clocks are the closed form's, frame by frame.
  ASSERT_EQ(rtl.frames.size(), ref.frames.size());
  const int cycles = uwme::test::csv_column(ref.frames[0], "texture_cycles");
  ASSERT_GE(cycles, 0);
  int decided = 0;
  for (std::size_t k = 1; k < ref.frames.size(); ++k) {
    const std::string& closed_form = ref.frames[k][static_cast<std::size_t>(cycles)];
    EXPECT_EQ(rtl.frames[k][static_cast<std::size_t>(cycles)], closed_form) << "frame " << k - 1;
    decided += closed_form != "0";
  }
  EXPECT_EQ(decided, static_cast<int>(ref.frames.size()) - 2) << "every frame after the first is decided";

  for (const ViewRun* v : {&ref, &tlm, &rtl}) {
    EXPECT_EQ(v->report["partition"]["texture"], "board");
    EXPECT_EQ(v->report["resources"]["texture_unit"], ref.report["resources"]["texture_unit"]);
    EXPECT_EQ(v->report["stages"]["texture"]["cycles_per_frame"], ref.report["stages"]["texture"]["cycles_per_frame"]);
  }
}

TEST(CliPartitionViews, TheDefaultSequenceIsDecidedAlikeInTheThreeViews) {
  expect_views_agree("default", kDefault, "");
}

TEST(CliPartitionViews, AKeyframeReferenceKeptOnTheBoardIsDecidedAlike) {
  const fs::path seq = uwme::test::fresh_dir("partition_views", "rocks");
  const auto g = run_uwme_sim("stimuli --out '" + seq.string() + "' --scene rocks --seed 5 --frames 12");
  ASSERT_EQ(g.status, 0) << g.err;
  ViewRun ref;
  expect_views_agree("keyframe", seq, "--set host.reference=keyframe", &ref);
  ASSERT_GT(ref.frames.size(), 1u);
  // The reference stayed on the board: commands of the prediction alone, nine int64
  // (Q39.24) words, went down for the frames after it.
  const int down = uwme::test::csv_column(ref.frames[0], "pci_bytes_down");
  ASSERT_GE(down, 0);
  int kept_on_board = 0;
  for (std::size_t k = 1; k < ref.frames.size(); ++k) kept_on_board += ref.frames[k][static_cast<std::size_t>(down)] == "72";
  EXPECT_GE(kept_on_board, 5);
}

}  // namespace
