#pragma once
// Runs one of the project's matplotlib scripts (scripts/plots/*.py) on a folder of CSV data.
// The data is always written first by the C++ code; plotting is optional: when no python3
// with matplotlib is found, a message says how to get the plots and nothing fails.
#include <ostream>
#include <string>
#include <vector>

namespace afloc::reference {

/// Folder of the plotting scripts: $AFLOC_PLOT_SCRIPTS, else the source tree's scripts/plots.
std::string plot_scripts_dir();

/// A python3 interpreter that imports matplotlib ($AFLOC_PYTHON, /usr/bin/python3, python3),
/// or "" when there is none. The probe runs once per process.
std::string python_with_matplotlib();

/// Runs `python script args...`; returns true when the script ran and exited 0. When
/// matplotlib is missing, writes to `log` how to make the plots later and returns false.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args,
                     std::ostream& log);

}  // namespace afloc::reference
