#pragma once
// The DEM's own operations on bodies, which keep the invariants of its stores (the physics of a
// merge or a split, Eq 7-9 and the momenta, is the caller's: flocs/rigid_floc.cpp):
//   - a body's primaries are the list from BodyStore::first through PrimaryStore::next, of
//     length BodyStore::count, and each of them names the body in PrimaryStore::body;
//   - the bodies are numbered 0..n-1 without gaps: a removed body's slot is refilled by the
//     last body (BodyStore::swap_remove), whose primaries are renumbered.
// Both cost in proportion to the primaries of the bodies involved, never to the particle count.
// Every per-body array is moved or copied through BodyStore::for_each_real_array, so a field
// added to the store is carried by both without a change here.
#include <span>

#include "dem/dem_system.hpp"

namespace afloc::dem {

/// A body renumbered by a removal: the body that was at `from` is now at `to` (from == kNone
/// if the removed body was the last one, and nothing moved).
struct BodyMove {
  Index from = kNone;
  Index to = kNone;
};

/// What join_bodies did.
struct BodyJoin {
  Index body = kNone;  ///< index of the joined body after the removal (keep, or where it moved)
  BodyMove moved;      ///< the body renumbered to refill gone's slot
};

/// Moves every primary of body `gone` into body `keep` (keep != gone; gone's primaries go in
/// front of keep's in the list), then removes body gone by BodyStore::swap_remove and renumbers
/// the primaries of the body moved into its slot. keep's per-body state is left as it was: set
/// it (mass, centre, velocities, forces) before or after the call. Marks the contact list stale.
BodyJoin join_bodies(DemSystem& dem, Index keep, Index gone);

/// Appends a new body holding the primaries `part` of body b (a non-empty proper subset of
/// them) and returns its index. The new body starts with every per-body value of b (the rigid
/// motion included), and both primaries lists are relinked; their mass properties, centres and
/// force sums are the caller's to recompute. Throws InputError, before changing anything, if
/// the part is empty, all of b, or holds a primary of another body. Marks the contact list stale.
Index split_off_primaries(DemSystem& dem, Index b, std::span<const Index> part);

/// Renumbers the bodies: the body at old index order[k] becomes body k (order is a
/// permutation of 0..n-1). Every per-body array is permuted through the field visitor, and
/// each primary's body index follows; primaries, contacts and the modules' per-primary state
/// are untouched (they do not name bodies). Throws InputError, before changing anything, if
/// order is not a permutation. Marks the body lists stale (the generation changes).
void permute_bodies(DemSystem& dem, std::span<const Index> order);

}  // namespace afloc::dem
