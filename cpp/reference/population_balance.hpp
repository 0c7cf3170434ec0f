#pragma once
// Discrete population balance (Smoluchowski) of flocs of 1..N primaries, with orthokinetic
// aggregation and shear fragmentation, integrated by CVODE BDF (Newton, dense analytic or
// banded difference-quotient Jacobian). n_k is the number density (1/m^3) of flocs of k
// primaries:
//   dn_k/dt = 1/2 sum_{i+j=k} K_ij n_i n_j - n_k sum_{j<=N-k} K_kj n_j
//             + sum_{i>k} b(k|i) S_i n_i - S_k n_k
// Orthokinetic kernel K_ij = c beta (4/3) gamma (R_i + R_j)^3, fractal collision radius
// R_i = R_p i^(1/d_f); c = 1 counts each pair once (strict pair count, 16/3 for equal
// primaries), c = 2 is Levich's count (32/3, Eq 16) that gives Chimmili's exponent.
// Fragmentation S_i = A gamma^b (R_i/R_p)^c_s for i >= 2, binary with a uniform daughter
// distribution b(k|i) = 2/(i-1), k = 1..i-1 (two fragments, mass conserved).
// Collisions with i + j > N are excluded from gain and loss alike, so sum_k k n_k is an exact
// invariant of the truncated system. See docs/reference_models.md.
#include <vector>

#include "core/real.hpp"
#include "reference/cvode_integrator.hpp"

namespace afloc::reference {

/// Aggregation kernel family.
enum class AggregationKernel {
  orthokinetic,  ///< c beta (4/3) gamma (R_i + R_j)^3 (m^3/s)
  constant,      ///< K_ij = constant_kernel_m3_per_s (Smoluchowski's solvable case)
};

/// How collisions are counted in the orthokinetic kernel.
enum class CollisionCount {
  strict_pairs,  ///< each pair collision once: (4/3) gamma (R_i+R_j)^3
  levich,        ///< Levich's Eq 16 count, twice the strict one (matches Eq 17-18)
};

/// Parameters of the discrete population balance (SI).
struct PopulationBalanceParameters {
  int class_count = 100;                ///< N: largest floc, in primaries
  Real primary_radius_m = 0.5e-6;       ///< R_p
  Real fractal_dimension = 1.7;         ///< d_f of the collision radius R_i = R_p i^(1/d_f)
  Real shear_rate_1_per_s = 9375;       ///< gamma
  Real collision_efficiency = 0.053;    ///< beta
  AggregationKernel kernel = AggregationKernel::orthokinetic;  ///< kernel family
  CollisionCount collision_count = CollisionCount::strict_pairs;  ///< collision convention
  Real constant_kernel_m3_per_s = 0;    ///< K for AggregationKernel::constant
  Real fragmentation_prefactor = 0;     ///< A in S_i = A gamma^b (R_i/R_p)^c, units 1/s^(1-b)
  Real fragmentation_shear_exponent = 1;  ///< b
  Real fragmentation_size_exponent = 1;   ///< c
};

/// Result of a solve: one state per output time.
struct PopulationHistory {
  std::vector<Real> time_s;                          ///< output times
  std::vector<std::vector<Real>> number_density;     ///< [time][k-1], 1/m^3
  CvodeStats stats;                                  ///< CVODE counters
};

/// The right-hand side, its Jacobian and the solve.
class PopulationBalance {
 public:
  /// Throws afloc::InputError on out-of-range parameters.
  explicit PopulationBalance(const PopulationBalanceParameters& p);

  /// Aggregation kernel K_ij (m^3/s) for classes i, j (1-based primaries counts).
  Real kernel_m3_per_s(int i, int j) const;
  /// Fragmentation rate S_i (1/s), zero for i = 1.
  Real fragmentation_rate_1_per_s(int i) const;
  /// Collision radius R_i = R_p i^(1/d_f) (m).
  Real collision_radius_m(int i) const;
  /// dn/dt (1/(m^3 s)) of the state n (1/m^3), both of size N.
  void rhs(const Real* n, Real* dndt) const;
  /// d(dn_k/dt)/dn_l into jac[k + l*N] (column-major, zero on entry), 1/s.
  void jacobian(const Real* n, Real* jac) const;
  /// Integrate from t = 0 and state n0 (1/m^3) to each of times_s (ascending, >= 0). The
  /// state is scaled by the primary number density sum k n0_k (or 1/m^3 when that is zero), so
  /// `options` tolerances are relative to the total mass.
  PopulationHistory solve(const std::vector<Real>& n0, const std::vector<Real>& times_s,
                          const CvodeOptions& options) const;
  /// Number of classes N.
  int class_count() const { return p_.class_count; }
  /// The parameters.
  const PopulationBalanceParameters& parameters() const { return p_; }

 private:
  PopulationBalanceParameters p_;
  std::vector<Real> K_;   // N x N kernel, row-major
  std::vector<Real> S_;   // fragmentation rates
  void rhs_scaled(const Real* y, Real* dy, Real scale) const;
  void jacobian_scaled(const Real* y, Real* J, Real scale) const;
};

/// All mass in singlets: n_1 = primaries_per_m3, others zero (size N).
std::vector<Real> monodisperse_state(int class_count, Real primaries_per_m3);
/// Total number density sum_k n_k (1/m^3).
Real total_number_density(const std::vector<Real>& n);
/// Primary number density sum_k k n_k (1/m^3): the conserved mass.
Real primary_number_density(const std::vector<Real>& n);
/// Number-weighted mean collision radius over R_p, sum n_k k^(1/d_f) / sum n_k (Eq 21 form).
Real mean_radius_over_primary(const std::vector<Real>& n, Real fractal_dimension);
/// Mean primaries per floc, sum k n_k / sum n_k (Eq 22 form).
Real mean_primaries_per_floc(const std::vector<Real>& n);

}  // namespace afloc::reference
