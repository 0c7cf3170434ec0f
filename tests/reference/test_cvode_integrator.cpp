// CVODE wrapper: closed form of a linear ODE, and every error path gives a clear message.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"
#include "reference/cvode_integrator.hpp"

using namespace afloc;
using namespace afloc::reference;

TEST(CvodeIntegrator, DecayMatchesExponentialWithinToleranceDenseAndBand) {
  // y' = -A y with A = diag(1, 10, 100): y_i = exp(-a_i t). Global error bound 100 x reltol:
  // CVODE controls the local error, the global error is a modest multiple of it.
  const Real a[3] = {1, 10, 100};
  for (auto kind : {LinearSolverKind::dense, LinearSolverKind::dense_sundials, LinearSolverKind::band}) {
    CvodeOptions o;
    o.relative_tolerance = 1e-9;
    o.absolute_tolerance = 1e-15;
    o.linear_solver = kind;
    CvodeIntegrator cv(3, [&](Real, const Real* y, Real* d) { for (int i = 0; i < 3; ++i) d[i] = -a[i] * y[i]; },
                       [&](Real, const Real*, Real* J) { for (int i = 0; i < 3; ++i) J[i + 3 * i] = -a[i]; }, o);
    cv.initialize(0.0, {1, 1, 1});
    std::vector<Real> y;
    cv.advance_to(0.1, y);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(y[i], std::exp(-a[i] * 0.1), 100 * o.relative_tolerance * std::exp(-a[i] * 0.1) + 100 * o.absolute_tolerance);
    EXPECT_GT(cv.stats().steps, 0);
  }
}

TEST(CvodeIntegrator, BadArgumentsAreInputErrors) {
  auto rhs = [](Real, const Real*, Real* d) { d[0] = 0; };
  EXPECT_THROW(CvodeIntegrator(0, rhs, {}, {}), InputError);
  CvodeOptions bad;
  bad.relative_tolerance = 0;
  EXPECT_THROW(CvodeIntegrator(1, rhs, {}, bad), InputError);
  CvodeIntegrator cv(1, rhs, {}, {});
  std::vector<Real> y;
  EXPECT_THROW(cv.advance_to(1.0, y), InputError);  // not initialised
  EXPECT_THROW(cv.initialize(0.0, {1.0, 2.0}), InputError);
  EXPECT_THROW(cv.initialize(0.0, {std::numeric_limits<Real>::quiet_NaN()}), InputError);
  cv.initialize(1.0, {1.0});
  EXPECT_THROW(cv.advance_to(0.5, y), InputError);  // backwards
}

TEST(CvodeIntegrator, NonFiniteRightHandSideGivesNamedFlag) {
  CvodeIntegrator cv(1, [](Real, const Real*, Real* d) { d[0] = std::numeric_limits<Real>::infinity(); }, {}, {});
  cv.initialize(0.0, {1.0});
  std::vector<Real> y;
  try {
    cv.advance_to(1.0, y);
    FAIL() << "expected NumericalFailure";
  } catch (const NumericalFailure& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("CV_FIRST_RHSFUNC_ERR"), std::string::npos) << msg;
    EXPECT_NE(msg.find("non-finite"), std::string::npos) << msg;
  }
}

TEST(CvodeIntegrator, ExceptionInRightHandSideIsRethrown) {
  CvodeIntegrator cv(1, [](Real t, const Real*, Real* d) {
    if (t > 0.5) throw std::out_of_range("rhs says no");
    d[0] = 1; }, {}, {});
  cv.initialize(0.0, {0.0});
  std::vector<Real> y;
  EXPECT_THROW(cv.advance_to(1.0, y), std::out_of_range);
}

TEST(CvodeIntegrator, TooManyStepsIsNumericalFailureNamingMaxSteps) {
  CvodeOptions o;
  o.max_steps = 3;
  CvodeIntegrator cv(1, [](Real t, const Real*, Real* d) { d[0] = std::cos(1000 * t); }, {}, o);
  cv.initialize(0.0, {0.0});
  std::vector<Real> y;
  try {
    cv.advance_to(10.0, y);
    FAIL() << "expected NumericalFailure";
  } catch (const NumericalFailure& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("CV_TOO_MUCH_WORK"), std::string::npos) << msg;
    EXPECT_NE(msg.find("max_steps"), std::string::npos) << msg;
  }
}

TEST(CvodeIntegrator, FlagExplanationNamesTheFlag) {
  EXPECT_NE(cvode_flag_explanation(-1).find("CV_TOO_MUCH_WORK"), std::string::npos);
  EXPECT_NE(cvode_flag_explanation(-4).find("CV_CONV_FAILURE"), std::string::npos);
}
