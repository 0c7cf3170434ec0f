#include "dem/reach_test.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace afloc::dem {

Real segment_distance_from_origin(Real d0x, Real d0y, Real d1x, Real d1y) {
  const Real ex = d1x - d0x, ey = d1y - d0y;
  const Real e2 = ex * ex + ey * ey;
  Real s = e2 > 0 ? -(d0x * ex + d0y * ey) / e2 : Real(0);
  s = std::clamp(s, Real(0), Real(1));
  const Real cx = d0x + s * ex, cy = d0y + s * ey;
  return std::sqrt(cx * cx + cy * cy);
}

namespace {

// Clearance of a candidate pair over the step: the least distance of the chord between the
// centres minus the contact distance and both deviations (negative: may touch).
Real pair_clearance(const PrimaryStore& p, const Domain& d, const FreeFlight& f, Index i, Index j) {
  const Real d0x = d.min_image_dx(p.x_m[i] - p.x_m[j]);
  const Real d0y = p.y_m[i] - p.y_m[j];
  const Real d1x = d0x + f.primary_dx_m[i] - f.primary_dx_m[j];
  const Real d1y = d0y + f.primary_dy_m[i] - f.primary_dy_m[j];
  return segment_distance_from_origin(d0x, d0y, d1x, d1y) - (p.radius_m[i] + p.radius_m[j]) -
         f.chord_deviation_m[i] - f.chord_deviation_m[j];
}

Real pair_speed(const FreeFlight& f, Index i, Index j) {
  const Real dx = f.primary_dx_m[i] - f.primary_dx_m[j];
  const Real dy = f.primary_dy_m[i] - f.primary_dy_m[j];
  return std::sqrt(dx * dx + dy * dy) / f.step_s;
}

}  // namespace

ReachTestResult flag_bodies_that_may_touch(const PrimaryStore& p, BodyStore& b,
                                           const ContactList& contacts, const Domain& d,
                                           const FreeFlight& f, Real margin_m) {
  std::fill(b.fine_step.begin(), b.fine_step.end(), std::uint8_t(0));
  ReachScope all;
  all.whole_list = true;
  all.near_lower = contacts.near_lower();
  all.near_upper = contacts.near_upper();
  return flag_bodies_that_may_touch(p, b, contacts, all, d, f, margin_m, 0);
}

ReachTestResult flag_bodies_that_may_touch(const PrimaryStore& p, BodyStore& b,
                                           const ContactList& contacts, const ReachScope& scope,
                                           const Domain& d, const FreeFlight& f, Real margin_m,
                                           std::uint8_t level) {
  ReachTestResult r;
  const std::uint8_t flagged = level + 1;
  Real speed = 0;
  auto flag = [&](Index i) {
    if (b.fine_step[p.body[i]] != flagged) {
      b.fine_step[p.body[i]] = flagged;
      ++r.fine_bodies;
    }
  };
  const auto& cands = contacts.candidates();
  auto for_each_pair = [&](auto&& visit) {
    if (scope.whole_list) {
      for (const ContactCandidate& c : cands) visit(c);
    } else {
      for (const Index c : scope.pairs) visit(cands[static_cast<std::size_t>(c)]);
    }
  };
  for_each_pair([&](const ContactCandidate& c) {
    if (p.body[c.i] == p.body[c.j]) return;
    if (c.touching || pair_clearance(p, d, f, c.i, c.j) < margin_m) {
      flag(c.i);
      flag(c.j);
      speed = std::max(speed, pair_speed(f, c.i, c.j));
    }
  });
  // Boundaries: the centre's least distance along its chord (y is linear along the chord).
  for (const Index i : scope.near_lower) {
    const Real y_min = std::min(p.y_m[i], p.y_m[i] + f.primary_dy_m[i]);
    if (p.wall_touching[i] || y_min - f.chord_deviation_m[i] - p.radius_m[i] < margin_m) {
      flag(i);
      speed = std::max(speed, std::abs(f.primary_dy_m[i]) / f.step_s);
    }
  }
  for (const Index i : scope.near_upper) {
    const Real y_max = std::max(p.y_m[i], p.y_m[i] + f.primary_dy_m[i]);
    if (p.wall_touching[i] ||
        d.width_m - y_max - f.chord_deviation_m[i] - p.radius_m[i] < margin_m) {
      flag(i);
      speed = std::max(speed, std::abs(f.primary_dy_m[i]) / f.step_s);
    }
  }
  // A flagged body strays from its flight by at most 2 v_rel H (restitution <= 1, and a merge
  // or a split changes a velocity by less): test the mixed pairs again with that added.
  // Each pass judges the mixed pairs by the flags at its start and sets its flags after the
  // sweep: the flagged set is then the same in any order of the candidates (a re-sort of the
  // stores, DemSystem::reorder, leaves it as it is); flags set during the sweep would let a
  // pair met later in it escape the larger deviation of the next pass.
  std::vector<Index> newly_flagged;  // primaries of the pairs caught in this pass
  for (r.passes = 1; r.passes < 100; ++r.passes) {
    const Real deviation = 2 * speed * f.step_s;
    newly_flagged.clear();
    for_each_pair([&](const ContactCandidate& c) {
      const Index bi = p.body[c.i], bj = p.body[c.j];
      if (bi == bj || b.fine_step[bi] == b.fine_step[bj]) return;
      if (pair_clearance(p, d, f, c.i, c.j) < margin_m + deviation) {
        newly_flagged.push_back(c.i);
        newly_flagged.push_back(c.j);
        speed = std::max(speed, pair_speed(f, c.i, c.j));
      }
    });
    if (newly_flagged.empty()) break;
    for (const Index i : newly_flagged) flag(i);
  }
  r.largest_relative_speed_m_per_s = speed;
  return r;
}

}  // namespace afloc::dem
