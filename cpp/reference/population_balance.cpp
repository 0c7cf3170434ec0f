#include "reference/population_balance.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace afloc::reference {

PopulationBalance::PopulationBalance(const PopulationBalanceParameters& p) : p_(p) {
  auto bad = [](const std::string& what) { throw InputError("population balance: " + what); };
  if (p.class_count < 1) bad("class_count must be >= 1");
  if (p.class_count > 5000) bad("class_count > 5000 is too large for a dense Jacobian");
  if (!(p.primary_radius_m > 0)) bad("primary_radius_m must be > 0");
  if (!(p.fractal_dimension >= 1 && p.fractal_dimension <= 3)) bad("fractal_dimension must be in [1, 3]");
  if (!(p.shear_rate_1_per_s >= 0)) bad("shear_rate_1_per_s must be >= 0");
  if (!(p.collision_efficiency >= 0 && p.collision_efficiency <= 1))
    bad("collision_efficiency must be in [0, 1]");
  if (!(p.constant_kernel_m3_per_s >= 0)) bad("constant_kernel_m3_per_s must be >= 0");
  if (!(p.fragmentation_prefactor >= 0)) bad("fragmentation_prefactor must be >= 0");
  const int N = p.class_count;
  K_.assign(static_cast<std::size_t>(N) * N, 0.0);
  const Real count = p.collision_count == CollisionCount::levich ? 2.0 : 1.0;
  for (int i = 1; i <= N; ++i)
    for (int j = 1; j <= N; ++j) {
      Real K = 0;
      if (p.kernel == AggregationKernel::constant) {
        K = p.constant_kernel_m3_per_s;
      } else {
        const Real Rsum = collision_radius_m(i) + collision_radius_m(j);
        K = count * p.collision_efficiency * (4.0 / 3.0) * p.shear_rate_1_per_s * Rsum * Rsum * Rsum;
      }
      K_[static_cast<std::size_t>(i - 1) * N + (j - 1)] = K;
    }
  S_.assign(N, 0.0);
  for (int i = 2; i <= N; ++i)
    S_[i - 1] = p.fragmentation_prefactor *
                std::pow(p.shear_rate_1_per_s, p.fragmentation_shear_exponent) *
                std::pow(collision_radius_m(i) / p.primary_radius_m, p.fragmentation_size_exponent);
}

Real PopulationBalance::collision_radius_m(int i) const {
  return p_.primary_radius_m * std::pow(static_cast<Real>(i), 1.0 / p_.fractal_dimension);
}

Real PopulationBalance::kernel_m3_per_s(int i, int j) const {
  return K_[static_cast<std::size_t>(i - 1) * p_.class_count + (j - 1)];
}

Real PopulationBalance::fragmentation_rate_1_per_s(int i) const { return S_[i - 1]; }

// y = n / scale; dy/dt = f(n)/scale, so the kernel acts with K * scale.
void PopulationBalance::rhs_scaled(const Real* y, Real* dy, Real scale) const {
  const int N = p_.class_count;
  const auto K = [&](int i, int j) { return K_[static_cast<std::size_t>(i - 1) * N + (j - 1)]; };
  // Fragmentation gain of class k from all larger classes, as a suffix sum: O(N).
  Real frag_gain = 0;
  for (int k = N; k >= 1; --k) {
    Real gain = 0;
    for (int i = 1; i < k; ++i) gain += 0.5 * K(i, k - i) * y[i - 1] * y[k - i - 1];
    Real loss_rate = 0;
    for (int j = 1; j <= N - k; ++j) loss_rate += K(k, j) * y[j - 1];  // only i + j <= N
    dy[k - 1] = scale * (gain - y[k - 1] * loss_rate) + frag_gain - S_[k - 1] * y[k - 1];
    if (k >= 2) frag_gain += 2.0 / (k - 1) * S_[k - 1] * y[k - 1];  // b(m|k) = 2/(k-1)
  }
}

void PopulationBalance::jacobian_scaled(const Real* y, Real* J, Real scale) const {
  const int N = p_.class_count;
  const auto K = [&](int i, int j) { return K_[static_cast<std::size_t>(i - 1) * N + (j - 1)]; };
  const auto at = [&](int k, int l) -> Real& {
    return J[static_cast<std::size_t>(k - 1) + static_cast<std::size_t>(l - 1) * N];
  };
  for (int k = 1; k <= N; ++k) {
    for (int i = 1; i < k; ++i) {  // gain 1/2 K_{i,k-i} y_i y_{k-i}
      const int j = k - i;
      at(k, i) += scale * 0.5 * K(i, j) * y[j - 1];
      at(k, j) += scale * 0.5 * K(i, j) * y[i - 1];
    }
    Real loss_rate = 0;
    for (int j = 1; j <= N - k; ++j) {  // loss y_k sum_j K_kj y_j
      loss_rate += K(k, j) * y[j - 1];
      at(k, j) -= scale * y[k - 1] * K(k, j);
    }
    at(k, k) -= scale * loss_rate + S_[k - 1];
    for (int i = k + 1; i <= N; ++i) at(k, i) += 2.0 / (i - 1) * S_[i - 1];
  }
}

void PopulationBalance::rhs(const Real* n, Real* dndt) const { rhs_scaled(n, dndt, 1.0); }
void PopulationBalance::jacobian(const Real* n, Real* jac) const { jacobian_scaled(n, jac, 1.0); }

PopulationHistory PopulationBalance::solve(const std::vector<Real>& n0,
                                           const std::vector<Real>& times_s,
                                           const CvodeOptions& options) const {
  const int N = p_.class_count;
  if (static_cast<int>(n0.size()) != N)
    throw InputError("population balance: initial state has " + std::to_string(n0.size()) +
                     " classes, expected " + std::to_string(N));
  for (Real v : n0)
    if (!(v >= 0) || !std::isfinite(v))
      throw InputError("population balance: initial number densities must be finite and >= 0");
  for (std::size_t i = 0; i < times_s.size(); ++i)
    if (!(times_s[i] >= 0) || (i > 0 && times_s[i] < times_s[i - 1]))
      throw InputError("population balance: output times must be >= 0 and ascending");
  const Real mass = primary_number_density(n0);
  const Real scale = mass > 0 ? mass : 1.0;  // no particles: any scale, the state stays zero
  auto rhs = [this, scale](Real, const Real* y, Real* dy) { rhs_scaled(y, dy, scale); };
  DenseJacobianFunction jac;
  if (options.linear_solver == LinearSolverKind::dense)
    jac = [this, scale](Real, const Real* y, Real* J) { jacobian_scaled(y, J, scale); };
  CvodeIntegrator integrator(static_cast<std::size_t>(N), rhs, jac, options);
  std::vector<Real> y(n0.size());
  for (int k = 0; k < N; ++k) y[k] = n0[k] / scale;
  integrator.initialize(0.0, y);
  PopulationHistory out;
  for (Real t : times_s) {
    integrator.advance_to(t, y);
    std::vector<Real> n(y.size());
    for (int k = 0; k < N; ++k) n[k] = y[k] * scale;
    out.time_s.push_back(t);
    out.number_density.push_back(std::move(n));
  }
  out.stats = integrator.stats();
  return out;
}

std::vector<Real> monodisperse_state(int class_count, Real primaries_per_m3) {
  if (class_count < 1) throw InputError("monodisperse_state: class_count must be >= 1");
  std::vector<Real> n(static_cast<std::size_t>(class_count), 0.0);
  n[0] = primaries_per_m3;
  return n;
}

Real total_number_density(const std::vector<Real>& n) {
  Real s = 0;
  for (Real v : n) s += v;
  return s;
}

Real primary_number_density(const std::vector<Real>& n) {
  Real s = 0;
  for (std::size_t k = 0; k < n.size(); ++k) s += static_cast<Real>(k + 1) * n[k];
  return s;
}

Real mean_radius_over_primary(const std::vector<Real>& n, Real fractal_dimension) {
  Real num = 0, den = 0;
  for (std::size_t k = 0; k < n.size(); ++k) {
    num += n[k] * std::pow(static_cast<Real>(k + 1), 1.0 / fractal_dimension);
    den += n[k];
  }
  return den > 0 ? num / den : 0.0;
}

Real mean_primaries_per_floc(const std::vector<Real>& n) {
  const Real total = total_number_density(n);
  return total > 0 ? primary_number_density(n) / total : 0.0;
}

}  // namespace afloc::reference
