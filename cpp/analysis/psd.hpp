#pragma once
// Floc measures of one PSD snapshot (Eq 21-22, singlets count as flocs of one primary:
// notes item 9) and histograms of R_F/R_p. The radius is the run's `radius_over_Rp` column;
// its definition (gyration or equivalent-area) is set by the run.
#include <vector>

#include "analysis/run_folder.hpp"
#include "core/real.hpp"

namespace afloc::analysis {

/// Eq 21 and Eq 22 of one snapshot.
struct SnapshotMeasures {
  Real time_s = 0;                  ///< snapshot time
  long floc_count = 0;              ///< N_F
  Real mean_radius_over_Rp = 0;     ///< Eq 21: sum_i R_Fi / N_F / R_p
  Real mean_radius_standard_error = 0;  ///< sd(R_F/R_p) / sqrt(N_F): sampling error of Eq 21
  Real mean_primaries_per_floc = 0; ///< Eq 22: sum_i n_p-Fi / N_F
  long max_primaries = 0;           ///< largest floc
};

/// Eq 21-22 of a snapshot; an empty snapshot gives floc_count 0 and zero means.
SnapshotMeasures measure_snapshot(const PsdSnapshot& s);

/// R_F/R_p of every floc of a snapshot.
std::vector<Real> radii_over_Rp(const PsdSnapshot& s);

/// A PSD sample with the smallest flocs set apart: a singlet has R_F = R_p exactly (both radius
/// definitions) and a dimer of touching primaries R_F = sqrt(2) R_p (gyration radius), point
/// masses that no continuous size distribution has; the distributions are fitted to the flocs
/// of at least min_primaries primaries and the rest is counted.
struct SplitSample {
  std::vector<Real> fitted;      ///< R_F/R_p of the flocs of >= min_primaries primaries
  long floc_count = 0;           ///< all flocs, singlets included (N_F of Eq 21)
  long excluded_count = 0;       ///< flocs of fewer than min_primaries primaries
  long singlet_count = 0;        ///< flocs of one primary
  long dimer_count = 0;          ///< flocs of two primaries
  long min_primaries = 2;        ///< the split
  /// Singlets over all flocs (number fraction), NaN for an empty sample.
  Real singlet_fraction() const;
  /// Dimers over all flocs (number fraction), NaN for an empty sample.
  Real dimer_fraction() const;
};

/// Splits the flocs of a snapshot (or of several, appended) at min_primaries (>= 2; compare uses
/// CompareOptions::psd_min_primaries).
SplitSample split_singlets(const std::vector<FlocRecord>& flocs, long min_primaries);

/// A histogram with `edges.size() - 1` bins.
struct Histogram {
  std::vector<Real> edges;              ///< bin edges (R_F/R_p), ascending
  std::vector<long> counts;             ///< flocs per bin
  std::vector<Real> frequency_percent;  ///< 100 counts / total
  std::vector<Real> density;            ///< counts / (total * bin width): compares with a pdf
};

/// Histogram of `values` on `bins` equal bins over [lo, hi]; values outside fall in the end bins.
Histogram make_histogram(const std::vector<Real>& values, int bins, Real lo, Real hi);

/// Indices of `count` snapshots spread evenly over the run (first and last included), or the
/// ones nearest to each of `times_s` when that is not empty.
std::vector<std::size_t> choose_snapshots(const std::vector<PsdSnapshot>& psd, int count,
                                          const std::vector<Real>& times_s);

}  // namespace afloc::analysis
