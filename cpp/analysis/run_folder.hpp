#pragma once
// Reader of a run folder as written by `run` (docs/architecture.md, "Run folder contract").
// Columns are looked up by name; missing optional files are reported as empty.
#include <map>
#include <string>
#include <vector>

#include "core/real.hpp"

namespace afloc::analysis {

/// A CSV table: column names and numeric columns of equal length.
struct Table {
  std::vector<std::string> names;                 ///< header, in file order
  std::map<std::string, std::vector<Real>> columns;  ///< by name
  /// True when the column exists.
  bool has(const std::string& name) const { return columns.count(name) != 0; }
  /// The column; throws afloc::InputError naming the file's columns when it is missing.
  const std::vector<Real>& at(const std::string& name) const;
  /// Number of rows.
  std::size_t rows() const;
};

/// One floc of a PSD snapshot (psd/psd_NNNNNN.csv row).
struct FlocRecord {
  long floc_id = 0;                ///< floc id
  long primaries = 0;              ///< primaries in the floc (singlets: 1)
  Real radius_m = 0;               ///< floc radius R_F as defined by the run (m)
  Real radius_over_Rp = 0;         ///< R_F / R_p
};

/// One PSD snapshot.
struct PsdSnapshot {
  int index = 0;                   ///< NNNNNN of the file name
  Real time_s = 0;                 ///< from the "# time_s = T" first line
  std::vector<FlocRecord> flocs;   ///< one per floc
};

/// Everything compare needs from a run folder.
struct RunFolder {
  std::string path;                          ///< the folder
  std::map<std::string, std::string> scene;  ///< scene.txt key = value
  Table timeseries;                          ///< timeseries.csv (empty when absent)
  std::vector<PsdSnapshot> psd;              ///< psd/*.csv sorted by time
  std::vector<std::string> fluid_files;      ///< fluid/fluid_NNNNNN.vtr sorted

  /// A numeric scene value; throws afloc::InputError when absent or not a number.
  Real scene_value(const std::string& key) const;
  /// A numeric scene value or `fallback` when absent.
  Real scene_value_or(const std::string& key, Real fallback) const;
};

/// Reads scene.txt, timeseries.csv, psd/ and the list of fluid files. Throws afloc::InputError
/// when the folder or scene.txt is missing or a file is malformed (file and line named).
RunFolder read_run_folder(const std::string& path);

/// Parses a CSV file with one header line (lines starting with '#' skipped).
Table read_csv_table(const std::string& file);

/// Parses one PSD snapshot file.
PsdSnapshot read_psd_snapshot(const std::string& file);

}  // namespace afloc::analysis
