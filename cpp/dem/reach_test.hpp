#pragma once
// The reach test of the multi-rate integrator (docs/multirate.md): which bodies may touch
// another body or a boundary within one macro step, so that they take contact-resolving fine
// steps while every other body takes its free flight in one step.
//
// A pair is cleared when the straight chord between the start and end of its predicted
// relative path stays farther than R_i + R_j + the two primaries' chord deviations (H^2/8
// max |a|) + a margin: the path itself cannot come closer. A pair already touching, or a
// primary touching a boundary, is never cleared. Bodies flagged for fine steps leave their
// free flight when they collide; a flagged body changes its velocity by at most twice the
// largest relative speed of the flagged pairs (restitution <= 1), so pairs of one flagged and
// one free body are tested again with that deviation added, until no new body is flagged.
#include <cstdint>
#include <span>

#include "core/real.hpp"
#include "dem/contact_list.hpp"
#include "dem/domain.hpp"
#include "dem/free_flight.hpp"
#include "dem/particle_store.hpp"

namespace afloc::dem {

struct ReachTestResult {
  Index fine_bodies = 0;       ///< bodies flagged for fine steps
  Real largest_relative_speed_m_per_s = 0;  ///< of the flagged pairs (for the deviation bound)
  int passes = 0;              ///< deviation passes until no new body was flagged
};

/// What a reach test looks at: every candidate of the contact list (the macro step), or the
/// listed candidates (indices into contacts.candidates(): those between two bodies of a
/// sub-step's set), and the primaries near each boundary.
struct ReachScope {
  bool whole_list = false;
  std::span<const Index> pairs, near_lower, near_upper;
};

/// Sets b.fine_step[k] to 1 for every body that may touch within the flight's step, 0 for the
/// others. margin_m is added to every clearance.
ReachTestResult flag_bodies_that_may_touch(const PrimaryStore& p, BodyStore& b,
                                           const ContactList& contacts, const Domain& d,
                                           const FreeFlight& flight, Real margin_m);

/// The test of a sub-step (docs/multirate.md): the bodies of the scope carry fine_step ==
/// level; those that may touch within the flight's step get level + 1, the others keep it.
ReachTestResult flag_bodies_that_may_touch(const PrimaryStore& p, BodyStore& b,
                                           const ContactList& contacts, const ReachScope& scope,
                                           const Domain& d, const FreeFlight& flight,
                                           Real margin_m, std::uint8_t level);

/// Minimum distance from the origin of the segment d0 -> d1 (2D).
Real segment_distance_from_origin(Real d0x, Real d0y, Real d1x, Real d1y);

}  // namespace afloc::dem
