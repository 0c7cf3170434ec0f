#pragma once
// Smoluchowski's closed-form solution for a constant kernel K from a monodisperse start
// (n_1 = N0 at t = 0), with the 1/2 on the gain term (each pair counted once):
//   N(t)   = N0 / (1 + tau/2),  tau = K N0 t
//   n_k(t) = N0 (tau/2)^(k-1) / (1 + tau/2)^(k+1)
#include "core/real.hpp"

namespace afloc::reference {

/// n_k(t) (1/m^3) for class k >= 1, initial singlet density n0 (1/m^3), kernel K (m^3/s).
Real smoluchowski_constant_kernel_class(int k, Real n0_per_m3, Real kernel_m3_per_s, Real t_s);
/// N(t) = sum_k n_k (1/m^3).
Real smoluchowski_constant_kernel_total(Real n0_per_m3, Real kernel_m3_per_s, Real t_s);

}  // namespace afloc::reference
