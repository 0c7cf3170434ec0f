#pragma once
// Free flight of a body over one macro step of the multi-rate integrator (docs/multirate.md):
// Eq 5-6 with no contact force, the drag of each primary linear in its slip with the drag
// coefficient c_i frozen over the step, F_i = c_i (U_i - v_i), the fluid velocity U_i held at
// its value at the start of the step, and gravity.
//
// For a free primary (a body of one) this is m dv/dt = c (U - v) + m_g g, solved exactly:
//   v(H) = v0 + H phi1(cH/m) a0,   x(H) = x0 + H v0 + H^2 phi2(cH/m) a0,
//   a0 = (c (U - v0) + m_g g) / m,  phi1(z) = (1 - e^-z)/z,  phi2(z) = (z - 1 + e^-z)/z^2;
// its corrector lets U vary quadratically in time along the predicted path.
// For a rigid floc the velocity q = (v_x, v_y, omega) obeys M dq/dt = f - D q, with the
// resistance matrix D = sum_i c_i [[1, 0, -r_iy], [0, 1, r_ix], [-r_iy, r_ix, |r_i|^2]] (the
// lever arms r_i frozen at the start) and f = sum_i c_i (U_ix, U_iy, r_i x U_i) + gravity;
// the same formulas hold with phi1, phi2 of the matrix H M^-1 D, evaluated through the
// eigenvectors of the symmetric M^-1/2 D M^-1/2.
// With a hydrodynamic torque k_i (Omega_i - omega) on each primary (off by default), D_ww
// gains sum k_i and f_w sum k_i Omega_i; a free primary's rotation relaxes exactly,
//   omega(H) = omega0 + H phi1(kH/I) alpha0,  theta(H) = theta0 + H omega0 + H^2 phi2 alpha0,
//   alpha0 = k (Omega - omega0) / I, Omega the fluid rotation at the middle of its path.
//
// One predictor and one corrector pass. For a free primary the corrector takes the fluid
// velocity quadratic in time along its predicted path (the fluid sampler is asked at its
// middle and end) and
// the drag coefficient averaged over the predicted slip history by Simpson's rule (the
// Reynolds-number dependence of the drag, Schiller-Naumann, about 1 % at Re_p = 0.03); the
// porosity of the drag is held at its start value. For a floc it takes the fluid, the slip and
// the lever arms at the predicted midpoint, second order in H. A floc flies in pieces of at most turn_per_piece_rad of turn each (a
// doublet in the paper's shear turns about 5e-4 to 1e-3 rad per 1e-7 s), each with its own
// predictor and corrector, so that its flight matches the uniform step to about 1e-6.
//
// The drag impulse of each primary, J_i = c_i (U_i H - integral of v_i), is exact for the
// flight taken: the fluid receives -J_i, and sum_i J_i + m_g g H equals the body's momentum
// change to round-off (two-way coupling conserves momentum).
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/real.hpp"
#include "dem/modules.hpp"
#include "dem/particle_store.hpp"

namespace afloc::dem {

/// phi1(z) = (1 - e^-z)/z and phi2(z) = (z - 1 + e^-z)/z^2 for z >= 0, accurate to
/// round-off near z = 0 (series) and for large z.
Real phi1(Real z);
Real phi2(Real z);
/// phi3(z) = (1/2 - phi2(z))/z and phi4(z) = (1/6 - phi3(z))/z (the responses to a fluid
/// velocity varying in time along the path).
Real phi3(Real z);
Real phi4(Real z);
/// All four at once (what a flight needs): one evaluation for the price of one of them.
struct PhiValues {
  Real phi1, phi2, phi3, phi4;
};
PhiValues phi_values(Real z);
/// phi1(A) w and phi2(A) w for a symmetric positive semi-definite 3x3 A (a floc's flight:
/// A = h M^-1/2 D M^-1/2): the series on the vector where trace(A) < 1, else through the
/// eigenvectors of A.
struct PhiVectors {
  Eigen::Matrix<Real, 3, 1> phi1_w, phi2_w;
};
PhiVectors phi_apply(const Eigen::Matrix<Real, 3, 3>& A, const Eigen::Matrix<Real, 3, 1>& w);

/// The flights of every body over one macro step, indexed as the stores were at its start.
struct FreeFlight {
  /// Largest turn of a floc in one piece of its flight, rad: the lever arms and the fluid are
  /// taken at each piece's midpoint, which is second order in the turn.
  Real turn_per_piece_rad = 1e-4;
  /// A free primary whose estimated displacement error over a step exceeds this flies in
  /// pieces (the error falls as the square of the piece count), m. Off (infinite) by default:
  /// in the coupled paper scene almost every primary would qualify and the flights would cost
  /// ten times more (docs/multirate.md).
  Real displacement_tolerance_m = INFINITY;
  /// k_i of the hydrodynamic torque per primary, N m s (DemSystem's; null without one): a
  /// body's rotation then relaxes toward the fluid's rotation rate, which the sampler fills in
  /// p.fluid_rotation_rad_per_s, exactly for a free primary and through the resistance matrix
  /// D (D_ww += k_i, f_w += k_i Omega_i) for a floc.
  const std::vector<Real>* rotational_resistance_N_m_s = nullptr;
  /// Running counts: free primaries and flocs flown in pieces, and their pieces (profiling).
  std::uint64_t pieced_primaries = 0, pieced_flocs = 0, pieces_flown = 0;
  Real step_s = 0;
  // per body: end velocity, rotation and centre displacement over the step
  std::vector<Real> vx_m_per_s, vy_m_per_s, omega_rad_per_s, dx_m, dy_m, dtheta_rad;
  // per primary: displacement of the centre over the step (unwrapped), a bound on how far
  // its path strays from the straight chord between start and end (H^2/8 max |a|), the drag
  // impulse of the step and the frozen drag coefficient
  std::vector<Real> primary_dx_m, primary_dy_m, chord_deviation_m, impulse_x_N_s,
      impulse_y_N_s, drag_coefficient_N_s_per_m;
  // per body: the drag's torque impulse about the centre of gravity over the step, N m s
  std::vector<Real> drag_torque_impulse_N_m_s;

  /// Computes every body's flight of H from the current state. p.fluid_u*_m_per_s and
  /// p.porosity must hold the fluid sampled at the start; fluid and drag may be null;
  /// gravity_mass_kg is m (or m - rho_f V with buoyancy) per primary. On return the fluid
  /// arrays of p hold the fluid at the midpoints of the paths, and p's positions are as they
  /// were (x is wrapped with period_m).
  void predict(PrimaryStore& p, const BodyStore& b, FluidSampler* fluid, DragLaw* drag,
               const std::vector<Real>& gravity_mass_kg, Vec2 gravity_m_per_s2, Real period_m,
               Real time_s, Real H);
  /// The same for the listed bodies and their primaries only (the sub-steps of the bodies
  /// that may touch within a macro step); the entries of the other bodies are left as they
  /// were. p's fluid arrays must hold the fluid at the listed primaries.
  void predict_selected(PrimaryStore& p, const BodyStore& b, std::span<const Index> bodies,
                        std::span<const Index> primaries, FluidSampler* fluid, DragLaw* drag,
                        const std::vector<Real>& gravity_mass_kg, Vec2 gravity_m_per_s2,
                        Real period_m, Real time_s, Real H);

 private:
  void predict_over(PrimaryStore& p, const BodyStore& b, std::span<const Index> bodies,
                    std::span<const Index> primaries, bool everything, FluidSampler* fluid,
                    DragLaw* drag, const std::vector<Real>& gravity_mass_kg, Vec2 g,
                    Real period_m, Real time_s, Real H);
  void size(Index primaries, Index bodies);
  void fly_free_primary(const BodyStore& b, Index k, Real mg, Vec2 g);
  void fly_free_primary_in_pieces(PrimaryStore& p, const BodyStore& b, Index k, Real mg, Vec2 g,
                                  FluidSampler* fluid, DragLaw* drag, Real period_m, Real time_s,
                                  int pieces);
  void set_free_primary_flight(const BodyStore& b, Index k, Real mg, Vec2 g, Vec2 dv, Vec2 dx,
                               Real accel_bound);
  // one floc's primaries: start offsets and positions, lever arms, coefficients, impulses
  // (one per thread: the flocs fly in parallel)
  struct FlocScratch {
    std::vector<Index> members;
    std::vector<Real> r0x, r0y, x0, y0, lx, ly, c, jx, jy;
  };
  void fly_floc(FlocScratch& scratch, PrimaryStore& p, const BodyStore& b, Index k,
                FluidSampler* fluid, DragLaw* drag, const std::vector<Real>& gravity_mass_kg,
                Vec2 g, Real period_m, Real time_s);

  std::vector<Index> all_primaries_, all_bodies_;
  std::vector<Index> singles_;  // the primaries of the bodies of one among those flown
  std::vector<Real> slip_m_per_s_, x_start_m_, y_start_m_;
  // a free primary's fluid velocity at the start and its rate of change along the path, m/s^2
  std::vector<Real> start_ux_, start_uy_, mid_ux_, mid_uy_, end_ux_, end_uy_, start_porosity_,
      fluid_rate_x_, fluid_rate_y_, fluid_curvature_x_, fluid_curvature_y_, flight_rotation_,
      start_coefficient_, mid_coefficient_, slip_end_m_per_s_, slip_end_c_, start_slip_;
  std::vector<FlocScratch> floc_scratch_;
};

}  // namespace afloc::dem
