#include "reference/smoluchowski.hpp"

#include <cmath>

#include "core/error.hpp"

namespace afloc::reference {

Real smoluchowski_constant_kernel_class(int k, Real n0_per_m3, Real kernel_m3_per_s, Real t_s) {
  if (k < 1) throw InputError("smoluchowski_constant_kernel_class: class k must be >= 1");
  const Real half_tau = 0.5 * kernel_m3_per_s * n0_per_m3 * t_s;
  if (half_tau <= 0) return k == 1 ? n0_per_m3 : 0.0;  // t = 0: all singlets
  // Logs keep large k from overflowing the powers.
  return n0_per_m3 * std::exp((k - 1) * std::log(half_tau) - (k + 1) * std::log1p(half_tau));
}

Real smoluchowski_constant_kernel_total(Real n0_per_m3, Real kernel_m3_per_s, Real t_s) {
  return n0_per_m3 / (1.0 + 0.5 * kernel_m3_per_s * n0_per_m3 * t_s);
}

}  // namespace afloc::reference
