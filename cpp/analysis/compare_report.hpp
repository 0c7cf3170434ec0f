#pragma once
// The `compare` report (DEM against Chimmili's model and the population balance) and the
// velocity sweep (paper Figures 8-13). Data goes out as Markdown and CSV; PNG figures are made
// by scripts/plots/*.py when python3-matplotlib is present, otherwise a message says how.
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "reference/aggregation_kernels.hpp"
#include "reference/breakage_models.hpp"
#include "analysis/chimmili_fit.hpp"
#include "analysis/collision_rates.hpp"
#include "analysis/equilibrium.hpp"
#include "analysis/distribution_fit.hpp"
#include "analysis/fractal_dimension.hpp"
#include "analysis/measured_kernels.hpp"
#include "analysis/psd.hpp"
#include "analysis/run_folder.hpp"
#include "core/real.hpp"

namespace afloc::analysis {

/// Choices of the analysis (defaults are those of `asphaltene-floc compare`).
struct CompareOptions {
  std::vector<Real> psd_times_s;   ///< PSD times to show; empty: psd_snapshot_count spread evenly
  int psd_snapshot_count = 5;      ///< snapshots shown when psd_times_s is empty
  int histogram_bins = 20;         ///< bins of the PSD histograms (equal width in R_F/R_p)
  Real fractal_t_min_s = 0;        ///< Eq 23 window start (s)
  Real fractal_t_max_s = std::numeric_limits<Real>::infinity();  ///< Eq 23 window end (s)
  FractalValidity fractal_validity;  ///< when an Eq 23 fit is valid (smallest flocs, fewest points, largest se)
  long psd_min_primaries = 3;      ///< PSD fits use the flocs of at least this many primaries (singlets, R_F = R_p,
                                   ///< and dimers, R_F = sqrt 2 R_p, are point masses: docs/analysis.md)
  int ks_bootstrap_replicates = 199;  ///< parametric-bootstrap replicates of each KS p-value (0: none)
  bool run_population_balance = true;  ///< fit and show the population balance
  int pbe_max_classes = 300;       ///< cap on the population balance's classes
  bool measured_kernels = true;    ///< measure kernels from floc_events.csv and predict with them
  Real kernel_bin_ratio = 1.5;     ///< size bins of the measured kernels: e_{k+1} = max(e_k + 1, ceil(r e_k))
  bool make_plots = true;          ///< call the plotting scripts
  /// The population balance beside the DEM (the case's &reference group): its kernel, its
  /// breakage selection (prefactor A fitted by least squares for power_law and linear_bonds)
  /// and its daughters. Defaults: orthokinetic, S_i = A gamma (R_i/R_p), uniform.
  reference::AggregationKernelSpec pbe_aggregation;
  reference::BreakageSelectionSpec pbe_breakage = default_pbe_breakage();
  reference::DaughterSpec pbe_daughters;
  static reference::BreakageSelectionSpec default_pbe_breakage() {
    reference::BreakageSelectionSpec b;
    b.name = "power_law";
    b.shear_exponent = 1;
    b.size_exponent = 1;
    return b;
  }
  /// Standard errors of the mean-radius curve to weight the Chimmili fit with, one per curve
  /// point (an ensemble's seed-to-seed errors); empty: the run's own sampling errors.
  std::vector<Real> mean_radius_se;
};

/// PSD analysis of one snapshot (or of pooled snapshots).
struct PsdAnalysis {
  Real time_s = 0;                 ///< snapshot time (pooled: the last)
  bool pooled = false;             ///< several snapshots pooled (flocs repeat: no KS p-value)
  std::vector<Real> all_radii;     ///< R_F/R_p of every floc, singlets included (the histograms)
  SplitSample split;               ///< the fitted flocs (>= psd_min_primaries primaries) and the counts set apart
  DistributionChoice fits;         ///< ML fits of split.fitted and the AIC choice
};

/// Population balance fitted to the DEM curve (fragmentation prefactor A only).
struct PbeComparison {
  bool ok = false;                     ///< false: skipped or failed (message says)
  std::string message;                 ///< what was done or why not
  int classes = 0;                     ///< N
  Real fractal_dimension = 0;          ///< d_f of the collision radius (from Eq 23)
  Real collision_efficiency = 0;       ///< beta used (measured when available)
  Real fragmentation_prefactor = 0;    ///< fitted A in S_i = A gamma (R_i/R_p)
  std::vector<Real> mean_radius_over_Rp;   ///< at the DEM times
  std::vector<Real> mean_primaries;        ///< at the DEM times
};

/// Error measures of a model curve against the DEM curve.
struct ErrorMeasures {
  Real rmse = 0;                   ///< sqrt(mean (DEM - model)^2), R_F/R_p
  Real max_abs = 0;                ///< max |DEM - model|
  Real mean_relative = 0;          ///< mean |DEM - model| / DEM
  Real r_squared = 0;              ///< 1 - SSR/SST
  Real mean_residual_early = 0;    ///< mean DEM - model over the first third of the time span
  Real mean_residual_middle = 0;   ///< over the middle third
  Real mean_residual_late = 0;     ///< over the last third
};

/// Everything the report shows for one run.
struct RunAnalysis {
  std::string run_dir;                   ///< input
  std::string curve_source;              ///< "psd snapshots (Eq 21-22)" or "timeseries.csv"
  Real primary_radius_m = 0;             ///< R_p (scene)
  Real shear_rate_1_per_s = 0;           ///< gamma (scene mean_shear_rate_1_per_s)
  Real volume_fraction = 0;              ///< phi (scene volume_fraction)
  Real bulk_velocity_m_per_s = 0;        ///< U (scene, 0 if absent)
  Real measured_collision_efficiency = std::numeric_limits<Real>::quiet_NaN();  ///< DEM beta
  std::string measured_beta_source;      ///< where it came from (which contacts it counts)
  /// every new contact and the first contact per encounter against Eq 16, and beta per each
  CollisionRates collision_rates;
  std::vector<Real> time_s;              ///< DEM curve times
  std::vector<Real> mean_radius_over_Rp; ///< Eq 21
  std::vector<Real> mean_primaries;      ///< Eq 22
  std::vector<Real> mean_radius_se;      ///< standard error of each Eq 21 mean (floor 1e-3 of it); empty from timeseries.csv
  /// Dynamic equilibrium of the mean R_F/R_p (docs/analysis.md "Dynamic equilibrium"), judged on
  /// timeseries.csv (many more points than the PSD snapshots) or, without it, on the curve above.
  EquilibriumVerdict equilibrium;
  std::string equilibrium_source;        ///< which series it was judged on
  ChimmiliFit chimmili_fit;              ///< fitted R_eq, beta (weighted by mean_radius_se)
  std::vector<Real> chimmili_fit_curve;  ///< Eq 20 with the fit, at time_s
  bool prediction_ok = false;            ///< a measured beta was available
  Real prediction_equilibrium_over_Rp = 0;  ///< R_eq/R_p of the prediction (DEM plateau)
  std::vector<Real> chimmili_prediction_curve;  ///< Eq 20 with measured beta, at time_s
  FractalFit fractal;                    ///< Eq 23 over time (ok only inside its validity window)
  FractalFit fractal_per_floc;           ///< Eq 23 over the flocs of the last snapshot
  FractalFit fractal_dimension;          ///< the d_f reported and used: per floc if determined, else the time series,
                                         ///< else not ok with both reasons in its message
  std::vector<long> last_snapshot_primaries;  ///< primaries of every floc of the last snapshot
  std::vector<PsdAnalysis> psd;          ///< chosen snapshots
  PsdAnalysis steady_psd;                ///< pooled flocs of the last fifth of the run
  PbeComparison pbe;                     ///< population balance
  MeasuredKernels measured;              ///< kernels measured from the event log
  MeasuredPrediction measured_prediction;  ///< population balance with them (no fitted parameter)
  ErrorMeasures fit_errors, prediction_errors, pbe_errors, measured_errors;  ///< against the DEM curve (R_F/R_p)
  ErrorMeasures measured_primaries_errors;  ///< measured-kernel prediction against the DEM's mean primaries (Eq 22)
};

/// Seed-to-seed statistics of an ensemble group's analysed curves (one entry per curve point).
struct EnsembleBands {
  std::size_t members = 0;                       ///< completed members analysed
  std::vector<Real> radius_mean, radius_se, radius_lo95, radius_hi95;        ///< Eq 21, over seeds
  std::vector<Real> primaries_mean, primaries_se, primaries_lo95, primaries_hi95;  ///< Eq 22
  Real fractal_mean = 0, fractal_se = 0, fractal_lo95 = 0, fractal_hi95 = 0;   ///< d_f of each member (RunAnalysis::fractal_dimension; NaN where not determined)
  std::size_t fractal_members = 0;               ///< members whose d_f is determined
};

/// One parameter group of an ensemble, analysed: the pooled run and the bands over seeds.
struct EnsembleGroupAnalysis {
  std::string label;     ///< the group's swept values
  int group = 0;         ///< its index
  RunAnalysis pooled;    ///< analyse_run of the members' flocs pooled per snapshot
  EnsembleBands bands;   ///< over seeds, at pooled.time_s
};

/// Analyses every group of an ensemble folder that has a completed member.
std::vector<EnsembleGroupAnalysis> analyse_ensemble(const std::string& ensemble_dir, const CompareOptions& options);

/// Analyses a run folder (no files written).
RunAnalysis analyse_run(const RunFolder& run, const CompareOptions& options);

/// Error measures of `model` against `dem` over `time_s`.
ErrorMeasures error_measures(const std::vector<Real>& time_s, const std::vector<Real>& dem,
                             const std::vector<Real>& model);

/// `asphaltene-floc compare RUN [--out DIR]`: writes compare.md, *.csv and PNG figures into
/// out_dir ("" = RUN/compare). Returns 0 on success, 1 on bad input (message in `log`).
/// RUN may be an ensemble folder (docs/ensembles.md): one report per parameter group in
/// out_dir/gNN ("" = RUN/compare/gNN), on the members' flocs pooled, with the seed-to-seed 95 %
/// band of the curves (compare_bands.csv) and the fit weighted by the seed standard errors.
int run_compare(const std::string& run_dir, const std::string& out_dir, std::ostream& log);
/// Same with explicit options.
int run_compare(const std::string& run_dir, const std::string& out_dir, std::ostream& log,
                const CompareOptions& options);

/// `asphaltene-floc sweep RUN...`: Figures 8-13 from several runs at different bulk
/// velocities (scene bulk_velocity_m_per_s). Writes sweep.md, sweep_*.csv and PNGs into
/// out_dir ("" = ./sweep). Returns 0 on success, 1 on bad input. A RUN that is an ensemble
/// folder gives one sweep point per parameter group, with 95 % bands over its seeds (the
/// *_lo95 / *_hi95 columns; NaN for a plain run folder).
int run_sweep(const std::vector<std::string>& run_dirs, const std::string& out_dir, std::ostream& log);

}  // namespace afloc::analysis
