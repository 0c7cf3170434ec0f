// The Eigen-backed dense linear solver of CVODE's Newton systems: a solve against a known
// solution, and a singular matrix reported as SUNDIALS' own dense solver reports it.
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>

#include "reference/eigen_dense_linear_solver.hpp"

using afloc::reference::make_eigen_dense_linear_solver;

namespace {
struct Sundials {
  SUNContext context = nullptr;
  Sundials() { SUNContext_Create(nullptr, &context); }
  ~Sundials() { SUNContext_Free(&context); }
};
}  // namespace

TEST(EigenDenseLinearSolver, SolvesAPivotingSystemToRoundOff) {
  // A needs row pivoting (zero leading entry); x = (1, -2, 3) exactly.
  Sundials s;
  const long n = 3;
  SUNMatrix a = SUNDenseMatrix(n, n, s.context);
  const double rows[3][3] = {{0, 2, 1}, {4, 1, -1}, {2, -3, 5}};
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < n; ++j) SM_ELEMENT_D(a, i, j) = rows[i][j];
  const double x_true[3] = {1, -2, 3};
  N_Vector b = N_VNew_Serial(n, s.context), x = N_VNew_Serial(n, s.context);
  for (long i = 0; i < n; ++i) {
    double bi = 0;
    for (long j = 0; j < n; ++j) bi += rows[i][j] * x_true[j];
    NV_Ith_S(b, i) = bi;
  }
  SUNLinearSolver ls = make_eigen_dense_linear_solver(n, s.context);
  ASSERT_NE(ls, nullptr);
  EXPECT_EQ(SUNLinSolGetType(ls), SUNLINEARSOLVER_DIRECT);
  ASSERT_EQ(SUNLinSolInitialize(ls), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSetup(ls, a), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSolve(ls, a, x, b, 0.0), SUNLS_SUCCESS);
  for (long i = 0; i < n; ++i) EXPECT_NEAR(NV_Ith_S(x, i), x_true[i], 1e-14);
  // x and b may be one vector
  ASSERT_EQ(SUNLinSolSolve(ls, a, b, b, 0.0), SUNLS_SUCCESS);
  for (long i = 0; i < n; ++i) EXPECT_NEAR(NV_Ith_S(b, i), x_true[i], 1e-14);
  SUNLinSolFree(ls);
  N_VDestroy(b);
  N_VDestroy(x);
  SUNMatDestroy(a);
}

TEST(EigenDenseLinearSolver, SingularMatrixIsARecoverableFactorisationFailure) {
  // rank 1: CVODE must be told (SUNLS_LUFACT_FAIL > 0, so it retries with a smaller step),
  // not handed a solution full of infinities; the last flag names the zero pivot (1-based).
  Sundials s;
  const long n = 2;
  SUNMatrix a = SUNDenseMatrix(n, n, s.context);
  SM_ELEMENT_D(a, 0, 0) = 1;
  SM_ELEMENT_D(a, 0, 1) = 2;
  SM_ELEMENT_D(a, 1, 0) = 2;
  SM_ELEMENT_D(a, 1, 1) = 4;
  SUNLinearSolver ls = make_eigen_dense_linear_solver(n, s.context);
  EXPECT_EQ(SUNLinSolSetup(ls, a), SUNLS_LUFACT_FAIL);
  EXPECT_EQ(SUNLinSolLastFlag(ls), 2);
  // a matrix of the wrong size is refused
  SUNMatrix wrong = SUNDenseMatrix(3, 3, s.context);
  EXPECT_EQ(SUNLinSolSetup(ls, wrong), SUNLS_ILL_INPUT);
  SUNLinSolFree(ls);
  SUNMatDestroy(wrong);
  SUNMatDestroy(a);
}
