#pragma once
// What one pass of the time step runs over: every body, primary and contact candidate (the
// uniform step), or those of the bodies that take fine steps in a macro step of the
// multi-rate integrator (docs/multirate.md). The passes of DemSystem are templates on the
// index range, so that the uniform step keeps its plain counted loops.
#include <cstdint>
#include <span>
#include <vector>

#include "dem/particle_store.hpp"

namespace afloc::dem {

/// 0, 1, ..., n - 1.
struct IndexRange {
  Index n;
  [[nodiscard]] Index size() const { return n; }
  Index operator[](Index k) const { return k; }
};

/// The listed indices.
struct IndexList {
  std::span<const Index> list;
  [[nodiscard]] Index size() const { return static_cast<Index>(list.size()); }
  Index operator[](Index k) const { return list[static_cast<std::size_t>(k)]; }
};

/// The bodies whose fine_step flag equals `flag`, their primaries, the contact candidates
/// between two such bodies and their primaries near a boundary. DemSystem keeps the lists
/// current: they are rebuilt when bodies are appended or removed (merge, split) and when the
/// contact list is rebuilt.
struct StepSelection {
  StepSelection() = default;
  StepSelection(std::uint8_t flag_value, bool contacts, bool or_deeper = false,
                StepSelection* inside = nullptr)
      : flag(flag_value), with_contacts(contacts), at_least(or_deeper), within(inside) {}
  std::uint8_t flag = 1;
  bool with_contacts = true;  ///< false: no pairs and no boundary neighbours (free bodies)
  bool at_least = false;      ///< select fine_step >= flag (a sub-step level's scope)
  /// Filter this selection's lists instead of every body and candidate (the scope of the level
  /// above: a sub-step's bodies are a few of all); refreshed first.
  StepSelection* within = nullptr;
  std::vector<Index> bodies, primaries, pairs, near_lower, near_upper;
  std::uint64_t body_generation = ~std::uint64_t(0);
  std::uint64_t contact_rebuilds = ~std::uint64_t(0);
  [[nodiscard]] bool selects(std::uint8_t f) const { return at_least ? f >= flag : f == flag; }
  /// Forgets the lists (the flags have changed).
  void invalidate() {
    body_generation = ~std::uint64_t(0);
    contact_rebuilds = ~std::uint64_t(0);
  }
};

}  // namespace afloc::dem
