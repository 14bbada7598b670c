// The five window configurations of table 6.13 on five chips in one simulation: the
// cycles per point measured between the matcher's starts equal eq. 6.14 (349, 737,
// 1341, 2209, 3389) and every pair equals the reference model.
#include "chip_check.h"

namespace {

struct Row {
  int n, search;
  std::uint64_t t_pe;  // table 6.13
};

TEST(ChipTable613, CyclesPerPointAndPairsForEveryRow) {
  const Row rows[] = {{7, 13, 349}, {9, 17, 737}, {11, 21, 1341}, {13, 25, 2209}, {15, 29, 3389}};
  std::vector<std::unique_ptr<chip_check::ChipRun>> runs;
  std::vector<uwme::AcceleratorParams> algos;
  const auto frames = chip_check::default_sequence(3);
  for (const Row& r : rows) {
    uwme::tb::ChipTestbenchConfig cfg;
    cfg.stop_when_done = false;
    cfg.accelerator.algorithm.match.corr_window = r.n;
    cfg.accelerator.algorithm.match.search_window = r.search;
    cfg.accelerator.algorithm.match.min_score_fixed = 0;
    cfg.accelerator.algorithm.corner.n_points = 40;
    cfg.accelerator.algorithm.corner.margin = uwme::required_corner_margin(cfg.accelerator.algorithm.match);
    algos.push_back(cfg.accelerator.algorithm);
    runs.push_back(std::make_unique<chip_check::ChipRun>("tb_" + std::to_string(r.n), cfg, frames,
                                                         uwme::FixedHomography::identity()));
  }
  chip_check::simulate_until_all_done(runs);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SCOPED_TRACE("table 6.13 row " + std::to_string(rows[i].n) + "x" + std::to_string(rows[i].n));
    const auto& run = *runs[i];
    ASSERT_TRUE(run.bench->error().empty()) << run.bench->error();
    ASSERT_EQ(run.got.size(), frames.size());
    chip_check::expect_equal_to_reference(run, algos[i]);
    EXPECT_EQ(static_cast<std::uint64_t>(uwme::timing::pe_cycles_per_point(rows[i].n, rows[i].search)), rows[i].t_pe);
    for (const auto& f : run.got) {
      if (f.frame == 0 || f.monitor.corners < 2) continue;
      EXPECT_EQ(f.monitor.array_cycles, (f.monitor.corners - 1) * rows[i].t_pe) << "frame " << f.frame;
      std::printf("%dx%d in %dx%d, frame %d: %u points, %.1f cycles per point\n", rows[i].n, rows[i].n,
                  rows[i].search, rows[i].search, f.frame, f.monitor.corners,
                  static_cast<double>(f.monitor.array_cycles) / (f.monitor.corners - 1));
    }
  }
}

}  // namespace
