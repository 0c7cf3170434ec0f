#pragma once
// Prescribed flows (coupling mode "prescribed": no CFD): the fluid velocity is a closed form.
//   still          u = 0
//   uniform_shear  u = gamma y (zero at the lower boundary)
//   half_channel   laminar half channel of the paper, wall at y = 0, symmetry plane at y = W:
//                  u = 1.5 U (1 - (s/W)^2), s = W - y the distance from the symmetry plane,
//                  U the bulk (mean) velocity; wall shear rate 3 U / W (physics notes).
// Porosity stays 1 (the particles do not displace a prescribed flow).
#include <memory>
#include <string>
#include <vector>

#include "core/registry.hpp"
#include "dem/modules.hpp"

namespace afloc::flow {

struct ProfileParameters {
  Real bulk_velocity_m_per_s = 0.75;   // U, for half_channel
  Real shear_rate_1_per_s = 0;         // gamma, for uniform_shear
  Real width_m = 1.2e-4;               // W
};

/// A prescribed flow built from the profile parameters.
using PrescribedFlowFactory = std::unique_ptr<dem::FluidSampler> (*)(const ProfileParameters& parameters);
/// A registry entry: the factory and what the profile assumes of the domain.
struct PrescribedFlow {
  PrescribedFlowFactory make = nullptr;
  /// The profile holds between a wall at y = 0 and a symmetry plane at y = W (half channel).
  bool needs_wall_below_symmetry_above = false;
};
/// &fluid prescribed_profile: "half_channel" (u = 1.5 U (1 - (s/W)^2)), "uniform_shear"
/// (u = gamma y), "still".
const Registry<PrescribedFlow>& prescribed_flow_registry();

/// prescribed_flow_registry().at(name)(parameters); throws InputError for an unknown name.
std::unique_ptr<dem::FluidSampler> make_prescribed_flow(const std::string& name,
                                                        const ProfileParameters& parameters);

}  // namespace afloc::flow
