#include "flocs/bond_graph.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"

namespace afloc::flocs {

void BondGraph::ensure_primaries(Index n) {
  if (n <= primaries()) return;
  degree_.resize(static_cast<std::size_t>(n), 0);
  partner_.resize(static_cast<std::size_t>(n) * kMaxBondsPerPrimary, kNone);
}

bool BondGraph::has_bond(Index i, Index j) const {
  const auto p = partners(i);
  return std::find(p.begin(), p.end(), j) != p.end();
}

bool BondGraph::add(Index i, Index j) {
  if (i == j || !has_room(i, j) || has_bond(i, j)) return false;
  partner_[static_cast<std::size_t>(i) * kMaxBondsPerPrimary + degree_[i]] = j;
  partner_[static_cast<std::size_t>(j) * kMaxBondsPerPrimary + degree_[j]] = i;
  ++degree_[i];
  ++degree_[j];
  ++bonds_;
  return true;
}

bool BondGraph::remove(Index i, Index j) {
  // Removes `who` from the slots of `from` by moving the last slot into its place.
  auto drop = [this](Index from, Index who) {
    Index* slots = partner_.data() + static_cast<std::size_t>(from) * kMaxBondsPerPrimary;
    const int n = degree_[from];
    for (int s = 0; s < n; ++s) {
      if (slots[s] == who) {
        slots[s] = slots[n - 1];
        slots[n - 1] = kNone;
        --degree_[from];
        return true;
      }
    }
    return false;
  };
  if (!drop(i, j)) return false;
  drop(j, i);
  --bonds_;
  return true;
}

std::vector<Bond> BondGraph::bond_list() const {
  std::vector<Bond> out;
  out.reserve(static_cast<std::size_t>(bonds_));
  for (Index i = 0; i < primaries(); ++i) {
    for (const Index j : partners(i)) {
      if (i < j) out.emplace_back(i, j);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

void BondGraph::restore(Index primaries, const std::vector<Bond>& bonds) {
  partner_.assign(static_cast<std::size_t>(primaries) * kMaxBondsPerPrimary, kNone);
  degree_.assign(static_cast<std::size_t>(primaries), 0);
  bonds_ = 0;
  for (const auto& [i, j] : bonds) {
    if (i < 0 || j < 0 || i >= primaries || j >= primaries || i == j) {
      throw InputError("bond (" + std::to_string(i) + ", " + std::to_string(j) +
                       ") is not a pair of two primaries out of " + std::to_string(primaries));
    }
    if (!has_room(i, j)) {
      throw InputError("bond (" + std::to_string(i) + ", " + std::to_string(j) +
                       "): a primary holds at most " + std::to_string(kMaxBondsPerPrimary) +
                       " bonds");
    }
    add(i, j);
  }
}

}  // namespace afloc::flocs
