#pragma once
// Closed-form solutions of the population balance used to verify it (docs/reference_models.md
// "Closed forms"). Aggregation from a monodisperse start (n_1 = N0 at t = 0), with the 1/2 on
// the gain term (each pair counted once):
//   constant K0:     tau = K0 N0 t, N = N0/(1 + tau/2), n_k = N0 (tau/2)^(k-1)/(1 + tau/2)^(k+1),
//                    M2 = N0 (1 + tau)
//   sum K0 (i+j):    T = 1 - exp(-K0 N0 t), N = N0 (1 - T), n_k = N0 (1-T) (kT)^(k-1) e^(-kT)/k!,
//                    M2 = N0 exp(2 K0 N0 t)
//   product K0 i j:  T = K0 N0 t < 1 (before gelation), N = N0 (1 - T/2),
//                    n_k = N0 k^(k-3) T^(k-1) e^(-kT)/(k-1)!, M2 = N0/(1 - T)
// Breakage:
//   random scission (S_i = A (i-1), uniform daughters) of chains of L primaries, q = e^(-A t):
//     n_L = n0 q^(L-1), n_k = n0 q^(k-1) (1-q) [2 + (L-k-1)(1-q)] for k < L
//   equal binary cascade (S constant for i >= 2) from flocs of 2^m primaries:
//     n(2^(m-j)) = n0 2^j (St)^j e^(-St)/j! for j < m, n(1) = n0 2^m P(Poisson(St) >= m)
// Aggregation-breakage steady state: constant K0 and random scission A (detailed balance
// K0 n_i n_j = 2 A n_(i+j)): n_k = a x^k, a = 2A/K0, x = 1 - N/M, N = (sqrt(a^2 + 4 a M) - a)/2.
#include "core/real.hpp"

namespace afloc::reference {

/// n_k(t) (1/m^3) for class k >= 1, initial singlet density n0 (1/m^3), kernel K (m^3/s).
Real smoluchowski_constant_kernel_class(int k, Real n0_per_m3, Real kernel_m3_per_s, Real t_s);
/// N(t) = sum_k n_k (1/m^3).
Real smoluchowski_constant_kernel_total(Real n0_per_m3, Real kernel_m3_per_s, Real t_s);
/// M2(t) = sum_k k^2 n_k (1/m^3), constant kernel.
Real smoluchowski_constant_kernel_second_moment(Real n0_per_m3, Real kernel_m3_per_s, Real t_s);

/// Sum kernel K0 (i + j): n_k(t), N(t), M2(t) (K0 in m^3/s).
Real smoluchowski_sum_kernel_class(int k, Real n0_per_m3, Real k0_m3_per_s, Real t_s);
Real smoluchowski_sum_kernel_total(Real n0_per_m3, Real k0_m3_per_s, Real t_s);
Real smoluchowski_sum_kernel_second_moment(Real n0_per_m3, Real k0_m3_per_s, Real t_s);

/// Product kernel K0 i j before gelation (K0 N0 t < 1, else InputError): n_k(t), N(t), M2(t).
Real smoluchowski_product_kernel_class(int k, Real n0_per_m3, Real k0_m3_per_s, Real t_s);
Real smoluchowski_product_kernel_total(Real n0_per_m3, Real k0_m3_per_s, Real t_s);
Real smoluchowski_product_kernel_second_moment(Real n0_per_m3, Real k0_m3_per_s, Real t_s);

/// Random scission of chains of `length` primaries (n0 chains per m^3, bond rate A in 1/s):
/// n_k(t) for 1 <= k <= length.
Real random_scission_class(int k, int length, Real n0_per_m3, Real bond_rate_1_per_s, Real t_s);
/// Equal binary cascade from flocs of 2^m primaries (n0 per m^3, rate S in 1/s): the density of
/// flocs of 2^(m-j) primaries, j = 0..m.
Real equal_binary_cascade_level(int j, int m, Real n0_per_m3, Real rate_1_per_s, Real t_s);

/// Steady total number density (1/m^3) of constant aggregation K0 with random scission A, mass
/// M (primaries per m^3).
Real aggregation_scission_steady_total(Real k0_m3_per_s, Real bond_rate_1_per_s, Real primaries_per_m3);
/// Its class densities n_k = a x^k (1/m^3).
Real aggregation_scission_steady_class(int k, Real k0_m3_per_s, Real bond_rate_1_per_s, Real primaries_per_m3);

}  // namespace afloc::reference
