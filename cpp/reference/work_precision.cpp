#include "reference/work_precision.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "reference/chimmili_model.hpp"
#include "reference/plot_script.hpp"
#include "reference/population_balance.hpp"
#include "reference/smoluchowski.hpp"

namespace afloc::reference {

namespace {

// CPU seconds of one call of `solve`, repeated until 0.05 s of CPU time have passed so that
// fast solves are not lost in the clock's resolution.
Real cpu_seconds_per_call(const std::function<void()>& solve) {
  int reps = 0;
  const std::clock_t start = std::clock();
  std::clock_t now = start;
  do {
    solve();
    ++reps;
    now = std::clock();
  } while (static_cast<Real>(now - start) / CLOCKS_PER_SEC < 0.05 && reps < 100000);
  return static_cast<Real>(now - start) / CLOCKS_PER_SEC / reps;
}

ChimmiliParameters paper_like_chimmili() {
  ChimmiliParameters p;  // defaults: R_p = 0.5 um, phi = 0.0303, gamma = 9375 1/s, beta = 0.053
  p.equilibrium_radius_m = 10 * p.primary_radius_m;
  return p;
}

const char* solver_name(LinearSolverKind k) {
  switch (k) {
    case LinearSolverKind::dense: return "dense";
    case LinearSolverKind::dense_sundials: return "dense (SUNDIALS LU)";
    case LinearSolverKind::band: return "band";
  }
  return "?";
}

}  // namespace

std::vector<WorkPrecisionRow> chimmili_work_precision(const std::vector<Real>& relative_tolerances) {
  const ChimmiliParameters p = paper_like_chimmili();
  const Real k = chimmili_rate_constant_1_per_s(p);
  std::vector<Real> times;
  for (int i = 0; i <= 40; ++i) times.push_back(5.0 / k * i / 40.0);
  std::vector<WorkPrecisionRow> rows;
  for (Real rtol : relative_tolerances) {
    CvodeOptions o;
    o.relative_tolerance = rtol;
    o.absolute_tolerance = rtol * 1e-3;  // x = n/n0 falls to 1e-3 = (R_p/R_eq)^3
    RadiusHistory h;
    WorkPrecisionRow row;
    row.cpu_s = cpu_seconds_per_call([&] { h = solve_chimmili_ode(p, times, o); });
    row.problem = "chimmili_eq19";
    row.linear_solver = "dense";
    row.relative_tolerance = rtol;
    row.absolute_tolerance = o.absolute_tolerance;
    for (std::size_t i = 0; i < times.size(); ++i) {
      const Real exact = chimmili_radius_m(p, times[i]);
      row.max_error = std::max(row.max_error, std::abs(h.radius_m[i] - exact) / exact);
    }
    row.stats = h.stats;
    rows.push_back(row);
  }
  return rows;
}

std::vector<WorkPrecisionRow> smoluchowski_work_precision(
    const std::vector<Real>& relative_tolerances, LinearSolverKind solver) {
  PopulationBalanceParameters p;
  p.grid.largest_size = 60;  // at tau = 2, n_60 / N0 = 2^-61: truncation is far below every tolerance
  p.aggregation.name = "constant";
  p.aggregation.rate_constant_m3_per_s = 1e-17;
  const Real n0 = 5.79e16;  // primaries per m^3 at phi = 0.0303, R_p = 0.5 um
  const Real K0 = p.aggregation.rate_constant_m3_per_s;
  const Real tau_unit_s = 1.0 / (K0 * n0);
  const std::vector<Real> times = {0.5 * tau_unit_s, 1.0 * tau_unit_s, 2.0 * tau_unit_s};
  const PopulationBalance pbe(p);
  std::vector<WorkPrecisionRow> rows;
  for (Real rtol : relative_tolerances) {
    CvodeOptions o;
    o.relative_tolerance = rtol;
    o.absolute_tolerance = rtol * 1e-3;
    o.linear_solver = solver;
    o.band_upper = 2;  // an approximate (banded) Newton matrix: cheaper, still converges
    o.band_lower = 2;
    PopulationHistory h;
    WorkPrecisionRow row;
    row.cpu_s = cpu_seconds_per_call([&] { h = pbe.solve(monodisperse_state(pbe.class_count(), n0), times, o); });
    row.problem = "smoluchowski_constant";
    row.linear_solver = solver_name(solver);
    row.relative_tolerance = rtol;
    row.absolute_tolerance = o.absolute_tolerance;
    for (std::size_t t = 0; t < times.size(); ++t)
      for (int kk = 1; kk <= pbe.class_count(); ++kk) {
        const Real exact = smoluchowski_constant_kernel_class(kk, n0, K0, times[t]);
        row.max_error = std::max(row.max_error, std::abs(h.number_density[t][kk - 1] - exact) / n0);
      }
    row.stats = h.stats;
    rows.push_back(row);
  }
  return rows;
}

namespace {

PopulationBalanceParameters sectional_problem(long largest) {
  PopulationBalanceParameters p;
  p.grid.largest_size = largest;
  p.physics.fractal_dimension = 1.7;
  p.aggregation.name = "perikinetic";
  p.breakage.name = "power_law";
  p.breakage.prefactor = 0.01;
  p.breakage.shear_exponent = 0;
  p.breakage.size_exponent = 1;
  return p;
}

struct GridMeasures {
  std::vector<Real> mean_radius, mass_mean, number;
};

GridMeasures measure(const PopulationBalance& pbe, const PopulationHistory& h) {
  GridMeasures m;
  for (const auto& n : h.number_density) {
    m.mean_radius.push_back(pbe.mean_radius_over_primary(n, 1.7));
    m.mass_mean.push_back(pbe.moment(n, 2) / pbe.moment(n, 1));
    m.number.push_back(pbe.moment(n, 0));
  }
  return m;
}

Real max_relative(const std::vector<Real>& a, const std::vector<Real>& ref) {
  Real e = 0;
  for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, std::abs(a[i] - ref[i]) / std::abs(ref[i]));
  return e;
}

}  // namespace

std::vector<GridPrecisionRow> sectional_work_precision(const std::vector<Real>& ratios) {
  constexpr long kLargest = 800;
  constexpr Real kN0 = 5.79e16;
  const std::vector<Real> times = {5, 10, 20, 40, 60};
  CvodeOptions ref_o;
  ref_o.relative_tolerance = 1e-10;
  ref_o.absolute_tolerance = 1e-16;
  const PopulationBalance reference(sectional_problem(kLargest));
  const GridMeasures ref = measure(reference, reference.solve(reference.monodisperse(kN0), times, ref_o));
  CvodeOptions o;
  o.relative_tolerance = 1e-7;
  o.absolute_tolerance = 1e-13;
  std::vector<GridPrecisionRow> rows;
  auto run = [&](const PopulationBalanceParameters& p, const std::string& label, Real ratio) {
    const PopulationBalance pbe(p);
    PopulationHistory h;
    GridPrecisionRow row;
    row.cpu_s = cpu_seconds_per_call([&] { h = pbe.solve(pbe.monodisperse(kN0), times, o); });
    const GridMeasures m = measure(pbe, h);
    row.grid = label;
    row.ratio = ratio;
    row.pivots = pbe.class_count();
    row.max_error_mean_radius = max_relative(m.mean_radius, ref.mean_radius);
    row.max_error_mass_mean = max_relative(m.mass_mean, ref.mass_mean);
    row.max_error_number = max_relative(m.number, ref.number);
    row.stats = h.stats;
    rows.push_back(row);
  };
  run(sectional_problem(kLargest), "discrete", 1);
  for (Real r : ratios) {
    PopulationBalanceParameters p = sectional_problem(kLargest);
    p.grid.kind = "geometric";
    p.grid.ratio = r;
    std::ostringstream label;
    label << "geometric r = " << r;
    run(p, label.str(), r);
  }
  return rows;
}

namespace {

void print_grid_table(std::ostream& out, const std::vector<GridPrecisionRow>& rows) {
  out << "| grid | pivots | error <R>/R_p | error M2/M1 | error M0 | CPU time (s) | steps | RHS evals | Jacobian evals |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    std::ostringstream line;
    line << "| " << r.grid << " | " << r.pivots << " | " << std::scientific << std::setprecision(2)
         << r.max_error_mean_radius << " | " << r.max_error_mass_mean << " | " << r.max_error_number << " | "
         << r.cpu_s << " | " << r.stats.steps << " | " << r.stats.rhs_evals << " | " << r.stats.jacobian_evals
         << " |\n";
    out << line.str();
  }
}

void print_table(std::ostream& out, const std::vector<WorkPrecisionRow>& rows) {
  out << "| problem | linear solver | reltol | abstol | max error | CPU time (s) | steps | RHS evals | Jacobian evals |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    std::ostringstream line;
    line << "| " << r.problem << " | " << r.linear_solver << " | " << std::scientific
         << std::setprecision(0) << r.relative_tolerance << " | " << r.absolute_tolerance << " | "
         << std::setprecision(2) << r.max_error << " | " << r.cpu_s << " | " << r.stats.steps
         << " | " << r.stats.rhs_evals << " | " << r.stats.jacobian_evals << " |\n";
    out << line.str();
  }
}

struct CaseOutcome {
  std::string name, outcome;
  bool ok;
};

// The stiff and degenerate cases of issue 6: each must finish (or fail with a clear
// message) within a bounded number of steps.
std::vector<CaseOutcome> extreme_cases() {
  std::vector<CaseOutcome> cases;
  auto run = [&](const std::string& name, const std::function<std::string()>& body) {
    try {
      cases.push_back({name, body(), true});
    } catch (const std::exception& e) {
      cases.push_back({name, std::string("error: ") + e.what(), false});
    }
  };
  CvodeOptions o;
  o.relative_tolerance = 1e-8;
  o.absolute_tolerance = 1e-14;
  run("fragmentation 1e6 x faster than aggregation (N = 2, closed-form steady state)", [&] {
    PopulationBalanceParameters p;
    p.grid.largest_size = 2;
    p.aggregation.name = "constant";
    p.aggregation.rate_constant_m3_per_s = 1e-17;
    const Real M = 5.79e16, K = p.aggregation.rate_constant_m3_per_s;
    p.breakage.name = "power_law";
    p.breakage.prefactor = 1e6 * K * M;  // S_2, gamma^b = 1
    p.breakage.shear_exponent = 0;
    p.breakage.size_exponent = 0;
    const PopulationBalance pbe(p);
    auto h = pbe.solve(monodisperse_state(2, M), {1e3 / (K * M)}, o);
    // Steady state: K/2 n1^2 = S n2, n1 + 2 n2 = M  ->  K n1^2 + S n1 - S M = 0.
    const Real S = pbe.fragmentation_rate_1_per_s(2);
    const Real n1 = 2 * S * M / (S + std::sqrt(S * S + 4 * K * S * M));
    const Real err = std::abs(h.number_density.back()[0] - n1) / M;
    std::ostringstream s;
    s << "steps " << h.stats.steps << ", abs(n1 - exact)/M = " << std::scientific << std::setprecision(1) << err;
    if (err > 1e-6) throw NumericalFailure(s.str());
    return s.str();
  });
  run("wide and stiff: orthokinetic (beta 0.053) with breakage S = 0.1 gamma (R/R_p), ~100 x the aggregation "
      "rate, geometric grid r = 1.5 to 1e5 primaries, dense analytic Jacobian", [&] {
    PopulationBalanceParameters p;
    p.grid.kind = "geometric";
    p.grid.ratio = 1.5;
    p.grid.largest_size = 100000;
    p.efficiency.value = 0.053;
    p.breakage.name = "power_law";
    p.breakage.prefactor = 0.1;
    const PopulationBalance pbe(p);
    const Real M = 5.79e16;
    auto h = pbe.solve(pbe.monodisperse(M), {0.01, 1.0, 100.0}, o);
    const Real mass_error = std::abs(pbe.moment(h.number_density.back(), 1) - M) / M;
    std::ostringstream s;
    s << pbe.class_count() << " pivots, steps " << h.stats.steps << ", Jacobian evals " << h.stats.jacobian_evals
      << ", |dM1|/M1 = " << std::scientific << std::setprecision(1) << mass_error << ", mean primaries at 100 s "
      << std::defaultfloat << std::setprecision(4) << pbe.mean_primaries(h.number_density.back());
    if (mass_error > 100 * o.relative_tolerance) throw NumericalFailure(s.str());
    return s.str();
  });
  run("Chimmili started at equilibrium (R_eq = R_p)", [&] {
    ChimmiliParameters p;
    p.equilibrium_radius_m = p.primary_radius_m;
    auto h = solve_chimmili_ode(p, {0.0, 1.0, 10.0}, o);
    std::ostringstream s;
    s << "steps " << h.stats.steps << ", R_F/R_p at 10 s = " << std::setprecision(15) << h.radius_m.back() / p.primary_radius_m;
    return s.str();
  });
  run("one class (N = 1)", [&] {
    PopulationBalanceParameters p;
    p.grid.largest_size = 1;
    auto h = PopulationBalance(p).solve(monodisperse_state(1, 5.79e16), {1.0}, o);
    std::ostringstream s;
    s << "steps " << h.stats.steps << ", n1 unchanged: " << (h.number_density.back()[0] == 5.79e16 ? "yes" : "no");
    return s.str();
  });
  run("no particles (all n_k = 0)", [&] {
    PopulationBalanceParameters p;
    p.grid.largest_size = 20;
    auto h = PopulationBalance(p).solve(std::vector<Real>(20, 0.0), {1.0}, o);
    std::ostringstream s;
    s << "steps " << h.stats.steps << ", total stays " << total_number_density(h.number_density.back());
    return s.str();
  });
  run("max_steps = 5 on the orthokinetic PBE (expected: clear CVODE message)", [&] {
    PopulationBalanceParameters p;
    p.grid.largest_size = 40;
    p.efficiency.value = 0.053;
    CvodeOptions tight = o;
    tight.max_steps = 5;
    try {
      PopulationBalance(p).solve(monodisperse_state(40, 5.79e16), {10.0}, tight);
    } catch (const NumericalFailure& e) {
      return std::string("NumericalFailure: ") + e.what();
    }
    throw NumericalFailure("expected CV_TOO_MUCH_WORK, the solve finished");
  });
  return cases;
}

}  // namespace

int run_reference_verification(std::ostream& out, const std::string& output_dir) {
  const std::vector<Real> rtols = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
  auto chim = chimmili_work_precision(rtols);
  auto smol_dense = smoluchowski_work_precision(rtols, LinearSolverKind::dense);
  auto smol_band = smoluchowski_work_precision(rtols, LinearSolverKind::band);
  out << "## Work-precision: Eq 19 (CVODE BDF) against Eq 20\n\n"
      << "Error norm: max over 41 times in [0, 5/k] of |R_F - R_F,Eq20| / R_F,Eq20.\n\n";
  print_table(out, chim);
  out << "\n## Work-precision: constant-kernel population balance against Smoluchowski\n\n"
      << "Error norm: max over classes 1..60 and tau = 0.5, 1, 2 of |n_k - n_k,exact| / N0.\n\n";
  print_table(out, smol_dense);
  print_table(out, smol_band);
  const auto grids = sectional_work_precision({1.05, 1.1, 1.2, 1.35, 1.5, 2.0});
  out << "\n## Work-precision: sectional (fixed pivot) against discrete on one problem\n\n"
      << "Perikinetic aggregation (R_p = 0.5 um, T = 408 K, mu = 1 mPa s, d_f = 1.7) with power-law breakage "
         "S = 0.01 (R/R_p) 1/s from N0 = 5.79e16 1/m^3, t = 5..60 s, sizes to 800 primaries; reference: the "
         "discrete grid at reltol 1e-10. Every row at reltol 1e-7, abstol 1e-13; error = max over the five "
         "output times of the relative error of each measure.\n\n";
  print_grid_table(out, grids);
  auto cases = extreme_cases();
  out << "\n## Stiff and extreme cases\n\n| case | outcome |\n|---|---|\n";
  bool all_ok = true;
  for (const auto& c : cases) {
    out << "| " << c.name << " | " << c.outcome << " |\n";
    all_ok = all_ok && c.ok;
  }
  // Closed-form checks: the error must fall as the tolerance tightens over the sweep.
  const bool chim_ok = chim.back().max_error < 1e-3 * chim.front().max_error;
  const bool smol_ok = smol_dense.back().max_error < 1e-3 * smol_dense.front().max_error;
  // Sectional: the finest geometric grid is within 1 % of the discrete reference and the error
  // grows with the ratio (first order in ln r for the fixed pivot's moments beyond M0, M1).
  const bool grid_ok = grids[1].max_error_mean_radius < 1e-2 && grids.back().max_error_mean_radius > grids[1].max_error_mean_radius;
  all_ok = all_ok && chim_ok && smol_ok && grid_ok;
  if (!output_dir.empty()) {
    std::filesystem::create_directories(output_dir);
    const auto csv = std::filesystem::path(output_dir) / "work_precision.csv";
    std::ofstream f(csv);
    f << "problem,linear_solver,relative_tolerance,absolute_tolerance,max_error,cpu_s,steps,rhs_evals,jacobian_evals\n";
    f << std::setprecision(10);
    for (const auto* set : {&chim, &smol_dense, &smol_band})
      for (const auto& r : *set)
        f << r.problem << "," << r.linear_solver << "," << r.relative_tolerance << ","
          << r.absolute_tolerance << "," << r.max_error << "," << r.cpu_s << "," << r.stats.steps
          << "," << r.stats.rhs_evals << "," << r.stats.jacobian_evals << "\n";
    f.close();
    out << "\nwrote " << csv.string() << "\n";
    const auto gcsv = std::filesystem::path(output_dir) / "sectional_precision.csv";
    std::ofstream g(gcsv);
    g << "grid,ratio,pivots,max_error_mean_radius,max_error_mass_mean,max_error_number,cpu_s,steps,rhs_evals,jacobian_evals\n"
      << std::setprecision(10);
    for (const auto& r : grids)
      g << r.grid << "," << r.ratio << "," << r.pivots << "," << r.max_error_mean_radius << "," << r.max_error_mass_mean
        << "," << r.max_error_number << "," << r.cpu_s << "," << r.stats.steps << "," << r.stats.rhs_evals << ","
        << r.stats.jacobian_evals << "\n";
    out << "wrote " << gcsv.string() << "\n";
    std::ostringstream log;
    if (run_plot_script("plot_work_precision.py", {csv.string(), (std::filesystem::path(output_dir) / "work_precision.png").string()}, log))
      out << "wrote " << (std::filesystem::path(output_dir) / "work_precision.png").string() << "\n";
    out << log.str();
  }
  out << "\nreference verification: " << (all_ok ? "PASSED" : "FAILED") << "\n";
  return all_ok ? 0 : 1;
}

}  // namespace afloc::reference
