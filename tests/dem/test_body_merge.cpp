// The DEM's body primitives keep its stores' invariants exactly: after join_bodies and
// split_off_primaries every primary names the body whose list holds it, each list has its
// body's count, the bodies stay numbered without gaps, and a split copies every per-body
// array (through the store's field visitor: a field added to the store is carried too).
#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <vector>

#include "core/error.hpp"
#include "dem/body_merge.hpp"
#include "dem/dem_system.hpp"

namespace afloc::dem {
namespace {

std::unique_ptr<DemSystem> scene_of(int n) {
  DemParameters q;
  q.domain.length_m = 1e-4;
  q.domain.width_m = 5e-5;
  auto dem = std::make_unique<DemSystem>(q);
  for (int k = 0; k < n; ++k) dem->add_primary(5e-6 + 4e-6 * k, 2e-5, 1e-6, 1200, 0, 0);
  return dem;
}

// Every primary is in exactly one list, the one of the body it names; counts match.
void expect_consistent(const DemSystem& dem) {
  const BodyStore& B = dem.bodies();
  const PrimaryStore& P = dem.primaries();
  std::set<Index> seen;
  for (Index b = 0; b < B.size(); ++b) {
    Index n = 0;
    for (Index i = B.first[b]; i != kNone; i = P.next[i], ++n) {
      EXPECT_EQ(P.body[i], b) << "primary " << i;
      EXPECT_TRUE(seen.insert(i).second) << "primary " << i << " in two lists";
    }
    EXPECT_EQ(n, B.count[b]) << "body " << b;
  }
  EXPECT_EQ(static_cast<Index>(seen.size()), P.size());
}

// A renumbering of the bodies changes no trajectory: two equal scenes, one with its bodies
// permuted, stepped alike, give the same primary positions and velocities bit for bit.
TEST(BodyPrimitives, PermutedBodiesStepAlike) {
  auto a = scene_of(6), b = scene_of(6);
  for (auto* d : {a.get(), b.get()}) {
    BodyStore& B = d->bodies();
    for (Index k = 0; k < B.size(); ++k) {
      B.vx_m_per_s[k] = 0.01 * (k % 3) - 0.01;
      B.vy_m_per_s[k] = 1e-3 * k;
    }
    join_bodies(*d, 4, 5);  // one body of two primaries
  }
  const std::vector<Index> order = {3, 0, 4, 1, 2};
  permute_bodies(*b, order);
  expect_consistent(*b);
  EXPECT_EQ(b->bodies().x_m[0], a->bodies().x_m[3]);
  EXPECT_EQ(b->bodies().count[2], a->bodies().count[4]);
  a->initialise();
  b->initialise();
  a->advance_to(2e-8);
  b->advance_to(2e-8);
  for (Index i = 0; i < a->primaries().size(); ++i) {
    EXPECT_EQ(a->primaries().x_m[i], b->primaries().x_m[i]) << "primary " << i;
    EXPECT_EQ(a->primary_velocity(i).y(), b->primary_velocity(i).y()) << "primary " << i;
  }
  EXPECT_THROW(permute_bodies(*b, std::vector<Index>{0, 0, 1, 2, 3}), InputError);
  EXPECT_THROW(permute_bodies(*b, std::vector<Index>{0, 1}), InputError);
}

TEST(BodyPrimitives, JoinMovesThePrimariesAndRefillsTheSlot) {
  auto owner = scene_of(4);
  DemSystem& dem = *owner;
  const BodyJoin j = join_bodies(dem, 0, 1);
  EXPECT_EQ(j.body, 0);
  EXPECT_EQ(j.moved.from, 3);  // the last body refills slot 1
  EXPECT_EQ(j.moved.to, 1);
  EXPECT_EQ(dem.bodies().size(), 3);
  EXPECT_EQ(dem.bodies().count[0], 2);
  EXPECT_EQ(dem.primaries().body[3], 1);
  expect_consistent(dem);
}

TEST(BodyPrimitives, JoinIntoTheLastBodyReportsWhereItMoved) {
  auto owner = scene_of(3);
  DemSystem& dem = *owner;
  const BodyJoin j = join_bodies(dem, 2, 0);  // keep is the last body: it refills slot 0
  EXPECT_EQ(j.body, 0);
  EXPECT_EQ(j.moved.from, 2);
  EXPECT_EQ(j.moved.to, 0);
  EXPECT_EQ(dem.bodies().count[0], 2);
  EXPECT_EQ(dem.primaries().body[0], 0);
  EXPECT_EQ(dem.primaries().body[2], 0);
  expect_consistent(dem);
}

TEST(BodyPrimitives, SplitCopiesEveryPerBodyArrayAndRelinks) {
  auto owner = scene_of(4);
  DemSystem& dem = *owner;
  (void)join_bodies(dem, 0, 1);
  (void)join_bodies(dem, 0, 1);  // body 0 holds primaries 0, 1 and one more
  ASSERT_EQ(dem.bodies().count[0], 3);
  // a distinct value in every per-body array of body 0
  Real mark = 1;
  dem.bodies().for_each_real_array([&](std::vector<Real>& v) { v[0] = mark++; });
  const Index part[] = {1};
  const Index n = split_off_primaries(dem, 0, part);
  EXPECT_EQ(n, dem.bodies().size() - 1);
  EXPECT_EQ(dem.bodies().count[0], 2);
  EXPECT_EQ(dem.bodies().count[n], 1);
  EXPECT_EQ(dem.bodies().first[n], 1);
  std::size_t arrays = 0;
  dem.bodies().for_each_real_array([&](std::vector<Real>& v) {
    ++arrays;
    EXPECT_EQ(v[static_cast<std::size_t>(n)], v[0]);
  });
  EXPECT_EQ(static_cast<Real>(arrays), mark - 1);
  expect_consistent(dem);
}

TEST(BodyPrimitives, ABadSplitIsRefusedBeforeAnythingChanges) {
  auto owner = scene_of(3);
  DemSystem& dem = *owner;
  (void)join_bodies(dem, 0, 1);  // body 0: primaries 0 and 1; body 1: primary 2
  const Index bodies = dem.bodies().size();
  const Index whole[] = {0, 1}, foreign[] = {2};
  EXPECT_THROW(split_off_primaries(dem, 0, whole), InputError);
  EXPECT_THROW(split_off_primaries(dem, 0, foreign), InputError);
  EXPECT_THROW(split_off_primaries(dem, 0, std::span<const Index>{}), InputError);
  EXPECT_EQ(dem.bodies().size(), bodies);
  expect_consistent(dem);
}

}  // namespace
}  // namespace afloc::dem
