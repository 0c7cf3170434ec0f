#pragma once
// Storage of the discrete phase: primaries (the spheres of Table 2) and bodies
// (rigid multi-sphere flocs, Kruggel-Emden et al. 2008; a free primary is a body of one).
//
// Both are structure-of-arrays in contiguous std::vector storage: no per-particle heap
// objects. The DEM integrates bodies (Eq 5-6 for one primary, Newton + Euler for flocs,
// Eq 7-9); primary positions are derived from their body's state and a body-frame offset.
// A body's primaries form a singly linked list (first/next) so that merging two bodies and
// splitting one cost in proportion to the bodies involved, never to the particle count.
#include <cstdint>
#include <vector>

#include "core/real.hpp"

namespace afloc::dem {

using Index = std::int32_t;
inline constexpr Index kNone = -1;

/// Per-primary state and scratch (SoA). Units: m, m/s, kg, N, N m.
struct PrimaryStore {
  // geometry and material
  std::vector<Real> radius_m, mass_kg;
  // world position of the centre (x wrapped into [0, L) on the periodic axis)
  std::vector<Real> x_m, y_m;
  // world-frame offset from the body's centre of gravity (R(theta) times the body-frame offset)
  std::vector<Real> rx_m, ry_m;
  // body-frame offset, fixed while the primary belongs to one rigid body
  std::vector<Real> ox_m, oy_m;
  // owning body and next primary of the same body (kNone at the end)
  std::vector<Index> body, next;
  // the primary's creation index (its index at add_primary): stable across re-sorts
  // (DemSystem::reorder), so outputs name a primary by it, never by its storage index
  std::vector<Index> id;
  // fluid velocity and 3D porosity sampled at the centre (set by the fluid field each step)
  std::vector<Real> fluid_ux_m_per_s, fluid_uy_m_per_s, porosity;
  // forces of this step on the primary: total external (contact + drag + gravity), drag alone,
  // and the torque about the primary's centre from tangential contact forces (Eq 6)
  std::vector<Real> fx_N, fy_N, drag_x_N, drag_y_N, torque_Nm;
  // tangential overlap of the contact with the wall, carried across steps (Table 1), m
  std::vector<Real> wall_tangential_overlap_m;
  std::vector<std::uint8_t> wall_touching;  // 1 while touching a boundary (counts collisions)
  // the boundary contact's last overlap and force parts (normal along +-y, tangential along
  // x), for the impulse correction of the step in which it ends (contact_law.hpp)
  std::vector<Real> wall_last_overlap_m, wall_last_normal_spring_N, wall_last_normal_damping_N,
      wall_last_tangential_spring_N, wall_last_tangential_damping_N;
  // positions at the last contact-list build (for the skin criterion)
  std::vector<Real> x_at_build_m, y_at_build_m;
  // the fluid's rotation rate (half its vorticity) at the centre, rad/s: sized and filled only
  // when a hydrodynamic torque is on (FluidSampler::want_rotation), empty otherwise. Scratch,
  // sampled before every use, so not in the checkpointed list below.
  std::vector<Real> fluid_rotation_rad_per_s;

  [[nodiscard]] Index size() const { return static_cast<Index>(radius_m.size()); }
  void resize(Index n);
  /// Calls f(array) for every per-primary Real array: the one field list that resizing and
  /// checkpoints use.
  template <class F>
  void for_each_real_array(F&& f) {
    visit_reals(*this, f);
  }
  template <class F>
  void for_each_real_array(F&& f) const {
    visit_reals(*this, f);
  }

 private:
  template <class Self, class F>
  static void visit_reals(Self& s, F& f) {
    for (auto* v : {&s.radius_m, &s.mass_kg, &s.x_m, &s.y_m, &s.rx_m, &s.ry_m, &s.ox_m, &s.oy_m,
                    &s.fluid_ux_m_per_s, &s.fluid_uy_m_per_s, &s.porosity, &s.fx_N, &s.fy_N,
                    &s.drag_x_N, &s.drag_y_N, &s.torque_Nm, &s.wall_tangential_overlap_m,
                    &s.wall_last_overlap_m, &s.wall_last_normal_spring_N,
                    &s.wall_last_normal_damping_N, &s.wall_last_tangential_spring_N,
                    &s.wall_last_tangential_damping_N, &s.x_at_build_m, &s.y_at_build_m}) {
      f(*v);
    }
  }
};

/// Per-body state (SoA). In this 2D scene a body rotates about the out-of-plane axis only
/// (physics notes item 5): theta and omega are scalars, inertia is I_zz.
struct BodyStore {
  std::vector<Real> x_m, y_m;             // centre of gravity (Eq 8)
  std::vector<Real> vx_m_per_s, vy_m_per_s;
  std::vector<Real> theta_rad, omega_rad_per_s;
  // velocities predicted at the end of the step, v + (dt/2) F_old / m: what velocity-dependent
  // forces (contact damping, drag) see, so that they enter at second order (docs/model.md)
  std::vector<Real> vx_pred_m_per_s, vy_pred_m_per_s, omega_pred_rad_per_s;
  std::vector<Real> cos_theta, sin_theta;  // kept in step with theta for multi-primary bodies
  std::vector<Real> mass_kg;               // Eq 7
  std::vector<Real> inertia_kg_m2;         // I_zz of Eq 9
  // 1/m and 1/I_zz, kept with them by set_mass_properties (the kick multiplies, never divides)
  std::vector<Real> inverse_mass_1_per_kg, inverse_inertia_1_per_kg_m2;
  std::vector<Real> fx_N, fy_N, torque_Nm; // summed over the body's primaries
  // the same at the step before: the predicted end-of-step velocity extrapolates the force,
  // v + (dt/2)(2 F - F_prev)/m (docs/model.md "Velocity-dependent forces")
  std::vector<Real> fx_prev_N, fy_prev_N, torque_prev_Nm;
  std::vector<Index> first, count;         // head of the primaries list, number of primaries
  // 1 while the body takes contact-resolving fine steps in the current macro step of the
  // multi-rate integrator, 0 while it flies free (docs/multirate.md); new bodies get 1, so
  // the parts of a floc that breaks during fine steps go on with fine steps.
  std::vector<std::uint8_t> fine_step;
  /// fine_step of bodies appended by a split (the multi-rate sub-step level that splits them)
  std::uint8_t appended_fine_step = 1;

  [[nodiscard]] Index size() const { return static_cast<Index>(mass_kg.size()); }
  void resize(Index n);
  /// Sets mass and inertia of body b (and their inverses). Always use this to change them.
  void set_mass_properties(Index b, Real mass_kg, Real inertia_kg_m2);
  /// Calls f(array) for every per-body Real array: the one field list that resizing,
  /// swap_remove and checkpoints use.
  template <class F>
  void for_each_real_array(F&& f) {
    visit_reals(*this, f);
  }
  template <class F>
  void for_each_real_array(F&& f) const {
    visit_reals(*this, f);
  }
  /// Appends an empty body and returns its index.
  Index append();
  /// Removes body b by moving the last body into its slot; returns the old index of the
  /// body that moved (kNone if b was last). The caller renumbers that body's primaries.
  Index swap_remove(Index b);
  /// Forgets body k's previous force (no extrapolation at its next step): after a merge, a
  /// split or a free flight.
  void reset_force_history(Index k) {
    fx_prev_N[static_cast<std::size_t>(k)] = fx_N[static_cast<std::size_t>(k)];
    fy_prev_N[static_cast<std::size_t>(k)] = fy_N[static_cast<std::size_t>(k)];
    torque_prev_Nm[static_cast<std::size_t>(k)] = torque_Nm[static_cast<std::size_t>(k)];
  }
  /// Changes each time a body is appended or removed (body indices may have moved).
  [[nodiscard]] std::uint64_t generation() const { return generation_; }

 private:
  template <class Self, class F>
  static void visit_reals(Self& s, F& f) {
    for (auto* v : {&s.x_m, &s.y_m, &s.vx_m_per_s, &s.vy_m_per_s, &s.theta_rad, &s.omega_rad_per_s,
                    &s.vx_pred_m_per_s, &s.vy_pred_m_per_s, &s.omega_pred_rad_per_s, &s.cos_theta,
                    &s.sin_theta, &s.mass_kg, &s.inertia_kg_m2, &s.inverse_mass_1_per_kg,
                    &s.inverse_inertia_1_per_kg_m2, &s.fx_N, &s.fy_N, &s.torque_Nm, &s.fx_prev_N,
                    &s.fy_prev_N, &s.torque_prev_Nm}) {
      f(*v);
    }
  }
  std::uint64_t generation_ = 0;
};

/// Storage index of each primary by its id: index_by_id(p)[p.id[i]] == i (outputs walk the
/// primaries in id order, which no re-sort changes).
std::vector<Index> index_by_id(const PrimaryStore& p);

/// A label per body that no renumbering changes: the smallest id among its primaries (a
/// free primary's own id; a floc's changes only when its membership does).
std::vector<Index> body_labels(const PrimaryStore& p, const BodyStore& b);

/// Moment of inertia of a solid sphere about a diameter, kg m^2 (I_p of Eq 9).
inline Real sphere_inertia(Real mass_kg, Real radius_m) {
  return Real(0.4) * mass_kg * radius_m * radius_m;
}

}  // namespace afloc::dem
