#include "dem/dem_system.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "dem/parallel.hpp"

namespace afloc::dem {

DemSystem::DemSystem(const DemParameters& parameters)
    : parameters_(parameters), contacts_(parameters.skin_m) {
  if (!(parameters_.time_step_s > 0)) throw InputError("DEM: the particle time step must be > 0 s");
  if (!(parameters_.skin_m >= 0)) throw InputError("DEM: the contact-list skin must be >= 0 m");
  if (parameters_.resort_interval_rebuilds < 0)
    throw InputError("DEM: the re-sort interval must be >= 0 contact-list rebuilds (0: off)");
  if (!(parameters_.encounter_gap_over_radius > 0))
    throw InputError("DEM: the encounter gap must be > 0 (in units of the pair's mean radius)");
}

Index DemSystem::add_primary(Real x_m, Real y_m, Real radius_m, Real density_kg_per_m3,
                             Real vx_m_per_s, Real vy_m_per_s, Real omega_rad_per_s) {
  const Index i = primaries_.size();
  primaries_.resize(i + 1);
  const Index b = bodies_.append();
  const Real volume = Real(4) / 3 * kPi * radius_m * radius_m * radius_m;
  const Real mass = density_kg_per_m3 * volume;
  const auto k = static_cast<std::size_t>(i);
  primaries_.radius_m[k] = radius_m;
  primaries_.mass_kg[k] = mass;
  primaries_.x_m[k] = parameters_.domain.wrap_x(x_m);
  primaries_.y_m[k] = y_m;
  primaries_.body[k] = b;
  primaries_.next[k] = kNone;
  const auto kb = static_cast<std::size_t>(b);
  bodies_.x_m[kb] = primaries_.x_m[k];
  bodies_.y_m[kb] = y_m;
  bodies_.vx_m_per_s[kb] = vx_m_per_s;
  bodies_.vy_m_per_s[kb] = vy_m_per_s;
  bodies_.omega_rad_per_s[kb] = omega_rad_per_s;
  bodies_.set_mass_properties(b, mass, sphere_inertia(mass, radius_m));
  bodies_.first[kb] = i;
  bodies_.count[kb] = 1;
  const Real buoyant = parameters_.buoyancy ? parameters_.fluid_density_kg_per_m3 * volume : 0;
  gravity_mass_kg_.push_back(mass - buoyant);
  contacts_.invalidate();
  return i;
}

Real DemSystem::shortest_contact_duration_s() const {
  if (primaries_.size() == 0) return INFINITY;
  const Real m_min = *std::min_element(primaries_.mass_kg.begin(), primaries_.mass_kg.end());
  const auto& c = parameters_.contact;
  return contact_duration_s(c.normal_stiffness_N_per_m, m_min / 2, c.normal_damping_ratio);
}

void DemSystem::check_time_step(Real dt_s) const {
  if (primaries_.size() == 0) return;
  const auto& c = parameters_.contact;
  const Real m_min = *std::min_element(primaries_.mass_kg.begin(), primaries_.mass_kg.end());
  const Real t_c = shortest_contact_duration_s();
  const Real limit = t_c / parameters_.min_steps_per_contact;
  if (dt_s > limit * (1 + 1e-12)) {
    std::ostringstream msg;
    msg.precision(4);
    msg << "particle time step " << dt_s << " s does not resolve contacts: two primaries of "
        << m_min << " kg (effective mass " << m_min / 2 << " kg) with k_n = "
        << c.normal_stiffness_N_per_m << " N/m and damping ratio " << c.normal_damping_ratio
        << " stay in contact t_c = " << t_c << " s, i.e. " << t_c / dt_s
        << " steps; at least " << parameters_.min_steps_per_contact
        << " are required, so the step must be <= " << limit
        << " s (the stability limit of the undamped spring, 2 sqrt(m_eff/k_n), is "
        << 2 * std::sqrt(m_min / 2 / c.normal_stiffness_N_per_m) << " s)";
    throw InputError(msg.str());
  }
}

void DemSystem::initialise() {
  check_time_step(parameters_.time_step_s);
  // The predicted end-of-step velocity extrapolates the force only where the contact damping
  // is well resolved: 2 zeta omega_0 dt below 0.1 for the lightest pair (0.07 at the paper's
  // step and e = 0.5); beyond it the extrapolation loses stability for strong damping.
  if (primaries_.size() > 0) {
    const auto& c = parameters_.contact;
    const Real m_min = *std::min_element(primaries_.mass_kg.begin(), primaries_.mass_kg.end());
    const Real omega0 = std::sqrt(c.normal_stiffness_N_per_m / (m_min / 2));
    extrapolation_ = 2 * c.normal_damping_ratio * omega0 * parameters_.time_step_s < Real(0.1) ? 1 : 0;
  }
  if (parameters_.integrator == Integrator::multirate) {
    if (drag_ && !drag_->has_scalar_coefficient()) {
      throw InputError("the multi-rate integrator needs a drag law of the form F = c slip (drag '" +
                       drag_->name() + "' is not)");
    }
    if (!(parameters_.multirate.macro_step_s >= parameters_.time_step_s)) {
      throw InputError("the multi-rate macro step must not be shorter than the particle step");
    }
  }
  prepare_modules();
  if (primaries_.size() > 0) {
    // A pair leaves the candidate list only with a gap beyond the skin: if the encounter gap
    // were larger, an encounter could end unseen (docs/model.md "Contacts and encounters").
    const Real r_max = *std::max_element(primaries_.radius_m.begin(), primaries_.radius_m.end());
    if (parameters_.encounter_gap_over_radius * r_max > parameters_.skin_m * (1 + 1e-12)) {
      std::ostringstream msg;
      msg << "DEM: the encounter gap " << parameters_.encounter_gap_over_radius << " x " << r_max
          << " m exceeds the contact-list skin " << parameters_.skin_m
          << " m: a pair could leave the candidate list with its encounter open";
      throw InputError(msg.str());
    }
  }
  // Placement is at random: the first re-sort is the one that matters most.
  if (parameters_.resort_interval_rebuilds > 0) reorder_spatially();
  if (primaries_.size() > 0) contacts_.rebuild(primaries_, parameters_.domain);
  predict_velocities(0);  // no force yet: the prediction is the velocity itself
  compute_forces(parameters_.time_step_s);
  for (Index k = 0; k < bodies_.size(); ++k) bodies_.reset_force_history(k);
}

void DemSystem::prepare_modules() {
  rotational_resistance_N_m_s_.clear();
  primaries_.fluid_rotation_rad_per_s.clear();
  if (torque_) {
    if (!fluid_) throw InputError("a hydrodynamic torque needs a fluid to sample its rotation");
    check_rotational_relaxation(parameters_.time_step_s);
    for (Index i = 0; i < primaries_.size(); ++i) {
      rotational_resistance_N_m_s_.push_back(torque_->resistance_N_m_s(primaries_.radius_m[i]));
    }
    primaries_.fluid_rotation_rad_per_s.assign(static_cast<std::size_t>(primaries_.size()), 0);
    fluid_->want_rotation(true);
  }
  flight_.rotational_resistance_N_m_s = torque_ ? &rotational_resistance_N_m_s_ : nullptr;
  sub_flight_.rotational_resistance_N_m_s = flight_.rotational_resistance_N_m_s;
}

void DemSystem::check_rotational_relaxation(Real dt_s) const {
  // The torque k (Omega - omega) is taken explicitly at the predicted angular velocity: stable
  // and second order while dt is well below the relaxation time I/k of the lightest body, a
  // free primary (I/k = m / (20 pi mu R) for a sphere in Stokes flow: 8.3e-8 s for Table 2).
  Real shortest = INFINITY;
  for (Index i = 0; i < primaries_.size(); ++i) {
    const Real r = primaries_.radius_m[i];
    shortest = std::min(shortest, sphere_inertia(primaries_.mass_kg[i], r) / torque_->resistance_N_m_s(r));
  }
  if (dt_s > Real(0.1) * shortest) {
    std::ostringstream msg;
    msg << "particle time step " << dt_s << " s does not resolve the rotational relaxation of a "
        << "primary under the hydrodynamic torque '" << torque_->name() << "' (I/k = " << shortest
        << " s): the step must be at most a tenth of it";
    throw InputError(msg.str());
  }
}

Vec2 DemSystem::primary_velocity(Index i) const {
  const auto k = static_cast<std::size_t>(i);
  const auto b = static_cast<std::size_t>(primaries_.body[k]);
  const Real w = bodies_.omega_rad_per_s[b];
  return {bodies_.vx_m_per_s[b] - w * primaries_.ry_m[k],
          bodies_.vy_m_per_s[b] + w * primaries_.rx_m[k]};
}

void DemSystem::place_body_primaries(Index b) {
  const auto kb = static_cast<std::size_t>(b);
  const Real c = bodies_.cos_theta[kb], s = bodies_.sin_theta[kb];
  for (Index i = bodies_.first[kb]; i != kNone; i = primaries_.next[i]) {
    const auto k = static_cast<std::size_t>(i);
    primaries_.rx_m[k] = c * primaries_.ox_m[k] - s * primaries_.oy_m[k];
    primaries_.ry_m[k] = s * primaries_.ox_m[k] + c * primaries_.oy_m[k];
    primaries_.x_m[k] = parameters_.domain.wrap_x(bodies_.x_m[kb] + primaries_.rx_m[k]);
    primaries_.y_m[k] = bodies_.y_m[kb] + primaries_.ry_m[k];
  }
}

template <class Bodies>
void DemSystem::half_kick(Real dt_s, Bodies bodies) {
  parallel::blocks(bodies.size(), [&](Index q0, Index q1) { half_kick_dense(dt_s, bodies, q0, q1); });
  half_kick_sparse(dt_s);
}

template <class Bodies>
void DemSystem::half_kick_dense(Real dt_s, Bodies bodies, Index q0, Index q1) {
  const Real h = Real(0.5) * dt_s;
  BodyStore& b = bodies_;
  for (Index q = q0; q < q1; ++q) {
    const Index k = bodies[q];
    b.vx_m_per_s[k] += h * b.fx_N[k] * b.inverse_mass_1_per_kg[k];
    b.vy_m_per_s[k] += h * b.fy_N[k] * b.inverse_mass_1_per_kg[k];
    b.omega_rad_per_s[k] += h * b.torque_Nm[k] * b.inverse_inertia_1_per_kg_m2[k];
  }
}

void DemSystem::half_kick_sparse(Real dt_s) {
  const Real h = Real(0.5) * dt_s;
  BodyStore& b = bodies_;
  // Contacts that began or ended inside this step (contact_law.hpp): their impulse differs
  // from the trapezoid of the two end forces; the stored forces stay the end-of-step ones.
  const PrimaryStore& p = primaries_;
  for (const ContactEntry& e : kick_corrections_) {
    const Index k = p.body[e.primary];
    b.vx_m_per_s[k] += h * e.fx_N * b.inverse_mass_1_per_kg[k];
    b.vy_m_per_s[k] += h * e.fy_N * b.inverse_mass_1_per_kg[k];
    b.omega_rad_per_s[k] += h * (e.torque_Nm + p.rx_m[e.primary] * e.fy_N - p.ry_m[e.primary] * e.fx_N) *
                            b.inverse_inertia_1_per_kg_m2[k];
  }
}

void DemSystem::predict_velocities(Real dt_s) {
  const Real h = Real(0.5) * dt_s;
  BodyStore& b = bodies_;
  parallel::blocks(b.size(), [&](Index k0, Index k1) {
    for (Index k = k0; k < k1; ++k) {
      b.vx_pred_m_per_s[k] = b.vx_m_per_s[k] + h * b.fx_N[k] * b.inverse_mass_1_per_kg[k];
      b.vy_pred_m_per_s[k] = b.vy_m_per_s[k] + h * b.fy_N[k] * b.inverse_mass_1_per_kg[k];
      b.omega_pred_rad_per_s[k] =
          b.omega_rad_per_s[k] + h * b.torque_Nm[k] * b.inverse_inertia_1_per_kg_m2[k];
    }
  });
}

template <class Bodies, class Primaries>
bool DemSystem::kick_predict_drift(Real dt_s, Bodies bodies, Primaries primaries) {
  // One pass over the bodies: half kick with the force of the previous step, the velocity
  // predicted at the end of the step, v(t + dt) ~ v(t + dt/2) + (dt/2) a(t), which the
  // velocity-dependent forces (damping, drag) see so that they enter at second order (with the
  // half-step velocity they would be first order: a lag of about dt/2), and the drift.
  const Real h = Real(0.5) * dt_s;
  BodyStore& b = bodies_;
  const Domain& d = parameters_.domain;
  const Index nb = bodies.size();
  const Real extrapolate = extrapolation_;
  auto drift = [&](Index q0, Index q1) {
    for (Index q = q0; q < q1; ++q) {
      const Index k = bodies[q];
      const Real ax = b.fx_N[k] * b.inverse_mass_1_per_kg[k];
      const Real ay = b.fy_N[k] * b.inverse_mass_1_per_kg[k];
      const Real alpha = b.torque_Nm[k] * b.inverse_inertia_1_per_kg_m2[k];
      // a(t + dt) extrapolated from this step's and the last step's force (x = 1), or held
      // (x = 0) where the damping is too coarsely resolved for the extrapolation
      const Real ax1 = ax + extrapolate * (ax - b.fx_prev_N[k] * b.inverse_mass_1_per_kg[k]);
      const Real ay1 = ay + extrapolate * (ay - b.fy_prev_N[k] * b.inverse_mass_1_per_kg[k]);
      const Real alpha1 = alpha + extrapolate * (alpha - b.torque_prev_Nm[k] * b.inverse_inertia_1_per_kg_m2[k]);
      const Real vx = b.vx_m_per_s[k] + h * ax, vy = b.vy_m_per_s[k] + h * ay;
      const Real w = b.omega_rad_per_s[k] + h * alpha;
      b.vx_m_per_s[k] = vx;
      b.vy_m_per_s[k] = vy;
      b.omega_rad_per_s[k] = w;
      b.vx_pred_m_per_s[k] = vx + h * ax1;
      b.vy_pred_m_per_s[k] = vy + h * ay1;
      b.omega_pred_rad_per_s[k] = w + h * alpha1;
      b.x_m[k] = d.wrap_x(b.x_m[k] + dt_s * vx);
      b.y_m[k] += dt_s * vy;
      b.theta_rad[k] += dt_s * w;
    }
  };
  // Rigid flocs: rotate the body-frame offsets (free primaries have none); a separate pass
  // keeps the loop above free of branches and inner loops, so that it vectorises.
  auto rotate = [&](Index q0, Index q1) {
    for (Index q = q0; q < q1; ++q) {
      const Index k = bodies[q];
      if (b.count[k] > 1) {
        b.cos_theta[k] = std::cos(b.theta_rad[k]);
        b.sin_theta[k] = std::sin(b.theta_rad[k]);
        const Real c = b.cos_theta[k], s = b.sin_theta[k];
        for (Index i = b.first[k]; i != kNone; i = primaries_.next[i]) {
          primaries_.rx_m[i] = c * primaries_.ox_m[i] - s * primaries_.oy_m[i];
          primaries_.ry_m[i] = s * primaries_.ox_m[i] + c * primaries_.oy_m[i];
        }
      }
    }
  };
  // Primary centres, and the largest displacement since the contact list was built.
  PrimaryStore& p = primaries_;
  const Index np = primaries.size();
  auto place = [&](Index q0, Index q1) {
    Real moved2 = 0;
    for (Index q = q0; q < q1; ++q) {
      const Index i = primaries[q];
      const Index k = p.body[i];
      const Real x = d.wrap_x(b.x_m[k] + p.rx_m[i]), y = b.y_m[k] + p.ry_m[i];
      p.x_m[i] = x;
      p.y_m[i] = y;
      const Real dx = d.min_image_dx(x - p.x_at_build_m[i]), dy = y - p.y_at_build_m[i];
      moved2 = std::max(moved2, dx * dx + dy * dy);
    }
    return moved2;
  };
  Real moved2 = 0;
  if (parallel::on(np)) {
    // One parallel region for the three passes: a body's drift and rotation are in the same
    // block (no barrier between them); the primaries need every body placed (a barrier).
#pragma omp parallel num_threads(parallel::threads()) reduction(max : moved2)
    {
      const parallel::Block kb = parallel::block_of(nb);
      drift(kb.begin, kb.end);
      rotate(kb.begin, kb.end);
#pragma omp barrier
      const parallel::Block kp = parallel::block_of(np);
      moved2 = std::max(moved2, place(kp.begin, kp.end));
    }
  } else {
    drift(0, nb);
    rotate(0, nb);
    moved2 = place(0, np);
  }
  return moved2 > Real(0.25) * contacts_.skin_m() * contacts_.skin_m();
}

namespace {
// Fraction of a step of dt during which an overlap that is `overlap` at its end has existed,
// given the rate at which it grew, d(overlap)/dt (linear over the step).
Real onset_fraction(Real overlap, Real growth_rate, Real dt) {
  return growth_rate * dt > overlap ? overlap / (growth_rate * dt) : Real(1);
}
}  // namespace

template <class Pairs>
void DemSystem::contact_forces(Real dt_s, Pairs pairs) {
  PrimaryStore& p = primaries_;
  const BodyStore& b = bodies_;
  const Domain& d = parameters_.domain;
  const LinearSpringDashpot& law = parameters_.contact;
  new_contacts_.clear();
  Index touching = 0;
  auto& cands = contacts_.candidates();
  // Velocity of a primary's centre over the drift (the half-step velocity), m/s.
  auto centre_velocity = [&](Index i) {
    const Index k = p.body[i];
    const Real w = b.omega_rad_per_s[k];
    return Vec2(b.vx_m_per_s[k] - w * p.ry_m[i], b.vy_m_per_s[k] + w * p.rx_m[i]);
  };
  // Adds a force acting in the step's second half kick only (the onset and end corrections).
  auto correct = [&](Index i, Index j, Real fn, Real ft, Real nx, Real ny) {
    const Real fx = fn * nx - ft * ny, fy = fn * ny + ft * nx;
    kick_corrections_.push_back({i, fx, fy, -p.radius_m[i] * ft});
    kick_corrections_.push_back({j, -fx, -fy, -p.radius_m[j] * ft});
  };
  // A pair's encounter ends once its centres are further apart than reach (1 + g/2), g the
  // encounter gap over the mean radius: (R_i + R_j)(1 + g/2) = R_i + R_j + g (R_i + R_j)/2.
  const Real encounter_reach = 1 + Real(0.5) * parameters_.encounter_gap_over_radius;
  const Real encounter_reach2 = encounter_reach * encounter_reach;
  const Index n = pairs.size();
  for (Index q = 0; q < n; ++q) {
    const Index c = pairs[q];
    ContactCandidate& cc = cands[c];
    const Index i = cc.i, j = cc.j;
    const Real dx = d.min_image_dx(p.x_m[i] - p.x_m[j]);
    const Real dy = p.y_m[i] - p.y_m[j];
    const Real reach = p.radius_m[i] + p.radius_m[j];
    const Real r2 = dx * dx + dy * dy;
    if (r2 >= reach * reach) {
      if (cc.encounter_contacts != 0 && r2 > encounter_reach2 * reach * reach) cc.encounter_contacts = 0;
      if (cc.touching && p.body[i] != p.body[j]) {
        // The contact ended inside this step: its decaying force acted for a fraction of it.
        const ContactMemory& m = cc.last;
        const Real separation = std::sqrt(r2) - reach;
        const Real phi = m.overlap_m / (m.overlap_m + separation);
        correct(i, j, partial_step_correction(phi, m.normal_spring_N, m.normal_damping_N),
                partial_step_correction(phi, m.tangential_spring_N, m.tangential_damping_N), m.nx,
                m.ny);
      }
      cc.touching = false;
      cc.tangential_overlap_m = 0;
      continue;
    }
    const Index bi = p.body[i], bj = p.body[j];
    if (bi == bj) continue;  // bonded into one floc since the last rebuild
    const Real r = std::sqrt(r2);
    const Real nx = dx / r, ny = dy / r;
    const Real overlap = reach - r;
    // Fraction of the step in contact (1 for a contact that goes on).
    Real phi = 1;
    const bool new_contact = !cc.touching;
    if (new_contact) {
      cc.touching = true;
      ++counters_.collisions;
      // the first contact since the pair last separated beyond the encounter gap
      if (cc.encounter_contacts == 0) ++counters_.encounters;
      if (cc.encounter_contacts != UINT32_MAX) ++cc.encounter_contacts;
      new_contacts_.push_back(c);
      const Vec2 dv = centre_velocity(i) - centre_velocity(j);
      phi = onset_fraction(overlap, -(dv.x() * nx + dv.y() * ny), dt_s);
    }
    ++touching;
    counters_.max_overlap_fraction = std::max(counters_.max_overlap_fraction, overlap / reach);
    // Lever arms from each body's centre of gravity to the contact point (Table 1's R_i is
    // the vector from a primary's centre to the contact point, -R_i n for i, +R_j n for j).
    const Real ai_x = p.rx_m[i] - p.radius_m[i] * nx, ai_y = p.ry_m[i] - p.radius_m[i] * ny;
    const Real aj_x = p.rx_m[j] + p.radius_m[j] * nx, aj_y = p.ry_m[j] + p.radius_m[j] * ny;
    const Real wi = b.omega_pred_rad_per_s[bi], wj = b.omega_pred_rad_per_s[bj];
    const Real vx = (b.vx_pred_m_per_s[bi] - wi * ai_y) - (b.vx_pred_m_per_s[bj] - wj * aj_y);
    const Real vy = (b.vy_pred_m_per_s[bi] + wi * ai_x) - (b.vy_pred_m_per_s[bj] + wj * aj_x);
    const Real vn = vx * nx + vy * ny;
    const Real vt = -vx * ny + vy * nx;  // t = (-n_y, n_x)
    const Real mi = b.mass_kg[bi], mj = b.mass_kg[bj];
    // the tangential history grows only over the part of the step in contact
    const ContactForce f = evaluate_contact(law, overlap, vn, vt, mi * mj / (mi + mj), phi * dt_s,
                                            cc.tangential_overlap_m);
    const Real fx = f.normal_N * nx - f.tangential_N * ny;
    const Real fy = f.normal_N * ny + f.tangential_N * nx;
    // Eq 6: torque of the tangential force about each primary's centre, (-R_i n) x (F_t t)
    // for i and (R_j n) x (-F_t t) for j; both are -R F_t.
    contact_entries_.push_back({i, fx, fy, -p.radius_m[i] * f.tangential_N});
    contact_entries_.push_back({j, -fx, -fy, -p.radius_m[j] * f.tangential_N});
    ContactMemory& m = cc.last;
    m.overlap_m = overlap;
    m.normal_spring_N = law.normal_stiffness_N_per_m * overlap;
    m.normal_damping_N = f.normal_N - m.normal_spring_N;
    m.tangential_spring_N =
        law.tangential ? -law.tangential_stiffness_N_per_m * cc.tangential_overlap_m : Real(0);
    m.tangential_damping_N = f.tangential_N - m.tangential_spring_N;
    m.nx = nx;
    m.ny = ny;
    if (new_contact) {
      // the damping force jumps at the onset: corrected even for a whole step (phi = 1)
      correct(i, j, partial_step_correction(phi, m.normal_spring_N, m.normal_damping_N),
              partial_step_correction(phi, m.tangential_spring_N, m.tangential_damping_N), nx, ny);
    }
  }
  counters_.touching = touching;
}

void DemSystem::close_separated_encounters() {
  const PrimaryStore& p = primaries_;
  const Domain& d = parameters_.domain;
  const Real encounter_reach = 1 + Real(0.5) * parameters_.encounter_gap_over_radius;
  const Real encounter_reach2 = encounter_reach * encounter_reach;
  for (ContactCandidate& cc : contacts_.candidates()) {
    if (cc.encounter_contacts == 0 || cc.touching) continue;
    const Real dx = d.min_image_dx(p.x_m[cc.i] - p.x_m[cc.j]), dy = p.y_m[cc.i] - p.y_m[cc.j];
    const Real reach = p.radius_m[cc.i] + p.radius_m[cc.j];
    if (dx * dx + dy * dy > encounter_reach2 * reach * reach) cc.encounter_contacts = 0;
  }
}

void DemSystem::boundary_forces(Real dt_s, std::span<const Index> near_lower,
                                std::span<const Index> near_upper) {
  PrimaryStore& p = primaries_;
  const BodyStore& b = bodies_;
  const Domain& d = parameters_.domain;
  const LinearSpringDashpot& law = parameters_.contact;
  // A force along (x, y) on primary i acting in the step's second half kick only.
  auto correct = [&](Index i, Real fn, Real ft, Real ny) {
    // n = (0, ny), t = (-ny, 0); torque -R F_t as for a pair
    kick_corrections_.push_back({i, -ft * ny, fn * ny, -p.radius_m[i] * ft});
  };
  // side: +1 lower boundary (normal +y into the domain), -1 upper boundary (normal -y).
  auto one_side = [&](std::span<const Index> near, BoundaryKind kind, Real ny) {
    for (const Index i : near) {
      const Real gap = ny > 0 ? p.y_m[i] : d.width_m - p.y_m[i];
      const Real overlap = p.radius_m[i] - gap;
      if (overlap <= 0) {
        if (p.wall_touching[i]) {
          // ended inside this step (onset and end: contact_law.hpp)
          const Real last = p.wall_last_overlap_m[i];
          const Real phi = last / (last - overlap);
          correct(i, partial_step_correction(phi, p.wall_last_normal_spring_N[i], p.wall_last_normal_damping_N[i]),
                  partial_step_correction(phi, p.wall_last_tangential_spring_N[i],
                                          p.wall_last_tangential_damping_N[i]),
                  ny);
        }
        p.wall_touching[i] = 0;
        p.wall_tangential_overlap_m[i] = 0;
        continue;
      }
      const Index k = p.body[i];
      Real phi = 1;
      const bool new_contact = !p.wall_touching[i];
      if (new_contact) {
        p.wall_touching[i] = 1;
        ++counters_.wall_collisions;
        const Real vy_centre = b.vy_m_per_s[k] + b.omega_rad_per_s[k] * p.rx_m[i];
        phi = onset_fraction(overlap, -vy_centre * ny, dt_s);
      }
      p.wall_last_overlap_m[i] = overlap;
      if (kind == BoundaryKind::symmetry) {
        // Perfectly elastic, frictionless virtual wall: the spring alone.
        const Real fn = law.normal_stiffness_N_per_m * overlap;
        contact_entries_.push_back({i, 0, ny * fn, 0});
        p.wall_last_normal_spring_N[i] = fn;
        p.wall_last_normal_damping_N[i] = 0;
        p.wall_last_tangential_spring_N[i] = 0;
        p.wall_last_tangential_damping_N[i] = 0;
        if (new_contact) correct(i, partial_step_correction(phi, fn, 0), 0, ny);
        continue;
      }
      const Real ax = p.rx_m[i], ay = p.ry_m[i] - ny * p.radius_m[i];
      const Real w = b.omega_pred_rad_per_s[k];
      const Real vx = b.vx_pred_m_per_s[k] - w * ay;
      const Real vy = b.vy_pred_m_per_s[k] + w * ax;
      const Real vn = vy * ny;       // n = (0, ny)
      const Real vt = -vx * ny;      // t = (-n_y, n_x) = (-ny, 0)
      // The wall is an infinite-diameter sphere at rest: effective mass = the body's mass.
      const ContactForce f = evaluate_contact(law, overlap, vn, vt, b.mass_kg[k], phi * dt_s,
                                              p.wall_tangential_overlap_m[i]);
      contact_entries_.push_back(
          {i, -f.tangential_N * ny, f.normal_N * ny, -p.radius_m[i] * f.tangential_N});
      const Real spring_n = law.normal_stiffness_N_per_m * overlap;
      const Real spring_t =
          law.tangential ? -law.tangential_stiffness_N_per_m * p.wall_tangential_overlap_m[i] : Real(0);
      p.wall_last_normal_spring_N[i] = spring_n;
      p.wall_last_normal_damping_N[i] = f.normal_N - spring_n;
      p.wall_last_tangential_spring_N[i] = spring_t;
      p.wall_last_tangential_damping_N[i] = f.tangential_N - spring_t;
      if (new_contact) {
        correct(i, partial_step_correction(phi, spring_n, f.normal_N - spring_n),
                partial_step_correction(phi, spring_t, f.tangential_N - spring_t), ny);
      }
    }
  };
  one_side(near_lower, d.lower, Real(1));
  one_side(near_upper, d.upper, Real(-1));
}

template <class Bodies>
void DemSystem::sum_forces_on_bodies(Bodies bodies) {
  // Eq 5: contact + fluid + gravity on each primary, summed into its body with the torque of
  // the force about the body's centre of gravity (zero for a free primary). The dense pass
  // overwrites every primary and body total (no clearing pass); the sparse contact
  // contributions of this step are added after it.
  // per body: its own entries and its own primaries' (each primary is in one body)
  parallel::blocks(bodies.size(), [&](Index q0, Index q1) { sum_forces_dense(bodies, q0, q1); });
  sum_forces_sparse();
}

template <class Bodies>
void DemSystem::sum_forces_dense(Bodies bodies, Index q0, Index q1) {
  PrimaryStore& p = primaries_;
  BodyStore& b = bodies_;
  const Real gx = parameters_.gravity_m_per_s2.x(), gy = parameters_.gravity_m_per_s2.y();
  for (Index q = q0; q < q1; ++q) {
    const Index k = bodies[q];
    b.fx_prev_N[k] = b.fx_N[k];
    b.fy_prev_N[k] = b.fy_N[k];
    b.torque_prev_Nm[k] = b.torque_Nm[k];
    if (b.count[k] == 1) {  // a free primary: its force is its body's, no lever arm
      const Index i = b.first[k];
      const Real fx = p.drag_x_N[i] + gravity_mass_kg_[i] * gx;
      const Real fy = p.drag_y_N[i] + gravity_mass_kg_[i] * gy;
      p.fx_N[i] = fx;
      p.fy_N[i] = fy;
      p.torque_Nm[i] = 0;
      b.fx_N[k] = fx;
      b.fy_N[k] = fy;
      b.torque_Nm[k] = 0;
      continue;
    }
    Real fbx = 0, fby = 0, tb = 0;
    for (Index i = b.first[k]; i != kNone; i = p.next[i]) {
      const Real fx = p.drag_x_N[i] + gravity_mass_kg_[i] * gx;
      const Real fy = p.drag_y_N[i] + gravity_mass_kg_[i] * gy;
      p.fx_N[i] = fx;
      p.fy_N[i] = fy;
      p.torque_Nm[i] = 0;
      fbx += fx;
      fby += fy;
      tb += p.rx_m[i] * fy - p.ry_m[i] * fx;
    }
    b.fx_N[k] = fbx;
    b.fy_N[k] = fby;
    b.torque_Nm[k] = tb;
  }
  // The hydrodynamic torque about each primary's own centre, at the predicted angular velocity
  // (which the drag sees too); it adds to the body's torque without a lever arm.
  if (!rotational_resistance_N_m_s_.empty()) {
    const Real* k_r = rotational_resistance_N_m_s_.data();
    const Real* omega_f = p.fluid_rotation_rad_per_s.data();
    for (Index q = q0; q < q1; ++q) {
      const Index k = bodies[q];
      const Real w = b.omega_pred_rad_per_s[k];
      Real t_body = 0;
      for (Index i = b.first[k]; i != kNone; i = p.next[i]) {
        const Real t = k_r[i] * (omega_f[i] - w);
        p.torque_Nm[i] += t;
        t_body += t;
      }
      b.torque_Nm[k] += t_body;
    }
  }
}

// the multi-rate integrator's free bodies (multirate_step.cpp)
template void DemSystem::sum_forces_on_bodies<IndexList>(IndexList bodies);

void DemSystem::sum_forces_sparse() {
  PrimaryStore& p = primaries_;
  BodyStore& b = bodies_;
  for (const ContactEntry& e : contact_entries_) {
    p.fx_N[e.primary] += e.fx_N;
    p.fy_N[e.primary] += e.fy_N;
    p.torque_Nm[e.primary] += e.torque_Nm;
    const Index k = p.body[e.primary];
    b.fx_N[k] += e.fx_N;
    b.fy_N[k] += e.fy_N;
    b.torque_Nm[k] += e.torque_Nm + p.rx_m[e.primary] * e.fy_N - p.ry_m[e.primary] * e.fx_N;
  }
}

namespace {
// Adds the time since `since` to `into` and restarts the clock, when profiling.
struct PhaseClock {
  bool on;
  std::chrono::steady_clock::time_point since = on ? std::chrono::steady_clock::now()
                                                   : std::chrono::steady_clock::time_point{};
  void lap(double& into) {
    if (!on) return;
    const auto now = std::chrono::steady_clock::now();
    into += std::chrono::duration<double>(now - since).count();
    since = now;
  }
};
}  // namespace

// The uniform step: every body, primary and candidate, and the modules' whole-array calls.
struct DemSystem::Everything {
  static constexpr bool kWholeArrays = true;  // may take fused_fluid_drag_sums
  DemSystem* dem;
  [[nodiscard]] IndexRange bodies() const { return {dem->bodies_.size()}; }
  [[nodiscard]] IndexRange primaries() const { return {dem->primaries_.size()}; }
  [[nodiscard]] IndexRange pairs() const {
    return {static_cast<Index>(dem->contacts_.candidates().size())};
  }
  [[nodiscard]] std::span<const Index> near_lower() const { return dem->contacts_.near_lower(); }
  [[nodiscard]] std::span<const Index> near_upper() const { return dem->contacts_.near_upper(); }
  void refresh_if_stale() const {}
  void refresh_bodies() const {}
  void refresh_pairs() const {}
  void sample(FluidSampler& f, PrimaryStore& p, Real t) const { f.sample(p, t); }
  void drag(DragLaw& d, PrimaryStore& p, const BodyStore& b) const { d.apply(p, b); }
  void exchange(FluidSampler& f, const PrimaryStore& p, Real dt) const { f.after_forces(p, dt); }
  void fragmentation_check(FragmentationModel& m, DemSystem& d, Real dt) const { m.check(d, dt); }
};

// The fine step of the multi-rate integrator: the bodies flagged for fine steps.
struct DemSystem::Selected {
  static constexpr bool kWholeArrays = false;
  DemSystem* dem;
  StepSelection* s;
  [[nodiscard]] IndexList bodies() const { return {s->bodies}; }
  [[nodiscard]] IndexList primaries() const { return {s->primaries}; }
  [[nodiscard]] IndexList pairs() const { return {s->pairs}; }
  [[nodiscard]] std::span<const Index> near_lower() const { return s->near_lower; }
  [[nodiscard]] std::span<const Index> near_upper() const { return s->near_upper; }
  void refresh_if_stale() const { dem->refresh_selection(*s); }
  void refresh_bodies() const { dem->refresh_selection(*s); }
  void refresh_pairs() const { dem->refresh_selection(*s); }
  // a floc's fluid sample may be held over several fine steps (held_floc_sample.hpp)
  void sample(FluidSampler& f, PrimaryStore& p, Real t) const {
    f.sample_primaries(p, dem->held_sample_.to_sample(*s, p, dem->bodies_,
                                                      dem->parameters_.multirate.fine_step_fluid_hold), t);
  }
  void drag(DragLaw& d, PrimaryStore& p, const BodyStore& b) const {
    d.apply_primaries(p, b, s->primaries);
  }
  void exchange(FluidSampler& f, const PrimaryStore& p, Real dt) const {
    f.accumulate_step_impulse(p, s->primaries, dt);
  }
  void fragmentation_check(FragmentationModel& m, DemSystem& d, Real dt) const {
    m.check_bodies(d, dt, s->bodies);
  }
};

void DemSystem::refresh_selection(StepSelection& s) {
  const BodyStore& b = bodies_;
  const PrimaryStore& p = primaries_;
  if (s.within != nullptr) refresh_selection(*s.within);
  if (s.body_generation != b.generation()) {
    s.bodies.clear();
    s.primaries.clear();
    auto take = [&](Index k) {
      if (!s.selects(b.fine_step[k])) return;
      s.bodies.push_back(k);
      for (Index i = b.first[k]; i != kNone; i = p.next[i]) s.primaries.push_back(i);
    };
    if (s.within != nullptr) {
      for (const Index k : s.within->bodies) take(k);
    } else {
      for (Index k = 0; k < b.size(); ++k) take(k);
    }
    s.body_generation = b.generation();
  }
  if (s.contact_rebuilds != contacts_.rebuilds()) {
    s.pairs.clear();
    s.near_lower.clear();
    s.near_upper.clear();
    if (s.with_contacts) {
      // A pair between a selected and an unselected body cannot touch in this macro step
      // (the reach test put every body that may touch another into the selection).
      const auto& cands = contacts_.candidates();
      auto take_pair = [&](std::size_t c) {
        if (s.selects(b.fine_step[p.body[cands[c].i]]) && s.selects(b.fine_step[p.body[cands[c].j]])) {
          s.pairs.push_back(static_cast<Index>(c));
        }
      };
      if (s.within != nullptr) {
        for (const Index c : s.within->pairs) take_pair(static_cast<std::size_t>(c));
      } else {
        for (std::size_t c = 0; c < cands.size(); ++c) take_pair(c);
      }
      const bool inside = s.within != nullptr;
      for (const Index i : inside ? s.within->near_lower : contacts_.near_lower()) {
        if (s.selects(b.fine_step[p.body[i]])) s.near_lower.push_back(i);
      }
      for (const Index i : inside ? s.within->near_upper : contacts_.near_upper()) {
        if (s.selects(b.fine_step[p.body[i]])) s.near_upper.push_back(i);
      }
    }
    s.contact_rebuilds = contacts_.rebuilds();
  }
}

void DemSystem::compute_forces(Real dt_s) { compute_forces_over(dt_s, Everything{this}); }

bool DemSystem::fused_fluid_drag_sums() {
  // Sampling and drag of a primary need nothing of another primary, so each thread takes its
  // block of primaries through both; the force sums of a body need all its primaries' drag (a
  // barrier). One fork and join instead of three: a paper-scene step is about 85 us of work.
  PrimaryStore& p = primaries_;
  const Index np = p.size(), nb = bodies_.size();
  if (!parallel::on(np) || (fluid_ && !fluid_->samples_ranges()) ||
      (drag_ && !drag_->applies_ranges())) {
    return false;
  }
  if (drag_) drag_->prepare_ranges(p);
  // the profile: thread 0's time in each part (the parts of the other threads are as long)
  double sample_s = 0, drag_s = 0, sum_s = 0;
#pragma omp parallel num_threads(parallel::threads())
  {
    PhaseClock c{profiling_ && parallel::thread_number() == 0};
    const parallel::Block kp = parallel::block_of(np);
    if (fluid_) fluid_->sample_range(p, kp.begin, kp.end, time_s_);
    c.lap(sample_s);
    if (drag_) drag_->apply_range(p, bodies_, kp.begin, kp.end);
    c.lap(drag_s);
#pragma omp barrier
    const parallel::Block kb = parallel::block_of(nb);
    sum_forces_dense(IndexRange{nb}, kb.begin, kb.end);
    c.lap(sum_s);
  }
  PhaseClock c{profiling_};
  sum_forces_sparse();
  c.lap(sum_s);
  timers_.fluid_sample += sample_s;
  timers_.drag += drag_s;
  timers_.force_sum += sum_s;
  return true;
}

bool DemSystem::fused_exchange_half_kick(Real dt_s) {
  // The exchange reads the primaries' drag and the half kick the bodies' forces: neither
  // writes what the other reads, so one region does both, each thread its blocks, no barrier.
  const PrimaryStore& p = primaries_;
  const Index np = p.size(), nb = bodies_.size();
  if (!parallel::on(np) || (fluid_ && !fluid_->exchanges_ranges())) return false;
  double exchange_s = 0, kick_s = 0;  // thread 0's, for the profile
#pragma omp parallel num_threads(parallel::threads())
  {
    PhaseClock c{profiling_ && parallel::thread_number() == 0};
    const parallel::Block kp = parallel::block_of(np);
    if (fluid_) fluid_->exchange_range(p, kp.begin, kp.end, dt_s);
    c.lap(exchange_s);
    const parallel::Block kb = parallel::block_of(nb);
    half_kick_dense(dt_s, IndexRange{nb}, kb.begin, kb.end);
    c.lap(kick_s);
  }
  PhaseClock c{profiling_};
  if (fluid_) fluid_->finish_exchange(dt_s);
  c.lap(exchange_s);
  half_kick_sparse(dt_s);
  c.lap(kick_s);
  timers_.coupling_exchange += exchange_s;
  timers_.integrate += kick_s;
  return true;
}

template <class Selection>
void DemSystem::compute_forces_over(Real dt_s, Selection sel) {
  PrimaryStore& p = primaries_;
  PhaseClock clock{profiling_};
  contact_entries_.clear();
  kick_corrections_.clear();
  contact_forces(dt_s, sel.pairs());
  boundary_forces(dt_s, sel.near_lower(), sel.near_upper());
  clock.lap(timers_.contact_forces);
  if (coalescence_ && !new_contacts_.empty()) {
    // In the order of the pairs' ids (two new contacts of one body are judged one after the
    // other, the second with the merged body): the same whatever the stores' order. Without a
    // re-sort the candidates' own order is the id order already.
    const PrimaryStore& q = primaries_;
    const auto& cands = contacts_.candidates();
    auto ids = [&](Index c) {
      const ContactCandidate& cc = cands[static_cast<std::size_t>(c)];
      return std::minmax(q.id[cc.i], q.id[cc.j]);
    };
    std::sort(new_contacts_.begin(), new_contacts_.end(), [&](Index a, Index b) { return ids(a) < ids(b); });
    coalescence_->on_new_contacts(*this, new_contacts_);
    sel.refresh_bodies();  // a merge renumbers bodies
  }
  clock.lap(timers_.coalescence);
  if constexpr (Selection::kWholeArrays) {
    if (fused_fluid_drag_sums()) {
      clock.since = profiling_ ? std::chrono::steady_clock::now() : clock.since;
      return;
    }
  }
  if (fluid_) sel.sample(*fluid_, p, time_s_);
  clock.lap(timers_.fluid_sample);
  if (drag_) sel.drag(*drag_, p, bodies_);
  clock.lap(timers_.drag);
  sum_forces_on_bodies(sel.bodies());
  clock.lap(timers_.force_sum);
}

void DemSystem::step(Real dt_s) { step_over(dt_s, Everything{this}); }

void DemSystem::step_selected(Real dt_s, StepSelection& selection) {
  step_over(dt_s, Selected{this, &selection});
}

template <class Selection>
void DemSystem::step_over(Real dt_s, Selection sel) {
  PhaseClock clock{profiling_};
  sel.refresh_if_stale();
  const bool moved_beyond_skin = kick_predict_drift(dt_s, sel.bodies(), sel.primaries());
  time_s_ += dt_s;
  clock.lap(timers_.integrate);
  if (moved_beyond_skin || !contacts_.valid() || contacts_.crowded(primaries_.size())) {
    // A rebuild of the uniform step is a safe point for a re-sort: the step's scratch is
    // consumed, and the renumbered candidates are merged into the new list at once.
    if constexpr (Selection::kWholeArrays) resort_if_due();
    contacts_.rebuild(primaries_, parameters_.domain);
    sel.refresh_pairs();
  }
  clock.lap(timers_.contact_search);
  compute_forces_over(dt_s, sel);
  clock.since = profiling_ ? std::chrono::steady_clock::now() : clock.since;
  bool fused = false;
  if constexpr (Selection::kWholeArrays) fused = fused_exchange_half_kick(dt_s);
  if (fused) {
    clock.since = profiling_ ? std::chrono::steady_clock::now() : clock.since;
  } else {
    if (fluid_) sel.exchange(*fluid_, primaries_, dt_s);
    clock.lap(timers_.coupling_exchange);
    half_kick(dt_s, sel.bodies());
    clock.lap(timers_.integrate);
  }
  if (fragmentation_) {
    sel.fragmentation_check(*fragmentation_, *this, dt_s);
    sel.refresh_bodies();  // a split appends bodies
  }
  clock.lap(timers_.fragmentation);
  ++counters_.steps;
  if (parameters_.health_check_interval > 0 &&
      counters_.steps % static_cast<std::uint64_t>(parameters_.health_check_interval) == 0) {
    check_health();
    counters_.max_overlap_fraction = 0;
  }
}

void DemSystem::advance_to(Real t_end_s) {
  const Real dt = parameters_.integrator == Integrator::multirate
                      ? parameters_.multirate.macro_step_s
                      : parameters_.time_step_s;
  if (parameters_.integrator == Integrator::multirate) {
    while (t_end_s - time_s_ > Real(1.001) * dt) macro_step(dt);
    const Real rest = t_end_s - time_s_;
    if (rest > 0) macro_step(rest);
    time_s_ = t_end_s;
    return;
  }
  // Land exactly on t_end: full steps, then one shorter step; a remainder within 0.1 % of a
  // full step is taken as one slightly longer step rather than a full step plus a sliver.
  while (t_end_s - time_s_ > Real(1.001) * dt) step(dt);
  const Real rest = t_end_s - time_s_;
  if (rest > 0) step(rest);
  time_s_ = t_end_s;
}

Real DemSystem::kinetic_energy_J() const {
  const BodyStore& b = bodies_;
  Real e = 0;
  for (Index k = 0; k < b.size(); ++k) {
    e += Real(0.5) * b.mass_kg[k] *
             (b.vx_m_per_s[k] * b.vx_m_per_s[k] + b.vy_m_per_s[k] * b.vy_m_per_s[k]) +
         Real(0.5) * b.inertia_kg_m2[k] * b.omega_rad_per_s[k] * b.omega_rad_per_s[k];
  }
  return e;
}

Vec2 DemSystem::linear_momentum_kg_m_per_s() const {
  Vec2 m(0, 0);
  for (Index k = 0; k < bodies_.size(); ++k) {
    m.x() += bodies_.mass_kg[k] * bodies_.vx_m_per_s[k];
    m.y() += bodies_.mass_kg[k] * bodies_.vy_m_per_s[k];
  }
  return m;
}

void DemSystem::check_health() const {
  const BodyStore& b = bodies_;
  for (Index k = 0; k < b.size(); ++k) {
    const Real s = b.x_m[k] + b.y_m[k] + b.vx_m_per_s[k] + b.vy_m_per_s[k] + b.omega_rad_per_s[k];
    if (!std::isfinite(s)) {
      std::ostringstream msg;
      msg << "DEM state is not finite at t = " << time_s_ << " s (step " << counters_.steps
          << "): body " << k << " of " << b.count[k] << " primaries has position (" << b.x_m[k]
          << ", " << b.y_m[k] << ") m, velocity (" << b.vx_m_per_s[k] << ", " << b.vy_m_per_s[k]
          << ") m/s, angular velocity " << b.omega_rad_per_s[k]
          << " rad/s; the time step is too large for the forces acting (contacts or drag)";
      throw NumericalFailure(msg.str());
    }
    const Real y = b.y_m[k];
    if (y < -parameters_.domain.width_m || y > 2 * parameters_.domain.width_m) {
      std::ostringstream msg;
      msg << "DEM: body " << k << " left the domain through a boundary at t = " << time_s_
          << " s (y = " << y << " m, width " << parameters_.domain.width_m
          << " m): the boundary contact was not resolved; reduce the particle time step";
      throw NumericalFailure(msg.str());
    }
  }
  if (counters_.max_overlap_fraction > parameters_.max_overlap_fraction) {
    std::ostringstream msg;
    msg << "DEM: a contact overlap reached " << 100 * counters_.max_overlap_fraction
        << " % of the sum of radii by t = " << time_s_ << " s (limit "
        << 100 * parameters_.max_overlap_fraction
        << " %): impacts are too fast for the spring constant and time step";
    throw NumericalFailure(msg.str());
  }
}

}  // namespace afloc::dem
