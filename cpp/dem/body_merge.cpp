#include "dem/body_merge.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace afloc::dem {

BodyJoin join_bodies(DemSystem& dem, Index keep, Index gone) {
  BodyStore& B = dem.bodies();
  PrimaryStore& P = dem.primaries();
  if (keep == gone) throw InputError("join_bodies: a body cannot join itself");
  // The list stays valid: the pairs between the two bodies are now pairs inside one, which
  // every user of the list skips; enough of them and the next step rebuilds it.
  dem.contacts().note_merge(std::min(B.count[keep], B.count[gone]));
  // Concatenate the lists: gone's primaries join keep, in front of keep's own.
  Index tail = kNone;
  for (Index i = B.first[gone]; i != kNone; i = P.next[i]) {
    P.body[i] = keep;
    tail = i;
  }
  P.next[tail] = B.first[keep];
  B.first[keep] = B.first[gone];
  B.count[keep] += B.count[gone];

  BodyJoin result;
  result.body = keep;
  const Index moved = B.swap_remove(gone);
  if (moved != kNone) {
    for (Index i = B.first[gone]; i != kNone; i = P.next[i]) P.body[i] = gone;
    result.moved = {moved, gone};
    if (moved == keep) result.body = gone;
  }
  return result;
}

Index split_off_primaries(DemSystem& dem, Index b, std::span<const Index> part) {
  BodyStore& B = dem.bodies();
  PrimaryStore& P = dem.primaries();
  if (part.empty() || static_cast<Index>(part.size()) >= B.count[b]) {
    throw InputError("split_body: the part must be a non-empty proper subset of the body");
  }
  for (const Index i : part) {
    if (i < 0 || i >= P.size() || P.body[i] != b) {
      throw InputError("split_body: a primary of the part is not in the body");
    }
  }
  const Index n = B.append();  // may reallocate: no references into B held across this
  B.for_each_real_array([&](std::vector<Real>& v) { v[static_cast<std::size_t>(n)] = v[static_cast<std::size_t>(b)]; });
  // Relink: the part's primaries form n's list, the rest stay in b's (each list reversed).
  for (const Index i : part) P.body[i] = n;
  Index head_b = kNone, head_n = kNone, count_b = 0, count_n = 0;
  for (Index i = B.first[b], next = kNone; i != kNone; i = next) {
    next = P.next[i];
    if (P.body[i] == n) {
      P.next[i] = head_n;
      head_n = i;
      ++count_n;
    } else {
      P.next[i] = head_b;
      head_b = i;
      ++count_b;
    }
  }
  B.first[b] = head_b;
  B.count[b] = count_b;
  B.first[n] = head_n;
  B.count[n] = count_n;
  // The pairs between the two parts are not all listed (the search leaves out the pairs
  // inside a body): the list is rebuilt, and those it holds start without the history they
  // had before the merge that made them one body.
  dem.contacts().separate_bodies(P, B, b, n);
  return n;
}

void permute_bodies(DemSystem& dem, std::span<const Index> order) {
  BodyStore& b = dem.bodies();
  PrimaryStore& p = dem.primaries();
  const auto n = static_cast<std::size_t>(b.size());
  if (order.size() != n) throw InputError("permute_bodies: the order must list every body once");
  std::vector<Index> new_index(n, kNone);
  for (std::size_t k = 0; k < n; ++k) {
    const Index old = order[k];
    if (old < 0 || static_cast<std::size_t>(old) >= n || new_index[static_cast<std::size_t>(old)] != kNone) {
      throw InputError("permute_bodies: the order is not a permutation of the bodies");
    }
    new_index[static_cast<std::size_t>(old)] = static_cast<Index>(k);
  }
  auto permute = [&](auto& v) {
    auto copy = v;
    for (std::size_t k = 0; k < n; ++k) v[k] = copy[static_cast<std::size_t>(order[k])];
  };
  b.for_each_real_array(permute);
  permute(b.first);
  permute(b.count);
  permute(b.fine_step);
  b.resize(b.size());  // the same size: only the generation changes (selections go stale)
  for (Index i = 0; i < p.size(); ++i) p.body[i] = new_index[static_cast<std::size_t>(p.body[i])];
}

}  // namespace afloc::dem
