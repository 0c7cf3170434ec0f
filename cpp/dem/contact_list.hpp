#pragma once
// Contact candidates found ahead of time: a Verlet list of primary pairs whose centres are
// within reach plus a skin, rebuilt by the NBS search only when some primary has moved more
// than half the skin or when a floc splits. A merge keeps the list: the pairs between the two
// bodies become pairs inside one, which every user of the list skips (p.body[i] == p.body[j]),
// and the next rebuild drops. A split cannot keep it, as the pairs it exposes were not listed
// inside the body (docs/performance.md, "Contact list across merges"). Each candidate carries
// the history of its contact (touching flag and tangential overlap of Table 1) and of its
// encounter (docs/model.md "Contacts and encounters"), which survive rebuilds. Primaries near
// the boundaries are listed too, so that the per-step wall check touches only them.
#include <cstdint>
#include <span>
#include <vector>

#include "dem/contact_law.hpp"
#include "dem/domain.hpp"
#include "dem/nbs_search.hpp"
#include "dem/particle_store.hpp"

namespace afloc::dem {

struct ContactCandidate {
  Index i, j;                   // primaries, i < j
  Real tangential_overlap_m;    // xi_t, carried across steps while touching
  bool touching;                // overlap > 0 at the last force evaluation
  /// Contacts begun in the pair's current encounter: 0 while the pair has no open encounter
  /// (never touched while listed, or separated beyond the encounter gap since its last
  /// contact); the contact that makes it 1 is the first contact of a new encounter. (Beside
  /// the flag, in its padding: the candidate stays 88 bytes.)
  std::uint32_t encounter_contacts = 0;
  ContactMemory last{};         // force parts of the last evaluation while touching
};

class ContactList {
 public:
  explicit ContactList(Real skin_m = 0) : skin_m_(skin_m) {}

  [[nodiscard]] Real skin_m() const { return skin_m_; }
  void set_skin(Real skin_m) { skin_m_ = skin_m; }

  /// Marks the list stale: the next step rebuilds it.
  void invalidate() { valid_ = false; }
  /// A merge moved `primaries` primaries (those of the smaller body) into another body: the
  /// listed pairs between the two, at most a few per moved primary, are now pairs inside one.
  void note_merge(Index primaries) {
    merged_since_rebuild_ += static_cast<std::uint64_t>(primaries);
  }
  /// True once merges have moved more than a sixteenth of the `primaries` since the last
  /// rebuild: the pairs inside bodies that the list then carries cost more to skip than a
  /// rebuild costs to drop (a rebuild per N/16 merged primaries: constant per primary).
  [[nodiscard]] bool crowded(Index primaries) const {
    return 16 * merged_since_rebuild_ > static_cast<std::uint64_t>(primaries);
  }
  /// Primaries moved by merges since the last rebuild (checkpoints).
  [[nodiscard]] std::uint64_t merged_since_rebuild() const { return merged_since_rebuild_; }
  void set_merged_since_rebuild(std::uint64_t n) { merged_since_rebuild_ = n; }
  /// Primaries of bodies a and b were one body until now (a split): the list is marked stale,
  /// and the pairs between them that it still holds (pairs that a merge since the last rebuild
  /// made inside one body) start afresh, as a pair new to the list does (not touching, no open
  /// encounter, no tangential history), instead of taking back the history they had before
  /// that merge.
  void separate_bodies(const PrimaryStore& p, const BodyStore& bodies, Index a, Index b);
  /// Declares that primaries i and j (any order) are already in contact when they next become
  /// a candidate pair: the next rebuild creates that pair with touching = true, so the contact
  /// goes on rather than beginning (used when a floc splits at a bond whose primaries overlap:
  /// the split is not a new collision for the coalescence model to judge, and the pair is in
  /// an encounter that has had its first contact). Also invalidates.
  void carry_touching(Index i, Index j);
  [[nodiscard]] bool valid() const { return valid_; }

  /// Rebuilds candidates and boundary lists, keeping the history of pairs still listed.
  void rebuild(PrimaryStore& p, const Domain& d);
  /// Primary old is now new_primary[old] (DemSystem::reorder): maps every stored index and
  /// sorts the lists again as a rebuild leaves them (candidates by (i, j), i < j, which the
  /// next rebuild's merge needs), keeping each pair's history (a pair whose ends swap has its
  /// stored normal reversed). Validity is unchanged.
  void renumber(std::span<const Index> new_primary);

  std::vector<ContactCandidate>& candidates() { return candidates_; }
  [[nodiscard]] const std::vector<ContactCandidate>& candidates() const { return candidates_; }
  /// Primaries within reach of the lower (y = 0) and upper (y = W) boundary.
  [[nodiscard]] const std::vector<Index>& near_lower() const { return near_lower_; }
  [[nodiscard]] const std::vector<Index>& near_upper() const { return near_upper_; }
  [[nodiscard]] std::uint64_t rebuilds() const { return rebuilds_; }
  /// Pairs waiting for carry_touching at the next rebuild (checkpoints).
  [[nodiscard]] const std::vector<CandidatePair>& carried() const { return carried_; }
  /// Restores a list saved from candidates(), near_lower(), near_upper(), rebuilds(), carried()
  /// and valid() (restart).
  void restore(std::vector<ContactCandidate> candidates, std::vector<Index> near_lower,
               std::vector<Index> near_upper, std::uint64_t rebuilds,
               std::vector<CandidatePair> carried, bool valid) {
    candidates_ = std::move(candidates);
    near_lower_ = std::move(near_lower);
    near_upper_ = std::move(near_upper);
    rebuilds_ = rebuilds;
    carried_ = std::move(carried);
    valid_ = valid;
  }

 private:
  Real skin_m_;
  bool valid_ = false;
  std::uint64_t rebuilds_ = 0;
  std::uint64_t merged_since_rebuild_ = 0;
  NbsSearch search_;
  std::vector<CandidatePair> found_;
  std::vector<ContactCandidate> candidates_, previous_;
  std::vector<CandidatePair> carried_;  // pairs for carry_touching, applied at the next rebuild
  std::vector<Index> near_lower_, near_upper_;
};

}  // namespace afloc::dem
