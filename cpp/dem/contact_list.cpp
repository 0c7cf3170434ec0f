#include "dem/contact_list.hpp"

#include <algorithm>

namespace afloc::dem {

namespace {
// The state of a pair new to the list: in contact or not (ContactList::rebuild).
void start_afresh(ContactCandidate& c, bool in_contact) {
  c.tangential_overlap_m = 0;
  c.touching = in_contact;
  c.encounter_contacts = in_contact ? 1u : 0u;
  c.last = ContactMemory{};
}
}  // namespace

void ContactList::separate_bodies(const PrimaryStore& p, const BodyStore& bodies, Index a,
                                  Index b) {
  if (valid_) {
    // Candidates are sorted by (i, j), i < j: a pair between the two bodies is found once, in
    // the run of candidates of its lower index.
    for (const Index k : {a, b}) {
      for (Index i = bodies.first[k]; i != kNone; i = p.next[i]) {
        auto c = std::lower_bound(candidates_.begin(), candidates_.end(), i,
                                  [](const ContactCandidate& x, Index v) { return x.i < v; });
        for (; c != candidates_.end() && c->i == i; ++c) {
          const Index bi = p.body[c->i], bj = p.body[c->j];
          if (bi != bj && (bi == a || bi == b) && (bj == a || bj == b)) start_afresh(*c, false);
        }
      }
    }
  }
  valid_ = false;
}

void ContactList::carry_touching(Index i, Index j) {
  carried_.emplace_back(std::min(i, j), std::max(i, j));
  valid_ = false;
}

void ContactList::renumber(std::span<const Index> new_primary) {
  auto to = [&](Index i) { return new_primary[static_cast<std::size_t>(i)]; };
  for (ContactCandidate& c : candidates_) {
    const Index i = to(c.i), j = to(c.j);
    c.i = std::min(i, j);
    c.j = std::max(i, j);
    // n points from j to i: a pair whose ends swap sees n reversed. The scalar history (the
    // tangential overlap along t = (-n_y, n_x) of the velocity of i relative to j, the force
    // parts along n and t) is unchanged, as both the relative velocity and t reverse.
    if (i > j) {
      c.last.nx = -c.last.nx;
      c.last.ny = -c.last.ny;
    }
  }
  std::sort(candidates_.begin(), candidates_.end(), [](const ContactCandidate& a, const ContactCandidate& b) {
    return a.i < b.i || (a.i == b.i && a.j < b.j);
  });
  for (auto* list : {&near_lower_, &near_upper_}) {
    for (Index& i : *list) i = to(i);
    std::sort(list->begin(), list->end());
  }
  for (auto& [i, j] : carried_) {
    const Index a = to(i), b = to(j);
    i = std::min(a, b);
    j = std::max(a, b);
  }
}

void ContactList::rebuild(PrimaryStore& p, const Domain& d) {
  found_.clear();
  search_.find_pairs(p, d, skin_m_, found_);
  std::sort(found_.begin(), found_.end());
  if (!carried_.empty()) std::sort(carried_.begin(), carried_.end());
  auto carried = carried_.begin();

  // Carry the history of pairs present in both lists (both sorted by (i, j)).
  previous_.swap(candidates_);
  candidates_.clear();
  candidates_.reserve(found_.size());
  auto old = previous_.begin();
  for (const auto& [i, j] : found_) {
    while (old != previous_.end() && (old->i < i || (old->i == i && old->j < j))) ++old;
    while (carried != carried_.end() && *carried < CandidatePair(i, j)) ++carried;
    const bool is_carried = carried != carried_.end() && *carried == CandidatePair(i, j);
    const bool was_listed = old != previous_.end() && old->i == i && old->j == j;
    if (was_listed && !is_carried) {
      candidates_.push_back(*old);
    } else {
      // A pair new to the list is not touching and has no open encounter (it was not listed,
      // so its surfaces were further apart than the skin, which is at least the encounter gap),
      // unless carry_touching declared it in contact (a split: an encounter already begun).
      candidates_.push_back({i, j, Real(0), false, 0u, ContactMemory{}});
      start_afresh(candidates_.back(), is_carried);
    }
  }
  carried_.clear();

  near_lower_.clear();
  near_upper_.clear();
  const Index n = p.size();
  for (Index i = 0; i < n; ++i) {
    const Real reach = p.radius_m[i] + skin_m_;
    const bool lower = p.y_m[i] < reach;
    const bool upper = p.y_m[i] > d.width_m - reach;
    if (lower) near_lower_.push_back(i);
    if (upper) near_upper_.push_back(i);
    if (!lower && !upper) {  // out of reach: no boundary contact to remember
      p.wall_tangential_overlap_m[i] = 0;
      p.wall_touching[i] = 0;
    }
    p.x_at_build_m[i] = p.x_m[i];
    p.y_at_build_m[i] = p.y_m[i];
  }
  valid_ = true;
  merged_since_rebuild_ = 0;
  ++rebuilds_;
}

}  // namespace afloc::dem
