#pragma once
// The state shared by the coalescence and fragmentation modules: the bond graph, the per-floc
// bond-force caches and the running statistics, with the two operations that change flocs
// (bond and merge; break and split). One object, held by std::shared_ptr by both modules.
#include <vector>

#include "dem/dem_system.hpp"
#include "flocs/bond_forces.hpp"
#include "flocs/bond_graph.hpp"
#include <string>

#include "flocs/floc_event_log.hpp"
#include "flocs/floc_statistics.hpp"
#include "flocs/rigid_floc.hpp"

namespace afloc::flocs {

/// Which primary pairs a merge bonds (docs/flocs.md "Bonded pairs").
enum class BondRule {
  touching_pair,    ///< the pair whose contact triggered the merge (flocs stay trees)
  within_distance,  ///< also every pair of the two bodies with centre distance <= factor (R_i + R_j)
};

class FlocState {
 public:
  BondGraph& bonds() { return bonds_; }
  [[nodiscard]] const BondGraph& bonds() const { return bonds_; }
  BondForceSolver& solver() { return solver_; }
  FlocStatistics& statistics() { return statistics_; }
  [[nodiscard]] const FlocStatistics& statistics() const { return statistics_; }

  /// Bonds primaries i and j (of different bodies) and the pairs the rule adds, then merges
  /// their bodies (merge_bodies). Returns false, changing nothing, if i or j has no room for a
  /// bond. Counts a success; the caller counts the attempt.
  bool bond_and_merge(dem::DemSystem& dem, Index i, Index j, BondRule rule = BondRule::touching_pair,
                      Real distance_factor = 1);

  /// Breaks bond (i, j) of one body; if the body falls apart, splits it (split_body) and
  /// returns the new body, else kNone (the bond was on a loop). Primaries of the two parts
  /// that overlap stay in contact (ContactList::carry_touching), so the split is not a new
  /// collision. Counts the breakage.
  Index break_bond(dem::DemSystem& dem, Index i, Index j);

  /// Bonds (raw slots, for a bit-identical restart) and statistics, as bytes (checkpoints).
  [[nodiscard]] std::string checkpoint_state() const;
  /// Restores what checkpoint_state wrote; the per-floc caches rebuild themselves.
  void restore_state(const std::string& bytes);

  /// The primaries and bodies were renumbered (DemSystem::reorder): the bonds and the
  /// solver's caches move with them. Both floc modules pass it on; it is applied once.
  void renumber(const dem::Renumbering& r);

  /// Grows the per-primary and per-body arrays to the DEM's current sizes.
  void sync(const dem::DemSystem& dem);

  /// How long the two fragments of a split may not coalesce with each other, s (the
  /// coalescence module sets it; 0: no split is remembered).
  void set_rejoin_delay(Real seconds) { rejoin_delay_s_ = seconds; }
  /// True if bodies a and b hold the two fragments of a split less than the rejoin delay ago
  /// (either of them may have merged with other flocs since). Forgets older splits.
  bool rejoins_recent_split(const dem::DemSystem& dem, Index a, Index b);

  /// Who is told of each collision and break (the event log); null = nobody. Not owned.
  void set_event_observer(FlocEventObserver* o) { observer_ = o; }
  [[nodiscard]] FlocEventObserver* event_observer() const { return observer_; }

 private:
  BondGraph bonds_;
  BondForceSolver solver_;
  FlocStatistics statistics_;
  FlocEventObserver* observer_ = nullptr;
  std::vector<Index> queue_;            // scratch: breadth-first search
  std::vector<std::uint8_t> mark_;      // scratch, per primary
  std::vector<Bond> pending_;           // scratch: bonds of a merge
  std::uint64_t renumbered_ = 0;        // serial of the last renumbering applied
  // splits younger than the rejoin delay: the broken bond's primaries and the time (checkpointed)
  struct RecentSplit {
    Index i, j;
    Real time_s;
  };
  Real rejoin_delay_s_ = 0;
  std::vector<RecentSplit> recent_splits_;
};

}  // namespace afloc::flocs
