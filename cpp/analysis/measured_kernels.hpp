#pragma once
// Kernels measured by the DEM (docs/reference_models.md "Kernels measured by the DEM"): the
// event log floc_events.csv of a run (flocs/floc_event_log.hpp) is replayed from the run's
// first floc population, which gives the exact number of flocs of every size at every moment.
// With V the domain volume and, for size bins a <= b, the pair exposure
//   E_ab = integral over the run of the number of distinct floc pairs (n_a n_b, or n_a(n_a-1)/2
//          for a = b) dt                                              (s)
// the measured quantities are
//   collision kernel   Q_ab = C_ab V / E_ab,   se = sqrt(C_ab) V / E_ab        (m^3/s)
//   efficiency         alpha_ab = S_ab / C_ab, se = sqrt(alpha (1-alpha) / C_ab)
//   coalescence kernel K_ab = S_ab V / E_ab = alpha_ab Q_ab                    (m^3/s)
//   breakage rate      S_a = B_a / integral n_a dt,  se = sqrt(B_a) / integral n_a dt   (1/s)
//   daughters          the observed splits (s, x - s) of each parent size x
// (C attempts, S coalescences, B splitting breaks; a pair with no event has the one-count
// resolution V/E as its se). These are the rates of the population balance's own convention
// (the 1/2 on like pairs), so they go into it with no fitted parameter.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "analysis/run_folder.hpp"
#include "core/real.hpp"
#include "reference/population_balance.hpp"

namespace afloc::analysis {

/// One row of floc_events.csv.
struct FlocEvent {
  Real time_s = 0;      ///< DEM time of the step
  int event = 0;        ///< 1 collision, 2 break
  long size_i = 0;      ///< collision: first floc; break: the floc (primaries)
  long size_j = 0;      ///< collision: second floc; break: 0
  long fragment_i = 0;  ///< break: one part
  long fragment_j = 0;  ///< break: the other (0: loop bond, the floc stayed whole)
  int outcome = 0;      ///< collision: 1 coalesced / 0 not; break: 1 straining / 2 shearing
};

/// Reads floc_events.csv; InputError naming file:line for a malformed row or bad code.
std::vector<FlocEvent> read_floc_events(const std::string& path);

/// Collision statistics of one pair of size bins.
struct MeasuredPair {
  int bin_a = 0, bin_b = 0;             ///< bin indices, a <= b
  std::uint64_t attempts = 0;           ///< C_ab
  std::uint64_t coalesced = 0;          ///< S_ab
  Real exposure_s = 0;                  ///< E_ab: pair-count integral, s
  Real collision_kernel_m3_per_s = 0;   ///< Q_ab
  Real collision_kernel_se = 0;         ///< its standard error (Poisson)
  Real efficiency = 0;                  ///< alpha_ab (NaN with no attempt)
  Real efficiency_se = 0;               ///< binomial standard error
  Real coalescence_kernel_m3_per_s = 0; ///< K_ab = alpha Q
  Real coalescence_kernel_se = 0;       ///< Poisson on S_ab
};

/// Breakage statistics of one size bin.
struct MeasuredBreakage {
  int bin = 0;
  std::uint64_t splits = 0;             ///< B_a: breaks that split a floc of this bin
  std::uint64_t loop_breaks = 0;        ///< breaks of a bond on a loop (no split)
  std::uint64_t straining = 0, shearing = 0;  ///< all breaks by mode
  Real floc_exposure_s = 0;             ///< integral of the bin's floc count, s
  Real rate_1_per_s = 0;                ///< S_a
  Real rate_se = 0;                     ///< its standard error (Poisson; one-count resolution at 0)
};

/// Everything measured from one run's event log.
struct MeasuredKernels {
  bool ok = false;                      ///< false: no log, or nothing to measure (message says)
  std::string message;
  Real volume_m3 = 0;                   ///< V = primaries v_p / phi (scene.txt)
  Real start_time_s = 0, end_time_s = 0;  ///< the replayed span
  std::vector<long> bin_edges;          ///< bin a = [edges[a], edges[a+1]) in primaries
  std::vector<MeasuredPair> pairs;      ///< every pair of bins with exposure
  std::vector<MeasuredBreakage> breakage;  ///< every bin with exposure
  std::map<long, std::vector<Real>> splits;  ///< parent -> counts of the smaller part s = 1..parent/2
  std::uint64_t attempts = 0, coalesced = 0, breaks = 0, splitting_breaks = 0;  ///< log totals
  /// The DEM's own counters at the end (timeseries.csv), -1 when absent.
  long dem_attempts = -1, dem_coalesced = -1, dem_breaks = -1;
  /// Counts the measured kernels give back, sum over bins of rate x exposure (must equal the log's).
  Real kernel_attempts = 0, kernel_coalesced = 0, kernel_splits = 0;
  /// Snapshots whose floc sizes the replay reproduced exactly, of those it spanned.
  int snapshots_matched = 0, snapshots_checked = 0;
  std::string first_mismatch;           ///< the first snapshot that differed (empty if none)
  long largest_size = 1;                ///< largest floc seen in the replay
  /// Initial floc counts by size (index = primaries), from the first snapshot or all singlets.
  std::vector<Real> initial_counts;
};

/// Geometric bin edges 1, 2, ... with e_{k+1} = max(e_k + 1, ceil(r e_k)) covering `largest`.
std::vector<long> size_bin_edges(long largest, Real ratio);

/// Replays RUN/floc_events.csv against the run's snapshots and counters; bins of ratio
/// `bin_ratio` (> 1) up to the run's largest floc, or up to `bin_largest` when that is larger
/// (so several runs share their bins). Not ok (with a message) when the log is missing.
MeasuredKernels measure_kernels(const RunFolder& run, Real bin_ratio = 1.5, long bin_largest = 0);

/// The members of an ensemble group pooled: counts and exposures per unit volume add, so
/// Q = sum C / sum (E/V), S = sum B / sum (floc exposure); the first populations add (volume
/// sum V). Members must share their bins and start time (InputError otherwise); members that
/// are not ok are left out (not ok if none is).
MeasuredKernels pool_measured(const std::vector<MeasuredKernels>& members);

/// The population-balance model of the measurement: coalescence kernel K (efficiency 1),
/// breakage rate S per bin and the observed daughter splits (uniform for unobserved parents).
/// Bins or bin pairs with no exposure take the nearest measured one (in bin index).
reference::PopulationBalanceModel measured_model(const MeasuredKernels& m);

/// The prediction from measured kernels: the discrete population balance from the run's first
/// population, at the given times.
struct MeasuredPrediction {
  bool ok = false;
  std::string message;
  int classes = 0;
  std::vector<Real> mean_primaries;        ///< Eq 22 form, at the times
  std::vector<Real> mean_radius_over_Rp;   ///< Eq 21 form with R = R_p k^(1/d_f)
  std::vector<std::vector<Real>> number_density;  ///< per time, per class (1/m^3)
};
MeasuredPrediction predict_from_measured(const MeasuredKernels& m, const std::vector<Real>& times_s,
                                         Real fractal_dimension, int max_classes);

}  // namespace afloc::analysis
