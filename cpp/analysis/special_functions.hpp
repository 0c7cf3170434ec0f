#pragma once
// Special functions the distribution fits need (not in <cmath>).
#include "core/real.hpp"

namespace afloc::analysis {

/// Digamma psi(x) = d ln Gamma / dx for x > 0 (recurrence to x >= 6, then the asymptotic series).
Real digamma(Real x);
/// Trigamma psi'(x) for x > 0 (same method).
Real trigamma(Real x);
/// Regularised lower incomplete gamma P(a, x), a > 0, x >= 0 (series for x < a + 1,
/// Lentz continued fraction for Q otherwise); relative accuracy ~1e-14.
Real regularized_gamma_p(Real a, Real x);

/// Regularised incomplete beta I_x(a, b), a, b > 0, x in [0, 1] (continued fraction of
/// DLMF 8.17.22 by modified Lentz, with I_x(a, b) = 1 - I_{1-x}(b, a) past its convergence point).
Real regularized_incomplete_beta(Real a, Real b, Real x);

/// Student's t distribution function P(T <= t) with dof > 0 degrees of freedom (DLMF 8.17.25 form:
/// 1 - I_{dof/(dof+t^2)}(dof/2, 1/2) / 2 for t >= 0).
Real student_t_cdf(Real t, Real dof);

/// Quantile t_p of Student's t with dof degrees of freedom, p in (0, 1), by bisection on
/// student_t_cdf to a relative 1e-13 (t_0.975 = 12.706 for dof 1, -> 1.95996 as dof -> infinity).
Real student_t_quantile(Real p, Real dof);

}  // namespace afloc::analysis
