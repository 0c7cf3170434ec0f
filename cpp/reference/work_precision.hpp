#pragma once
// Error against run time of the CVODE reference solvers, measured against closed forms:
// Eq 19 against Eq 20, and the constant-kernel population balance against Smoluchowski.
#include <ostream>
#include <string>
#include <vector>

#include "core/real.hpp"
#include "reference/cvode_integrator.hpp"

namespace afloc::reference {

/// One point of a work-precision diagram.
struct WorkPrecisionRow {
  std::string problem;          ///< "chimmili_eq19" or "smoluchowski_constant"
  std::string linear_solver;    ///< "dense" or "band"
  Real relative_tolerance = 0;  ///< CVODE reltol
  Real absolute_tolerance = 0;  ///< CVODE abstol (state units)
  Real max_error = 0;           ///< see the problem functions for the norm
  Real cpu_s = 0;               ///< CPU time of one solve (s), mean over repetitions
  CvodeStats stats;             ///< CVODE counters of one solve
};

/// Eq 19 by CVODE against Eq 20 at 41 times over 5/k (k = 8 phi gamma beta/pi, paper-like
/// parameters, R_eq = 10 R_p); max_error = max relative error of R_F. abstol = reltol * 1e-3.
std::vector<WorkPrecisionRow> chimmili_work_precision(const std::vector<Real>& relative_tolerances);

/// Constant-kernel population balance (N = 60 classes) against Smoluchowski's n_k(t) at
/// tau = K N0 t = 0.5, 1, 2; max_error = max over classes and times of |n_k - exact| / N0.
/// abstol = reltol * 1e-3 (state scaled by N0).
std::vector<WorkPrecisionRow> smoluchowski_work_precision(
    const std::vector<Real>& relative_tolerances, LinearSolverKind solver);

/// One grid of the sectional-against-discrete comparison.
struct GridPrecisionRow {
  std::string grid;              ///< "discrete" or "geometric r = ..."
  Real ratio = 1;                ///< r (1 for the discrete grid)
  int pivots = 0;                ///< M
  Real max_error_mean_radius = 0;  ///< max over times of |<R>/R_p - reference| / reference
  Real max_error_mass_mean = 0;    ///< same for the mass-mean size M2/M1 (primaries)
  Real max_error_number = 0;       ///< same for M0
  Real cpu_s = 0;                ///< CPU time of one solve (s)
  CvodeStats stats;              ///< CVODE counters
};

/// The same problem (perikinetic aggregation of primaries of R_p = 0.5 um at T = 408 K in
/// mu = 1 mPa s, d_f = 1.7, with power-law breakage S = 0.01 (R/R_p) 1/s, N0 = 5.79e16 1/m^3,
/// to t = 60 s) on geometric grids of the given ratios to 2000 primaries, against the discrete
/// grid of 2000 classes at reltol 1e-10 (the reference). Every grid is solved at reltol 1e-7.
/// The first row is the discrete grid at 1e-7 itself.
std::vector<GridPrecisionRow> sectional_work_precision(const std::vector<Real>& ratios);

/// Prints the work-precision tables and the stiff/extreme-case table (Markdown) to `out`,
/// writes work_precision.csv (and work_precision.png when matplotlib is present) into
/// output_dir ("" = no files). Returns 0 when every closed-form check passed, 1 otherwise.
int run_reference_verification(std::ostream& out, const std::string& output_dir);

}  // namespace afloc::reference
