#pragma once
// A spatially coherent order of the stores (docs/architecture.md "Spatial order of the
// stores"): bodies sorted by the Morton (Z-order) index of the NBS search cell that holds
// their first primary, and the primaries body by body, each body's in the order of its list.
// Neighbours in space are then mostly neighbours in memory, so that the contact pass, the
// boundary lists, the force sums over a body's list and the floc bond solver read contiguous
// memory instead of gathering from all over it (docs/performance.md, issue 12).
#include <vector>

#include <cstdint>
#include "dem/particle_store.hpp"

namespace afloc::dem {

/// The two gathers of a re-sort: new body k is old body_order[k], new primary k is old
/// primary_order[k] (the argument of DemSystem::reorder).
struct SpatialOrder {
  std::vector<Index> primary_order, body_order;
};

/// Morton index of cell (column, row): the bits of the two interleaved (column in the even
/// bits). Cells close in the plane get close indices, except across the block boundaries of
/// the curve.
std::uint64_t morton_index(std::uint32_t column, std::uint32_t row);

/// The spatial order of the stores, with square cells of cell_m (the NBS cell: the largest
/// diameter plus the skin; x is wrapped into [0, L), y is measured from the lower boundary).
/// Ties (bodies whose first primary is in one cell) keep their
/// current order, so a store already in order is left as it is.
SpatialOrder spatial_order(const PrimaryStore& p, const BodyStore& b, Real cell_m);

}  // namespace afloc::dem
