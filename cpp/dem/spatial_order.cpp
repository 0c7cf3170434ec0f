#include "dem/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace afloc::dem {
namespace {

// The bits of x spread to the even positions of a 64-bit word.
std::uint64_t spread_bits(std::uint32_t x) {
  std::uint64_t v = x;
  v = (v | (v << 16)) & 0x0000FFFF0000FFFFull;
  v = (v | (v << 8)) & 0x00FF00FF00FF00FFull;
  v = (v | (v << 4)) & 0x0F0F0F0F0F0F0F0Full;
  v = (v | (v << 2)) & 0x3333333333333333ull;
  v = (v | (v << 1)) & 0x5555555555555555ull;
  return v;
}

// The cell coordinate of a position along an axis, clamped into [0, 2^32) (a primary a
// little outside the domain, inside a wall's reach, takes the edge cell).
std::uint32_t cell_of(Real offset_m, Real cell_m) {
  const Real c = std::floor(offset_m / cell_m);
  if (!(c > 0)) return 0;
  if (c >= Real(4294967295.0)) return 4294967295u;
  return static_cast<std::uint32_t>(c);
}

}  // namespace

std::uint64_t morton_index(std::uint32_t column, std::uint32_t row) {
  return spread_bits(column) | (spread_bits(row) << 1);
}

SpatialOrder spatial_order(const PrimaryStore& p, const BodyStore& b, Real cell_m) {
  const Index nb = b.size();
  std::vector<std::uint64_t> key(static_cast<std::size_t>(nb));
  for (Index k = 0; k < nb; ++k) {
    const Index i = b.first[k];
    key[static_cast<std::size_t>(k)] = morton_index(cell_of(p.x_m[i], cell_m), cell_of(p.y_m[i], cell_m));
  }
  SpatialOrder o;
  o.body_order.resize(static_cast<std::size_t>(nb));
  std::iota(o.body_order.begin(), o.body_order.end(), Index(0));
  std::stable_sort(o.body_order.begin(), o.body_order.end(), [&](Index a, Index c) {
    return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(c)];
  });
  o.primary_order.reserve(static_cast<std::size_t>(p.size()));
  for (const Index k : o.body_order) {
    for (Index i = b.first[k]; i != kNone; i = p.next[i]) o.primary_order.push_back(i);
  }
  return o;
}

}  // namespace afloc::dem
