#include "analysis/special_functions.hpp"

#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace afloc::analysis {

Real digamma(Real x) {
  if (!(x > 0)) throw InputError("digamma: x must be > 0");
  Real acc = 0;
  while (x < 10) {  // psi(x) = psi(x + 1) - 1/x; at x >= 10 the series below errs < 3e-14
    acc -= 1 / x;
    x += 1;
  }
  const Real f = 1 / (x * x);
  // Asymptotic series: ln x - 1/(2x) - sum_{k=1..6} B_2k / (2k x^2k).
  const Real series = f * (1.0 / 12 - f * (1.0 / 120 - f * (1.0 / 252 - f * (1.0 / 240 - f * (1.0 / 132 - f * (691.0 / 32760))))));
  return acc + std::log(x) - 0.5 / x - series;
}

Real trigamma(Real x) {
  if (!(x > 0)) throw InputError("trigamma: x must be > 0");
  Real acc = 0;
  while (x < 10) {  // psi'(x) = psi'(x + 1) + 1/x^2; series error < 3e-14 at x >= 10
    acc += 1 / (x * x);
    x += 1;
  }
  const Real f = 1 / (x * x);
  // 1/x + 1/(2x^2) + sum B_2k / x^(2k+1).
  const Real series = (1 + f * (1.0 / 6 - f * (1.0 / 30 - f * (1.0 / 42 - f * (1.0 / 30 - f * (5.0 / 66)))))) / x;
  return acc + series + 0.5 * f;
}

Real regularized_gamma_p(Real a, Real x) {
  if (!(a > 0) || !(x >= 0)) throw InputError("regularized_gamma_p: need a > 0 and x >= 0");
  if (x == 0) return 0;
  const Real eps = std::numeric_limits<Real>::epsilon();
  const Real log_prefactor = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1) {
    // P = x^a e^-x / Gamma(a+1) * sum_n x^n / ((a+1)...(a+n)).
    Real term = 1 / a, sum = term, ap = a;
    for (int n = 0; n < 10000; ++n) {
      ap += 1;
      term *= x / ap;
      sum += term;
      if (std::abs(term) < std::abs(sum) * eps) break;
    }
    return sum * std::exp(log_prefactor);
  }
  // Q by the continued fraction 1/(x+1-a- 1(1-a)/(x+3-a- 2(2-a)/(x+5-a- ...))), modified Lentz.
  const Real tiny = 1e-300;
  Real b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const Real an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const Real delta = d * c;
    h *= delta;
    if (std::abs(delta - 1) < eps) break;
  }
  return 1 - std::exp(log_prefactor) * h;
}

namespace {

// The continued fraction of I_x(a, b) (DLMF 8.17.22), converging fast for x < (a + 1) / (a + b + 2):
// I_x = front / (1 + d1 / (1 + d2 / (1 + ...))), d_{2m} = m (b - m) x / ((a + 2m - 1)(a + 2m)),
// d_{2m+1} = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1)). The denominator G = 1 + d1 / (...)
// is evaluated by modified Lentz (b_0 = 1, every b_n = 1, a_n = d_n); returns 1 / G.
Real incomplete_beta_fraction(Real a, Real b, Real x) {
  const Real eps = std::numeric_limits<Real>::epsilon();
  const Real tiny = 1e-300;
  Real c = 1, d = 0, g = 1;
  for (int n = 1; n < 20000; ++n) {
    Real dn = 0;
    if (n % 2 == 0) {
      const Real m = n / 2;
      dn = m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m));
    } else {
      const Real m = (n - 1) / 2;
      dn = -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
    }
    d = 1 + dn * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1 + dn / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const Real delta = c * d;
    g *= delta;
    if (std::abs(delta - 1) < eps) break;
  }
  return 1 / g;
}

}  // namespace

Real regularized_incomplete_beta(Real a, Real b, Real x) {
  if (!(a > 0) || !(b > 0) || !(x >= 0 && x <= 1))
    throw InputError("regularized_incomplete_beta: need a, b > 0 and x in [0, 1]");
  if (x == 0) return 0;
  if (x == 1) return 1;
  if (x > (a + 1) / (a + b + 2)) return 1 - regularized_incomplete_beta(b, a, 1 - x);
  const Real log_front = a * std::log(x) + b * std::log1p(-x) + std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b);
  return std::exp(log_front) / a * incomplete_beta_fraction(a, b, x);
}

Real student_t_cdf(Real t, Real dof) {
  if (!(dof > 0)) throw InputError("student_t_cdf: dof must be > 0");
  if (std::isnan(t)) return t;
  const Real tail = 0.5 * regularized_incomplete_beta(0.5 * dof, 0.5, dof / (dof + t * t));
  return t >= 0 ? 1 - tail : tail;
}

Real student_t_quantile(Real p, Real dof) {
  if (!(p > 0 && p < 1) || !(dof > 0)) throw InputError("student_t_quantile: need p in (0, 1) and dof > 0");
  if (p < 0.5) return -student_t_quantile(1 - p, dof);
  if (p == 0.5) return 0;
  Real lo = 0, hi = 1;
  while (student_t_cdf(hi, dof) < p) {
    lo = hi;
    hi *= 2;
    if (hi > 1e300) return std::numeric_limits<Real>::infinity();
  }
  for (int it = 0; it < 400 && hi - lo > 1e-13 * hi; ++it) {
    const Real mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace afloc::analysis
