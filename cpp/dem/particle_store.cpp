#include "dem/particle_store.hpp"

namespace afloc::dem {

void PrimaryStore::resize(Index n) {
  const auto m = static_cast<std::size_t>(n);
  for (auto* v : {&radius_m, &mass_kg, &x_m, &y_m, &rx_m, &ry_m, &ox_m, &oy_m, &fluid_ux_m_per_s,
                  &fluid_uy_m_per_s, &fx_N, &fy_N, &drag_x_N, &drag_y_N, &torque_Nm,
                  &wall_tangential_overlap_m, &x_at_build_m, &y_at_build_m}) {
    v->resize(m, Real(0));
  }
  porosity.resize(m, Real(1));
  wall_touching.resize(m, 0);
  body.resize(m, kNone);
  next.resize(m, kNone);
}

void BodyStore::resize(Index n) {
  const auto m = static_cast<std::size_t>(n);
  for (auto* v : {&x_m, &y_m, &vx_m_per_s, &vy_m_per_s, &theta_rad, &omega_rad_per_s,
                  &vx_pred_m_per_s, &vy_pred_m_per_s, &omega_pred_rad_per_s, &sin_theta,
                  &mass_kg, &inertia_kg_m2, &inverse_mass_1_per_kg, &inverse_inertia_1_per_kg_m2,
                  &fx_N, &fy_N, &torque_Nm}) {
    v->resize(m, Real(0));
  }
  cos_theta.resize(m, Real(1));
  first.resize(m, kNone);
  count.resize(m, 0);
}

void BodyStore::set_mass_properties(Index b, Real mass, Real inertia) {
  const auto k = static_cast<std::size_t>(b);
  mass_kg[k] = mass;
  inertia_kg_m2[k] = inertia;
  inverse_mass_1_per_kg[k] = 1 / mass;
  inverse_inertia_1_per_kg_m2[k] = 1 / inertia;
}

Index BodyStore::append() {
  const Index b = size();
  resize(b + 1);
  return b;
}

Index BodyStore::swap_remove(Index b) {
  const Index last = size() - 1;
  auto move_last = [&](auto& v) {
    v[static_cast<std::size_t>(b)] = v[static_cast<std::size_t>(last)];
    v.pop_back();
  };
  for (auto* v : {&x_m, &y_m, &vx_m_per_s, &vy_m_per_s, &theta_rad, &omega_rad_per_s,
                  &vx_pred_m_per_s, &vy_pred_m_per_s, &omega_pred_rad_per_s, &cos_theta,
                  &sin_theta, &mass_kg, &inertia_kg_m2, &inverse_mass_1_per_kg,
                  &inverse_inertia_1_per_kg_m2, &fx_N, &fy_N, &torque_Nm}) {
    move_last(*v);
  }
  move_last(first);
  move_last(count);
  return b == last ? kNone : last;
}

}  // namespace afloc::dem
