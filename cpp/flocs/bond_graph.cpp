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

void BondGraph::renumber(const dem::Renumbering& r) {
  r.permute_primaries(degree_);
  r.permute_primaries(partner_, kMaxBondsPerPrimary);
  for (Index& j : partner_) j = r.primary(j);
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

void BondGraph::restore_slots(std::vector<Index> partner_slots, std::vector<std::uint8_t> degrees) {
  const auto n = degrees.size();
  if (partner_slots.size() != n * kMaxBondsPerPrimary) {
    throw InputError("bond slots: " + std::to_string(partner_slots.size()) + " slots for " +
                     std::to_string(n) + " primaries (expected " +
                     std::to_string(n * kMaxBondsPerPrimary) + ")");
  }
  std::int64_t ends = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (degrees[i] > kMaxBondsPerPrimary) throw InputError("bond slots: a count over capacity");
    for (int s = 0; s < degrees[i]; ++s) {
      const Index j = partner_slots[i * kMaxBondsPerPrimary + s];
      if (j < 0 || static_cast<std::size_t>(j) >= n || static_cast<std::size_t>(j) == i) {
        throw InputError("bond slots: a partner index out of range");
      }
      const Index* js = partner_slots.data() + static_cast<std::size_t>(j) * kMaxBondsPerPrimary;
      if (std::find(js, js + degrees[j], static_cast<Index>(i)) == js + degrees[j]) {
        throw InputError("bond slots: a bond recorded at one end only");
      }
    }
    ends += degrees[i];
  }
  partner_ = std::move(partner_slots);
  degree_ = std::move(degrees);
  bonds_ = ends / 2;
}

}  // namespace afloc::flocs
