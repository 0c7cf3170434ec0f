#pragma once
// Rigid multi-sphere flocs (Kruggel-Emden et al. 2008) on the DEM's bodies: merging two bodies
// into one and splitting one into two, with Eq 7-9 for the new bodies and linear and angular
// momentum conserved (docs/flocs.md "Momentum at merge and split").
//
// Both operations cost in proportion to the primaries of the bodies involved, never to the
// particle count. The bookkeeping of the stores (primaries lists, the removed body's slot
// refilled, every per-body array copied) is the DEM's own (dem/body_merge.hpp: join_bodies,
// split_off_primaries); this file adds the physics.
// After either operation the new bodies have theta = 0 (cos 1, sin 0): their body-frame offsets
// are the current world offsets from the new centre of gravity. The contact list is marked
// stale (pairs inside one body are not candidates).
#include <span>

#include "dem/body_merge.hpp"
#include "dem/dem_system.hpp"

namespace afloc::flocs {

using dem::Index;
using dem::kNone;

/// What BodyStore::swap_remove did (dem/body_merge.hpp).
using dem::BodyMove;

struct MergeResult {
  Index body = kNone;  ///< index of the merged body
  Index removed = kNone;  ///< index whose slot was freed (before the move)
  BodyMove moved;      ///< the body renumbered to refill that slot
};

/// Merges bodies a and b (a != b) into one rigid body (Eq 7-9 zz):
///   m = m_a + m_b, r_CG = (m_a r_a + m_b r_b)/m with the minimum image on the periodic axis,
///   v = (m_a v_a + m_b v_b)/m,
///   omega = [I_a w_a + I_b w_b + sum_k m_k (r_k - r_CG) x (v_k - v)] / I,
///   I = sum over primaries (2/5 m_p R_p^2 + m_p |r_p - r_CG|^2).
/// The predicted velocities are merged by the same formulas (so the prediction stays
/// v + dt/2 F/m of the merged body), forces and torques are summed about the new centre.
/// The body with the lower index survives.
MergeResult merge_bodies(dem::DemSystem& dem, Index a, Index b);

/// Moves the primaries `part` (a non-empty proper subset of body b's primaries) into a new
/// body appended at the end; returns its index. Each part k keeps the rigid motion it had:
///   v_k = v + omega x (r_CG,k - r_CG), omega_k = omega,
/// which conserves linear and angular momentum exactly (docs/flocs.md).
Index split_body(dem::DemSystem& dem, Index b, std::span<const Index> part);

/// Recomputes mass, centre of gravity, I_zz, body-frame offsets and force sums of body b from
/// its primaries' current world offsets; keeps its rigid motion (velocity at the new centre
/// by v + omega x dr). Used by split_body; exposed for tests and restarts.
void rebuild_body_from_primaries(dem::DemSystem& dem, Index b);

/// Angular momentum of body b about the point (x0, y0), kg m^2/s, with the minimum image on
/// the periodic axis: I w + m (r_CG - r0) x v.
Real body_angular_momentum(const dem::DemSystem& dem, Index b, Real x0_m, Real y0_m);

}  // namespace afloc::flocs
