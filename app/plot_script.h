#pragma once
// The plots of `sweep` and `eval` are drawn by python scripts with Debian's matplotlib
// (scripts/plot_*.py). A missing python or matplotlib is said on stderr, once, and is
// not an error: the CSVs are the results, the plots a view of them.
#include <filesystem>

namespace uwme::app {

// Runs `script argument` with /usr/bin/python3 (else python3 on PATH); whatever it
// prints, or its failure, goes to stderr after "uwme-sim <command>: plots: ".
void run_plot_script(const char* script, const std::filesystem::path& argument, const char* command);

}  // namespace uwme::app
