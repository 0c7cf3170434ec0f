#pragma once
// The bonds of the flocs (section 2.1b-c): which primaries coalescence glued together.
//
// Stored per primary in fixed-capacity contiguous arrays (no per-floc heap objects): equal
// discs in a plane touch at most 6 neighbours, so a primary holds at most
// kMaxBondsPerPrimary bonds. A bond joins two primaries of the same rigid body; the bonds of a
// floc form a connected graph over its primaries (a tree under the "touching_pair" rule).
// The bond list is what checkpoint/restart must carry (physics notes item 11).
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "dem/particle_store.hpp"
#include "dem/renumbering.hpp"

namespace afloc::flocs {

using dem::Index;
using dem::kNone;

/// Bonds a primary can hold: the kissing number of equal discs in a plane.
inline constexpr int kMaxBondsPerPrimary = 6;

/// One bond, i < j (primary indices).
using Bond = std::pair<Index, Index>;

class BondGraph {
 public:
  /// Grows the per-primary arrays to n primaries (new primaries have no bonds).
  void ensure_primaries(Index n);
  [[nodiscard]] Index primaries() const { return static_cast<Index>(degree_.size()); }

  /// Number of bonds of primary i.
  [[nodiscard]] int degree(Index i) const { return degree_[static_cast<std::size_t>(i)]; }
  /// The primaries bonded to i.
  [[nodiscard]] std::span<const Index> partners(Index i) const {
    return {partner_.data() + static_cast<std::size_t>(i) * kMaxBondsPerPrimary,
            static_cast<std::size_t>(degree(i))};
  }
  [[nodiscard]] bool has_bond(Index i, Index j) const;
  /// True if both primaries have room for one more bond.
  [[nodiscard]] bool has_room(Index i, Index j) const {
    return degree(i) < kMaxBondsPerPrimary && degree(j) < kMaxBondsPerPrimary;
  }
  /// Adds bond (i, j); false (and no change) if it exists already or a primary is full.
  bool add(Index i, Index j);
  /// Removes bond (i, j); false if there was none.
  bool remove(Index i, Index j);
  /// Total number of bonds.
  [[nodiscard]] std::int64_t bond_count() const { return bonds_; }

  /// Every bond once, (i < j), sorted: for checkpoints and tests.
  [[nodiscard]] std::vector<Bond> bond_list() const;
  /// Replaces all bonds (restart); throws InputError for a self bond, an index out of range or
  /// a primary over capacity. The slot order may differ from the original's, which changes
  /// the floc's breadth-first order and so summation orders: use the raw slots below for a
  /// bit-identical restart.
  void restore(Index primaries, const std::vector<Bond>& bonds);

  /// The primaries were renumbered (DemSystem::reorder): each primary's slots move with it
  /// and every partner is mapped, the slot order kept (so a floc's breadth-first order, and
  /// with it every summation order of the bond solver, is the same as without the re-sort).
  void renumber(const dem::Renumbering& r);

  /// Raw storage for checkpoints: kMaxBondsPerPrimary partner slots per primary (kNone when
  /// unused) and the used-slot count per primary.
  [[nodiscard]] const std::vector<Index>& partner_slots() const { return partner_; }
  [[nodiscard]] const std::vector<std::uint8_t>& degrees() const { return degree_; }
  /// Restores the raw storage exactly (bit-identical restart); throws InputError if the sizes
  /// or the slots are inconsistent (asymmetric bonds, a count over capacity).
  void restore_slots(std::vector<Index> partner_slots, std::vector<std::uint8_t> degrees);

 private:
  std::vector<Index> partner_;        // kMaxBondsPerPrimary slots per primary
  std::vector<std::uint8_t> degree_;  // used slots per primary
  std::int64_t bonds_ = 0;
};

}  // namespace afloc::flocs
