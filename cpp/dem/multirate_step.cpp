// The macro step of the multi-rate integrator (docs/multirate.md).
//
// Almost every primary is free almost all the time (physics notes: a primary is in contact
// about one millionth of the time), so the bodies that cannot touch anything within a macro
// step H take their exact free flight in the held fluid in one step, and only the bodies that
// may touch take velocity-Verlet steps of dt_p, synchronised with the others at the end of H:
//   1. sample the fluid at every primary, predict every body's free flight (free_flight.hpp);
//   2. make sure the contact candidates cover the step (rebuild them if the skin could be
//      used up within it);
//   3. reach test (reach_test.hpp): flag the bodies that may touch;
//   4. the free bodies take their flight; their drag impulse goes to the fluid;
//   5. the flagged bodies take fine steps of dt_p to t + H, with contacts, coalescence and
//      fragmentation as in the uniform step;
//   6. forces of the free bodies' end state; fragmentation of the free flocs; a check that no
//      free body ended in contact (a missed contact is counted; tests assert none).
// At the end of every macro step each body has the force of its current state, as after a
// uniform step, so a body can go from free flight to fine steps and back at any macro step.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "dem/dem_system.hpp"
#include "dem/reach_test.hpp"

namespace afloc::dem {

void DemSystem::macro_step(Real H) {
  PrimaryStore& p = primaries_;
  BodyStore& b = bodies_;
  const Domain& d = parameters_.domain;
  const Real t0 = time_s_;
  const Real margin = parameters_.multirate.margin_m;

  using clock = std::chrono::steady_clock;
  auto lap = [this, since = profiling_ ? clock::now() : clock::time_point{}](double& into) mutable {
    if (!profiling_) return;
    const auto now = clock::now();
    into += std::chrono::duration<double>(now - since).count();
    since = now;
  };
  // 1. free flights in the fluid of the start
  if (fluid_) fluid_->sample(p, t0);
  flight_.turn_per_piece_rad = parameters_.multirate.floc_turn_per_piece_rad;
  flight_.displacement_tolerance_m = parameters_.multirate.free_flight_displacement_tolerance_m;
  flight_.predict(p, b, fluid_.get(), drag_.get(), gravity_mass_kg_, parameters_.gravity_m_per_s2,
                  d.length_m, t0, H);

  // 2. the candidates must hold every pair that can touch before the end of the step
  auto skin_used = [&]() {
    Real worst = 0;
    for (Index i = 0; i < p.size(); ++i) {
      const Real dx = d.min_image_dx(p.x_m[i] + flight_.primary_dx_m[i] - p.x_at_build_m[i]);
      const Real dy = p.y_m[i] + flight_.primary_dy_m[i] - p.y_at_build_m[i];
      const Real start_dx = d.min_image_dx(p.x_m[i] - p.x_at_build_m[i]);
      const Real start_dy = p.y_m[i] - p.y_at_build_m[i];
      const Real reach = std::max(std::sqrt(dx * dx + dy * dy),
                                  std::sqrt(start_dx * start_dx + start_dy * start_dy));
      worst = std::max(worst, reach + flight_.chord_deviation_m[i]);
    }
    return worst;
  };
  const Real allowed = Real(0.5) * contacts_.skin_m() - margin;
  if (!contacts_.valid() || skin_used() > allowed) {
    contacts_.rebuild(p, d);
    const Real used = skin_used();
    if (used > allowed) {
      std::ostringstream msg;
      msg << "multi-rate integrator: a primary moves " << used << " m within one macro step of "
          << H << " s (t = " << t0 << " s), more than half the contact-list skin ("
          << contacts_.skin_m() << " m) less the reach margin (" << margin
          << " m): shorten the macro step or widen the skin";
      throw NumericalFailure(msg.str());
    }
  }

  lap(timers_.free_flight);
  // 3. who may touch
  const ReachTestResult reach = flag_bodies_that_may_touch(p, b, contacts_, d, flight_, margin);
  lap(timers_.reach_test);

  // 4. free bodies take their flight (indices as at the start: nothing has merged yet)
  for (Index k = 0; k < b.size(); ++k) {
    if (b.fine_step[k]) continue;
    b.x_m[k] = d.wrap_x(b.x_m[k] + flight_.dx_m[k]);
    b.y_m[k] += flight_.dy_m[k];
    b.vx_m_per_s[k] = b.vx_pred_m_per_s[k] = flight_.vx_m_per_s[k];
    b.vy_m_per_s[k] = b.vy_pred_m_per_s[k] = flight_.vy_m_per_s[k];
    b.omega_rad_per_s[k] = b.omega_pred_rad_per_s[k] = flight_.omega_rad_per_s[k];
    b.theta_rad[k] += flight_.dtheta_rad[k];
    if (b.count[k] > 1) {
      b.cos_theta[k] = std::cos(b.theta_rad[k]);
      b.sin_theta[k] = std::sin(b.theta_rad[k]);
      place_body_primaries(k);
    } else {
      const Index i = b.first[k];
      p.x_m[i] = b.x_m[k];
      p.y_m[i] = b.y_m[k];
    }
  }

  lap(timers_.free_flight);
  // 5. fine steps of the flagged bodies
  const Real dt = parameters_.time_step_s;
  counters_.fine_bodies = reach.fine_bodies;
  counters_.fine_body_macro_steps += static_cast<std::uint64_t>(reach.fine_bodies);
  counters_.body_macro_steps += static_cast<std::uint64_t>(b.size());
  fine_.invalidate();
  if (reach.fine_bodies > 0) {
    const Real t1 = t0 + H;
    while (t1 - time_s_ > Real(1.001) * dt) {
      step_selected(dt, fine_);
      counters_.fine_body_steps += fine_.bodies.size();
    }
    const Real rest = t1 - time_s_;
    if (rest > 0) {
      step_selected(rest, fine_);
      counters_.fine_body_steps += fine_.bodies.size();
    }
  } else {
    counters_.touching = 0;
  }
  time_s_ = t0 + H;
  double fine_steps_timed_inside = 0;  // the fine steps time their own parts
  lap(fine_steps_timed_inside);

  // 6. end state of the free bodies (renumbered by any merge or split of step 5: the
  // fine_step flags moved with them)
  free_.invalidate();
  refresh_selection(free_);
  free_forces(free_);
  if (fluid_) {
    fluid_->accumulate_flight_impulse(p, free_.primaries, flight_.impulse_x_N_s.data(),
                                      flight_.impulse_y_N_s.data());
    fluid_->advance_exchange_time(H);
  }
  if (fragmentation_ && !free_.bodies.empty()) {
    fragmentation_->check_bodies(*this, H, free_.bodies);
  }
  counters_.missed_contacts += count_missed_contacts();
  ++counters_.macro_steps;
  check_health();
  counters_.max_overlap_fraction = 0;
  lap(timers_.free_end_state);
}

void DemSystem::free_forces(StepSelection& s) {
  PrimaryStore& p = primaries_;
  contact_entries_.clear();
  if (fluid_) fluid_->sample_primaries(p, s.primaries, time_s_);
  if (drag_) drag_->apply_primaries(p, bodies_, s.primaries);
  sum_forces_on_bodies(IndexList{s.bodies});
  for (const Index k : s.bodies) bodies_.reset_force_history(k);
}

std::uint64_t DemSystem::count_missed_contacts() const {
  const PrimaryStore& p = primaries_;
  const BodyStore& b = bodies_;
  const Domain& d = parameters_.domain;
  std::uint64_t missed = 0;
  for (const ContactCandidate& c : contacts_.candidates()) {
    const Index bi = p.body[c.i], bj = p.body[c.j];
    if (bi == bj || (b.fine_step[bi] && b.fine_step[bj])) continue;
    const Real dx = d.min_image_dx(p.x_m[c.i] - p.x_m[c.j]), dy = p.y_m[c.i] - p.y_m[c.j];
    const Real reach = p.radius_m[c.i] + p.radius_m[c.j];
    if (dx * dx + dy * dy < reach * reach) ++missed;
  }
  for (const Index i : contacts_.near_lower()) {
    if (!b.fine_step[p.body[i]] && p.y_m[i] < p.radius_m[i]) ++missed;
  }
  for (const Index i : contacts_.near_upper()) {
    if (!b.fine_step[p.body[i]] && d.width_m - p.y_m[i] < p.radius_m[i]) ++missed;
  }
  return missed;
}

}  // namespace afloc::dem
