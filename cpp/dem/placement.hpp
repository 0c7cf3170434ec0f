#pragma once
// Initial state of the discrete phase (Figure 2, first box): primaries placed at random in the
// domain with no contact, reproducibly from a seed, and given the local fluid velocity.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/real.hpp"
#include "dem/domain.hpp"

namespace afloc::dem {

/// Reproducible uniform random numbers: std::mt19937_64's sequence is fixed by the C++
/// standard, and the mapping to [0, 1) is ours (53 random bits), so a seed gives the same
/// placement with any conforming standard library.
class SeededUniform {
 public:
  explicit SeededUniform(std::uint64_t seed);
  Real next();  ///< uniform in [0, 1)
  [[nodiscard]] std::uint64_t draws() const { return draws_; }
  /// Full generator state as text (for checkpoints).
  [[nodiscard]] std::string state() const;
  void set_state(const std::string& s);

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
  std::uint64_t draws_ = 0;
};

struct PlacementRequest {
  std::int64_t count = 0;          ///< number of primaries
  Real radius_m = 0.5e-6;          ///< primary radius
  Real min_gap_m = 0;              ///< smallest surface-to-surface gap between primaries
  Real wall_gap_m = 0;             ///< smallest gap to the lower and upper boundaries
  std::uint64_t seed = 1;
  std::int64_t max_attempts_per_primary = 100000;
};

/// Centres of `count` non-overlapping discs in the domain by random sequential addition with
/// a cell grid (O(N) expected). Throws InputError when the area fraction is too high for
/// random sequential addition (near its jamming limit of about 0.547) or the attempts run out.
std::vector<Vec2> place_primaries_at_random(const Domain& domain, const PlacementRequest& request);

}  // namespace afloc::dem
