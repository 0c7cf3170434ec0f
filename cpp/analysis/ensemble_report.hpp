#pragma once
// Aggregated results of an ensemble folder (docs/ensembles.md): per parameter group, the
// statistics over seeds of every time-series column, of the floc measures and of the PSD, into
// ENSEMBLE/aggregate/gNN/; figures with bands by scripts/plots/plot_ensemble.py when matplotlib is
// there. `compare` and `sweep` given an ensemble folder use these bands (ensemble_compare.hpp).
#include <ostream>
#include <string>

namespace afloc::analysis {

/// Writes aggregate/groups.csv and, for every group with a completed member, aggregate/gNN/
/// timeseries.csv, measures.csv and psd.csv (when the members wrote PSD snapshots). Returns the
/// number of groups aggregated. Throws InputError on malformed or inconsistent member folders.
int aggregate_ensemble(const std::string& ensemble_dir, std::ostream& log, bool make_plots);

/// "aggregate/g03": the folder of a group's aggregate, relative to the ensemble folder.
std::string group_folder(int group);

}  // namespace afloc::analysis
