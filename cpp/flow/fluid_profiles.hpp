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

#include "dem/modules.hpp"

namespace afloc::flow {

struct ProfileParameters {
  Real bulk_velocity_m_per_s = 0.75;   // U, for half_channel
  Real shear_rate_1_per_s = 0;         // gamma, for uniform_shear
  Real width_m = 1.2e-4;               // W
};

/// Names accepted by make_prescribed_flow.
const std::vector<std::string>& prescribed_flow_names();

/// Builds the prescribed flow of that name; throws InputError for an unknown name.
std::unique_ptr<dem::FluidSampler> make_prescribed_flow(const std::string& name,
                                                        const ProfileParameters& parameters);

}  // namespace afloc::flow
