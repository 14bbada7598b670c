// Other rows of table 6.7 on the whole chip: 210x144 at 4 MHz with the time-shared SPE
// array (N/2 elements) and 630x288 at 12 MHz, in one simulation; every pair equals the
// reference model and the measured latency is eq. 6.13 for each line width.
#include "chip_check.h"

namespace {

struct Format {
  int width, height;
  double pixel_hz;
  uwme::SpeMode spe;
  int n_points, corr, search;
};

TEST(ChipFormats, Table67RowsEqualTheReference) {
  const Format formats[] = {{210, 144, 4.0e6, uwme::SpeMode::TimeShared, 37, 11, 21},
                            {630, 288, 12.0e6, uwme::SpeMode::Full, 50, 9, 17}};
  std::vector<std::unique_ptr<chip_check::ChipRun>> runs;
  std::vector<uwme::AcceleratorParams> algos;
  for (const Format& f : formats) {
    uwme::tb::ChipTestbenchConfig cfg;
    cfg.stop_when_done = false;
    cfg.accelerator.width = f.width;
    cfg.accelerator.height = f.height;
    cfg.clocks.pixel_hz = f.pixel_hz;
    cfg.accelerator.algorithm.corner.spe_mode = f.spe;
    cfg.accelerator.algorithm.corner.n_points = f.n_points;
    cfg.accelerator.algorithm.match.corr_window = f.corr;
    cfg.accelerator.algorithm.match.search_window = f.search;
    cfg.accelerator.algorithm.match.min_score_fixed = 1 << 18;
    cfg.accelerator.algorithm.corner.margin = uwme::required_corner_margin(cfg.accelerator.algorithm.match);
    algos.push_back(cfg.accelerator.algorithm);
    runs.push_back(std::make_unique<chip_check::ChipRun>(
        "tb_" + std::to_string(f.width), cfg, chip_check::default_sequence(3, {f.width, f.height}),
        uwme::FixedHomography::from_double({1, 0, 0.5, 0, 1, -1.5, 0, 0, 1})));
  }
  chip_check::simulate_until_all_done(runs);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SCOPED_TRACE(std::to_string(formats[i].width) + "x" + std::to_string(formats[i].height));
    ASSERT_TRUE(runs[i]->bench->error().empty()) << runs[i]->bench->error();
    ASSERT_EQ(runs[i]->got.size(), 3u);
    chip_check::expect_equal_to_reference(*runs[i], algos[i]);
    for (const auto& f : runs[i]->got) {
      EXPECT_EQ(f.monitor.corner_latency, static_cast<std::uint64_t>(uwme::timing::corner_latency_cycles(formats[i].width)));
      EXPECT_FALSE(f.dropped);
      if (f.frame > 0) {
        EXPECT_GT(f.pairs.size(), 0u);
      }
    }
  }
}

}  // namespace
