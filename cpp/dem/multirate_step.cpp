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
#include <span>
#include <sstream>

#include "core/error.hpp"
#include "dem/dem_system.hpp"
#include "dem/parallel.hpp"
#include "dem/fine_step_clusters.hpp"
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
  // 0. the start of a macro step is a safe point for a re-sort: no flight, selection or
  // sub-step state is in use yet (the selections are refreshed below in any case)
  resort_if_due();
  // 1. free flights in the fluid of the start
  if (fluid_) fluid_->sample(p, t0);
  flight_.turn_per_piece_rad = parameters_.multirate.floc_turn_per_piece_rad;
  flight_.displacement_tolerance_m = parameters_.multirate.free_flight_displacement_tolerance_m;
  flight_.predict(p, b, fluid_.get(), drag_.get(), gravity_mass_kg_, parameters_.gravity_m_per_s2,
                  d.length_m, t0, H);

  // 2. the candidates must hold every pair that can touch before the end of the step
  auto skin_used = [&]() {
    // a max: exact for any partition into threads
    return parallel::max_over_blocks(p.size(), Real(0), [&](Index i0, Index i1) {
      Real worst = 0;
      for (Index i = i0; i < i1; ++i) {
        const Real dx = d.min_image_dx(p.x_m[i] + flight_.primary_dx_m[i] - p.x_at_build_m[i]);
        const Real dy = p.y_m[i] + flight_.primary_dy_m[i] - p.y_at_build_m[i];
        const Real start_dx = d.min_image_dx(p.x_m[i] - p.x_at_build_m[i]);
        const Real start_dy = p.y_m[i] - p.y_at_build_m[i];
        const Real reach = std::max(std::sqrt(dx * dx + dy * dy),
                                    std::sqrt(start_dx * start_dx + start_dy * start_dy));
        worst = std::max(worst, reach + flight_.chord_deviation_m[i]);
      }
      return worst;
    });
  };
  if (!contacts_.valid() || contacts_.crowded(p.size()) ||
      skin_used() > Real(0.5) * contacts_.skin_m() - margin) {
    // The skin is sized to the step: a list built now must hold for the whole flight, which
    // carries a primary up to max |dx| + deviation (about the fluid speed times H: 1.1e-6 m at
    // 1.1 m/s and H = 1e-6 s). A quarter more than that leaves room for the next step; the
    // case's skin is the floor. The skin is part of the list's state (checkpointed).
    const Real flight_reach = parallel::max_over_blocks(p.size(), Real(0), [&](Index i0, Index i1) {
      Real reach = 0;
      for (Index i = i0; i < i1; ++i) {
        reach = std::max(reach, std::hypot(flight_.primary_dx_m[i], flight_.primary_dy_m[i]) +
                                    flight_.chord_deviation_m[i]);
      }
      return reach;
    });
    // A flight longer than a tenth of the period (720 m/s at the paper's H and length) is a
    // diverged motion, not a scene: diagnose it here, before the skin sized to it makes the
    // contact search refuse the domain as too short.
    if (!(flight_reach <= Real(0.1) * d.length_m)) {
      std::ostringstream msg;
      msg << "multi-rate integrator: a primary flies " << flight_reach << " m within one macro step of "
          << H << " s (t = " << t0 << " s, speed about " << flight_reach / H
          << " m/s), more than a tenth of the periodic length " << d.length_m
          << " m: the motion diverged or the macro step is far too long for these velocities";
      throw NumericalFailure(msg.str());
    }
    contacts_.set_skin(std::max(parameters_.skin_m, Real(2.5) * flight_reach + 2 * margin));
    contacts_.rebuild(p, d);
    const Real used = skin_used();
    const Real allowed = Real(0.5) * contacts_.skin_m() - margin;
    if (!(used <= allowed)) {
      std::ostringstream msg;
      msg << "multi-rate integrator: a primary moves " << used << " m within one macro step of "
          << H << " s (t = " << t0 << " s), more than half the contact-list skin ("
          << contacts_.skin_m() << " m) less the reach margin (" << margin
          << " m) after the skin was sized to the step: the flight is not finite or the "
             "macro step is far too long";
      throw NumericalFailure(msg.str());
    }
  }

  lap(timers_.free_flight);
  // 3. who may touch
  const ReachTestResult reach = flag_bodies_that_may_touch(p, b, contacts_, d, flight_, margin);
  lap(timers_.reach_test);

  // 4. free bodies take their flight (indices as at the start: nothing has merged yet)
  forget_selections(0);  // the flags have changed
  refresh_selection(free_);
  take_flights(flight_, free_.bodies);

  lap(timers_.free_flight);
  // 5. the flagged bodies: sub-steps (each with its own flights and reach test) down to fine
  // steps of dt_p for the bodies that may touch within them
  counters_.fine_bodies = reach.fine_bodies;
  counters_.fine_body_macro_steps += static_cast<std::uint64_t>(reach.fine_bodies);
  counters_.body_macro_steps += static_cast<std::uint64_t>(b.size());
  counters_.body_seconds += static_cast<double>(b.size()) * H;
  if (reach.fine_bodies > 0) {
    advance_flagged(1, t0, H);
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
  // Missed contacts are those of the flights: counted before the end state's fragmentation,
  // whose split fragments start in contact (bonded primaries overlap by their merge's overlap;
  // the next reach test flags them, ContactList::carry_touching). Counted after it, a split
  // whose parts were still listed as a pair (a merge since the last rebuild) came out as a
  // missed contact: 55 in the default case to 0.4 ms, none of them a flight ending in contact.
  counters_.missed_contacts += count_missed_contacts();
  if (fragmentation_ && !free_.bodies.empty()) {
    fragmentation_->check_bodies(*this, H, free_.bodies);
  }
  close_separated_encounters();  // pairs of free bodies separate unseen by the fine steps
  ++counters_.macro_steps;
  check_health();
  counters_.max_overlap_fraction = 0;
  lap(timers_.free_end_state);
}

void DemSystem::take_flights(const FreeFlight& flight, std::span<const Index> bodies) {
  PrimaryStore& p = primaries_;
  BodyStore& b = bodies_;
  const Domain& d = parameters_.domain;
  // per body: its own state and its own primaries (threaded: dem/parallel.hpp)
  parallel::blocks(static_cast<Index>(bodies.size()), [&](Index q0, Index q1) {
    for (Index q = q0; q < q1; ++q) {
      const Index k = bodies[static_cast<std::size_t>(q)];
      b.x_m[k] = d.wrap_x(b.x_m[k] + flight.dx_m[k]);
      b.y_m[k] += flight.dy_m[k];
      b.vx_m_per_s[k] = b.vx_pred_m_per_s[k] = flight.vx_m_per_s[k];
      b.vy_m_per_s[k] = b.vy_pred_m_per_s[k] = flight.vy_m_per_s[k];
      b.omega_rad_per_s[k] = b.omega_pred_rad_per_s[k] = flight.omega_rad_per_s[k];
      b.theta_rad[k] += flight.dtheta_rad[k];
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
  });
}

StepSelection& DemSystem::level_selection(std::uint8_t level, bool with_contacts) {
  // Level l >= 1: its scope (fine_step >= l, inside the scope of level l - 1), the bodies of
  // the level's set (== l) and the same without contacts (the set's free bodies after its
  // reach test raised the others to l + 1).
  while (level_scopes_.size() <= level) {
    const auto l = static_cast<std::uint8_t>(level_scopes_.size());
    StepSelection* above = l >= 2 ? &level_scopes_[l - 1] : nullptr;
    level_scopes_.emplace_back(l, true, true, above);
    level_sets_.emplace_back(l, true, false, &level_scopes_.back());
    level_free_sets_.emplace_back(l, false, false, &level_scopes_.back());
  }
  StepSelection& s = with_contacts ? level_sets_[level] : level_free_sets_[level];
  refresh_selection(s);
  return s;
}

void DemSystem::set_level(std::uint8_t from, std::uint8_t to) {
  // the bodies of level `from` lie in the scope of level `to` (fine_step >= to)
  StepSelection& scope = level_scopes_[to];
  refresh_selection(scope);
  for (const Index k : scope.bodies) {
    if (bodies_.fine_step[k] == from) bodies_.fine_step[k] = to;
  }
  forget_selections(to);
}

void DemSystem::forget_selections(std::uint8_t level) {
  // Flags of level `level` changed: its own sets and every deeper level are stale; the scopes
  // of `level` and above are not (fine_step >= level still holds for the same bodies).
  for (std::size_t l = level; l < level_scopes_.size(); ++l) {
    if (l > level) level_scopes_[l].invalidate();
    level_sets_[l].invalidate();
    level_free_sets_[l].invalidate();
  }
  if (level == 0) {
    for (StepSelection& s : level_scopes_) s.invalidate();
    free_.invalidate();
  }
}

// Flags of the heavy-cluster pass (step_heavy_clusters), above any sub-step level: the heavy
// clusters waiting for their steps (tags kHeavyTag + g, several clusters to a tag beyond
// kHeavyTags) and the light bodies of the set parked meanwhile, both only within the pass; the
// clusters done at level l, kHeavyDone + l, until the level's light bodies have had their
// sub-steps. The done flag is per level: the light bodies' sub-steps go deeper, and a deeper
// level must not take a shallower level's done clusters for its own.
constexpr std::uint8_t kHeavyDone = 100, kHeavyTag = 200, kHeavyTags = 40, kParked = 254;
constexpr std::uint8_t kHeavyLevels = 99;  // levels at which the pass runs (1 to 98)

void DemSystem::advance_flagged(std::uint8_t level, Real t0, Real H) {
  if (parameters_.multirate.fine_step_multiple_max <= 1) {
    advance_flagged_set(level, t0, H);
    return;
  }
  // The set's heavy clusters take their own longer fine steps over the whole span; the rest of
  // the set goes on as before (fine_step_clusters.hpp).
  const bool stepped = level < kHeavyLevels && step_heavy_clusters(level, t0, H);
  if (!level_selection(level, true).bodies.empty()) advance_flagged_set(level, t0, H);
  if (stepped) reflag_scope(level, static_cast<std::uint8_t>(kHeavyDone + level), level);
  time_s_ = t0 + H;
}

void DemSystem::reflag_scope(std::uint8_t level, std::uint8_t from, std::uint8_t to) {
  StepSelection& scope = level_scopes_[level];  // every flag >= level: all the pass's tags
  refresh_selection(scope);
  for (const Index k : scope.bodies) {
    if (bodies_.fine_step[k] == from) bodies_.fine_step[k] = to;
  }
  forget_selections(level);
}

int DemSystem::fine_step_multiple(const StepSelection& s, Real span_s) {
  if (lightest_pair_mass_kg_ <= 0) {
    lightest_pair_mass_kg_ =
        Real(0.5) * *std::min_element(primaries_.mass_kg.begin(), primaries_.mass_kg.end());
  }
  find_fine_clusters(s, primaries_, bodies_, contacts_, parameters_.domain, span_s,
                     parameters_.multirate.margin_m, lightest_pair_mass_kg_,
                     parameters_.multirate.fine_step_multiple_max, cluster_scratch_, clusters_);
  int m = parameters_.multirate.fine_step_multiple_max;
  for (const int c : clusters_.multiple) m = std::min(m, c);
  return m;
}

void DemSystem::fine_steps(StepSelection& fine, Real t0, Real t1, Real dt_s) {
  const Real dt_p = parameters_.time_step_s;
  Real dt = dt_s;
  std::uint64_t generation = bodies_.generation();
  time_s_ = t0;
  held_sample_.start_run();
  auto step = [&](Real h) {
    step_selected(h, fine);
    counters_.fine_body_steps += fine.bodies.size();
    counters_.fine_body_seconds += static_cast<double>(fine.bodies.size()) * h;
  };
  while (t1 - time_s_ > Real(1.001) * dt) {
    step(dt);
    if (dt > dt_p && bodies_.generation() != generation) {
      // A split makes lighter bodies, in contact with what they broke from; the contact list
      // that would show their pairs is rebuilt only in the next step. So the rest of the span
      // goes at dt_p (merges and splits are rare; a merge changes the generation too).
      generation = bodies_.generation();
      dt = dt_p;
    }
  }
  if (t1 - time_s_ > 0) step(t1 - time_s_);
  time_s_ = t1;
}

bool DemSystem::step_heavy_clusters(std::uint8_t level, Real t0, Real H) {
  BodyStore& b = bodies_;
  const MultirateParameters& mr = parameters_.multirate;
  const Real dt = parameters_.time_step_s;
  const int ratio = mr.sub_step_ratio;
  const bool leaf = ratio < 2 || H / ratio < mr.shortest_sub_step_s || level == 255;
  // The clusters need every pair that can touch: after a split the list lacks the pairs
  // between its parts until the next rebuild, so the set then keeps dt_p.
  if (!contacts_.valid()) return false;
  (void)fine_step_multiple(level_selection(level, true), H);  // fills clusters_
  // A cluster is heavy if its steps are longer than dt_p and it would take fine steps at this
  // level with them: its sub-steps would be shorter than shortest_sub_step_s in its own steps.
  int tags = 0;
  for (std::size_t c = 0; c < clusters_.bodies.size(); ++c) {
    const int m = clusters_.multiple[c];
    if (m < 2 || !(leaf || H / ratio < mr.shortest_sub_step_s * m)) continue;
    const auto tag = static_cast<std::uint8_t>(kHeavyTag + tags % kHeavyTags);
    for (const Index k : clusters_.bodies[c]) b.fine_step[k] = tag;
    ++tags;
  }
  if (tags == 0) return false;
  forget_selections(level);
  reflag_scope(level, level, kParked);
  const std::uint8_t appended_before = b.appended_fine_step;
  b.appended_fine_step = level;  // a floc split in these steps stays with its cluster
  const Real t1 = t0 + H;
  for (int g = 0; g < std::min(tags, static_cast<int>(kHeavyTags)); ++g) {
    // the clusters of one tag step together (independent within the span) at the step of the
    // lightest of them; flags move with the bodies through merges and splits
    reflag_scope(level, static_cast<std::uint8_t>(kHeavyTag + g), level);
    StepSelection& fine = level_selection(level, true);
    fine_steps(fine, t0, t1, fine_step_multiple(fine, H) * dt);
    reflag_scope(level, level, static_cast<std::uint8_t>(kHeavyDone + level));
  }
  b.appended_fine_step = appended_before;
  reflag_scope(level, kParked, level);
  return true;
}

void DemSystem::advance_flagged_set(std::uint8_t level, Real t0, Real H) {
  PrimaryStore& p = primaries_;
  BodyStore& b = bodies_;
  const Domain& d = parameters_.domain;
  const MultirateParameters& mr = parameters_.multirate;
  const Real dt = parameters_.time_step_s;
  const int ratio = mr.sub_step_ratio;
  const Real t1 = t0 + H;
  const std::uint8_t appended_before = b.appended_fine_step;
  b.appended_fine_step = level;  // a floc split in these steps stays in the set
  // Fine steps of dt_p for the whole span when a sub-step would be shorter than the shortest
  // sub-step (or sub-steps are off, ratio < 2).
  if (ratio < 2 || H / ratio < mr.shortest_sub_step_s || level == 255) {
    fine_steps(level_selection(level, true), t0, t1, dt);
    b.appended_fine_step = appended_before;
    return;
  }
  using clock = std::chrono::steady_clock;
  auto lap = [this, since = profiling_ ? clock::now() : clock::time_point{}](double& into) mutable {
    if (!profiling_) return;
    const auto now = clock::now();
    into += std::chrono::duration<double>(now - since).count();
    since = now;
  };
  // The margin covers round-off and the Verlet path's small departure from the exact flight,
  // both smaller for a shorter flight: by default it shrinks in proportion to the sub-step
  // (docs/multirate.md gives what each choice changes against the uniform step).
  const Real margin = mr.scaled_sub_step_margin ? mr.margin_m * (H / ratio) / mr.macro_step_s
                                                : mr.margin_m;
  const std::uint8_t deeper = level + 1;
  for (int j = 0; j < ratio; ++j) {
    time_s_ = t0 + H * j / ratio;
    const Real h = (j + 1 == ratio ? t1 : t0 + H * (j + 1) / ratio) - time_s_;
    // flights of the set over h, in the fluid at their start
    StepSelection& set = level_selection(level, true);
    if (fluid_) fluid_->sample_primaries(p, set.primaries, time_s_);
    sub_flight_.turn_per_piece_rad = mr.floc_turn_per_piece_rad;
    sub_flight_.displacement_tolerance_m = mr.free_flight_displacement_tolerance_m;
    sub_flight_.predict_selected(p, b, set.bodies, set.primaries, fluid_.get(), drag_.get(),
                                 gravity_mass_kg_, parameters_.gravity_m_per_s2, d.length_m,
                                 time_s_, h);
    counters_.sub_step_flights += set.bodies.size();
    // the candidates must cover the flights of the set
    const Real used = parallel::max_over_blocks(
        static_cast<Index>(set.primaries.size()), Real(0), [&](Index q0, Index q1) {
          Real u = 0;
          for (Index q = q0; q < q1; ++q) {
            const Index i = set.primaries[static_cast<std::size_t>(q)];
            const Real dx = d.min_image_dx(p.x_m[i] + sub_flight_.primary_dx_m[i] - p.x_at_build_m[i]);
            const Real dy = p.y_m[i] + sub_flight_.primary_dy_m[i] - p.y_at_build_m[i];
            const Real sx = d.min_image_dx(p.x_m[i] - p.x_at_build_m[i]);
            const Real sy = p.y_m[i] - p.y_at_build_m[i];
            u = std::max(u, std::max(std::hypot(dx, dy), std::hypot(sx, sy)) +
                                sub_flight_.chord_deviation_m[i]);
          }
          return u;
        });
    // A list made invalid in the previous sub-step's deeper steps (a floc split at a bond
    // whose primaries overlap: the pair between its parts appears at the next rebuild,
    // ContactList::carry_touching) is rebuilt before the reach test, as at the macro step:
    // without the pair, the two touching fragments went on as free bodies and ended the
    // sub-step in contact (a missed contact, now and then in the default scene).
    if (!contacts_.valid() || used > Real(0.5) * contacts_.skin_m() - mr.margin_m) contacts_.rebuild(p, d);
    StepSelection& scope_set = level_selection(level, true);
    lap(timers_.free_flight);
    ReachScope scope;
    scope.pairs = scope_set.pairs;
    scope.near_lower = scope_set.near_lower;
    scope.near_upper = scope_set.near_upper;
    const ReachTestResult reach =
        flag_bodies_that_may_touch(p, b, contacts_, scope, d, sub_flight_, margin, level);
    lap(timers_.reach_test);
    forget_selections(level);  // the reach test raised some flags to level + 1
    // the bodies of the set that cannot touch take their flight of h
    {
      StepSelection& sub_free = level_selection(level, false);
      take_flights(sub_flight_, sub_free.bodies);
    }
    lap(timers_.free_flight);
    if (reach.fine_bodies > 0) advance_flagged(deeper, time_s_, h);
    double deeper_steps_timed_inside = 0;  // the deeper steps time their own parts
    lap(deeper_steps_timed_inside);
    time_s_ = t0 + H * (j + 1) / ratio;
    if (j + 1 == ratio) time_s_ = t1;
    // end state of the set's free bodies (renumbered by any merge or split of the deeper
    // steps; the flags moved with them)
    StepSelection& sub_free = level_selection(level, false);
    free_forces(sub_free);
    if (fluid_) {
      fluid_->accumulate_flight_impulse(p, sub_free.primaries, sub_flight_.impulse_x_N_s.data(),
                                        sub_flight_.impulse_y_N_s.data());
    }
    // the flights' missed contacts, before the split fragments touch (as at the macro step)
    counters_.missed_contacts += count_missed_contacts_in(level_selection(level, true), deeper);
    if (fragmentation_ && !sub_free.bodies.empty()) {
      fragmentation_->check_bodies(*this, h, sub_free.bodies);
    }
    if (reach.fine_bodies > 0) set_level(deeper, level);
    lap(timers_.free_end_state);
  }
  b.appended_fine_step = appended_before;
}

std::uint64_t DemSystem::count_missed_contacts_in(const StepSelection& set,
                                                  std::uint8_t deeper) const {
  const PrimaryStore& p = primaries_;
  const BodyStore& b = bodies_;
  const Domain& d = parameters_.domain;
  std::uint64_t missed = 0;
  const auto& cands = contacts_.candidates();
  for (const Index c : set.pairs) {
    const ContactCandidate& cc = cands[static_cast<std::size_t>(c)];
    const Index bi = p.body[cc.i], bj = p.body[cc.j];
    if (bi == bj || (b.fine_step[bi] == deeper && b.fine_step[bj] == deeper)) continue;
    const Real dx = d.min_image_dx(p.x_m[cc.i] - p.x_m[cc.j]), dy = p.y_m[cc.i] - p.y_m[cc.j];
    const Real reach = p.radius_m[cc.i] + p.radius_m[cc.j];
    if (dx * dx + dy * dy < reach * reach) ++missed;
  }
  for (const Index i : set.near_lower) {
    if (b.fine_step[p.body[i]] != deeper && p.y_m[i] < p.radius_m[i]) ++missed;
  }
  for (const Index i : set.near_upper) {
    if (b.fine_step[p.body[i]] != deeper && d.width_m - p.y_m[i] < p.radius_m[i]) ++missed;
  }
  return missed;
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
