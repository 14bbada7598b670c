#pragma once
// `uwme-sim sweep`: design-space exploration over configuration keys.
//
// A sweep file (YAML) names the run every point shares and the keys that vary:
//   input: stimuli/default        # folder or video, relative to the sweep file
//   frames: 10                    # optional (0 / absent: all)
//   model: tlm                    # reference | rtl | tlm (default tlm)
//   base: thesis.yaml   # optional config file, relative to the sweep file
//   set: {corner.n_points: 50}    # optional overrides for every point
//   sweep:                        # entries multiplied together, first entry slowest
//     - zip: {match.corr_window: [7, 11, 15], match.search_window: [13, 21, 29]}
//     - match.clock_mhz: [15, 30]
// Every point runs `uwme-sim run` as its own process (N at a time) into
// OUT/points/NNNN: point.yaml records what it runs with (every key of its resolved
// configuration and the input's identity, app/provenance.h), its output and log go
// there. A point whose report.json is complete is not run again (resume), but only when
// its point.yaml equals what the sweep gives now: a point folder that ran with anything
// else is refused (exit status 2) before any point runs. OUT/sweep.csv has one row per
// point: the swept keys, then what the point's report.json measured (docs/sweep.md).
// `--emit slurm` writes OUT/sweep.slurm (a job array, one task per point, each running
// `uwme-sim sweep --point K`) instead of running; `--merge` (re)builds sweep.csv and the
// plots from whatever points have finished.
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace uwme::app {

struct SweepSpec {
  std::filesystem::path file;
  std::filesystem::path input;
  long long frames = 0;
  std::string model = "tlm";
  std::filesystem::path base;                              // empty: defaults
  std::vector<std::pair<std::string, std::string>> set;    // every point
  std::vector<std::string> keys;                           // swept keys, in column order
  std::vector<std::vector<std::string>> points;            // per point, a value per key
};

// Reads and checks a sweep file: unknown or repeated keys, zip lists of different
// lengths, empty lists, values a key does not accept (every point's resolved config is
// validated) are ConfigErrors naming the file and the key.
SweepSpec read_sweep(const std::filesystem::path& file);

struct SweepOptions {
  std::filesystem::path config;  // the sweep file
  std::filesystem::path out;
  int jobs = 1;
  std::string emit;              // "" or "slurm"
  bool merge = false;            // only (re)build sweep.csv and the plots
  int point = -1;                // run only this point (a Slurm array task)
};

// Exit status: 0 all points done, 1 some point failed (its row says so), 2 bad input or a
// point folder that ran with other settings, 130/143 interrupted (finished points stay,
// a re-run resumes).
int sweep_command(const SweepOptions& options);

// Starts this executable (uwme-sim) with `args`, stdout and stderr into `log`, stdin from
// /dev/null: a sweep point's or a thesis table's run in its own process. Throws
// std::system_error ("cannot start uwme-sim: ...") when it cannot be started.
pid_t spawn_self(const std::vector<std::string>& args, const std::filesystem::path& log);

}  // namespace uwme::app
