// The NBS cell search finds exactly the pairs that the all-pairs search finds, on random
// configurations that include centres exactly on cell edges and on both sides of the
// periodic seam, for periods of one, two and many cells.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.hpp"
#include "dem/nbs_search.hpp"
#include "dem/placement.hpp"
#include "dem_test_scene.hpp"

namespace afloc::dem {
namespace {

PrimaryStore random_cloud(const Domain& d, Index n, Real r, Real skin, std::uint64_t seed) {
  PrimaryStore p;
  p.resize(n);
  SeededUniform u(seed);
  const Real cell = 2 * r + skin;
  const auto cols = static_cast<Index>(d.length_m / cell);
  const Real cw = d.length_m / cols;
  for (Index i = 0; i < n; ++i) {
    p.radius_m[i] = r;
    p.body[i] = i;
    const Real pick = u.next();
    if (pick < 0.15) {
      p.x_m[i] = cw * static_cast<Real>(static_cast<Index>(u.next() * cols));  // on a column edge
    } else if (pick < 0.25) {
      p.x_m[i] = d.wrap_x(d.length_m - 0.5 * cell * u.next());  // just before the seam
    } else if (pick < 0.35) {
      p.x_m[i] = 0.5 * cell * u.next();  // just after the seam
    } else {
      p.x_m[i] = u.next() * d.length_m;
    }
    p.y_m[i] = pick < 0.45 ? cell * static_cast<Real>(static_cast<Index>(u.next() * 5)) : u.next() * d.width_m;
  }
  return p;
}

void expect_same_pairs(const PrimaryStore& p, const Domain& d, Real skin) {
  std::vector<CandidatePair> nbs, all;
  NbsSearch search;
  search.find_pairs(p, d, skin, nbs);
  find_pairs_all_pairs(p, d, skin, all);
  std::sort(nbs.begin(), nbs.end());
  std::sort(all.begin(), all.end());
  EXPECT_EQ(std::adjacent_find(nbs.begin(), nbs.end()), nbs.end()) << "a pair was found twice";
  ASSERT_EQ(nbs.size(), all.size());
  EXPECT_EQ(nbs, all);
}

TEST(NbsSearch, MatchesAllPairsOnRandomClouds) {
  const Real r = 0.5e-6, skin = 0.3e-6;
  for (const Real length : {2.7e-6, 4.0e-6, 5.5e-6, 30e-6}) {  // 1, 2, 3 and many columns
    Domain d;
    d.length_m = length;
    d.width_m = 12e-6;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      // dense enough that most cells hold several centres (overlaps allowed here)
      const auto n = static_cast<Index>(40 * length / 1e-6);
      const PrimaryStore p = random_cloud(d, n, r, skin, seed);
      SCOPED_TRACE(::testing::Message() << "length " << length << " seed " << seed);
      expect_same_pairs(p, d, skin);
    }
  }
}

TEST(NbsSearch, SkipsPairsInsideOneBody) {
  Domain d;
  d.length_m = 20e-6;
  PrimaryStore p;
  p.resize(3);
  for (Index i = 0; i < 3; ++i) {
    p.radius_m[i] = 0.5e-6;
    p.x_m[i] = 5e-6 + i * 1e-6;
    p.y_m[i] = 5e-6;
  }
  p.body = {0, 0, 1};
  std::vector<CandidatePair> pairs;
  NbsSearch().find_pairs(p, d, 0.1e-6, pairs);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], CandidatePair(1, 2));
}

TEST(NbsSearch, RefusesAPeriodShorterThanTwoCells) {
  Domain d;
  d.length_m = 1.5e-6;
  PrimaryStore p;
  p.resize(2);
  p.radius_m = {0.5e-6, 0.5e-6};
  p.body = {0, 1};
  std::vector<CandidatePair> pairs;
  EXPECT_THROW(NbsSearch().find_pairs(p, d, 0.2e-6, pairs), InputError);
}

}  // namespace
}  // namespace afloc::dem
