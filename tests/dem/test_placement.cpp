// Random initial placement: no overlaps, inside the boundaries, reproducible from a seed,
// and a clear refusal near jamming.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "dem/placement.hpp"

namespace afloc::dem {
namespace {

TEST(Placement, PaperSceneHasNoOverlapAndIsReproducible) {
  Domain d;  // the paper's domain, 5000 primaries
  PlacementRequest r;
  r.count = 5000;
  r.radius_m = 0.5e-6;
  r.seed = 42;
  const auto a = place_primaries_at_random(d, r);
  const auto b = place_primaries_at_random(d, r);
  ASSERT_EQ(a.size(), 5000u);
  EXPECT_EQ(a, b);
  r.seed = 43;
  EXPECT_NE(place_primaries_at_random(d, r), a);
  // no overlap (all pairs, with the periodic image) and inside [R, W - R]
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_GE(a[i].y(), r.radius_m);
    EXPECT_LE(a[i].y(), d.width_m - r.radius_m);
    for (std::size_t j = i + 1; j < a.size(); ++j) {
      const Real dx = d.min_image_dx(a[i].x() - a[j].x()), dy = a[i].y() - a[j].y();
      ASSERT_GE(dx * dx + dy * dy, 4 * r.radius_m * r.radius_m) << i << " " << j;
    }
  }
}

TEST(Placement, RefusesAnAreaFractionNearJamming) {
  Domain d;
  d.length_m = 20e-6;
  d.width_m = 20e-6;
  PlacementRequest r;
  r.radius_m = 0.5e-6;
  r.count = 300;  // area fraction 0.59
  EXPECT_THROW(place_primaries_at_random(d, r), InputError);
}

}  // namespace
}  // namespace afloc::dem
