#pragma once
// The registries of the model categories whose value is a setting of a library that does not
// choose by name itself (the DEM's boundaries and integrator, the coupling mode, the contact
// law's sub-models). The categories that build a module keep their registry beside the module:
// drag::drag_law_registry, flow::prescribed_flow_registry, flocs::coalescence_registry,
// flocs::fragmentation_registry and the flocs option registries. The case schema takes every
// choice key's allowed values from one of these (case_definition.cpp), and case_config.cpp
// turns each choice into its value by a lookup here: no if-chain on a choice string.
#include "core/registry.hpp"
#include "coupling/coupled_flow.hpp"
#include "dem/contact_law.hpp"
#include "dem/dem_system.hpp"
#include "dem/domain.hpp"

namespace afloc::app {

/// &domain lower_boundary / upper_boundary: "wall", "symmetry" (an unknown name is refused,
/// never taken for a symmetry plane).
const Registry<dem::BoundaryKind>& boundary_kind_registry();

/// &particles integrator: "uniform", "multirate" (docs/multirate.md).
const Registry<dem::Integrator>& integrator_registry();
/// &particles sub_step_margin: "full" (reach_margin_m at every sub-step level), "scaled"
/// (in proportion to the sub-step's length); the value is "scaled" (docs/multirate.md).
const Registry<bool>& sub_step_margin_registry();

/// How the bodies start moving (&particles initial_velocity).
enum class InitialVelocity {
  fluid,  ///< the local fluid velocity, spinning with half the local vorticity
  rest,   ///< at rest
};
/// &particles initial_velocity: "fluid", "rest".
const Registry<InitialVelocity>& initial_velocity_registry();

/// The contact settings a sub-model reads, in SI units (&contact).
struct ContactSettings {
  Real spring_constant_N_per_m;     ///< k_n
  Real restitution;                 ///< e
  Real tangential_stiffness_ratio;  ///< k_t / k_n
  Real friction_coefficient;        ///< mu_p
};
/// A contact sub-model: fills its part of the law from the settings.
using ContactSubModel = void (*)(const ContactSettings&, dem::LinearSpringDashpot&);
/// &contact normal_model: "linear_spring_dashpot" (Table 1).
const Registry<ContactSubModel>& normal_contact_registry();
/// &contact tangential_model: "spring_dashpot_coulomb" (Table 1), "none".
const Registry<ContactSubModel>& tangential_contact_registry();

/// &coupling mode: "two_way", "one_way".
const Registry<coupling::CouplingMode>& coupling_mode_registry();
/// &coupling fluid_time_scheme: "euler", "bdf2" (values of pf_options time_scheme).
const Registry<int>& fluid_time_scheme_registry();
/// &coupling exchange: "explicit", "semi_implicit" (docs/coupling.md).
const Registry<coupling::ExchangeScheme>& exchange_scheme_registry();

/// The fluid field over the DEM sub-steps of one fluid step.
enum class TimeInterpolation {
  hold,  ///< held at the start of the fluid step (Figure 2): the only one the coupling does
};
/// &coupling time_interpolation: "hold".
const Registry<TimeInterpolation>& time_interpolation_registry();

}  // namespace afloc::app
