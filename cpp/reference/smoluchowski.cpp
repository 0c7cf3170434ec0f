#include "reference/smoluchowski.hpp"

#include <cmath>

#include "core/error.hpp"

namespace afloc::reference {

namespace {
void check_class(int k, const char* who) {
  if (k < 1) throw InputError(std::string(who) + ": class k must be >= 1");
}
}  // namespace

Real smoluchowski_constant_kernel_class(int k, Real n0_per_m3, Real kernel_m3_per_s, Real t_s) {
  check_class(k, "smoluchowski_constant_kernel_class");
  const Real half_tau = 0.5 * kernel_m3_per_s * n0_per_m3 * t_s;
  if (half_tau <= 0) return k == 1 ? n0_per_m3 : 0.0;  // t = 0: all singlets
  // Logs keep large k from overflowing the powers.
  return n0_per_m3 * std::exp((k - 1) * std::log(half_tau) - (k + 1) * std::log1p(half_tau));
}

Real smoluchowski_constant_kernel_total(Real n0_per_m3, Real kernel_m3_per_s, Real t_s) {
  return n0_per_m3 / (1.0 + 0.5 * kernel_m3_per_s * n0_per_m3 * t_s);
}

Real smoluchowski_constant_kernel_second_moment(Real n0_per_m3, Real kernel_m3_per_s, Real t_s) {
  return n0_per_m3 * (1.0 + kernel_m3_per_s * n0_per_m3 * t_s);  // dM2/dt = K M1^2
}

Real smoluchowski_sum_kernel_class(int k, Real n0_per_m3, Real k0_m3_per_s, Real t_s) {
  check_class(k, "smoluchowski_sum_kernel_class");
  const Real T = -std::expm1(-k0_m3_per_s * n0_per_m3 * t_s);
  if (T <= 0) return k == 1 ? n0_per_m3 : 0.0;
  const Real kk = static_cast<Real>(k);
  return n0_per_m3 * std::exp(std::log1p(-T) + (kk - 1) * std::log(kk * T) - kk * T - std::lgamma(kk + 1));
}

Real smoluchowski_sum_kernel_total(Real n0_per_m3, Real k0_m3_per_s, Real t_s) {
  return n0_per_m3 * std::exp(-k0_m3_per_s * n0_per_m3 * t_s);  // dN/dt = -K0 M1 N
}

Real smoluchowski_sum_kernel_second_moment(Real n0_per_m3, Real k0_m3_per_s, Real t_s) {
  return n0_per_m3 * std::exp(2 * k0_m3_per_s * n0_per_m3 * t_s);  // dM2/dt = 2 K0 M1 M2
}

namespace {
Real product_time(Real n0, Real k0, Real t) {
  const Real T = k0 * n0 * t;
  if (!(T < 1)) throw InputError("product kernel closed form: K0 N0 t = " + std::to_string(T) + " is at or past gelation (1)");
  return T;
}
}  // namespace

Real smoluchowski_product_kernel_class(int k, Real n0_per_m3, Real k0_m3_per_s, Real t_s) {
  check_class(k, "smoluchowski_product_kernel_class");
  const Real T = product_time(n0_per_m3, k0_m3_per_s, t_s);
  if (T <= 0) return k == 1 ? n0_per_m3 : 0.0;
  const Real kk = static_cast<Real>(k);
  return n0_per_m3 * std::exp((kk - 3) * std::log(kk) + (kk - 1) * std::log(T) - kk * T - std::lgamma(kk));
}

Real smoluchowski_product_kernel_total(Real n0_per_m3, Real k0_m3_per_s, Real t_s) {
  return n0_per_m3 * (1 - 0.5 * product_time(n0_per_m3, k0_m3_per_s, t_s));  // dN/dt = -K0 M1^2/2
}

Real smoluchowski_product_kernel_second_moment(Real n0_per_m3, Real k0_m3_per_s, Real t_s) {
  return n0_per_m3 / (1 - product_time(n0_per_m3, k0_m3_per_s, t_s));  // dM2/dt = K0 M2^2
}

Real random_scission_class(int k, int length, Real n0_per_m3, Real bond_rate_1_per_s, Real t_s) {
  if (k < 1 || k > length) throw InputError("random_scission_class: k must be in 1..length");
  // Each of a chain's bonds survives independently with probability q; a fragment of k is k - 1
  // intact bonds bounded by two cuts (or a chain end).
  const Real q = std::exp(-bond_rate_1_per_s * t_s), p = -std::expm1(-bond_rate_1_per_s * t_s);
  const Real qk = std::pow(q, k - 1);
  if (k == length) return n0_per_m3 * qk;
  return n0_per_m3 * qk * p * (2 + (length - k - 1) * p);
}

Real equal_binary_cascade_level(int j, int m, Real n0_per_m3, Real rate_1_per_s, Real t_s) {
  if (m < 0 || j < 0 || j > m) throw InputError("equal_binary_cascade_level: need 0 <= j <= m");
  const Real st = rate_1_per_s * t_s;
  auto poisson = [st](int i) { return std::exp(i * std::log(st) - st - std::lgamma(i + 1.0)); };
  if (st <= 0) return j == 0 ? n0_per_m3 : 0.0;
  if (j < m) return n0_per_m3 * std::ldexp(poisson(j), j);
  Real below = 0;
  for (int i = 0; i < m; ++i) below += poisson(i);
  return n0_per_m3 * std::ldexp(1 - below, m);
}

Real aggregation_scission_steady_total(Real k0_m3_per_s, Real bond_rate_1_per_s, Real primaries_per_m3) {
  const Real a = 2 * bond_rate_1_per_s / k0_m3_per_s;
  // N^2 + a N - a M = 0, the stable root; written without cancellation.
  return 2 * a * primaries_per_m3 / (a + std::sqrt(a * a + 4 * a * primaries_per_m3));
}

Real aggregation_scission_steady_class(int k, Real k0_m3_per_s, Real bond_rate_1_per_s, Real primaries_per_m3) {
  check_class(k, "aggregation_scission_steady_class");
  const Real a = 2 * bond_rate_1_per_s / k0_m3_per_s;
  const Real x = 1 - aggregation_scission_steady_total(k0_m3_per_s, bond_rate_1_per_s, primaries_per_m3) / primaries_per_m3;
  return a * std::pow(x, k);
}

}  // namespace afloc::reference
