#pragma once
// A direct SUNDIALS linear solver for CVODE's Newton systems (I - gamma J) x = b on a
// SUNDenseMatrix, factorised by Eigen's partial-pivoting LU instead of SUNDIALS' own dense LU.
//
// Why: the population balance of `compare` has up to 300 discrete classes, a dense Jacobian,
// and a fit that integrates it about 35 times; SUNDlsMat_denseGETRF (an unblocked column LU)
// was 76 % of a `compare` of a paper-scene run at 12 ms. Eigen's blocked LU factorises a
// 300 x 300 matrix about 9x faster on this machine (docs/reference_models.md, "Linear solver").
// The factorisation is the same algorithm (LU with row partial pivoting); only the order of
// the floating-point operations differs, so solutions agree to round-off of the Newton
// iteration, well inside CVODE's tolerances (tests/reference/test_cvode_integrator.cpp).
//
// SUNDIALS types appear only here and in cvode_integrator.cpp.
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

namespace afloc::reference {

/// A new SUNLinearSolver of type SUNLINEARSOLVER_DIRECT for n x n SUNDenseMatrix systems.
/// Its setup returns SUNLS_LUFACT_FAIL (recoverable: CVODE retries with a smaller step) when a
/// pivot is zero or not finite, as SUNLinSol_Dense does for a zero pivot. Freed by
/// SUNLinSolFree. Returns nullptr if memory cannot be allocated.
SUNLinearSolver make_eigen_dense_linear_solver(long n, SUNContext context);

}  // namespace afloc::reference
