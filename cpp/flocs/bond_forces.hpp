#pragma once
// Internal bond forces of a rigid floc (Eq 14-15, physics notes item 7).
//
// Eq 14: every primary p of a rigid floc moves with the floc,
//   a_p = a_CG + alpha x r_p - omega^2 r_p      (2D, r_p the offset from the centre),
// and Eq 15 gives the sum of the bond forces on p as its residual
//   r_p = m_p a_p - F_p,   F_p = contact + drag + gravity on p (PrimaryStore::fx_N, fy_N).
// With B the floc's incidence matrix (primaries x bonds), the bond forces F satisfy B F = r per
// component. On a tree the solution is unique: the force on a child from its parent is the sum
// of r over the child's sub-tree. With loops it is statically indeterminate and we take the
// minimum-norm solution F = B^T phi, (B B^T) phi = r: the graph Laplacian, consistent because
// sum_p r_p = 0 for a rigid body (Eq 7-8). docs/flocs.md "Bond forces".
//
// A per-floc cache is rebuilt only after a merge or split: the floc's primary list is put in
// breadth-first order with each primary's parent (trees), or the reduced Laplacian is
// factorised once (loops). The per-step work is then O(primaries of the floc) for trees.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "dem/dem_system.hpp"
#include "flocs/bond_graph.hpp"
#include "flocs/rigid_floc.hpp"

namespace afloc::flocs {

/// The force one bond carries, and its parts along and across the bond's centre line.
struct BondLoad {
  Index i = kNone, j = kNone;  ///< the bonded primaries; the force is the one on i from j
  Real fx_N = 0, fy_N = 0;     ///< bond force on i (its opposite acts on j)
  Real tension_N = 0;  ///< -(F . n), n the unit vector from j to i: > 0 pulls i towards j (straining)
  Real shear_N = 0;    ///< |F x n|: the part across the centre line (shearing)
};

/// Ratio of one bond's load to the strength, and which part decides it.
struct BondRatio {
  Real ratio = 0;         ///< max(normal part, shear part) / strength
  bool shearing = false;  ///< true if the shear part decides
};

/// The breaking rule of section 2.1c, the one place it is written: a bond breaks when its
/// normal part (the tension, compression not counting, if tension_only; else |tension|) or its
/// shear part exceeds the strength, ratio > 1. Takes 1 / strength (the per-step check
/// multiplies, never divides).
inline BondRatio bond_load_ratio(Real tension_N, Real shear_N, Real inverse_strength_1_per_N, bool tension_only) {
  const Real normal = tension_only ? std::max(tension_N, Real(0)) : std::abs(tension_N);
  BondRatio r;
  r.shearing = shear_N > normal;
  r.ratio = (r.shearing ? shear_N : normal) * inverse_strength_1_per_N;
  return r;
}

/// The bond most over its strength in a floc (worst_bond).
struct WorstBond {
  Real ratio = 0;         ///< max(normal part, shear part) / strength
  Index i = kNone, j = kNone;
  bool shearing = false;  ///< true if the shear part decides
};

class BondForceSolver {
 public:
  BondForceSolver();
  ~BondForceSolver();
  BondForceSolver(BondForceSolver&&) noexcept;
  BondForceSolver& operator=(BondForceSolver&&) noexcept;

  /// Grows the per-body and per-primary arrays (new entries are stale).
  void ensure_size(Index bodies, Index primaries);
  /// Marks body b's cache stale (its primaries or bonds changed).
  void invalidate(Index b);
  /// Mirrors BodyStore::swap_remove after merge_bodies (call with the body count before it).
  void on_merge(const MergeResult& merge, Index bodies_before);

  /// The primaries and bodies were renumbered (DemSystem::reorder): the per-body caches and
  /// the per-primary breadth-first data move with them (local indices are relative to a
  /// floc's own order, which the renumbering keeps).
  void renumber(const dem::Renumbering& r);

  /// Residuals of Eq 15 and the bond forces of body b (count > 1) in the DEM's current state.
  /// The span is valid until the next call.
  std::span<const BondLoad> solve(dem::DemSystem& dem, const BondGraph& bonds, Index b);

  /// The same forces as solve(), reduced to the bond with the largest ratio of its normal part
  /// (tension only, or |normal| if tension_only is false) or shear part to the strength; no
  /// list is stored. This is the per-step fragmentation check (trees: one pass each way).
  WorstBond worst_bond(dem::DemSystem& dem, const BondGraph& bonds, Index b, Real strength_N,
                       bool tension_only);

  /// True if body b's bonds form a tree (valid after solve on b).
  [[nodiscard]] bool is_tree(Index b) const { return tree_[static_cast<std::size_t>(b)] != 0; }
  /// Primaries of the floc of the last solve(), in the order of last_residual_x/y (Eq 15).
  [[nodiscard]] std::span<const Index> last_order() const { return {order_.data(), n_}; }
  [[nodiscard]] std::span<const Real> last_residual_x() const { return {res_x_.data(), n_}; }
  [[nodiscard]] std::span<const Real> last_residual_y() const { return {res_y_.data(), n_}; }
  /// Number of cache rebuilds so far (for tests and the benchmark).
  [[nodiscard]] std::uint64_t rebuilds() const { return rebuilds_; }

 private:
  struct LoopFactor;
  void rebuild(dem::DemSystem& dem, const BondGraph& bonds, Index b);
  /// Fills order_ and res_x_/res_y_ with Eq 15 for body b (cache valid); returns the count.
  Index residuals(const dem::DemSystem& dem, Index b);

  std::vector<std::uint8_t> valid_, tree_;           // per body
  std::vector<std::unique_ptr<LoopFactor>> loop_;    // per body, only for flocs with loops
  std::vector<Index> local_, parent_local_;          // per primary
  std::vector<Real> inverse_bond_length_1_per_m_;    // per primary: 1/|bond to its parent| (trees)
  std::vector<Index> order_;                         // scratch: the floc's primaries
  std::vector<Real> res_x_, res_y_, sum_x_, sum_y_;  // scratch: residuals, sub-tree sums
  std::vector<BondLoad> loads_;                      // scratch: result
  std::size_t n_ = 0;                                // primaries of the last floc
  std::uint64_t rebuilds_ = 0;
};

}  // namespace afloc::flocs
