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

}  // namespace afloc::analysis
