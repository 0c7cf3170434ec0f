#include "analysis/compare_report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "analysis/ensemble_folder.hpp"
#include "analysis/ensemble_statistics.hpp"
#include "analysis/special_functions.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "reference/chimmili_model.hpp"
#include "reference/plot_script.hpp"
#include "reference/population_balance.hpp"

namespace fs = std::filesystem;

namespace afloc::analysis {

namespace {

constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();

// The DEM's collision efficiency: the last positive `collision_efficiency` of timeseries.csv
// (successes over attempts as the run counts them), else sums of the attempt/success columns.
void measured_beta(const RunFolder& run, RunAnalysis& a) {
  const Table& ts = run.timeseries;
  if (ts.has("collision_efficiency")) {
    const auto& c = ts.at("collision_efficiency");
    for (auto it = c.rbegin(); it != c.rend(); ++it)
      if (*it > 0 && *it <= 1) {
        a.measured_collision_efficiency = *it;
        a.measured_beta_source =
            "timeseries.csv collision_efficiency, last positive value: successes over the contacts the "
            "run judged (&coalescence test_at: every new contact, or the first contact of each encounter)";
        return;
      }
  }
  if (ts.has("collision_attempts") && ts.has("collision_successes")) {
    Real att = 0, suc = 0;
    for (Real v : ts.at("collision_attempts")) att += v;
    for (Real v : ts.at("collision_successes")) suc += v;
    if (att > 0 && suc > 0) {
      a.measured_collision_efficiency = suc / att;
      a.measured_beta_source = "timeseries.csv sum(collision_successes) / sum(collision_attempts)";
    }
  }
}

std::vector<Real> chimmili_curve(const reference::ChimmiliParameters& p, const std::vector<Real>& t) {
  std::vector<Real> y;
  for (Real ti : t) y.push_back(reference::chimmili_radius_m(p, ti) / p.primary_radius_m);
  return y;
}

// PSD fits of a snapshot's flocs (or of pooled snapshots): singlets set apart, ML fits of the
// rest, bootstrap KS p-values only for one snapshot (pooled snapshots repeat the same flocs, so
// the pooled sample is not independent and a p-value would be too small).
PsdAnalysis analyse_sample(Real time_s, const std::vector<FlocRecord>& flocs, bool pooled, const CompareOptions& o) {
  PsdAnalysis p;
  p.time_s = time_s;
  p.pooled = pooled;
  for (const auto& f : flocs) p.all_radii.push_back(f.radius_over_Rp);
  p.split = split_singlets(flocs, o.psd_min_primaries);
  p.fits = choose_distribution(p.split.fitted, pooled ? 0 : o.ks_bootstrap_replicates,
                               0x5eed + static_cast<std::uint64_t>(p.split.fitted.size()));
  return p;
}

// Population balance with beta and d_f from the run, fragmentation S_i = A gamma (R_i/R_p):
// A is the one free parameter, fitted by golden-section search on log10 A to the DEM mean
// radius (least squares).
PbeComparison compare_population_balance(const RunAnalysis& a, long max_primaries, int max_classes,
                                         const CompareOptions& options) {
  PbeComparison c;
  if (!a.fractal_dimension.ok) {
    c.message = "skipped: d_f, which sets the collision radius, is not determined (" + a.fractal_dimension.message + ")";
    return c;
  }
  if (!(a.shear_rate_1_per_s > 0) || !(a.volume_fraction > 0)) {
    c.message = "skipped: gamma or phi is zero";
    return c;
  }
  reference::PopulationBalanceParameters p;
  p.grid.largest_size = std::clamp<long>(2 * max_primaries, 20, max_classes);
  p.physics.primary_radius_m = a.primary_radius_m;
  p.physics.fractal_dimension = std::clamp(a.fractal_dimension.fractal_dimension, 1.0, 3.0);
  p.physics.shear_rate_1_per_s = a.shear_rate_1_per_s;
  const bool have_beta = std::isfinite(a.measured_collision_efficiency);
  p.efficiency.value = have_beta ? a.measured_collision_efficiency
                                 : std::clamp(a.chimmili_fit.collision_efficiency, 0.0, 1.0);
  const std::string kept_collision_count_note =
      options.pbe_aggregation.collision_count == reference::CollisionCount::strict_pairs ? "strict pair count"
                                                                                        : "Levich's count";
  p.aggregation = options.pbe_aggregation;
  p.breakage = options.pbe_breakage;
  p.daughters = options.pbe_daughters;
  // A is fitted where the selection has one; a tabulated or absent selection is taken as given
  const bool fit_prefactor = p.breakage.name == "power_law" || p.breakage.name == "linear_bonds";
  const Real n0 = a.volume_fraction / (4.0 / 3.0 * kPi * std::pow(a.primary_radius_m, 3));
  reference::CvodeOptions o;
  o.relative_tolerance = 1e-6;
  o.absolute_tolerance = 1e-12;
  auto solve = [&](Real log10_A, std::vector<Real>& r, std::vector<Real>& np) {
    if (fit_prefactor) p.breakage.prefactor = std::pow(10.0, log10_A);
    const reference::PopulationBalance pbe(p);
    auto h = pbe.solve(pbe.monodisperse(n0), a.time_s, o);
    r.clear();
    np.clear();
    for (const auto& n : h.number_density) {
      r.push_back(reference::mean_radius_over_primary(n, p.physics.fractal_dimension));
      np.push_back(reference::mean_primaries_per_floc(n));
    }
  };
  auto ssr = [&](Real log10_A) {
    std::vector<Real> r, np;
    try {
      solve(log10_A, r, np);
    } catch (const NumericalFailure&) {
      return std::numeric_limits<Real>::infinity();
    }
    Real s = 0;
    for (std::size_t i = 0; i < r.size(); ++i) s += (r[i] - a.mean_radius_over_Rp[i]) * (r[i] - a.mean_radius_over_Rp[i]);
    return s;
  };
  // Golden section on log10 A in [low, high]: S_i/(gamma) from 1e-8 (no breakage) to 10
  // (breakage dominates).
  constexpr int kLog10Low = -8, kLog10High = 1;
  const Real g = (std::sqrt(5.0) - 1) / 2;
  Real lo = kLog10Low, hi = kLog10High, x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  Real f1 = ssr(x1), f2 = ssr(x2);
  for (int it = 0; it < (fit_prefactor ? 30 : 0); ++it) {
    if (f1 < f2) {
      hi = x2; x2 = x1; f2 = f1; x1 = hi - g * (hi - lo); f1 = ssr(x1);
    } else {
      lo = x1; x1 = x2; f1 = f2; x2 = lo + g * (hi - lo); f2 = ssr(x2);
    }
  }
  Real best = f1 < f2 ? x1 : x2, ssr_best = std::min(f1, f2);
  // Is A determined? The 95 % profile-likelihood band of a one-parameter least-squares fit:
  // SSR(A) <= SSR_min (1 + t_{0.975, m-1}^2 / (m - 1)) (the criterion of the Chimmili fit,
  // docs/analysis.md). If an end of the search range lies inside it, the DEM curve cannot tell
  // A from that end: at 1e-8 breakage is too slow to show in the run's time span, and A is
  // only bounded from above. The ends are evaluated too because SSR(log A) need not be
  // unimodal: the golden section can settle on a local minimum worse than an end. (The
  // residuals of a time series are correlated, so the true band is wider: an A reported as
  // determined may still be loose; one reported as not determined is not.)
  bool lower_end_fits = false, upper_end_fits = false;
  const auto points = static_cast<Real>(a.mean_radius_over_Rp.size());
  if (fit_prefactor && points > 2 && std::isfinite(ssr_best)) {
    const Real ssr_lower_end = ssr(kLog10Low), ssr_upper_end = ssr(kLog10High);
    if (ssr_lower_end < ssr_best) {
      best = kLog10Low;
      ssr_best = ssr_lower_end;
    }
    if (ssr_upper_end < ssr_best) {
      best = kLog10High;
      ssr_best = ssr_upper_end;
    }
    const Real t = student_t_quantile(0.975, points - 1);
    const Real band = ssr_best * (1 + t * t / (points - 1));
    lower_end_fits = ssr_lower_end <= band;
    upper_end_fits = ssr_upper_end <= band;
  }
  if (!std::isfinite(ssr_best)) {
    c.message = "population balance failed for every fragmentation prefactor tried";
    return c;
  }
  solve(best, c.mean_radius_over_Rp, c.mean_primaries);
  c.ok = true;
  c.classes = static_cast<int>(p.grid.largest_size);
  c.fractal_dimension = p.physics.fractal_dimension;
  c.collision_efficiency = p.efficiency.value;
  c.fragmentation_prefactor = p.breakage.prefactor;
  c.message = std::string(fit_prefactor ? "fragmentation prefactor A fitted (golden section, least squares)"
                                         : "breakage as given (nothing fitted)") +
              (lower_end_fits ? "; A is not determined from below: A = 1e" + std::to_string(kLog10Low) +
                                    ", the lower end of the search range (breakage too slow to show), fits "
                                    "within the 95 % profile-likelihood band, so the DEM curve bounds A only "
                                    "from above"
                              : std::string()) +
              (upper_end_fits ? "; A is not determined from above: A = 1e" + std::to_string(kLog10High) +
                                    ", the upper end of the search range, fits within the 95 % "
                                    "profile-likelihood band"
                              : std::string()) +
              "; beta " + (have_beta ? "measured by the DEM" : "from the Chimmili fit (no measured beta)") +
              "; kernel " + p.aggregation.name + " (" + kept_collision_count_note + "); breakage " +
              p.breakage.name + ", daughters " + p.daughters.name + " (&reference)";
  return c;
}

std::string fmt(Real v, int precision = 4) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::setprecision(precision) << v;
  return s.str();
}

}  // namespace

ErrorMeasures error_measures(const std::vector<Real>& t, const std::vector<Real>& dem,
                             const std::vector<Real>& model) {
  ErrorMeasures e;
  const std::size_t n = std::min({t.size(), dem.size(), model.size()});
  if (n == 0) return e;
  Real ssr = 0, mean = 0, rel = 0;
  for (std::size_t i = 0; i < n; ++i) mean += dem[i];
  mean /= static_cast<Real>(n);
  Real sst = 0;
  const Real t0 = t.front(), span = t[n - 1] - t.front();
  Real sum[3] = {0, 0, 0};
  int cnt[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const Real r = dem[i] - model[i];
    ssr += r * r;
    sst += (dem[i] - mean) * (dem[i] - mean);
    e.max_abs = std::max(e.max_abs, std::abs(r));
    rel += dem[i] != 0 ? std::abs(r) / std::abs(dem[i]) : 0;
    const int third = span > 0 ? std::min(2, static_cast<int>(3 * (t[i] - t0) / span)) : 0;
    sum[third] += r;
    cnt[third]++;
  }
  e.rmse = std::sqrt(ssr / static_cast<Real>(n));
  e.mean_relative = rel / static_cast<Real>(n);
  e.r_squared = sst > 0 ? 1 - ssr / sst : kNaN;
  e.mean_residual_early = cnt[0] ? sum[0] / cnt[0] : kNaN;
  e.mean_residual_middle = cnt[1] ? sum[1] / cnt[1] : kNaN;
  e.mean_residual_late = cnt[2] ? sum[2] / cnt[2] : kNaN;
  return e;
}

RunAnalysis analyse_run(const RunFolder& run, const CompareOptions& options) {
  RunAnalysis a;
  a.run_dir = run.path;
  a.primary_radius_m = run.scene_value("primary_radius_m");
  a.shear_rate_1_per_s = run.scene_value("mean_shear_rate_1_per_s");
  a.volume_fraction = run.scene_value("volume_fraction");
  a.bulk_velocity_m_per_s = run.scene_value_or("bulk_velocity_m_per_s", 0.0);
  long max_primaries = 1;
  if (!run.psd.empty()) {
    a.curve_source = "psd snapshots (Eq 21-22)";
    for (const auto& s : run.psd) {
      const auto m = measure_snapshot(s);
      if (m.floc_count == 0) continue;
      a.time_s.push_back(m.time_s);
      a.mean_radius_over_Rp.push_back(m.mean_radius_over_Rp);
      a.mean_primaries.push_back(m.mean_primaries_per_floc);
      a.mean_radius_se.push_back(std::max(m.mean_radius_standard_error, 1e-3 * m.mean_radius_over_Rp));
      max_primaries = std::max(max_primaries, m.max_primaries);
    }
  } else if (run.timeseries.has("mean_floc_radius_over_Rp")) {
    a.curve_source = "timeseries.csv";
    a.time_s = run.timeseries.at("time_s");
    a.mean_radius_over_Rp = run.timeseries.at("mean_floc_radius_over_Rp");
    a.mean_primaries = run.timeseries.at("mean_primaries_per_floc");
    for (Real v : a.mean_primaries) max_primaries = std::max(max_primaries, static_cast<long>(std::ceil(v * 4)));
  } else {
    throw InputError(run.path + ": neither psd/ snapshots nor timeseries.csv with "
                     "mean_floc_radius_over_Rp: nothing to compare");
  }
  measured_beta(run, a);
  a.collision_rates = measure_collision_rates(run);
  const bool series = run.timeseries.has("mean_floc_radius_over_Rp");
  a.equilibrium_source = series ? "timeseries.csv mean_floc_radius_over_Rp" : a.curve_source + " mean R_F/R_p";
  try {
    a.equilibrium = series ? detect_equilibrium(run.timeseries.at("time_s"), run.timeseries.at("mean_floc_radius_over_Rp"))
                           : detect_equilibrium(a.time_s, a.mean_radius_over_Rp);
  } catch (const std::invalid_argument& e) {  // a series it cannot judge (repeated times, NaN)
    a.equilibrium = EquilibriumVerdict{};
    a.equilibrium.reason = std::string("not determined: ") + e.what();
  }
  reference::ChimmiliParameters fixed;
  fixed.primary_radius_m = a.primary_radius_m;
  fixed.volume_fraction = a.volume_fraction;
  fixed.shear_rate_1_per_s = a.shear_rate_1_per_s;
  if (options.mean_radius_se.size() == a.time_s.size() && !a.time_s.empty()) a.mean_radius_se = options.mean_radius_se;
  a.chimmili_fit = fit_chimmili(a.time_s, a.mean_radius_over_Rp, fixed, a.mean_radius_se);
  if (a.chimmili_fit.ok) {
    // Eq 20 evaluated directly: validate() would refuse beta > 1, which a free fit can reach
    // (the report flags it as unphysical).
    const Real k = 8 * fixed.volume_fraction * fixed.shear_rate_1_per_s * a.chimmili_fit.collision_efficiency / kPi;
    a.chimmili_fit_curve = eq20_curve(a.chimmili_fit.equilibrium_radius_over_Rp, k, a.time_s);
  }
  if (std::isfinite(a.measured_collision_efficiency) && !a.mean_radius_over_Rp.empty()) {
    // Prediction: beta measured by the DEM, R_eq from the DEM plateau; nothing is fitted.
    reference::ChimmiliParameters p = fixed;
    a.prediction_equilibrium_over_Rp = plateau_mean(a.mean_radius_over_Rp);
    p.equilibrium_radius_m = a.prediction_equilibrium_over_Rp * a.primary_radius_m;
    p.collision_efficiency = a.measured_collision_efficiency;
    a.chimmili_prediction_curve = chimmili_curve(p, a.time_s);
    a.prediction_ok = true;
  }
  a.fractal = fit_fractal_dimension_over_time(a.time_s, a.mean_radius_over_Rp, a.mean_primaries,
                                              options.fractal_t_min_s, options.fractal_t_max_s, options.fractal_validity);
  if (!run.psd.empty()) {
    const auto& last = run.psd.back();
    std::vector<long> np;
    for (const auto& f : last.flocs) np.push_back(f.primaries);
    a.fractal_per_floc = fit_fractal_dimension_per_floc(np, radii_over_Rp(last), options.fractal_validity);
    a.fractal_per_floc.window_rule += ", snapshot t = " + fmt(last.time_s) + " s";
    a.last_snapshot_primaries = np;
    for (std::size_t i : choose_snapshots(run.psd, options.psd_snapshot_count, options.psd_times_s))
      a.psd.push_back(analyse_sample(run.psd[i].time_s, run.psd[i].flocs, false, options));
    // Steady state: pool the snapshots of the last fifth of the run's time span.
    const Real t_cut = run.psd.front().time_s + 0.8 * (run.psd.back().time_s - run.psd.front().time_s);
    std::vector<FlocRecord> pooled;
    int pooled_snapshots = 0;
    for (const auto& s : run.psd)
      if (s.time_s >= t_cut) {
        pooled.insert(pooled.end(), s.flocs.begin(), s.flocs.end());
        ++pooled_snapshots;
      }
    a.steady_psd = analyse_sample(run.psd.back().time_s, pooled, pooled_snapshots > 1, options);
  } else {
    a.fractal_per_floc.message = "no psd/ snapshots (per-floc sizes) in the run folder";
  }
  // With the equivalent-area radius the time series is as empty of structure as the per-floc form.
  if (a.fractal_per_floc.message.find("equivalent-area") != std::string::npos) {
    a.fractal.ok = false;
    a.fractal.message = a.fractal_per_floc.message;
  }
  // The d_f reported and used: per floc (each floc its own point, no mixing of sizes) first.
  if (a.fractal_per_floc.ok) {
    a.fractal_dimension = a.fractal_per_floc;
  } else if (a.fractal.ok) {
    a.fractal_dimension = a.fractal;
  } else {
    a.fractal_dimension.ok = false;
    a.fractal_dimension.message = "per floc: " + a.fractal_per_floc.message + "; time series: " + a.fractal.message;
  }
  if (options.run_population_balance)
    a.pbe = compare_population_balance(a, max_primaries, options.pbe_max_classes, options);
  else
    a.pbe.message = "not requested";
  a.fit_errors = error_measures(a.time_s, a.mean_radius_over_Rp, a.chimmili_fit_curve);
  a.prediction_errors = error_measures(a.time_s, a.mean_radius_over_Rp, a.chimmili_prediction_curve);
  a.pbe_errors = error_measures(a.time_s, a.mean_radius_over_Rp, a.pbe.mean_radius_over_Rp);
  if (options.measured_kernels) {
    // Kernels measured by the DEM's event log, fed to the population balance with nothing fitted.
    a.measured = measure_kernels(run, options.kernel_bin_ratio);
    const Real d_f = a.fractal_dimension.ok ? std::clamp(a.fractal_dimension.fractal_dimension, 1.0, 3.0) : 2.0;
    if (a.measured.ok)
      a.measured_prediction = predict_from_measured(a.measured, a.time_s, d_f, options.pbe_max_classes);
    else
      a.measured_prediction.message = a.measured.message;
    a.measured_errors = error_measures(a.time_s, a.mean_radius_over_Rp, a.measured_prediction.mean_radius_over_Rp);
    a.measured_primaries_errors = error_measures(a.time_s, a.mean_primaries, a.measured_prediction.mean_primaries);
  } else {
    a.measured.message = a.measured_prediction.message = "not requested";
  }
  return a;
}

namespace {

Real at_or_nan(const std::vector<Real>& v, std::size_t i) { return i < v.size() ? v[i] : kNaN; }

void write_psd_files(const fs::path& dir, const std::vector<PsdAnalysis>& psd, int bins,
                     const std::string& prefix, const std::string& key_name,
                     const std::vector<Real>& keys) {
  Real hi = 1;
  for (const auto& p : psd)
    for (Real v : p.all_radii) hi = std::max(hi, v);
  hi *= 1.05;
  std::ofstream hist(dir / (prefix + "_histograms.csv"));
  std::ofstream fits(dir / (prefix + "_fits.csv"));
  std::ofstream curves(dir / (prefix + "_fit_curves.csv"));
  hist << key_name << ",bin_lo_over_Rp,bin_hi_over_Rp,count,frequency_percent,density\n";
  fits << key_name << ",distribution,param1_name,param1,param1_se,param2_name,param2,param2_se,"
          "log_likelihood,aic,ks_statistic,ks_p_value,ks_bootstrap_replicates,sample_size,floc_count,"
          "singlet_count,dimer_count,excluded_count,min_primaries,best,ok\n";
  curves << key_name << ",distribution,radius_over_Rp,pdf\n";
  hist << std::setprecision(10);
  fits << std::setprecision(10);
  curves << std::setprecision(8);
  for (std::size_t s = 0; s < psd.size(); ++s) {
    const auto& p = psd[s];
    const Real key = keys[s];
    if (!p.all_radii.empty()) {  // every floc, singlets included: the PSD as the run has it
      const auto h = make_histogram(p.all_radii, bins, 0.0, hi);
      for (int b = 0; b < bins; ++b)
        hist << key << "," << h.edges[b] << "," << h.edges[b + 1] << "," << h.counts[b] << ","
             << h.frequency_percent[b] << "," << h.density[b] << "\n";
    }
    for (std::size_t f = 0; f < p.fits.fits.size(); ++f) {
      const auto& fit = p.fits.fits[f];
      const auto names = parameter_names(fit.distribution);
      fits << key << "," << distribution_name(fit.distribution) << "," << names[0] << ","
           << fit.parameters[0] << "," << fit.standard_errors[0] << "," << names[1] << ","
           << fit.parameters[1] << "," << fit.standard_errors[1] << "," << fit.log_likelihood << ","
           << fit.aic << "," << fit.ks_statistic << "," << fit.ks_p_value << "," << fit.ks_replicates << ","
           << fit.sample_size << "," << p.split.floc_count << "," << p.split.singlet_count << "," << p.split.dimer_count << ","
           << p.split.excluded_count << "," << p.split.min_primaries << ","
           << (static_cast<int>(f) == p.fits.best_index ? 1 : 0) << "," << (fit.ok ? 1 : 0) << "\n";
      if (!fit.ok) continue;
      for (int i = 1; i <= 200; ++i) {
        const Real x = hi * i / 200;
        curves << key << "," << distribution_name(fit.distribution) << "," << x << ","
               << distribution_pdf(fit.distribution, fit.parameters, x) << "\n";
      }
    }
  }
}

std::string bin_label(const MeasuredKernels& m, int b) {
  const long lo = m.bin_edges[static_cast<std::size_t>(b)], hi = m.bin_edges[static_cast<std::size_t>(b + 1)] - 1;
  return lo == hi ? std::to_string(lo) : std::to_string(lo) + "-" + std::to_string(hi);
}

void write_measured_section(std::ostream& md, const RunAnalysis& a) {
  const MeasuredKernels& m = a.measured;
  md << "\n## Kernels measured by the DEM (floc_events.csv)\n\n";
  if (!m.ok) {
    md << "Not available: " << m.message << ".\n";
    return;
  }
  md << m.message << "; V = " << fmt(m.volume_m3) << " m^3. Bookkeeping: the log has " << m.attempts
     << " collisions (" << m.coalesced << " coalesced) and " << m.breaks << " breaks (" << m.splitting_breaks
     << " split a floc); the DEM's counters say " << m.dem_attempts << ", " << m.dem_coalesced << " and "
     << m.dem_breaks << "; the measured kernels times their exposures give back " << fmt(m.kernel_attempts) << ", "
     << fmt(m.kernel_coalesced) << " and " << fmt(m.kernel_splits) << " splits. The replayed population matched "
     << m.snapshots_matched << " of " << m.snapshots_checked << " PSD snapshots exactly"
     << (m.first_mismatch.empty() ? "" : " (first difference: " + m.first_mismatch + ")") << ".\n\n"
     << "Prediction: " << a.measured_prediction.message << ". Columns `measured_pbe_radius` and "
     << "`measured_pbe_primaries` of compare_timeseries.csv; tables in measured_kernels.csv and "
     << "measured_breakage.csv (counts, exposures, rates and standard errors).\n\n"
     << "| sizes i | sizes j | attempts | coalesced | Q (m^3/s) | efficiency +- se | K = alpha Q (m^3/s) +- se |\n"
     << "|---|---|---|---|---|---|---|\n";
  int shown = 0;
  for (const auto& q : m.pairs) {
    if (q.attempts == 0) continue;
    if (++shown > 30) {
      md << "| ... | (" << m.pairs.size() << " bin pairs in measured_kernels.csv) | | | | | |\n";
      break;
    }
    md << "| " << bin_label(m, q.bin_a) << " | " << bin_label(m, q.bin_b) << " | " << q.attempts << " | "
       << q.coalesced << " | " << fmt(q.collision_kernel_m3_per_s, 3) << " | " << fmt(q.efficiency, 3) << " +- "
       << fmt(q.efficiency_se, 2) << " | " << fmt(q.coalescence_kernel_m3_per_s, 3) << " +- "
       << fmt(q.coalescence_kernel_se, 2) << " |\n";
  }
  md << "\n| sizes | splits | loop breaks | straining | shearing | S (1/s) +- se |\n|---|---|---|---|---|---|\n";
  for (const auto& b : m.breakage)
    md << "| " << bin_label(m, b.bin) << " | " << b.splits << " | " << b.loop_breaks << " | " << b.straining << " | "
       << b.shearing << " | " << fmt(b.rate_1_per_s, 3) << " +- " << fmt(b.rate_se, 2) << " |\n";
}

void write_measured_files(const fs::path& out, const RunAnalysis& a) {
  const MeasuredKernels& m = a.measured;
  if (!m.ok) return;
  std::ofstream k(out / "measured_kernels.csv");
  k << std::setprecision(10)
    << "size_i_lo,size_i_hi,size_j_lo,size_j_hi,attempts,coalesced,pair_exposure_s,collision_kernel_m3_per_s,"
       "collision_kernel_se_m3_per_s,efficiency,efficiency_se,coalescence_kernel_m3_per_s,coalescence_kernel_se_m3_per_s\n";
  for (const auto& q : m.pairs)
    k << m.bin_edges[q.bin_a] << "," << m.bin_edges[q.bin_a + 1] - 1 << "," << m.bin_edges[q.bin_b] << ","
      << m.bin_edges[q.bin_b + 1] - 1 << "," << q.attempts << "," << q.coalesced << "," << q.exposure_s << ","
      << q.collision_kernel_m3_per_s << "," << q.collision_kernel_se << "," << q.efficiency << "," << q.efficiency_se
      << "," << q.coalescence_kernel_m3_per_s << "," << q.coalescence_kernel_se << "\n";
  std::ofstream b(out / "measured_breakage.csv");
  b << std::setprecision(10) << "size_lo,size_hi,splits,loop_breaks,straining,shearing,floc_exposure_s,rate_1_per_s,rate_se_1_per_s\n";
  for (const auto& q : m.breakage)
    b << m.bin_edges[q.bin] << "," << m.bin_edges[q.bin + 1] - 1 << "," << q.splits << "," << q.loop_breaks << ","
      << q.straining << "," << q.shearing << "," << q.floc_exposure_s << "," << q.rate_1_per_s << "," << q.rate_se << "\n";
  const MeasuredPrediction& p = a.measured_prediction;
  if (!p.ok || p.number_density.empty()) return;
  // PSD by size bin at the last time: DEM's last snapshot against the prediction (number fractions).
  std::ofstream s(out / "measured_psd.csv");
  s << std::setprecision(10) << "time_s,size_lo,size_hi,dem_number_fraction,pbe_number_fraction\n";
  const auto& n = p.number_density.back();
  Real total = 0;
  for (Real v : n) total += v;
  const std::size_t B = m.bin_edges.size() - 1;
  std::vector<Real> pbe(B, 0.0);
  for (std::size_t c = 0; c < n.size(); ++c) {
    const long size = static_cast<long>(c) + 1;
    std::size_t bin = B - 1;
    for (std::size_t q = 0; q < B; ++q)
      if (size < m.bin_edges[q + 1]) {
        bin = q;
        break;
      }
    pbe[bin] += total > 0 ? n[c] / total : 0;
  }
  std::vector<Real> dem(B, 0.0);
  Real t_last = a.time_s.empty() ? 0 : a.time_s.back();
  for (const auto& f : a.last_snapshot_primaries) {
    std::size_t bin = B - 1;
    for (std::size_t q = 0; q < B; ++q)
      if (f < m.bin_edges[q + 1]) {
        bin = q;
        break;
      }
    dem[bin] += 1.0 / static_cast<Real>(a.last_snapshot_primaries.size());
  }
  for (std::size_t q = 0; q < B; ++q)
    s << t_last << "," << m.bin_edges[q] << "," << m.bin_edges[q + 1] - 1 << "," << dem[q] << "," << pbe[q] << "\n";
}

// "value +- se (95 % profile interval [lo, hi])" or "not determined: reason".
std::string identified(Real value, Real se, const ParameterIdentification& id) {
  if (!id.determined) return "not determined: " + id.reason;
  return fmt(value) + " +- " + fmt(se, 2) + " (95 % profile interval [" + fmt(id.lower_95, 3) + ", " +
         fmt(id.upper_95, 3) + "])";
}

// The "At a glance" rows of contacts, encounters, Eq 16 and beta per each (collision_rates.hpp).
std::string collision_rate_rows(const CollisionRates& r) {
  std::ostringstream md;
  if (!r.ok) {
    md << "| new contacts and encounters per primary | not measured: " << r.message << " | 1/s | - |\n";
    return md.str();
  }
  const Real levich = r.levich_per_primary_per_s;
  md << "| new contacts per primary per second (every new contact) | " << fmt(r.contacts_per_primary_per_s)
     << " (" << fmt(r.contacts_per_primary_per_s / levich, 3) << " x Eq 16) | 1/s | collisions_total over "
     << r.message << ", per primary: every contact begun between different bodies, re-touches included |\n"
     << "| encounters per primary per second (first contact per encounter) | " << fmt(r.encounters_per_primary_per_s)
     << " (" << fmt(r.encounters_per_primary_per_s / levich, 3) << " x Eq 16) | 1/s | encounters_total over the same "
     << "rows: a pair's first contact after it separated beyond the encounter gap (docs/model.md); "
     << fmt(r.contacts_per_encounter, 3) << " contacts per encounter |\n"
     << "| Levich's pair collision rate per primary (Eq 16) | " << fmt(levich)
     << " | 1/s | N_C / (2 n) = (16/3) n R_p^3 gamma, n = N_p / V, gamma the mean shear rate (N_C counts each "
        "collision twice) |\n"
     << "| collision efficiency per new contact / per encounter | " << fmt(r.beta_per_contact) << " / "
     << fmt(r.beta_per_encounter)
     << " | - | collision_successes over collisions_total / over encounters_total (whole run) |\n";
  return md.str();
}

// "d_f +- se" or "not determined: reason".
std::string fractal_value(const FractalFit& f) {
  if (!f.ok) return "not determined: " + f.message;
  return fmt(f.fractal_dimension) + " +- " + fmt(f.standard_error, 2);
}

// The fit of `d` in a choice.
const DistributionFit* find_fit(const DistributionChoice& c, Distribution d) {
  for (const auto& f : c.fits)
    if (f.distribution == d) return &f;
  return nullptr;
}

std::string ks_p(const DistributionFit& d, const PsdAnalysis& p) {
  if (p.pooled) return "not computed (pooled snapshots share flocs)";
  if (!std::isfinite(d.ks_p_value)) return "not computed";
  // No replicate as far from its fit as the sample: p is at its floor 1/(B+1).
  if (d.ks_p_value * (d.ks_replicates + 1) < 1.5) return "<= " + fmt(d.ks_p_value, 2);
  return fmt(d.ks_p_value, 3);
}

// One line on the best PSD fit, or why there is none.
std::string best_psd_fit(const PsdAnalysis& p) {
  if (p.fits.best_index < 0) {
    const std::string why = p.fits.fits.empty() ? std::string("no flocs") : p.fits.fits.front().message;
    return "not determined: " + why + " (" + std::to_string(p.split.fitted.size()) + " flocs of >= " +
           std::to_string(p.split.min_primaries) + " primaries)";
  }
  const auto& d = p.fits.fits[static_cast<std::size_t>(p.fits.best_index)];
  const auto names = parameter_names(d.distribution);
  return distribution_name(d.distribution) + " (" + names[0] + " = " + fmt(d.parameters[0]) + ", " + names[1] +
         " = " + fmt(d.parameters[1]) + "), KS D = " + fmt(d.ks_statistic, 3) + ", KS p = " + ks_p(d, p);
}

void write_markdown(const fs::path& file, const RunAnalysis& a, const std::vector<std::string>& figures) {
  std::ofstream md(file);
  const auto& f = a.chimmili_fit;
  const Real t0 = a.time_s.empty() ? kNaN : a.time_s.front(), t1 = a.time_s.empty() ? kNaN : a.time_s.back();
  md << "# DEM run against the paper's reference models: " << a.run_dir << "\n\n"
     << "How to read this report. Floc sizes are the floc radius R_F in units of the primary radius R_p "
        "(written R_F/R_p, dimensionless; R_p = " << fmt(a.primary_radius_m) << " m); R_F is the run's own "
        "definition (the `radius_over_Rp` column of psd/). Times are in s. Every number says how it was obtained. "
        "A number the data cannot determine is written **not determined**, with the reason; nothing is "
        "extrapolated past the data. The method of each number is in docs/analysis.md.\n\n";

  md << "## At a glance\n\n| quantity | value | unit | how it is obtained |\n|---|---|---|---|\n";
  md << "| primary radius R_p | " << fmt(a.primary_radius_m) << " | m | scene.txt primary_radius_m |\n"
     << "| mean shear rate gamma | " << fmt(a.shear_rate_1_per_s) << " | 1/s | scene.txt mean_shear_rate_1_per_s (mean shear of the flow) |\n"
     << "| volume fraction phi | " << fmt(a.volume_fraction) << " | - | scene.txt volume_fraction (3D, as in Eq 19-20) |\n"
     << "| bulk velocity U | " << fmt(a.bulk_velocity_m_per_s) << " | m/s | scene.txt bulk_velocity_m_per_s |\n"
     << "| mean-size curve | " << a.time_s.size() << " points, t = " << fmt(t0) << " to " << fmt(t1) << " | s | "
     << a.curve_source << " |\n";
  if (!a.mean_radius_over_Rp.empty()) {
    const std::size_t n = a.mean_radius_over_Rp.size();
    md << "| mean floc radius at the end (Eq 21) | " << fmt(a.mean_radius_over_Rp[n - 1])
       << (a.mean_radius_se.size() == n ? " +- " + fmt(a.mean_radius_se[n - 1], 2) : std::string()) << " | R_F/R_p | "
       << "number mean over all flocs, singlets counted as flocs of one primary; +- its sampling standard error |\n"
       << "| mean primaries per floc at the end (Eq 22) | " << fmt(a.mean_primaries[n - 1])
       << " | primaries | primaries / flocs, singlets included |\n";
  }
  if (!a.psd.empty()) {
    const auto& last = a.psd.back().split;
    md << "| flocs at t = " << fmt(a.psd.back().time_s) << " s | " << last.floc_count << ": "
       << last.singlet_count << " singlets (" << fmt(100 * last.singlet_fraction(), 3) << " %), " << last.dimer_count
       << " dimers (" << fmt(100 * last.dimer_fraction(), 3) << " %) | flocs | last psd/ snapshot |\n";
  }
  // A long run of a small scene ends with a handful of flocs (the paper's scene past 30 ms:
  // about a dozen of hundreds of primaries). Its mean then moves by single merges, which the
  // reader must know before reading the equilibrium verdict below.
  constexpr std::size_t kFewFlocs = 30;
  const auto& last_np = a.last_snapshot_primaries;
  if (last_np.size() >= 2 && last_np.size() < kFewFlocs) {
    long total = 0, largest = 0;
    for (const long n_p : last_np) {
      total += n_p;
      largest = std::max(largest, n_p);
    }
    const auto flocs = static_cast<Real>(last_np.size());
    md << "| few flocs: the scene's size binds | " << last_np.size() << " flocs in the last psd/ snapshot; the largest holds "
       << largest << " primaries (" << fmt(100.0 * static_cast<Real>(largest) / static_cast<Real>(total), 3)
       << " % of all) | flocs | with fewer than " << kFewFlocs << " flocs one merge of two changes the mean primaries per floc by "
       << "1/(N-1) = " << fmt(100 / (flocs - 1), 3) << " %: the mean moves in steps of single events and the equilibrium test "
       << "below judges a handful of them, so a plateau or its absence says as much about the scene's size as about a balance "
       << "of agglomeration and fragmentation |\n";
  }
  md << "| collision efficiency beta, measured | " << fmt(a.measured_collision_efficiency) << " | - | "
     << (a.measured_beta_source.empty() ? "not available in the run folder" : a.measured_beta_source) << " |\n"
     << collision_rate_rows(a.collision_rates)
     << "| equilibrium radius R_eq, Chimmili fit | "
     << (f.ok ? identified(f.equilibrium_radius_over_Rp, f.equilibrium_radius_over_Rp_se, f.equilibrium_radius_id)
              : "fit failed: " + f.message)
     << " | R_F/R_p | Eq 20 by weighted least squares; determined only if its 95 % profile-likelihood interval is closed |\n"
     << "| collision efficiency beta, Chimmili fit | "
     << (f.ok ? identified(f.collision_efficiency, f.collision_efficiency_se, f.collision_efficiency_id)
              : "fit failed: " + f.message)
     << " | - | the same fit |\n"
     << "| fractal dimension d_f (Eq 23) | " << fractal_value(a.fractal_dimension) << " | - | "
     << (a.fractal_dimension.ok ? a.fractal_dimension.method + "; " + std::to_string(a.fractal_dimension.points_used) +
                                      " points: " + a.fractal_dimension.window_rule
                                : std::string("per-floc and time-series forms, see below"))
     << " |\n";
  const EquilibriumVerdict& eq = a.equilibrium;
  md << "| dynamic equilibrium of the mean R_F/R_p | "
     << (eq.reached ? "reached from t = " + fmt(eq.time_reached_s) + " s; plateau " + fmt(eq.plateau_value) + " +- " +
                          fmt(eq.plateau_standard_error, 2)
                    : eq.reason)
     << " | s, R_F/R_p | " << a.equilibrium_source
     << ": least-squares slope over the trailing quarter of the run indistinguishable from zero at 95 % "
        "(autocorrelation-aware) and a change of at most 5 % over it; onset = earliest such window |\n";
  const bool no_plateau = !eq.reached;
  if (!a.psd.empty())
    md << "| PSD at t = " << fmt(a.psd.back().time_s) << " s, best fit | " << best_psd_fit(a.psd.back())
       << " | R_F/R_p | ML on the flocs of >= " << a.psd.back().split.min_primaries
       << " primaries of the last snapshot; lowest AIC; KS p < 0.05: the family does not describe them |\n";
  if (!a.steady_psd.all_radii.empty())
    md << "| PSD of the last fifth of the run, best fit | " << best_psd_fit(a.steady_psd) << " | R_F/R_p | the same on "
       << "the snapshots of the last fifth pooled"
       << (no_plateau ? "; not a steady state: the run has not reached dynamic equilibrium (above)"
                      : "; the run is at dynamic equilibrium (above): the steady state")
       << " |\n";
  md << "\n";

  md << "## Chimmili's model (Eq 20)\n\n"
     << "**Fit**: R_eq and beta free, gamma and phi from the run; Levenberg-Marquardt on the mean radius, each point "
        "weighted by its standard error. Standard errors (+-) from the Jacobian at the optimum, scaled by the reduced "
        "chi-square. A parameter is reported only if the data determine it: its 95 % profile-likelihood interval "
        "(the other parameter re-fitted at each value) must close on both sides before the physical limit "
        "(R_eq/R_p -> 1 or infinity, beta -> 0 or infinity), and its relative standard error must be <= "
     << kChimmiliMaxRelativeSe << ".\n\n";
  if (f.ok) {
    md << "- R_eq/R_p: " << identified(f.equilibrium_radius_over_Rp, f.equilibrium_radius_over_Rp_se, f.equilibrium_radius_id) << "\n"
       << "- beta: " << identified(f.collision_efficiency, f.collision_efficiency_se, f.collision_efficiency_id) << "\n"
       << "- rms residual " << fmt(f.rms_residual, 3) << " (R_F/R_p), " << f.points << " points, correlation of the "
       << "two estimates " << fmt(f.correlation, 3) << ", " << f.iterations << " iterations; " << f.message << ".\n";
    if (!f.equilibrium_radius_id.determined || !f.collision_efficiency_id.determined)
      md << "- The fitted curve (`chimmili_fit` in compare_timeseries.csv) is still the least-squares curve, but a "
            "parameter marked not determined can take other values, along its open side, with the same curve.\n";
  } else {
    md << "Fit failed: " << f.message << ".\n";
  }
  md << "\n**Prediction** (nothing fitted): beta measured by the DEM and R_eq/R_p = the mean of the last fifth of the "
        "curve = " << fmt(a.prediction_equilibrium_over_Rp) << "; "
     << (a.prediction_ok ? "the curve `chimmili_prediction` in compare_timeseries.csv." : "not available (no measured beta).");
  if (a.prediction_ok && no_plateau)
    md << " The curve shows no plateau (see the fit above), so this R_eq is only the size reached at the end, a lower "
          "bound of the equilibrium.";
  md << "\n\n";

  md << "## Population balance\n\n";
  if (a.pbe.ok)
    md << a.pbe.classes << " discrete classes, d_f = " << fmt(a.pbe.fractal_dimension) << " (the d_f above), beta = "
       << fmt(a.pbe.collision_efficiency) << ", breakage prefactor A = " << fmt(a.pbe.fragmentation_prefactor)
       << " (S_i = A gamma (R_i/R_p), A dimensionless); " << a.pbe.message << ".\n\n";
  else
    md << a.pbe.message << ".\n\n";

  md << "## Error measures against the DEM mean radius (R_F/R_p)\n\n"
     << "Residual = DEM - model, in R_F/R_p: positive means the model under-predicts. RMSE and max abs are in R_F/R_p, "
        "mean rel is |residual| / DEM. The paper reports early under-prediction and later over-prediction for the "
        "fitted Chimmili model.\n\n"
     << "| model | kind | RMSE | max abs | mean rel | R^2 | mean residual early | middle | late |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  auto row = [&](const char* name, const char* kind, const ErrorMeasures& e, bool ok) {
    if (!ok) {
      md << "| " << name << " | " << kind << " | n/a | | | | | | |\n";
      return;
    }
    md << "| " << name << " | " << kind << " | " << fmt(e.rmse, 3) << " | " << fmt(e.max_abs, 3) << " | "
       << fmt(e.mean_relative, 3) << " | " << fmt(e.r_squared, 3) << " | " << fmt(e.mean_residual_early, 3)
       << " | " << fmt(e.mean_residual_middle, 3) << " | " << fmt(e.mean_residual_late, 3) << " |\n";
  };
  row("chimmili_fit", "fit", a.fit_errors, f.ok);
  row("chimmili_prediction", "prediction", a.prediction_errors, a.prediction_ok);
  row("population_balance", "fit (A only)", a.pbe_errors, a.pbe.ok);
  row("measured_kernels_pbe", "prediction (nothing fitted)", a.measured_errors, a.measured_prediction.ok);
  md << "\nMean primaries per floc (Eq 22, in primaries), no d_f needed:\n\n| model | kind | RMSE | max abs | mean rel | R^2 | mean residual early | middle | late |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  row("measured_kernels_pbe", "prediction (nothing fitted)", a.measured_primaries_errors, a.measured_prediction.ok);
  if (a.measured_prediction.ok && !a.fractal_dimension.ok)
    md << "\nThe measured-kernel prediction's radius uses d_f = 2 (compact discs), an assumption: d_f is not determined.\n";
  write_measured_section(md, a);

  md << "\n## Fractal dimension (Eq 23, n_p = k (R_F/R_p)^d_f)\n\n"
     << "Two forms, each used only where it is valid. **Per floc**: least squares of ln n_p on ln(R_F/R_p) across "
        "the flocs of the last snapshot that have enough primaries to be fractal objects (small flocs have "
        "R_F/R_p set by their first few primaries, not by d_f). **Time series** (the paper's Figure 7): the same "
        "on the Eq 21 and Eq 22 means over time, only where the mean primaries per floc is large enough (before that "
        "singlets and dimers dominate the means, and the slope follows how the mix changes, which is how a value "
        "above 2 can appear for flocs in a plane). The d_f reported above is the per-floc one if determined, "
        "else the time-series one. +- is the standard error of the slope.\n\n";
  md << "- per floc: " << fractal_value(a.fractal_per_floc);
  if (a.fractal_per_floc.ok)
    md << ", " << a.fractal_per_floc.points_used << " flocs, R_F/R_p in [" << fmt(a.fractal_per_floc.window_start, 3)
       << ", " << fmt(a.fractal_per_floc.window_end, 3) << "], k = " << fmt(a.fractal_per_floc.prefactor, 3)
       << ", R^2 = " << fmt(a.fractal_per_floc.r_squared, 4);
  md << " (" << a.fractal_per_floc.window_rule << ")\n";
  md << "- time series: " << fractal_value(a.fractal);
  if (a.fractal.ok)
    md << ", " << a.fractal.points_used << " snapshots, t = " << fmt(a.fractal.window_start) << " to "
       << fmt(a.fractal.window_end) << " s, k = " << fmt(a.fractal.prefactor, 3) << ", R^2 = " << fmt(a.fractal.r_squared, 4)
       << "; successive times are correlated, so this standard error is a lower bound";
  md << " (" << a.fractal.window_rule << ")\n\n";

  md << "## PSD fits (maximum likelihood on R_F/R_p)\n\n"
     << "Singlets have R_F = R_p exactly, and dimers of touching primaries R_F = sqrt 2 R_p (gyration radius): point "
        "masses no continuous distribution has. They are counted apart and the four families are fitted to the flocs "
        "of >= " << (a.psd.empty() ? 3 : a.psd.front().split.min_primaries)
     << " primaries (`psd_min_primaries`). Best = lowest AIC (all families have two parameters). KS D = the Kolmogorov-Smirnov "
        "distance between the fitted and the empirical distribution; KS p = its parametric-bootstrap p-value (the "
        "fit redone on samples drawn from itself; a small p, e.g. < 0.05, means the family does not describe the "
        "sample). Histograms in psd_histograms.csv include the singlets.\n\n"
     << "| time (s) | flocs | singlets | dimers | fitted flocs | distribution | parameters (+- se) | ln L | AIC | KS D | KS p | best |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto psd_rows = [&](const PsdAnalysis& p, const std::string& label) {
    const std::string counts = std::to_string(p.split.floc_count) + " | " + std::to_string(p.split.singlet_count) +
                               " (" + fmt(100 * p.split.singlet_fraction(), 3) + " %) | " +
                               std::to_string(p.split.dimer_count) + " (" + fmt(100 * p.split.dimer_fraction(), 3) +
                               " %) | " + std::to_string(p.split.fitted.size());
    for (std::size_t i = 0; i < p.fits.fits.size(); ++i) {
      const auto& d = p.fits.fits[i];
      const auto names = parameter_names(d.distribution);
      md << "| " << label << " | " << counts << " | " << distribution_name(d.distribution) << " | ";
      if (d.ok)
        md << names[0] << " = " << fmt(d.parameters[0]) << " +- " << fmt(d.standard_errors[0], 2) << ", " << names[1]
           << " = " << fmt(d.parameters[1]) << " +- " << fmt(d.standard_errors[1], 2) << " | " << fmt(d.log_likelihood, 6)
           << " | " << fmt(d.aic, 6) << " | " << fmt(d.ks_statistic, 3) << " | " << ks_p(d, p) << " | "
           << (static_cast<int>(i) == p.fits.best_index ? "**best**" : "") << " |\n";
      else
        md << "not fitted: " << d.message << " | | | | | |\n";
    }
  };
  for (const auto& p : a.psd) psd_rows(p, fmt(p.time_s));
  if (!a.steady_psd.all_radii.empty()) psd_rows(a.steady_psd, "last fifth, pooled");
  md << "\n## Files\n\n- `compare_timeseries.csv`: DEM curve, model curves and residuals\n"
        "- `psd_histograms.csv`, `psd_fits.csv`, `psd_fit_curves.csv`: PSDs (all flocs) and their fits (the flocs fitted)\n"
        "- `fractal.csv`: the time-series Eq 23 points and whether each is in its window\n"
        "- `summary.csv`: the numbers above, key,value (NaN where not determined)\n";
  for (const auto& fig : figures) md << "- ![" << fig << "](" << fig << ")\n";
}

void write_run_outputs(const fs::path& out, const RunAnalysis& a, const CompareOptions& options) {
  std::ofstream ts(out / "compare_timeseries.csv");
  ts << std::setprecision(10)
     << "time_s,dem_mean_radius_over_Rp,dem_mean_primaries_per_floc,chimmili_fit,chimmili_prediction,"
        "population_balance,population_balance_primaries,residual_fit,residual_prediction,residual_population_balance,"
        "measured_pbe_radius,measured_pbe_primaries,residual_measured_pbe\n";
  for (std::size_t i = 0; i < a.time_s.size(); ++i) {
    const Real d = a.mean_radius_over_Rp[i];
    const Real cf = at_or_nan(a.chimmili_fit_curve, i), cp = at_or_nan(a.chimmili_prediction_curve, i);
    const Real pb = at_or_nan(a.pbe.mean_radius_over_Rp, i);
    ts << a.time_s[i] << "," << d << "," << a.mean_primaries[i] << "," << cf << "," << cp << "," << pb << ","
       << at_or_nan(a.pbe.mean_primaries, i) << "," << d - cf << "," << d - cp << "," << d - pb << ","
       << at_or_nan(a.measured_prediction.mean_radius_over_Rp, i) << ","
       << at_or_nan(a.measured_prediction.mean_primaries, i) << ","
       << d - at_or_nan(a.measured_prediction.mean_radius_over_Rp, i) << "\n";
  }
  write_measured_files(out, a);
  std::ofstream fr(out / "fractal.csv");
  fr << std::setprecision(10) << "time_s,mean_radius_over_Rp,mean_primaries_per_floc,in_window\n";
  for (std::size_t i = 0; i < a.time_s.size(); ++i) {
    const bool in = a.fractal.ok && a.time_s[i] >= a.fractal.window_start && a.time_s[i] <= a.fractal.window_end &&
                    a.mean_primaries[i] >= options.fractal_validity.min_mean_primaries && a.mean_primaries[i] > 1;
    fr << a.time_s[i] << "," << a.mean_radius_over_Rp[i] << "," << a.mean_primaries[i] << "," << (in ? 1 : 0) << "\n";
  }
  std::vector<Real> keys;
  for (const auto& p : a.psd) keys.push_back(p.time_s);
  write_psd_files(out, a.psd, options.histogram_bins, "psd", "time_s", keys);
  std::ofstream s(out / "summary.csv");
  const ParameterIdentification& fr_id = a.chimmili_fit.equilibrium_radius_id;
  const ParameterIdentification& fb_id = a.chimmili_fit.collision_efficiency_id;
  auto determined_or_nan = [&](Real v, const ParameterIdentification& id) {
    return a.chimmili_fit.ok && id.determined ? v : kNaN;
  };
  s << std::setprecision(10) << "key,value\n"
    << "bulk_velocity_m_per_s," << a.bulk_velocity_m_per_s << "\n"
    << "primary_radius_m," << a.primary_radius_m << "\n"
    << "shear_rate_1_per_s," << a.shear_rate_1_per_s << "\n"
    << "volume_fraction," << a.volume_fraction << "\n"
    << "measured_collision_efficiency," << a.measured_collision_efficiency << "\n"
    << "contacts_per_primary_per_s," << a.collision_rates.contacts_per_primary_per_s << "\n"
    << "encounters_per_primary_per_s," << a.collision_rates.encounters_per_primary_per_s << "\n"
    << "levich_pair_collisions_per_primary_per_s," << a.collision_rates.levich_per_primary_per_s << "\n"
    << "collision_efficiency_per_contact," << a.collision_rates.beta_per_contact << "\n"
    << "collision_efficiency_per_encounter," << a.collision_rates.beta_per_encounter << "\n"
    << "equilibrium_reached," << (a.equilibrium.reached ? 1 : 0) << "\n"
    << "equilibrium_time_reached_s," << (a.equilibrium.reached ? a.equilibrium.time_reached_s : kNaN) << "\n"
    << "equilibrium_radius_over_Rp," << (a.equilibrium.reached ? a.equilibrium.plateau_value : kNaN) << "\n"
    << "equilibrium_radius_over_Rp_se," << (a.equilibrium.reached ? a.equilibrium.plateau_standard_error : kNaN) << "\n"
    << "fit_equilibrium_radius_over_Rp," << determined_or_nan(a.chimmili_fit.equilibrium_radius_over_Rp, fr_id) << "\n"
    << "fit_equilibrium_radius_over_Rp_se," << determined_or_nan(a.chimmili_fit.equilibrium_radius_over_Rp_se, fr_id) << "\n"
    << "fit_equilibrium_radius_over_Rp_lo95," << (a.chimmili_fit.ok ? fr_id.lower_95 : kNaN) << "\n"
    << "fit_equilibrium_radius_over_Rp_hi95," << (a.chimmili_fit.ok ? fr_id.upper_95 : kNaN) << "\n"
    << "fit_equilibrium_radius_determined," << (a.chimmili_fit.ok && fr_id.determined ? 1 : 0) << "\n"
    << "fit_collision_efficiency," << determined_or_nan(a.chimmili_fit.collision_efficiency, fb_id) << "\n"
    << "fit_collision_efficiency_se," << determined_or_nan(a.chimmili_fit.collision_efficiency_se, fb_id) << "\n"
    << "fit_collision_efficiency_lo95," << (a.chimmili_fit.ok ? fb_id.lower_95 : kNaN) << "\n"
    << "fit_collision_efficiency_hi95," << (a.chimmili_fit.ok ? fb_id.upper_95 : kNaN) << "\n"
    << "fit_collision_efficiency_determined," << (a.chimmili_fit.ok && fb_id.determined ? 1 : 0) << "\n"
    << "fractal_dimension," << (a.fractal.ok ? a.fractal.fractal_dimension : kNaN) << "\n"
    << "fractal_dimension_se," << (a.fractal.ok ? a.fractal.standard_error : kNaN) << "\n"
    << "fractal_prefactor," << (a.fractal.ok ? a.fractal.prefactor : kNaN) << "\n"
    << "fractal_window_start_s," << a.fractal.window_start << "\n"
    << "fractal_window_end_s," << a.fractal.window_end << "\n"
    << "fractal_dimension_per_floc," << (a.fractal_per_floc.ok ? a.fractal_per_floc.fractal_dimension : kNaN) << "\n"
    << "fractal_dimension_per_floc_se," << (a.fractal_per_floc.ok ? a.fractal_per_floc.standard_error : kNaN) << "\n"
    << "fractal_dimension_reported," << (a.fractal_dimension.ok ? a.fractal_dimension.fractal_dimension : kNaN) << "\n"
    << "fractal_dimension_reported_se," << (a.fractal_dimension.ok ? a.fractal_dimension.standard_error : kNaN) << "\n"
    << "steady_singlet_fraction," << a.steady_psd.split.singlet_fraction() << "\n"
    << "steady_dimer_fraction," << a.steady_psd.split.dimer_fraction() << "\n"
    << "pbe_fragmentation_prefactor," << a.pbe.fragmentation_prefactor << "\n"
    << "fit_rmse_radius_over_Rp," << (a.chimmili_fit.ok ? a.fit_errors.rmse : kNaN) << "\n"
    << "measured_pbe_rmse_radius_over_Rp," << (a.measured_prediction.ok ? a.measured_errors.rmse : kNaN) << "\n"
    << "measured_pbe_rmse_primaries," << (a.measured_prediction.ok ? a.measured_primaries_errors.rmse : kNaN) << "\n"
    << "event_log_collisions," << a.measured.attempts << "\n"
    << "event_log_coalesced," << a.measured.coalesced << "\n"
    << "event_log_breaks," << a.measured.breaks << "\n";
}


}  // namespace

namespace {

// The members' flocs pooled per snapshot (snapshot times are shared by the members of a group),
// with the first member's scene and the members' mean time series.
RunFolder pooled_run(const std::vector<const RunFolder*>& members, const std::string& label) {
  RunFolder pooled;
  pooled.path = label;
  pooled.scene = members.front()->scene;
  const TimeSeriesAggregate ts = aggregate_timeseries(members);
  pooled.timeseries.names.push_back("time_s");
  pooled.timeseries.columns["time_s"] = ts.time_s;
  for (std::size_t c = 0; c < ts.columns.size(); ++c) {
    pooled.timeseries.names.push_back(ts.columns[c]);
    auto& col = pooled.timeseries.columns[ts.columns[c]];
    for (const auto& st : ts.statistics[c]) col.push_back(st.mean);
  }
  pooled.psd = members.front()->psd;
  for (std::size_t k = 1; k < members.size(); ++k) {
    if (members[k]->psd.size() != pooled.psd.size())
      throw InputError(members[k]->path + "/psd: " + std::to_string(members[k]->psd.size()) + " snapshots, but " +
                       members.front()->path + " has " + std::to_string(pooled.psd.size()));
    for (std::size_t s = 0; s < pooled.psd.size(); ++s) {
      const auto& f = members[k]->psd[s].flocs;
      pooled.psd[s].flocs.insert(pooled.psd[s].flocs.end(), f.begin(), f.end());
    }
  }
  return pooled;
}

}  // namespace

std::vector<EnsembleGroupAnalysis> analyse_ensemble(const std::string& ensemble_dir, const CompareOptions& options) {
  const EnsembleIndex index = read_ensemble_index(ensemble_dir);
  std::vector<EnsembleGroupAnalysis> out;
  for (const EnsembleGroup& g : index.groups) {
    const auto done = index.completed(g.index);
    if (done.empty()) continue;
    std::vector<RunFolder> runs;
    for (const EnsembleMember* m : done) runs.push_back(read_run_folder(ensemble_dir + "/" + m->run_folder));
    std::vector<const RunFolder*> ptrs;
    for (const auto& r : runs) ptrs.push_back(&r);
    CompareOptions member_options = options;
    member_options.run_population_balance = false;
    member_options.measured_kernels = false;
    member_options.make_plots = false;
    std::vector<RunAnalysis> each;
    for (const auto& r : runs) each.push_back(analyse_run(r, member_options));
    EnsembleGroupAnalysis e;
    e.group = g.index;
    e.label = g.label();
    EnsembleBands& b = e.bands;
    b.members = runs.size();
    const std::size_t points = each.front().time_s.size();
    for (const auto& a : each)
      if (a.time_s != each.front().time_s)
        throw InputError(a.run_dir + ": its curve points differ in time from " + each.front().run_dir +
                         " (members of a group must share their output times)");
    std::vector<Real> values(each.size());
    for (std::size_t i = 0; i < points; ++i) {
      for (std::size_t k = 0; k < each.size(); ++k) values[k] = each[k].mean_radius_over_Rp[i];
      const SampleStatistics r = sample_statistics(values);
      for (std::size_t k = 0; k < each.size(); ++k) values[k] = each[k].mean_primaries[i];
      const SampleStatistics n = sample_statistics(values);
      b.radius_mean.push_back(r.mean);
      b.radius_se.push_back(r.standard_error);
      b.radius_lo95.push_back(r.lower_95);
      b.radius_hi95.push_back(r.upper_95);
      b.primaries_mean.push_back(n.mean);
      b.primaries_se.push_back(n.standard_error);
      b.primaries_lo95.push_back(n.lower_95);
      b.primaries_hi95.push_back(n.upper_95);
    }
    for (std::size_t k = 0; k < each.size(); ++k)
      values[k] = each[k].fractal_dimension.ok ? each[k].fractal_dimension.fractal_dimension : kNaN;
    const SampleStatistics df = sample_statistics(values);
    b.fractal_members = df.count;
    b.fractal_mean = df.mean;
    b.fractal_se = df.standard_error;
    b.fractal_lo95 = df.lower_95;
    b.fractal_hi95 = df.upper_95;
    // The Chimmili fit of the pooled curve, weighted by the seed-to-seed errors (with the
    // floor compare uses, so a point where every seed agrees does not dominate).
    CompareOptions pooled_options = options;
    const RunFolder pooled = pooled_run(ptrs, ensemble_dir + " group " + std::to_string(g.index) + " (" + e.label + ")");
    e.pooled = analyse_run(pooled, pooled_options);
    if (e.pooled.time_s == each.front().time_s && b.members > 1) {
      std::vector<Real> se;
      for (std::size_t i = 0; i < points; ++i)
        se.push_back(std::isfinite(b.radius_se[i]) ? std::max(b.radius_se[i], 1e-3 * b.radius_mean[i]) : 1e-3);
      pooled_options.mean_radius_se = se;
      e.pooled = analyse_run(pooled, pooled_options);
    }
    if (options.measured_kernels) {
      // The members' event logs pooled on common bins (the pooled run has no log of its own).
      long largest = 0;
      std::vector<MeasuredKernels> measured;
      for (const auto& r : runs) largest = std::max(largest, measure_kernels(r, options.kernel_bin_ratio).largest_size);
      for (const auto& r : runs) measured.push_back(measure_kernels(r, options.kernel_bin_ratio, largest));
      RunAnalysis& a = e.pooled;
      a.measured = pool_measured(measured);
      const Real d_f = a.fractal_dimension.ok ? std::clamp(a.fractal_dimension.fractal_dimension, 1.0, 3.0) : 2.0;
      a.measured_prediction = a.measured.ok ? predict_from_measured(a.measured, a.time_s, d_f, options.pbe_max_classes)
                                            : MeasuredPrediction{false, a.measured.message, 0, {}, {}, {}};
      a.measured_errors = error_measures(a.time_s, a.mean_radius_over_Rp, a.measured_prediction.mean_radius_over_Rp);
      a.measured_primaries_errors = error_measures(a.time_s, a.mean_primaries, a.measured_prediction.mean_primaries);
    }
    out.push_back(std::move(e));
  }
  if (out.empty()) throw InputError(ensemble_dir + ": no completed member to analyse");
  return out;
}

namespace {

void write_bands(const fs::path& file, const RunAnalysis& a, const EnsembleBands& b) {
  std::ofstream f(file);
  f << std::setprecision(17)  // round-trip: the bands are data for later analysis, not a report
    << "time_s,members,radius_over_Rp_seed_mean,radius_over_Rp_se,radius_over_Rp_lo95,radius_over_Rp_hi95,"
       "primaries_seed_mean,primaries_se,primaries_lo95,primaries_hi95\n";
  for (std::size_t i = 0; i < a.time_s.size() && i < b.radius_mean.size(); ++i)
    f << a.time_s[i] << "," << b.members << "," << b.radius_mean[i] << "," << b.radius_se[i] << ","
      << b.radius_lo95[i] << "," << b.radius_hi95[i] << "," << b.primaries_mean[i] << "," << b.primaries_se[i]
      << "," << b.primaries_lo95[i] << "," << b.primaries_hi95[i] << "\n";
}

}  // namespace

int run_compare(const std::string& run_dir, const std::string& out_dir, std::ostream& log) {
  return run_compare(run_dir, out_dir, log, CompareOptions{});
}

namespace {

int run_compare_ensemble(const std::string& dir, const std::string& out_dir, std::ostream& log,
                         const CompareOptions& options) {
  try {
    for (const EnsembleGroupAnalysis& e : analyse_ensemble(dir, options)) {
      char name[16];
      std::snprintf(name, sizeof name, "g%02d", e.group);
      const fs::path out = (out_dir.empty() ? fs::path(dir) / "compare" : fs::path(out_dir)) / name;
      fs::create_directories(out);
      write_run_outputs(out, e.pooled, options);
      write_bands(out / "compare_bands.csv", e.pooled, e.bands);
      std::vector<std::string> figures;
      if (options.make_plots && reference::run_plot_script("plot_compare.py", {out.string()}, log))
        for (const char* f : {"fig04_mean_radius_and_primaries.png", "fig05_psd.png", "fig06_lognormal_fits.png",
                              "fig07_fractal_dimension.png", "fig12_chimmili_comparison.png", "residuals.png"})
          if (fs::exists(out / f)) figures.emplace_back(f);
      write_markdown(out / "compare.md", e.pooled, figures);
      std::ofstream md(out / "compare.md", std::ios::app);
      md << "\n## Ensemble\n\nGroup " << e.group << " (" << e.label << "): " << e.bands.members
         << " seeds. The curves and PSDs above are of the members' flocs pooled per snapshot; the Chimmili fit is "
            "weighted by the seed-to-seed standard errors. `compare_bands.csv` holds the mean over seeds of each "
            "member's Eq 21 and Eq 22 curve with its standard error and 95 % band (Student t, n - 1 dof).\n\n"
         << "d_f over seeds (each member's reported d_f; " << e.bands.fractal_members << " of " << e.bands.members
         << " members have it determined): " << fmt(e.bands.fractal_mean) << ", 95 % band [" << fmt(e.bands.fractal_lo95)
         << ", " << fmt(e.bands.fractal_hi95) << "].\n";
      log << "compare: wrote " << (out / "compare.md").string() << " (" << e.label << ", " << e.bands.members
          << " seeds)\n";
    }
    return 0;
  } catch (const Error& e) {
    log << "compare: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int run_compare(const std::string& run_dir, const std::string& out_dir, std::ostream& log,
                const CompareOptions& options) {
  if (is_ensemble_folder(run_dir)) return run_compare_ensemble(run_dir, out_dir, log, options);
  try {
    const RunFolder run = read_run_folder(run_dir);
    const fs::path out = out_dir.empty() ? fs::path(run_dir) / "compare" : fs::path(out_dir);
    fs::create_directories(out);
    const RunAnalysis a = analyse_run(run, options);
    write_run_outputs(out, a, options);
    std::vector<std::string> figures;
    if (options.make_plots) {
      std::vector<std::string> args = {out.string()};
      if (reference::run_plot_script("plot_compare.py", args, log))
        for (const char* name : {"fig04_mean_radius_and_primaries.png", "fig05_psd.png", "fig06_lognormal_fits.png",
                                 "fig07_fractal_dimension.png", "fig12_chimmili_comparison.png", "residuals.png"})
          if (fs::exists(out / name)) figures.emplace_back(name);
      if (run.fluid_files.empty()) {
        log << "Figure 3 skipped: no fluid/fluid_NNNNNN.vtr in " << run_dir << "\n";
      } else {
        const std::string vtr = run.fluid_files[run.fluid_files.size() / 2];  // mid-run, as in the paper
        if (reference::run_plot_script("plot_fluid.py", {vtr, (out / "fig03_fluid_velocity.png").string()}, log) &&
            fs::exists(out / "fig03_fluid_velocity.png"))
          figures.emplace_back("fig03_fluid_velocity.png");
      }
    }
    write_markdown(out / "compare.md", a, figures);
    log << "compare: wrote " << (out / "compare.md").string() << " (" << figures.size() << " figures)\n";
    return 0;
  } catch (const Error& e) {
    log << "compare: error: " << e.what() << "\n";
    return 1;
  }
}

int run_sweep(const std::vector<std::string>& run_dirs, const std::string& out_dir, std::ostream& log) {
  try {
    if (run_dirs.empty()) throw InputError("sweep: give at least one run folder");
    CompareOptions options;
    options.run_population_balance = false;  // the sweep shows Chimmili fits (Figures 11-13)
    options.measured_kernels = false;
    // A sweep point: a run, or an ensemble group with its bands over seeds.
    struct Point {
      RunAnalysis a;
      EnsembleBands bands;  // members = 0 for a plain run
    };
    std::vector<Point> points;
    for (const auto& d : run_dirs) {
      if (is_ensemble_folder(d)) {
        for (auto& e : analyse_ensemble(d, options)) points.push_back({std::move(e.pooled), std::move(e.bands)});
      } else {
        points.push_back({analyse_run(read_run_folder(d), options), {}});
      }
    }
    std::stable_sort(points.begin(), points.end(), [](const Point& x, const Point& y) {
      return x.a.bulk_velocity_m_per_s < y.a.bulk_velocity_m_per_s;
    });
    const fs::path out = out_dir.empty() ? fs::path("sweep") : fs::path(out_dir);
    fs::create_directories(out);
    std::ofstream ts(out / "sweep_timeseries.csv");
    ts << std::setprecision(10)
       << "bulk_velocity_m_per_s,time_s,dem_mean_radius_over_Rp,dem_mean_primaries_per_floc,chimmili_fit,seeds,"
          "dem_mean_radius_over_Rp_lo95,dem_mean_radius_over_Rp_hi95,dem_mean_primaries_per_floc_lo95,"
          "dem_mean_primaries_per_floc_hi95\n";
    std::ofstream sm(out / "sweep_summary.csv");
    sm << std::setprecision(10)
       << "bulk_velocity_m_per_s,run_dir,fractal_dimension,fractal_dimension_se,lognormal_mu_log,lognormal_sigma_log,"
          "steady_best_distribution,fit_equilibrium_radius_over_Rp,fit_equilibrium_radius_over_Rp_se,"
          "fit_collision_efficiency,fit_collision_efficiency_se,measured_collision_efficiency,seeds,"
          "fractal_dimension_seed_mean,fractal_dimension_seed_lo95,fractal_dimension_seed_hi95\n";
    std::vector<PsdAnalysis> steady;
    std::vector<Real> keys;
    std::ofstream md(out / "sweep.md");
    md << "# Velocity sweep\n\nSizes in R_F/R_p (dimensionless), d_f and beta dimensionless; methods and the meaning of "
          "\"not determined\" as in each run's compare.md (docs/analysis.md).\n\n| U (m/s) | run | d_f (Eq 23) | steady log-normal mu, sigma (ln R_F/R_p) | best PSD fit | "
          "Chimmili fit R_eq/R_p | beta fit | beta measured | ensemble (95 % band over seeds) |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& point : points) {
      const RunAnalysis& a = point.a;
      const EnsembleBands& b = point.bands;
      for (std::size_t i = 0; i < a.time_s.size(); ++i)
        ts << a.bulk_velocity_m_per_s << "," << a.time_s[i] << "," << a.mean_radius_over_Rp[i] << ","
           << a.mean_primaries[i] << "," << at_or_nan(a.chimmili_fit_curve, i) << "," << std::max<std::size_t>(1, b.members)
           << "," << at_or_nan(b.radius_lo95, i) << "," << at_or_nan(b.radius_hi95, i) << ","
           << at_or_nan(b.primaries_lo95, i) << "," << at_or_nan(b.primaries_hi95, i) << "\n";
      const DistributionFit* ln = find_fit(a.steady_psd.fits, Distribution::lognormal);
      const bool ln_ok = ln && ln->ok;
      const std::string best = a.steady_psd.fits.best_index >= 0
                                   ? distribution_name(a.steady_psd.fits.fits[a.steady_psd.fits.best_index].distribution)
                                   : "none";
      const ChimmiliFit& cf = a.chimmili_fit;
      const bool r_ok = cf.ok && cf.equilibrium_radius_id.determined, b_ok = cf.ok && cf.collision_efficiency_id.determined;
      const FractalFit& df = a.fractal_dimension;  // NaN where not determined
      sm << a.bulk_velocity_m_per_s << "," << a.run_dir << "," << (df.ok ? df.fractal_dimension : kNaN) << ","
         << (df.ok ? df.standard_error : kNaN) << "," << (ln_ok ? ln->parameters[0] : kNaN) << ","
         << (ln_ok ? ln->parameters[1] : kNaN) << "," << best << "," << (r_ok ? cf.equilibrium_radius_over_Rp : kNaN)
         << "," << (r_ok ? cf.equilibrium_radius_over_Rp_se : kNaN) << "," << (b_ok ? cf.collision_efficiency : kNaN)
         << "," << (b_ok ? cf.collision_efficiency_se : kNaN) << "," << a.measured_collision_efficiency << ","
         << std::max<std::size_t>(1, b.members) << "," << (b.members ? b.fractal_mean : kNaN) << ","
         << (b.members ? b.fractal_lo95 : kNaN) << "," << (b.members ? b.fractal_hi95 : kNaN) << "\n";
      md << "| " << fmt(a.bulk_velocity_m_per_s) << " | " << a.run_dir << " | " << fractal_value(df) << " | "
         << (ln_ok ? fmt(ln->parameters[0]) + ", " + fmt(ln->parameters[1]) : "n/a") << " | " << best << " | "
         << (cf.ok ? identified(cf.equilibrium_radius_over_Rp, cf.equilibrium_radius_over_Rp_se, cf.equilibrium_radius_id)
                   : "fit failed: " + cf.message)
         << " | "
         << (cf.ok ? identified(cf.collision_efficiency, cf.collision_efficiency_se, cf.collision_efficiency_id)
                   : "fit failed: " + cf.message)
         << " | " << fmt(a.measured_collision_efficiency) << " | "
         << (b.members ? std::to_string(b.members) + " seeds, " + std::to_string(b.fractal_members) +
                             " with d_f determined: d_f in [" + fmt(b.fractal_lo95) + ", " + fmt(b.fractal_hi95) + "]"
                       : std::string("one run"))
         << " |\n";
      steady.push_back(a.steady_psd);
      keys.push_back(a.bulk_velocity_m_per_s);
    }
    write_psd_files(out, steady, options.histogram_bins, "sweep_steady_psd", "bulk_velocity_m_per_s", keys);
    ts.close();
    sm.close();
    if (reference::run_plot_script("plot_sweep.py", {out.string()}, log))
      md << "\nFigures: fig08_mean_radius_by_velocity.png, fig09_steady_lognormal_by_velocity.png, "
            "fig10_fractal_dimension_by_velocity.png, fig11-13 (fig1N_chimmili_U*.png).\n";
    log << "sweep: wrote " << (out / "sweep.md").string() << "\n";
    return 0;
  } catch (const Error& e) {
    log << "sweep: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace afloc::analysis
