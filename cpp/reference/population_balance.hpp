#pragma once
// Population balance (Smoluchowski) of flocs on a size grid of integer pivots x_1..x_M
// (size_grid.hpp: discrete classes, or the fixed-pivot geometric sectional grid), with an
// aggregation kernel, a collision efficiency, a breakage selection rate and a binary daughter
// distribution chosen by name (aggregation_kernels.hpp, breakage_models.hpp) or given as
// objects (C++ API). N_i is the number density (1/m^3) at pivot i. Fixed pivot (Kumar &
// Ramkrishna 1996), which on the discrete grid is the discrete equation
//   dn_k/dt = 1/2 sum_{i+j=k} K_ij n_i n_j - n_k sum_{j<=N-k} K_kj n_j
//             + sum_{i>k} b(k|i) S_i n_i - S_k n_k :
//   dN_i/dt = sum_{j<=k, x_j+x_k in [x_{i-1}, x_{i+1}]} (1 - delta_jk/2) eta_i(x_j+x_k) K_jk N_j N_k
//             - N_i sum_{k: x_i+x_k <= x_M} K_ik N_k
//             + sum_k F_ik S_k N_k - S_i N_i,
// K_jk = alpha(x_j, x_k) Q(x_j, x_k); F_ik = expected fragments a break of a floc of x_k
// primaries gives to pivot i (each binary split's two fragments shared by the fixed-pivot
// weights). Collisions beyond x_M are left out of gain and loss alike, so the primaries
// sum_i x_i N_i are an exact invariant of the equations (and every split keeps them by
// construction). Integrated by CVODE BDF with the dense analytic Jacobian (aggregation loss
// couples every pair of sections: the Jacobian is full), or CVODE's banded difference-quotient
// Newton matrix (an approximation, cheaper). See docs/reference_models.md.
#include <memory>
#include <vector>

#include "core/real.hpp"
#include "reference/aggregation_kernels.hpp"
#include "reference/breakage_models.hpp"
#include "reference/cvode_integrator.hpp"
#include "reference/size_grid.hpp"

namespace afloc::reference {

/// Everything of a population balance chosen by name (SI).
struct PopulationBalanceParameters {
  SizeGridSpec grid;                    ///< discrete 1..100 by default
  KernelContext physics;                ///< R_p, d_f, gamma, T, mu
  AggregationKernelSpec aggregation;    ///< orthokinetic, strict pair count by default
  CollisionEfficiencySpec efficiency;   ///< constant 1 by default
  BreakageSelectionSpec breakage;       ///< none by default
  DaughterSpec daughters;               ///< uniform by default
};

/// The model objects (C++ API: give your own, e.g. kernels measured by the DEM).
struct PopulationBalanceModel {
  std::shared_ptr<const AggregationKernel> kernel;        ///< null = no aggregation
  std::shared_ptr<const CollisionEfficiency> efficiency;  ///< null = 1
  std::shared_ptr<const BreakageSelection> selection;     ///< null = no breakage
  std::shared_ptr<const DaughterDistribution> daughters;  ///< null = uniform
};

/// The objects the registries build from `p` (InputError for a bad name or input).
PopulationBalanceModel make_population_balance_model(const PopulationBalanceParameters& p);

/// Result of a solve: one state per output time.
struct PopulationHistory {
  std::vector<Real> time_s;                          ///< output times
  std::vector<std::vector<Real>> number_density;     ///< [time][pivot], 1/m^3
  CvodeStats stats;                                  ///< CVODE counters
};

/// The right-hand side, its Jacobian and the solve.
class PopulationBalance {
 public:
  /// Throws afloc::InputError on out-of-range parameters or unknown names.
  explicit PopulationBalance(const PopulationBalanceParameters& p);
  /// A grid and model objects (C++ API).
  PopulationBalance(const SizeGrid& grid, const PopulationBalanceModel& model);

  /// Aggregation kernel K_ij = alpha Q (m^3/s) between pivots i, j (1-based).
  Real kernel_m3_per_s(int i, int j) const;
  /// Selection rate S_i (1/s) of pivot i (1-based), zero for x_i = 1.
  Real fragmentation_rate_1_per_s(int i) const;
  /// Expected fragments at pivot i per break of a floc at pivot k (1-based).
  Real fragments(int i, int k) const;
  /// dN/dt (1/(m^3 s)) of the state N (1/m^3), both of size M.
  void rhs(const Real* n, Real* dndt) const;
  /// d(dN_k/dt)/dN_l into jac[k + l*M] (column-major, zero on entry), 1/s.
  void jacobian(const Real* n, Real* jac) const;
  /// Integrate from t = 0 and state n0 (1/m^3) to each of times_s (ascending, >= 0). The
  /// state is scaled by the primary number density sum x_i n0_i (or 1/m^3 when that is zero),
  /// so `options` tolerances are relative to the total mass. CVODE failures throw
  /// NumericalFailure with CVODE's flag name and reason.
  PopulationHistory solve(const std::vector<Real>& n0, const std::vector<Real>& times_s,
                          const CvodeOptions& options) const;
  /// Number of pivots M.
  int class_count() const { return grid_.size(); }
  /// The grid.
  const SizeGrid& grid() const { return grid_; }

  /// All mass in singlets: N_1 = primaries_per_m3.
  std::vector<Real> monodisperse(Real primaries_per_m3) const;
  /// sum_i x_i^order N_i (order 0: number, 1: primaries, 2: second moment), primaries^order/m^3.
  Real moment(const std::vector<Real>& n, int order) const;
  /// Mean primaries per floc, M1/M0 (Eq 22 form).
  Real mean_primaries(const std::vector<Real>& n) const;
  /// Number-weighted mean collision radius over R_p, sum N_i x_i^(1/d_f) / sum N_i (Eq 21 form).
  Real mean_radius_over_primary(const std::vector<Real>& n, Real fractal_dimension) const;

 private:
  SizeGrid grid_;
  PopulationBalanceModel model_;
  std::vector<Real> K_;   // M x M kernel, row-major
  std::vector<Real> S_;   // selection rates
  std::vector<Real> F_;   // M x M fragments, F_[i*M + k]
  void build();
  void rhs_scaled(const Real* y, Real* dy, Real scale) const;
  void jacobian_scaled(const Real* y, Real* J, Real scale) const;
};

/// All mass in singlets on the discrete grid: n_1 = primaries_per_m3, others zero (size N).
std::vector<Real> monodisperse_state(int class_count, Real primaries_per_m3);
/// Total number density sum_k n_k (1/m^3), discrete classes.
Real total_number_density(const std::vector<Real>& n);
/// Primary number density sum_k k n_k (1/m^3), discrete classes: the conserved mass.
Real primary_number_density(const std::vector<Real>& n);
/// Number-weighted mean collision radius over R_p, discrete classes.
Real mean_radius_over_primary(const std::vector<Real>& n, Real fractal_dimension);
/// Mean primaries per floc, discrete classes.
Real mean_primaries_per_floc(const std::vector<Real>& n);

}  // namespace afloc::reference
