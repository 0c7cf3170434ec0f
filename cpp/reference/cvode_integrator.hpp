#pragma once
// A move-only C++ face on SUNDIALS CVODE (BDF, Newton iteration, dense or banded direct
// linear solver) for the reference models. SUNDIALS types stay inside the .cpp: every
// handle (SUNContext, N_Vector, CVODE memory, SUNMatrix, SUNLinearSolver) is owned by one
// object and freed in its destructor; every CVODE return flag that is not success becomes an
// afloc::NumericalFailure (or afloc::InputError for bad arguments) whose message says what
// happened and what to try.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/real.hpp"

namespace afloc::reference {

/// Which direct linear solver the Newton iteration uses.
enum class LinearSolverKind {
  dense,           ///< SUNDenseMatrix factorised by Eigen's LU (eigen_dense_linear_solver.hpp);
                   ///< analytic Jacobian if one is given
  dense_sundials,  ///< SUNDenseMatrix + SUNDIALS' own SUNLinSol_Dense (the same LU, unblocked:
                   ///< kept as the reference of the tests); analytic Jacobian if one is given
  band,            ///< SUNBandMatrix + SUNLinSol_Band; CVODE's difference-quotient band Jacobian
};

/// Integrator settings. Tolerances are in the units of the state vector the caller integrates.
struct CvodeOptions {
  Real relative_tolerance = 1e-8;   ///< CVODE reltol
  Real absolute_tolerance = 1e-14;  ///< CVODE abstol (scalar, state units)
  LinearSolverKind linear_solver = LinearSolverKind::dense;  ///< dense, dense_sundials or band
  long band_upper = 0;              ///< band: upper half-bandwidth mu
  long band_lower = 0;              ///< band: lower half-bandwidth ml
  long max_steps = 200000;          ///< CVODE mxstep per output interval: a bound so nothing hangs
};

/// Counters read from CVODE after a solve (for work-precision tables).
struct CvodeStats {
  long steps = 0;               ///< internal time steps
  long rhs_evals = 0;           ///< right-hand side evaluations (without those for DQ Jacobians)
  long jacobian_evals = 0;      ///< Jacobian evaluations
  long linear_setups = 0;       ///< linear-solver setups (LU factorisations)
  long error_test_failures = 0; ///< local error test failures
  long nonlinear_conv_failures = 0;  ///< Newton convergence failures
};

/// f(t, y) -> ydot; arrays of the system size. May throw: the exception is carried through
/// CVODE and rethrown from advance_to().
using RhsFunction = std::function<void(Real t, const Real* y, Real* ydot)>;
/// Dense Jacobian d f_i / d y_j into jac[i + j*n] (column-major, n x n, zero on entry).
using DenseJacobianFunction = std::function<void(Real t, const Real* y, Real* jac)>;

/// One CVODE problem. Move-only; frees all SUNDIALS memory on destruction.
class CvodeIntegrator {
 public:
  /// system_size >= 1; jacobian may be empty (CVODE then uses difference quotients).
  CvodeIntegrator(std::size_t system_size, RhsFunction rhs, DenseJacobianFunction jacobian,
                  const CvodeOptions& options);
  ~CvodeIntegrator();
  CvodeIntegrator(CvodeIntegrator&&) noexcept;
  CvodeIntegrator& operator=(CvodeIntegrator&&) noexcept;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// Set the initial time (s) and state; may be called again to restart.
  void initialize(Real t0, const std::vector<Real>& y0);
  /// Integrate to t_out (s, >= current time) and write the state there into y.
  void advance_to(Real t_out, std::vector<Real>& y);
  /// Counters accumulated since initialize().
  CvodeStats stats() const;
  /// Size of the state vector.
  std::size_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// CVODE's name for a return flag plus one sentence of what it means for the user.
std::string cvode_flag_explanation(int flag);

}  // namespace afloc::reference
