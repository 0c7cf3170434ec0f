#pragma once
// Physical and mathematical constants (SI).
#include "core/real.hpp"

namespace afloc {

inline constexpr Real kPi = 3.141592653589793238462643383279502884;
/// Boltzmann constant k_B, J/K (exact, SI 2019).
inline constexpr Real kBoltzmann_J_per_K = 1.380649e-23;

}  // namespace afloc
