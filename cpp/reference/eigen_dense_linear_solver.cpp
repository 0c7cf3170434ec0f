#include "reference/eigen_dense_linear_solver.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <cmath>
#include <new>

namespace afloc::reference {
namespace {

struct Content {
  explicit Content(long n) : lu(static_cast<Eigen::Index>(n)), x(static_cast<Eigen::Index>(n)) {}
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::VectorXd x;       // the solution before it is copied out (x and b may be one vector)
  sunindextype last_flag = SUNLS_SUCCESS;
};

Content& content(SUNLinearSolver s) { return *static_cast<Content*>(s->content); }

SUNLinearSolver_Type get_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID get_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int initialize(SUNLinearSolver s) {
  content(s).last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

int setup(SUNLinearSolver s, SUNMatrix a) {
  Content& c = content(s);
  const auto rows = static_cast<Eigen::Index>(SUNDenseMatrix_Rows(a));
  const auto columns = static_cast<Eigen::Index>(SUNDenseMatrix_Columns(a));
  if (rows != columns || rows != c.x.size()) {
    c.last_flag = SUNLS_ILL_INPUT;
    return SUNLS_ILL_INPUT;
  }
  // SUNDenseMatrix storage is column-major with leading dimension `rows`: Eigen's default.
  const Eigen::Map<const Eigen::MatrixXd> m(SUNDenseMatrix_Data(a), rows, columns);
  c.lu.compute(m);
  // A zero (or non-finite) pivot: the Newton matrix is singular at this step size. The
  // 1-based position of the first such pivot, as SUNLinSol_Dense reports it.
  const auto diagonal = c.lu.matrixLU().diagonal();
  for (Eigen::Index k = 0; k < rows; ++k) {
    if (!(std::isfinite(diagonal[k]) && diagonal[k] != 0)) {
      c.last_flag = static_cast<sunindextype>(k + 1);
      return SUNLS_LUFACT_FAIL;
    }
  }
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

int solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, realtype) {
  Content& c = content(s);
  const Eigen::Index n = c.x.size();
  const Eigen::Map<const Eigen::VectorXd> rhs(N_VGetArrayPointer(b), n);
  c.x = c.lu.solve(rhs);
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(x), n) = c.x;
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

sunindextype last_flag(SUNLinearSolver s) { return content(s).last_flag; }

int space(SUNLinearSolver s, long* real_words, long* integer_words) {
  const auto n = static_cast<long>(content(s).x.size());
  *real_words = n * n + n;  // the factors and the solution
  *integer_words = n;       // the permutation
  return SUNLS_SUCCESS;
}

int free_solver(SUNLinearSolver s) {
  if (s == nullptr) return SUNLS_SUCCESS;
  delete static_cast<Content*>(s->content);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver make_eigen_dense_linear_solver(long n, SUNContext context) {
  SUNLinearSolver s = SUNLinSolNewEmpty(context);
  if (s == nullptr) return nullptr;
  try {
    s->content = new Content(n);
  } catch (const std::bad_alloc&) {
    SUNLinSolFreeEmpty(s);
    return nullptr;
  }
  s->ops->gettype = get_type;
  s->ops->getid = get_id;
  s->ops->initialize = initialize;
  s->ops->setup = setup;
  s->ops->solve = solve;
  s->ops->lastflag = last_flag;
  s->ops->space = space;
  s->ops->free = free_solver;
  return s;
}

}  // namespace afloc::reference
