#include "app/model_registries.hpp"

namespace afloc::app {

const Registry<dem::BoundaryKind>& boundary_kind_registry() {
  static const Registry<dem::BoundaryKind> r("boundary kind",
                                             {{"wall", dem::BoundaryKind::wall}, {"symmetry", dem::BoundaryKind::symmetry}});
  return r;
}

const Registry<dem::Integrator>& integrator_registry() {
  static const Registry<dem::Integrator> r("integrator",
                                           {{"uniform", dem::Integrator::uniform}, {"multirate", dem::Integrator::multirate}});
  return r;
}

const Registry<bool>& sub_step_margin_registry() {
  static const Registry<bool> r("sub-step margin", {{"full", false}, {"scaled", true}});
  return r;
}

const Registry<InitialVelocity>& initial_velocity_registry() {
  static const Registry<InitialVelocity> r("initial velocity",
                                           {{"fluid", InitialVelocity::fluid}, {"rest", InitialVelocity::rest}});
  return r;
}

namespace {

// Table 1 normal law: k_n from the case, zeta_n from the restitution coefficient.
void linear_spring_dashpot(const ContactSettings& s, dem::LinearSpringDashpot& law) {
  law.normal_stiffness_N_per_m = s.spring_constant_N_per_m;
  law.normal_damping_ratio = dem::damping_ratio_from_restitution(s.restitution);
}

// Table 1 tangential law: k_t = ratio k_n, the normal damping ratio, Coulomb limit mu_p.
// Runs after the normal sub-model (it reads k_n and zeta_n from the law).
void spring_dashpot_coulomb(const ContactSettings& s, dem::LinearSpringDashpot& law) {
  law.tangential = true;
  law.tangential_stiffness_N_per_m = s.tangential_stiffness_ratio * law.normal_stiffness_N_per_m;
  law.tangential_damping_ratio = law.normal_damping_ratio;
  law.friction_coefficient = s.friction_coefficient;
}

void no_tangential(const ContactSettings& /*s*/, dem::LinearSpringDashpot& law) { law.tangential = false; }

}  // namespace

const Registry<ContactSubModel>& normal_contact_registry() {
  static const Registry<ContactSubModel> r("normal contact model", {{"linear_spring_dashpot", &linear_spring_dashpot}});
  return r;
}

const Registry<ContactSubModel>& tangential_contact_registry() {
  static const Registry<ContactSubModel> r("tangential contact model",
                                           {{"spring_dashpot_coulomb", &spring_dashpot_coulomb}, {"none", &no_tangential}});
  return r;
}

const Registry<coupling::CouplingMode>& coupling_mode_registry() {
  static const Registry<coupling::CouplingMode> r(
      "coupling mode", {{"two_way", coupling::CouplingMode::two_way}, {"one_way", coupling::CouplingMode::one_way}});
  return r;
}

const Registry<int>& fluid_time_scheme_registry() {
  static const Registry<int> r("fluid time scheme", {{"euler", PF_TIME_EULER}, {"bdf2", PF_TIME_BDF2}});
  return r;
}

const Registry<coupling::ExchangeScheme>& exchange_scheme_registry() {
  static const Registry<coupling::ExchangeScheme> r(
      "exchange scheme", {{"explicit", coupling::ExchangeScheme::explicit_impulse},
                          {"semi_implicit", coupling::ExchangeScheme::semi_implicit}});
  return r;
}

const Registry<TimeInterpolation>& time_interpolation_registry() {
  static const Registry<TimeInterpolation> r("time interpolation", {{"hold", TimeInterpolation::hold}});
  return r;
}

}  // namespace afloc::app
