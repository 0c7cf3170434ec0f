// The dynamic-equilibrium plateau of run folders (issue 9's plateau comparison;
// docs/multirate.md, "Plateau on the default scene"): for each run, the equilibrium verdict of
// docs/analysis.md ("Dynamic equilibrium") on the time series' mean R_F/R_p (Eq 21) and mean
// primaries per floc (Eq 22), and the fractal dimension of Eq 23 in two forms:
//   - over time: ln n_p-F on ln(R_F/R_p) of the time series, every row with n_p-F > 1 (the
//     paper's Figure 7; at the plateau both stand still, so the growth carries this form);
//   - per floc: each floc's n_p on its R_F/R_p, flocs of two or more primaries pooled over the
//     PSD snapshots of the last window (the same span in every run, whatever its verdict).
// Both are taken outside the validity window that `compare` applies to d_f (docs/analysis.md,
// "Fractal dimension": flocs of at least 10 primaries; the default scene's largest have about
// 5), so they are exponents that compare the structure of the two integrators' small flocs,
// not fractal dimensions: the validity is the one of the comparison, stated explicitly.
// A third form is d_f itself: per floc, with compare's validity window (flocs of at least 10
// primaries, a lever arm of 2 in R_F/R_p, at least 5 flocs), over the same pooled snapshots;
// NaN where the scene's flocs do not reach it.
// One tab-separated row per run on stdout (NaN where not determined; the last window's mean
// R_F/R_p is given whatever the verdict), the verdict's reason on stderr.
//   build/bin/bench_multirate_plateau RUN_FOLDER... > plateau.tsv
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "analysis/equilibrium.hpp"
#include "analysis/fractal_dimension.hpp"
#include "analysis/run_folder.hpp"

using namespace afloc;
using namespace afloc::analysis;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: bench_multirate_plateau RUN_FOLDER...\n";
    return 1;
  }
  const Real nan = std::numeric_limits<Real>::quiet_NaN();
  std::printf(
      "run\treached\ttime_reached_s\tend_time_s\tplateau_radius_over_Rp\tplateau_radius_se\t"
      "plateau_primaries_per_floc\tplateau_primaries_se\tradius_window_start_s\tfractal_dimension_time\t"
      "fractal_dimension_time_se\tfractal_dimension_per_floc\tfractal_dimension_per_floc_se\t"
      "per_floc_points\tbreakages\tcollision_successes\tlast_window_radius_over_Rp\t"
      "fractal_dimension_valid\tfractal_dimension_valid_se\tvalid_points\n");
  int status = 0;
  for (int a = 1; a < argc; ++a) {
    try {
      const RunFolder run = read_run_folder(argv[a]);
      const auto& t = run.timeseries.at("time_s");
      const auto& radius = run.timeseries.at("mean_floc_radius_over_Rp");
      const auto& primaries = run.timeseries.at("mean_primaries_per_floc");
      // The run writes its final state as an extra row; a repeated time is dropped.
      std::vector<Real> tt, rr, nn;
      for (std::size_t i = 0; i < t.size(); ++i) {
        if (!tt.empty() && !(t[i] > tt.back())) continue;
        tt.push_back(t[i]);
        rr.push_back(radius[i]);
        nn.push_back(primaries[i]);
      }
      const EquilibriumVerdict vr = detect_equilibrium(tt, rr);
      const EquilibriumVerdict vn = detect_equilibrium(tt, nn);
      std::cerr << argv[a] << ": R_F/R_p " << vr.reason << "\n" << argv[a] << ": n_p-F " << vn.reason << "\n";
      FractalValidity small_flocs;  // every row with n_p-F > 1, every floc of two or more primaries
      small_flocs.min_primaries = 2;
      small_flocs.min_mean_primaries = 1;
      small_flocs.min_radius_ratio = 1;
      small_flocs.max_standard_error = INFINITY;
      const FractalFit over_time = fit_fractal_dimension_over_time(tt, rr, nn, 0, tt.back(), small_flocs);
      std::vector<long> np;
      std::vector<Real> rf;
      {
        for (const PsdSnapshot& s : run.psd) {
          if (s.time_s < vr.last_window.window_start_s) continue;
          for (const FlocRecord& f : s.flocs) {
            np.push_back(f.primaries);
            rf.push_back(f.radius_over_Rp);
          }
        }
      }
      const FractalFit per_floc = np.empty() ? FractalFit{} : fit_fractal_dimension_per_floc(np, rf, small_flocs);
      const FractalFit valid = np.empty() ? FractalFit{} : fit_fractal_dimension_per_floc(np, rf, FractalValidity{});
      if (!valid.ok) std::cerr << argv[a] << ": d_f (flocs of >= 10 primaries) not determined: " << valid.message << "\n";
      const auto& breakages = run.timeseries.at("breakages");
      const auto& successes = run.timeseries.at("collision_successes");
      std::printf("%s\t%d\t%.6g\t%.6g\t%.6g\t%.3g\t%.6g\t%.3g\t%.6g\t%.5g\t%.3g\t%.5g\t%.3g\t%zu\t%.0f\t%.0f\t%.6g\t%.5g\t%.3g\t%zu\n",
                  argv[a], vr.reached ? 1 : 0, vr.time_reached_s, tt.back(), vr.plateau_value,
                  vr.plateau_standard_error, vn.plateau_value, vn.plateau_standard_error,
                  vr.last_window.window_start_s, over_time.ok ? over_time.fractal_dimension : nan,
                  over_time.ok ? over_time.standard_error : nan, per_floc.ok ? per_floc.fractal_dimension : nan,
                  per_floc.ok ? per_floc.standard_error : nan, per_floc.ok ? per_floc.points_used : std::size_t{0},
                  breakages.back(), successes.back(), vr.last_window.mean,
                  valid.ok ? valid.fractal_dimension : nan, valid.ok ? valid.standard_error : nan,
                  valid.ok ? valid.points_used : std::size_t{0});
    } catch (const std::exception& e) {
      std::cerr << argv[a] << ": " << e.what() << "\n";
      status = 1;
    }
  }
  return status;
}
