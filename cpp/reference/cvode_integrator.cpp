// RAII wrapper of SUNDIALS 6.4 CVODE. Calls follow the CVODE user guide's skeleton for a
// serial problem: SUNContext_Create, N_VNew_Serial, CVodeCreate(CV_BDF), CVodeInit,
// CVodeSStolerances, SUNDenseMatrix/SUNBandMatrix + a dense (Eigen's LU, or SUNLinSol_Dense)
// or SUNLinSol_Band linear solver, CVodeSetLinearSolver, CVodeSetJacFn; the default nonlinear
// solver is Newton.
#include "reference/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <utility>

#include "core/error.hpp"
#include "reference/eigen_dense_linear_solver.hpp"

namespace afloc::reference {

namespace {

const char* flag_meaning(int flag) {
  switch (flag) {
    case CV_TOO_MUCH_WORK:
      return "CVODE reached the maximum number of internal steps (mxstep) before the output "
             "time; the problem is stiffer or longer than expected: raise max_steps or loosen "
             "the tolerances";
    case CV_TOO_MUCH_ACC:
      return "the requested accuracy cannot be reached in double precision: loosen "
             "relative_tolerance (>= 1e-14) or raise absolute_tolerance";
    case CV_ERR_FAILURE:
      return "the local error test failed repeatedly (or at the minimum step size): the "
             "solution may have a singularity or the state is not finite";
    case CV_CONV_FAILURE:
      return "the Newton iteration failed to converge repeatedly: the Jacobian may be wrong "
             "or the problem has a singularity";
    case CV_LINIT_FAIL: return "the linear solver's initialisation failed";
    case CV_LSETUP_FAIL:
      return "the linear solver setup failed (a singular or non-finite Jacobian)";
    case CV_LSOLVE_FAIL: return "the linear solve failed (a singular iteration matrix)";
    case CV_RHSFUNC_FAIL:
    case CV_UNREC_RHSFUNC_ERR:
      return "the right-hand side function failed unrecoverably";
    case CV_FIRST_RHSFUNC_ERR:
      return "the right-hand side failed at the initial state (non-finite initial values?)";
    case CV_REPTD_RHSFUNC_ERR:
      return "the right-hand side returned non-finite values repeatedly, even after CVODE "
             "cut the step";
    case CV_MEM_NULL: return "CVODE memory was not created";
    case CV_ILL_INPUT: return "an input to CVODE was illegal (tolerances, sizes, times)";
    case CV_BAD_T: return "the requested time is outside the last step's interval";
    case CV_TOO_CLOSE:
      return "the output time is too close to the initial time to start the integration";
    default: return "see the CVODE user guide for this flag";
  }
}

}  // namespace

std::string cvode_flag_explanation(int flag) {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'd by CVODE: we free it
  std::string s = name ? name : "CV_UNKNOWN";
  std::free(name);
  s += " (";
  s += std::to_string(flag);
  s += "): ";
  s += flag_meaning(flag);
  return s;
}

struct CvodeIntegrator::Impl {
  std::size_t n = 0;
  RhsFunction rhs;
  DenseJacobianFunction jacobian;
  CvodeOptions options;
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  void* cvode = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  bool initialized = false;
  Real t_current = 0;
  std::exception_ptr pending;   // an exception thrown inside a callback
  std::string last_cvode_message;

  ~Impl() {
    if (cvode) CVodeFree(&cvode);
    if (linear_solver) SUNLinSolFree(linear_solver);
    if (matrix) SUNMatDestroy(matrix);
    if (y) N_VDestroy(y);
    if (context) SUNContext_Free(&context);
  }

  // CVODE prints errors to stderr by default; keep the text for our exception instead.
  static void error_handler(int, const char* module, const char* function, char* msg,
                            void* data) {
    auto* self = static_cast<Impl*>(data);
    self->last_cvode_message = std::string(module ? module : "") + "::" +
                               (function ? function : "") + ": " + (msg ? msg : "");
  }

  static int rhs_callback(realtype t, N_Vector yv, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    try {
      const Real* yy = N_VGetArrayPointer(yv);
      Real* dd = N_VGetArrayPointer(ydot);
      self->rhs(t, yy, dd);
      for (std::size_t i = 0; i < self->n; ++i)
        if (!std::isfinite(dd[i])) return 1;  // recoverable: CVODE retries with a smaller step
      return 0;
    } catch (...) {
      self->pending = std::current_exception();
      return -1;
    }
  }

  static int jacobian_callback(realtype t, N_Vector yv, N_Vector, SUNMatrix J, void* data,
                               N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(data);
    try {
      SUNMatZero(J);
      // Dense SUNMatrix storage is column-major with leading dimension n: the layout our
      // DenseJacobianFunction documents.
      self->jacobian(t, N_VGetArrayPointer(yv), SM_DATA_D(J));
      return 0;
    } catch (...) {
      self->pending = std::current_exception();
      return -1;
    }
  }

  void check(int flag, const char* call) {
    if (flag >= 0) return;
    if (pending) std::rethrow_exception(std::exchange(pending, nullptr));
    std::ostringstream os;
    os << "CVODE " << call << " failed: " << cvode_flag_explanation(flag);
    if (!last_cvode_message.empty()) os << " [" << last_cvode_message << "]";
    if (flag == CV_ILL_INPUT || flag == CV_BAD_T) throw InputError(os.str());
    throw NumericalFailure(os.str());
  }
};

CvodeIntegrator::CvodeIntegrator(std::size_t system_size, RhsFunction rhs,
                                 DenseJacobianFunction jacobian, const CvodeOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (system_size == 0) throw InputError("CvodeIntegrator: the system size must be at least 1");
  if (!rhs) throw InputError("CvodeIntegrator: no right-hand side function given");
  if (!(options.relative_tolerance > 0) || !(options.absolute_tolerance >= 0))
    throw InputError("CvodeIntegrator: relative_tolerance must be > 0 and absolute_tolerance >= 0");
  if (options.max_steps < 1) throw InputError("CvodeIntegrator: max_steps must be >= 1");
  Impl& m = *impl_;
  m.n = system_size;
  m.rhs = std::move(rhs);
  m.jacobian = std::move(jacobian);
  m.options = options;
  if (SUNContext_Create(nullptr, &m.context) != 0 || !m.context)
    throw NumericalFailure("CvodeIntegrator: SUNContext_Create failed");
  const auto n = static_cast<sunindextype>(system_size);
  m.y = N_VNew_Serial(n, m.context);
  if (!m.y) throw NumericalFailure("CvodeIntegrator: N_VNew_Serial failed (out of memory?)");
  N_VConst(0.0, m.y);
  m.cvode = CVodeCreate(CV_BDF, m.context);
  if (!m.cvode) throw NumericalFailure("CvodeIntegrator: CVodeCreate failed");
  m.check(CVodeSetErrHandlerFn(m.cvode, &Impl::error_handler, &m), "CVodeSetErrHandlerFn");
  m.check(CVodeInit(m.cvode, &Impl::rhs_callback, 0.0, m.y), "CVodeInit");
  m.check(CVodeSetUserData(m.cvode, &m), "CVodeSetUserData");
  m.check(CVodeSStolerances(m.cvode, options.relative_tolerance, options.absolute_tolerance),
          "CVodeSStolerances");
  m.check(CVodeSetMaxNumSteps(m.cvode, options.max_steps), "CVodeSetMaxNumSteps");
  const bool dense = options.linear_solver != LinearSolverKind::band;
  if (dense) {
    m.matrix = SUNDenseMatrix(n, n, m.context);
    if (!m.matrix) throw NumericalFailure("CvodeIntegrator: SUNDenseMatrix failed");
    m.linear_solver = options.linear_solver == LinearSolverKind::dense
                          ? make_eigen_dense_linear_solver(static_cast<long>(n), m.context)
                          : SUNLinSol_Dense(m.y, m.matrix, m.context);
  } else {
    const long mu = std::clamp(options.band_upper, 0L, static_cast<long>(system_size) - 1);
    const long ml = std::clamp(options.band_lower, 0L, static_cast<long>(system_size) - 1);
    m.matrix = SUNBandMatrix(n, static_cast<sunindextype>(mu), static_cast<sunindextype>(ml),
                             m.context);
    if (!m.matrix) throw NumericalFailure("CvodeIntegrator: SUNBandMatrix failed");
    m.linear_solver = SUNLinSol_Band(m.y, m.matrix, m.context);
  }
  if (!m.linear_solver) throw NumericalFailure("CvodeIntegrator: linear solver creation failed");
  m.check(CVodeSetLinearSolver(m.cvode, m.linear_solver, m.matrix), "CVodeSetLinearSolver");
  if (m.jacobian && dense)
    m.check(CVodeSetJacFn(m.cvode, &Impl::jacobian_callback), "CVodeSetJacFn");
}

CvodeIntegrator::~CvodeIntegrator() = default;
CvodeIntegrator::CvodeIntegrator(CvodeIntegrator&&) noexcept = default;
CvodeIntegrator& CvodeIntegrator::operator=(CvodeIntegrator&&) noexcept = default;

std::size_t CvodeIntegrator::size() const { return impl_->n; }

void CvodeIntegrator::initialize(Real t0, const std::vector<Real>& y0) {
  Impl& m = *impl_;
  if (y0.size() != m.n)
    throw InputError("CvodeIntegrator::initialize: initial state has " +
                     std::to_string(y0.size()) + " entries, expected " + std::to_string(m.n));
  for (Real v : y0)
    if (!std::isfinite(v))
      throw InputError("CvodeIntegrator::initialize: the initial state is not finite");
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(m.y));
  m.check(CVodeReInit(m.cvode, t0, m.y), "CVodeReInit");
  m.t_current = t0;
  m.initialized = true;
}

void CvodeIntegrator::advance_to(Real t_out, std::vector<Real>& y) {
  Impl& m = *impl_;
  if (!m.initialized) throw InputError("CvodeIntegrator::advance_to: call initialize() first");
  if (!(t_out >= m.t_current))
    throw InputError("CvodeIntegrator::advance_to: output time goes backwards");
  y.resize(m.n);
  if (t_out > m.t_current) {
    realtype t_reached = m.t_current;
    m.last_cvode_message.clear();
    const int flag = CVode(m.cvode, t_out, m.y, &t_reached, CV_NORMAL);
    if (flag < 0) {
      std::ostringstream at;
      at << "CVode at t = " << t_reached << " s (target " << t_out << " s)";
      m.check(flag, at.str().c_str());
    }
    m.t_current = t_out;
  }
  const Real* data = N_VGetArrayPointer(m.y);
  std::copy(data, data + m.n, y.begin());
}

CvodeStats CvodeIntegrator::stats() const {
  CvodeStats s;
  void* mem = impl_->cvode;
  CVodeGetNumSteps(mem, &s.steps);
  CVodeGetNumRhsEvals(mem, &s.rhs_evals);
  CVodeGetNumJacEvals(mem, &s.jacobian_evals);
  CVodeGetNumLinSolvSetups(mem, &s.linear_setups);
  CVodeGetNumErrTestFails(mem, &s.error_test_failures);
  CVodeGetNumNonlinSolvConvFails(mem, &s.nonlinear_conv_failures);
  return s;
}

}  // namespace afloc::reference
