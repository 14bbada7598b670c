#pragma once
// `uwme-sim thesis --out DIR`: does the model reproduce the thesis? Regenerates every
// table and equation of thesis chapters 5 and 6 that the project covers (table 5.2,
// tables 6.1–6.15, eq. 6.8, 6.13, 6.14, the PCI estimate of §6.3.4, the maximum clocks of
// §6.3.3) from the model: the bit widths, resource and clock models are evaluated
// (reference_model/), the cycles and times are measured in `uwme-sim run`s of the chosen
// view (--model, RTL by default) on generated frames. Each table is written as
// DIR/table_6_13.csv ... and all of them as one page, DIR/thesis.md (docs/thesis.md),
// with the thesis' printed value, the model's, their ratio and why they differ. The runs
// and their generated frames go to DIR/runs (emptied first).
//
// The printed values are typed in from the thesis, in one table (kThesisPrinted in
// app/thesis.cpp): they are the independent reference, never a model output.
#include <filesystem>
#include <string>
#include <vector>

namespace uwme::app {

struct ThesisOptions {
  std::filesystem::path out;
  std::string config_file;        // the base of every run and model value (configs/thesis.yaml if empty)
  std::vector<std::string> sets;  // --set key=value on top of it, for every run and table
  std::string model = "rtl";      // the view whose runs measure the cycles and times
  int frames = 2;                 // frames per run (frame 0 has no reference: at least 2)
  int jobs = 2;                   // runs at the same time
  // Table 6.2 for the user's footage (--input): the largest P of every image of this
  // folder, video or image, and the bits it needs (DIR/table_6_2_input.csv and a section
  // of the page). Empty: the generated frames only.
  std::filesystem::path input;
};

// Writes DIR/*.csv and DIR/thesis.md; prints one line with where and how long on stdout.
// Throws ConfigError for bad options (an --out that cannot be written, a bad --set),
// std::runtime_error when a run fails (naming its log).
int thesis_command(const ThesisOptions& options);

}  // namespace uwme::app
