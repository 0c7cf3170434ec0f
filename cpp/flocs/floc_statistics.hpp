#pragma once
// Running counts of coalescence and fragmentation through a run (time series columns
// collision_attempts, collision_successes, collision_efficiency, bonds, breakages).
#include <cstdint>
#include <limits>

#include "core/real.hpp"

namespace afloc::flocs {

struct FlocStatistics {
  /// Contacts begun between primaries of different bodies that the coalescence model judged.
  std::uint64_t collision_attempts = 0;
  /// Judged contacts above the energy barrier that merged two bodies.
  std::uint64_t collision_successes = 0;
  /// Above the barrier, but a primary of the touching pair had no room for another bond
  /// (kMaxBondsPerPrimary): the pair bounced instead (expected to stay 0; reported to check).
  std::uint64_t merges_refused = 0;
  /// Bonds recorded at merges, and extra bonds the "within_distance" rule skipped for capacity.
  std::uint64_t bonds_formed = 0;
  std::uint64_t bonds_skipped = 0;
  /// Bonds broken; by the mode that decided (straining = tension, shearing = tangential part).
  std::uint64_t breakages = 0;
  std::uint64_t breakages_straining = 0;
  std::uint64_t breakages_shearing = 0;
  /// Breakages that split a floc (the others broke a bond inside a loop).
  std::uint64_t splits = 0;

  /// DEM-measured collision efficiency beta = successes / attempts; NaN before any attempt.
  [[nodiscard]] Real collision_efficiency() const {
    if (collision_attempts == 0) return std::numeric_limits<Real>::quiet_NaN();
    return static_cast<Real>(collision_successes) / static_cast<Real>(collision_attempts);
  }
};

}  // namespace afloc::flocs
