#include "flocs/floc_state.hpp"

#include "io/binary_archive.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace afloc::flocs {

void FlocState::sync(const dem::DemSystem& dem) {
  const Index np = dem.primaries().size();
  bonds_.ensure_primaries(np);
  if (mark_.size() < static_cast<std::size_t>(np)) mark_.resize(static_cast<std::size_t>(np), 0);
  solver_.ensure_size(dem.bodies().size(), np);
}

void FlocState::renumber(const dem::Renumbering& r) {
  if (r.serial == renumbered_) return;  // the other floc module passed it on already
  renumbered_ = r.serial;
  bonds_.renumber(r);
  solver_.renumber(r);
  for (RecentSplit& s : recent_splits_) {
    s.i = r.primary(s.i);
    s.j = r.primary(s.j);
  }
}

bool FlocState::rejoins_recent_split(const dem::DemSystem& dem, Index a, Index b) {
  const Real now = dem.time_s();
  std::erase_if(recent_splits_, [&](const RecentSplit& s) { return now - s.time_s >= rejoin_delay_s_; });
  const dem::PrimaryStore& P = dem.primaries();
  for (const RecentSplit& s : recent_splits_) {
    const Index bi = P.body[s.i], bj = P.body[s.j];
    if ((bi == a && bj == b) || (bi == b && bj == a)) return true;
  }
  return false;
}

bool FlocState::bond_and_merge(dem::DemSystem& dem, Index i, Index j, BondRule rule,
                               Real distance_factor) {
  sync(dem);
  const dem::PrimaryStore& P = dem.primaries();
  const dem::BodyStore& B = dem.bodies();
  const Index bi = P.body[i], bj = P.body[j];
  if (bi == bj) throw InputError("bond_and_merge: the primaries belong to one body already");
  if (!bonds_.has_room(i, j)) {
    ++statistics_.merges_refused;
    return false;
  }
  bonds_.add(i, j);
  ++statistics_.bonds_formed;
  if (rule == BondRule::within_distance) {
    // Every other pair across the two bodies within factor (R_p + R_q): O(n_i n_j), the
    // bodies involved only.
    pending_.clear();
    for (Index p = B.first[bi]; p != kNone; p = P.next[p]) {
      for (Index q = B.first[bj]; q != kNone; q = P.next[q]) {
        if ((p == i && q == j)) continue;
        const Real dx = dem.domain().min_image_dx(P.x_m[p] - P.x_m[q]);
        const Real dy = P.y_m[p] - P.y_m[q];
        const Real reach = distance_factor * (P.radius_m[p] + P.radius_m[q]);
        if (dx * dx + dy * dy <= reach * reach) pending_.emplace_back(p, q);
      }
    }
    for (const auto& [p, q] : pending_) {
      if (bonds_.add(p, q)) {
        ++statistics_.bonds_formed;
      } else {
        ++statistics_.bonds_skipped;
      }
    }
  }
  const Index bodies_before = B.size();
  const MergeResult merge = merge_bodies(dem, bi, bj);
  solver_.on_merge(merge, bodies_before);
  ++statistics_.collision_successes;
  return true;
}

Index FlocState::break_bond(dem::DemSystem& dem, Index i, Index j) {
  sync(dem);
  dem::PrimaryStore& P = dem.primaries();
  const Index b = P.body[i];
  if (P.body[j] != b || !bonds_.remove(i, j)) {
    throw InputError("break_bond: no bond between these primaries in one body");
  }
  ++statistics_.breakages;
  solver_.invalidate(b);
  // Connected part of i without the bond (the floc's primaries only).
  queue_.clear();
  queue_.push_back(i);
  mark_[i] = 1;
  bool reached_j = false;
  for (std::size_t k = 0; k < queue_.size(); ++k) {
    for (const Index q : bonds_.partners(queue_[k])) {
      if (mark_[q]) continue;
      mark_[q] = 1;
      reached_j = reached_j || q == j;
      queue_.push_back(q);
    }
  }
  for (const Index q : queue_) mark_[q] = 0;
  if (reached_j) return kNone;  // the bond closed a loop: still one floc

  // Split off the smaller part (the cost of a split is that of the floc either way).
  const dem::BodyStore& B = dem.bodies();
  std::vector<Index>& part = queue_;
  if (2 * static_cast<Index>(part.size()) > B.count[b]) {
    for (const Index q : part) mark_[q] = 1;
    std::vector<Index> rest;
    rest.reserve(static_cast<std::size_t>(B.count[b]) - part.size());
    for (Index q = B.first[b]; q != kNone; q = P.next[q]) {
      if (!mark_[q]) rest.push_back(q);
    }
    for (const Index q : part) mark_[q] = 0;
    part.swap(rest);
  }
  const Index n = split_body(dem, b, part);
  if (rejoin_delay_s_ > 0) recent_splits_.push_back({i, j, dem.time_s()});
  sync(dem);
  solver_.invalidate(b);
  solver_.invalidate(n);
  ++statistics_.splits;
  // Primaries across the two parts that overlap (the broken bond's pair at least) go on
  // touching: without this the next step would judge them as a new collision.
  for (Index p = B.first[n]; p != kNone; p = P.next[p]) {
    for (Index q = B.first[b]; q != kNone; q = P.next[q]) {
      const Real dx = dem.domain().min_image_dx(P.x_m[p] - P.x_m[q]);
      const Real dy = P.y_m[p] - P.y_m[q];
      const Real reach = P.radius_m[p] + P.radius_m[q];
      if (dx * dx + dy * dy < reach * reach) dem.contacts().carry_touching(p, q);
    }
  }
  return n;
}

std::string FlocState::checkpoint_state() const {
  io::SectionWriter w;
  w.put_vector(bonds_.partner_slots());
  w.put_vector(bonds_.degrees());
  w.put(statistics_);
  // appended, and only when there is one: checkpoints without recent splits keep their layout
  if (!recent_splits_.empty()) {
    std::vector<Index> pairs;
    std::vector<Real> times;
    for (const RecentSplit& s : recent_splits_) {
      pairs.push_back(s.i);
      pairs.push_back(s.j);
      times.push_back(s.time_s);
    }
    w.put_vector(pairs);
    w.put_vector(times);
  }
  return std::string(w.bytes().begin(), w.bytes().end());
}

void FlocState::restore_state(const std::string& bytes) {
  io::SectionReader r("flocs", bytes);
  auto slots = r.get_vector<Index>();
  auto degrees = r.get_vector<std::uint8_t>();
  bonds_.restore_slots(std::move(slots), std::move(degrees));
  statistics_ = r.get<FlocStatistics>();
  recent_splits_.clear();
  if (!r.done()) {
    const auto pairs = r.get_vector<Index>();
    const auto times = r.get_vector<Real>();
    if (pairs.size() != 2 * times.size()) throw InputError("checkpoint: the floc state's recent splits are inconsistent");
    for (std::size_t k = 0; k < times.size(); ++k) recent_splits_.push_back({pairs[2 * k], pairs[2 * k + 1], times[k]});
  }
}

}  // namespace afloc::flocs
