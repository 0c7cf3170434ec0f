#include "reference/chimmili_model.hpp"

#include <cmath>
#include <string>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace afloc::reference {

void validate(const ChimmiliParameters& p, bool check_equilibrium) {
  auto bad = [](const std::string& what) { throw InputError("Chimmili model: " + what); };
  if (!(p.primary_radius_m > 0)) bad("primary_radius_m must be > 0");
  if (check_equilibrium && !(p.equilibrium_radius_m > 0)) bad("equilibrium_radius_m must be > 0");
  if (!(p.volume_fraction >= 0 && p.volume_fraction < 1)) bad("volume_fraction must be in [0, 1)");
  if (!(p.shear_rate_1_per_s >= 0) || !std::isfinite(p.shear_rate_1_per_s))
    bad("shear_rate_1_per_s must be finite and >= 0");
  if (!(p.collision_efficiency >= 0 && p.collision_efficiency <= 1))
    bad("collision_efficiency must be in [0, 1]");
}

Real chimmili_rate_constant_1_per_s(const ChimmiliParameters& p) {
  // Eq 19 with pi in the denominator (notes item 2); Eq 17 with n R^3 = 3 phi/(4 pi) gives the
  // same constant: (32/3)(3 phi/(4 pi)) gamma beta = 8 phi gamma beta / pi.
  return 8.0 * p.volume_fraction * p.shear_rate_1_per_s * p.collision_efficiency / kPi;
}

Real chimmili_radius_m(const ChimmiliParameters& p, Real t_s) {
  validate(p);
  const Real ratio3 = std::pow(p.equilibrium_radius_m / p.primary_radius_m, 3);
  const Real decay = std::exp(-chimmili_rate_constant_1_per_s(p) * t_s);
  return p.equilibrium_radius_m / std::cbrt(1.0 + (ratio3 - 1.0) * decay);  // Eq 20
}

Real no_fragmentation_radius_m(const ChimmiliParameters& p, Real t_s) {
  validate(p, false);
  return p.primary_radius_m * std::exp(chimmili_rate_constant_1_per_s(p) * t_s / 3.0);  // Eq 18
}

namespace {

RadiusHistory solve_radius_ode(const ChimmiliParameters& p, const std::vector<Real>& times_s,
                               const CvodeOptions& options, RhsFunction rhs,
                               DenseJacobianFunction jac) {
  for (std::size_t i = 0; i < times_s.size(); ++i)
    if (!(times_s[i] >= 0) || (i > 0 && times_s[i] < times_s[i - 1]))
      throw InputError("Chimmili ODE: output times must be >= 0 and ascending");
  RadiusHistory out;
  CvodeIntegrator integrator(1, std::move(rhs), std::move(jac), options);
  integrator.initialize(0.0, {1.0});  // x = n/n0 = 1: all primaries at t = 0
  std::vector<Real> x;
  for (Real t : times_s) {
    integrator.advance_to(t, x);
    if (!(x[0] > 0))
      throw NumericalFailure("Chimmili ODE: n/n0 = " + std::to_string(x[0]) + " <= 0 at t = " +
                             std::to_string(t) + " s; tighten the tolerances");
    out.time_s.push_back(t);
    out.radius_m.push_back(p.primary_radius_m / std::cbrt(x[0]));  // R_F = R_p (n0/n)^(1/3)
  }
  out.stats = integrator.stats();
  return out;
}

}  // namespace

RadiusHistory solve_chimmili_ode(const ChimmiliParameters& p, const std::vector<Real>& times_s,
                                 const CvodeOptions& options) {
  validate(p);
  const Real k = chimmili_rate_constant_1_per_s(p);
  const Real x_eq = std::pow(p.primary_radius_m / p.equilibrium_radius_m, 3);  // n_eq/n0
  // Eq 19 divided by n0.
  auto rhs = [k, x_eq](Real, const Real* x, Real* dx) { dx[0] = -k * (x[0] - x_eq); };
  auto jac = [k](Real, const Real*, Real* J) { J[0] = -k; };
  return solve_radius_ode(p, times_s, options, rhs, jac);
}

RadiusHistory solve_no_fragmentation_ode(const ChimmiliParameters& p,
                                         const std::vector<Real>& times_s,
                                         const CvodeOptions& options) {
  validate(p, false);
  const Real Rp3 = std::pow(p.primary_radius_m, 3);
  const Real n0 = 3.0 * p.volume_fraction / (4.0 * kPi * Rp3);  // primaries per m^3
  const Real gb = p.shear_rate_1_per_s * p.collision_efficiency;
  // Eq 17 divided by n0, x = n/n0, R_F^3 = R_p^3 / x (flocs keep the primaries' volume).
  auto rhs = [n0, Rp3, gb](Real, const Real* x, Real* dx) {
    const Real RF3 = Rp3 / x[0];
    dx[0] = -(32.0 / 3.0) * n0 * x[0] * x[0] * RF3 * gb;
  };
  auto jac = [n0, Rp3, gb](Real, const Real*, Real* J) { J[0] = -(32.0 / 3.0) * n0 * Rp3 * gb; };
  return solve_radius_ode(p, times_s, options, rhs, jac);
}

}  // namespace afloc::reference
