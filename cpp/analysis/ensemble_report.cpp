#include "analysis/ensemble_report.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>

#include "analysis/ensemble_folder.hpp"
#include "analysis/ensemble_statistics.hpp"
#include "analysis/run_folder.hpp"
#include "io/csv_writer.hpp"
#include "reference/plot_script.hpp"

namespace fs = std::filesystem;

namespace afloc::analysis {

std::string group_folder(int group) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "aggregate/g%02d", group);
  return buf;
}

int aggregate_ensemble(const std::string& ensemble_dir, std::ostream& log, bool make_plots) {
  const EnsembleIndex index = read_ensemble_index(ensemble_dir);
  fs::create_directories(ensemble_dir + "/aggregate");
  // groups.csv: the swept values as numbers (NaN for a value that is not one, e.g. a choice).
  std::vector<std::string> columns{"group", "members", "members_completed"};
  for (const auto& k : index.keys) columns.push_back(k);
  io::CsvWriter groups(ensemble_dir + "/aggregate/groups.csv", columns);
  int aggregated = 0;
  for (const EnsembleGroup& g : index.groups) {
    const auto done = index.completed(g.index);
    std::size_t total = 0;
    for (const auto& m : index.members) total += m.group == g.index ? 1 : 0;
    std::vector<Real> row{static_cast<Real>(g.index), static_cast<Real>(total), static_cast<Real>(done.size())};
    for (const auto& [k, v] : g.values) {
      char* end = nullptr;
      const Real x = std::strtod(v.c_str(), &end);
      row.push_back(end != v.c_str() && *end == '\0' ? x : std::numeric_limits<Real>::quiet_NaN());
    }
    groups.row(row);
    if (done.empty()) {
      log << "aggregate: group " << g.index << " (" << g.label() << ") has no completed member\n";
      continue;
    }
    std::vector<std::unique_ptr<RunFolder>> runs;
    std::vector<const RunFolder*> members;
    for (const EnsembleMember* m : done) {
      runs.push_back(std::make_unique<RunFolder>(read_run_folder(ensemble_dir + "/" + m->run_folder)));
      members.push_back(runs.back().get());
    }
    const std::string out = ensemble_dir + "/" + group_folder(g.index);
    fs::create_directories(out);
    write_timeseries_aggregate(out + "/timeseries.csv", aggregate_timeseries(members));
    write_measure_aggregate(out + "/measures.csv", aggregate_measures(members));
    write_psd_aggregate(out + "/psd.csv", members, 20);
    ++aggregated;
  }
  groups.flush();
  if (make_plots && aggregated > 0)
    reference::run_plot_script("plot_ensemble.py", {ensemble_dir + "/aggregate"}, log);
  return aggregated;
}

}  // namespace afloc::analysis
