#pragma once
// A renumbering of the primaries and bodies (DemSystem::reorder): the one description of a
// re-sort that every holder of primary or body indices is given, so that all of them move
// together (docs/architecture.md "Spatial order of the stores").
//
// Convention: what was at old index order[k] is at new index k (a gather); new_index is the
// inverse, new_index[old] = k (to map a stored index). Both for primaries and for bodies.
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <utility>
#include <span>
#include <stdexcept>
#include <vector>

#include "dem/particle_store.hpp"

namespace afloc::dem {

struct Renumbering {
  /// Counts the renumberings of one DemSystem (1, 2, ...): state shared by two modules (the
  /// floc state of coalescence and fragmentation) applies each renumbering once.
  std::uint64_t serial = 0;
  std::span<const Index> primary_order, new_primary;
  std::span<const Index> body_order, new_body;

  /// Gathers a per-primary array (stride entries per primary) into the new order; an empty
  /// array (a field a case does not use) stays empty. Entries past the primaries are kept.
  template <class T>
  void permute_primaries(std::vector<T>& v, std::size_t stride = 1) const {
    gather(v, primary_order, stride);
  }
  /// The same for a per-body array.
  template <class T>
  void permute_bodies(std::vector<T>& v, std::size_t stride = 1) const {
    gather(v, body_order, stride);
  }
  /// A stored primary (body) index in the new numbering; kNone stays kNone.
  [[nodiscard]] Index primary(Index old) const {
    return old == kNone ? kNone : new_primary[static_cast<std::size_t>(old)];
  }
  [[nodiscard]] Index body(Index old) const {
    return old == kNone ? kNone : new_body[static_cast<std::size_t>(old)];
  }

 private:
  template <class T>
  static void gather(std::vector<T>& v, std::span<const Index> order, std::size_t stride) {
    if (v.empty()) return;
    const std::size_t n = order.size();
    if (v.size() < n * stride) {
      throw std::logic_error("Renumbering: an index-sized array is shorter than the store");
    }
    // moved, not copied: an entry may own memory (the floc solver's factorisations)
    std::vector<T> old(std::make_move_iterator(v.begin()),
                       std::make_move_iterator(v.begin() + static_cast<std::ptrdiff_t>(n * stride)));
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t from = static_cast<std::size_t>(order[k]) * stride;
      for (std::size_t s = 0; s < stride; ++s) v[k * stride + s] = std::move(old[from + s]);
    }
  }
};

}  // namespace afloc::dem
