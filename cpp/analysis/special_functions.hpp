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

}  // namespace afloc::analysis
