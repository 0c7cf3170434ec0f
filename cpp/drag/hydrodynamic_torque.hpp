#pragma once
// Hydrodynamic torque on each primary about its own centre: a choice absent from the paper
// (Eq 5-6 have no fluid torque), off by default, a case key so that its effect on every claim
// can be measured (docs/model.md "Hydrodynamic torque").
//
// "stokes_rotlet": a sphere of radius R rotating at omega in a fluid whose local rotation rate
// is Omega (half the vorticity) feels, in creeping flow, T = 8 pi mu R^3 (Omega - omega)
// (the rotlet; Happel and Brenner): k = 8 pi mu R^3. At Table 2 (mu = 2.4e-4 Pa s, R = 0.5 um)
// k = 7.5e-22 N m s and a free primary's rotation relaxes to Omega in I/k = 8.3e-8 s. The
// porosity correction of the drag (Gidaspow) is not applied to the torque: no correlation
// for it exists at these porosities, and the flocs of this scene are dilute (eps > 0.8).
// The reaction torque on the fluid is not fed back: the volume-averaged momentum equations
// (Eq 2) carry no couple, as in unresolved CFD-DEM generally.
#include <memory>
#include <string>

#include "core/registry.hpp"
#include "dem/modules.hpp"
#include "drag/drag_correlations.hpp"

namespace afloc::drag {

/// A hydrodynamic torque for a fluid; null for "none".
using HydrodynamicTorqueFactory = std::unique_ptr<dem::HydrodynamicTorque> (*)(const FluidProperties& fluid);
/// &drag hydrodynamic_torque: "none" (the paper), "stokes_rotlet".
const Registry<HydrodynamicTorqueFactory>& hydrodynamic_torque_registry();

/// hydrodynamic_torque_registry().at(name)(fluid); nullptr for "none". Throws InputError for
/// an unknown name.
std::unique_ptr<dem::HydrodynamicTorque> make_hydrodynamic_torque(const std::string& name,
                                                                  const FluidProperties& fluid);

}  // namespace afloc::drag
