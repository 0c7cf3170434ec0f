#pragma once
// Statistics over the seeds of an ensemble (docs/ensembles.md, "Aggregated files"): for each
// value, the mean over the n members, its standard error s / sqrt(n) (s the sample standard
// deviation, n - 1 in its denominator) and the 95 % confidence band of the mean,
// mean +- t_{0.975, n-1} s / sqrt(n) (Student's t: the members are independent samples of the
// same random process). The band therefore narrows as 1/sqrt(n).
#include <string>
#include <vector>

#include "analysis/run_folder.hpp"
#include "core/real.hpp"

namespace afloc::analysis {

/// Mean, standard error and 95 % band of one quantity over the members.
struct SampleStatistics {
  std::size_t count = 0;  ///< finite values used (NaN values, e.g. a column a member does not fill, are left out)
  Real mean = 0;          ///< NaN when count = 0
  Real standard_error = 0;  ///< NaN when count < 2
  Real lower_95 = 0;      ///< mean - t se (NaN when count < 2)
  Real upper_95 = 0;      ///< mean + t se
};

/// Statistics of the finite entries of values.
SampleStatistics sample_statistics(const std::vector<Real>& values);

/// Time-series columns aggregated over members that share their time rows.
struct TimeSeriesAggregate {
  std::vector<Real> time_s;                               ///< the shared times
  std::vector<std::string> columns;                       ///< aggregated columns, in file order
  std::vector<std::vector<SampleStatistics>> statistics;  ///< [column][row]
  std::size_t members = 0;                                ///< members aggregated
};

/// Columns left out of the aggregate: the time (shared) and the wall time, which measures the
/// machine, not the process simulated (and would make two identical ensembles differ).
bool is_aggregated_column(const std::string& name);

/// Aggregates timeseries.csv of the members; InputError when their time rows differ (member
/// folder and row named) or a member lacks a column of the first.
TimeSeriesAggregate aggregate_timeseries(const std::vector<const RunFolder*>& members);

/// Writes time_s, members, then for each column c: c_mean, c_se, c_lo95, c_hi95 (shortest
/// round-trip numbers, so identical inputs give identical files).
void write_timeseries_aggregate(const std::string& path, const TimeSeriesAggregate& a);

/// Per-member scalar measures aggregated over seeds (summary.csv of a group).
struct MeasureAggregate {
  std::vector<std::string> names;             ///< measure names
  std::vector<SampleStatistics> statistics;   ///< one per name
};

/// Floc measures of each member reduced to scalars and aggregated: the final row of the
/// R_F/R_p (Eq 21), n_pF (Eq 22), floc count and beta columns, the Eq 23 fractal dimension of
/// each member's curve, and the PSD-based mean radius of the last snapshot.
MeasureAggregate aggregate_measures(const std::vector<const RunFolder*>& members);

/// Writes measure, members, mean, se, lo95, hi95: one row per measure (the name in the first
/// column as text).
void write_measure_aggregate(const std::string& path, const MeasureAggregate& a);

/// PSD snapshots of the members at the same times: per snapshot and R_F/R_p bin, the frequency
/// (%) of each member aggregated over seeds, and the pooled frequency of all members' flocs.
/// Bins: `bins` equal bins on [0, 1.05 max R_F/R_p over all members and times].
/// Writes snapshot, time_s, bin_lo_over_Rp, bin_hi_over_Rp, members, frequency_percent_mean,
/// _se, _lo95, _hi95, pooled_count, pooled_frequency_percent; plus rows with snapshot = -1 for
/// the flocs pooled over the last fifth of the run (steady state). Nothing is written when the
/// members have no psd/ snapshots; returns the number of snapshots aggregated.
std::size_t write_psd_aggregate(const std::string& path, const std::vector<const RunFolder*>& members, int bins);

}  // namespace afloc::analysis
