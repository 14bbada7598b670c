#pragma once
// `uwme-sim eval`: the thesis' chapter-4 experiments on sequences with ground truth
// (docs/experiments.md).
//
//   uwme-sim eval --input SEQ [--input SEQ]... --out DIR [--config F] [--set k=v]... [--frames N]
//
// Every experiment compares consecutive frames, as the thesis does ("two consecutive
// images", fig. 4.12): frame k is the current image Ic, frame k−1 the reference Ir, the
// search window is centred on the point (no prediction). A pair (c, r) is right when r
// lies within quality.tolerance_px of H_{k−1}⁻¹·H_k·c (gt.csv, as app/quality.h).
// Windows, λ, N, the texture operator and ε come from the usual configuration keys.
//
//   criteria.csv       fig. 4.8: right matches of SAD, SSD, CC, NCC, MNCC (eq. 4.11–4.18,
//                      double precision) and the accelerator's fixed-point MNCC (PPE)
//   detectors.csv      fig. 4.7: modified Tomasi–Kanade (eq. 4.8–4.10, the hardware's
//                      detector) vs Harris–Stephens (eq. 4.6–4.7): repeatability and
//                      right MNCC matches
//   texture.csv        fig. 4.14 / table 4.2: right matches remaining after rejecting all
//                      outliers (threshold = the highest similarity of a wrong pair,
//                      thesis 4.4.1), 20 operators × m ∈ {11,15,19,25} × s ∈ {1,2,nine}
//   texture_pairs.csv  table 4.3: the six best operators, single, summed and minimum,
//                      m = 25, s = 2
//   robust.csv         texture rejection (the configured operator, ε threshold of
//                      fig. 4.10) vs RANSAC vs LMedS: precision, recall, time, pose error
//   pairs.csv          the MNCC pairs experiments 3 and 4 start from, with their verdict
//   eval.json          the headline figures, the configuration, the inputs
//   *.png              plots (scripts/plot_eval.py, needs python3-matplotlib)
//
// eval.windows = n/q,… (e.g. 15/29,25/61: the hardware's windows beside thesis 4.4.2's)
// writes all of these per setting into n<N>_q<Q>/ and windows.csv beside them.
#include <filesystem>
#include <vector>

#include "app/config.h"

namespace uwme::app {

struct EvalOptions {
  std::vector<std::filesystem::path> inputs;  // folders of frames, each with gt.csv
  std::filesystem::path out;
};

// Exit status: 0 done, 2 bad input (a missing folder, no or short gt.csv, fewer than two
// frames: InputError naming the file), 130/143 interrupted.
int eval_command(const Config& cfg, const EvalOptions& options);

}  // namespace uwme::app
