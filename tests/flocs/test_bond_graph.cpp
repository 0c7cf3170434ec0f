// The bond graph's bookkeeping: fixed capacity, symmetric storage, bond list for restarts.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "flocs/bond_graph.hpp"

namespace afloc::flocs {
namespace {

TEST(BondGraph, AddRemoveAreSymmetricAndCounted) {
  BondGraph g;
  g.ensure_primaries(5);
  EXPECT_TRUE(g.add(0, 3));
  EXPECT_FALSE(g.add(3, 0));  // exists already
  EXPECT_FALSE(g.add(2, 2));  // no self bond
  EXPECT_TRUE(g.add(3, 4));
  EXPECT_TRUE(g.has_bond(3, 0));
  EXPECT_EQ(g.degree(3), 2);
  EXPECT_EQ(g.bond_count(), 2);
  EXPECT_TRUE(g.remove(0, 3));
  EXPECT_FALSE(g.remove(0, 3));
  EXPECT_FALSE(g.has_bond(3, 0));
  EXPECT_EQ(g.degree(0), 0);
  EXPECT_EQ(g.degree(3), 1);
  EXPECT_EQ(g.bond_count(), 1);
  EXPECT_EQ(g.bond_list(), (std::vector<Bond>{{3, 4}}));
}

TEST(BondGraph, CapacityIsTheKissingNumberOfDiscs) {
  BondGraph g;
  g.ensure_primaries(kMaxBondsPerPrimary + 2);
  for (Index j = 1; j <= kMaxBondsPerPrimary; ++j) EXPECT_TRUE(g.add(0, j));
  EXPECT_FALSE(g.has_room(0, kMaxBondsPerPrimary + 1));
  EXPECT_FALSE(g.add(0, kMaxBondsPerPrimary + 1));
  EXPECT_EQ(g.bond_count(), kMaxBondsPerPrimary);
}

TEST(BondGraph, RestoreRoundTripsAndRejectsBadBonds) {
  BondGraph g;
  g.ensure_primaries(6);
  g.add(0, 1);
  g.add(4, 2);
  g.add(5, 1);
  const auto list = g.bond_list();
  BondGraph h;
  h.restore(6, list);
  EXPECT_EQ(h.bond_list(), list);
  EXPECT_EQ(h.bond_count(), 3);
  EXPECT_THROW(h.restore(6, {{0, 6}}), InputError);
  // Raw slots round-trip exactly (slot order included), and an asymmetric slot is refused.
  BondGraph k;
  k.restore_slots(g.partner_slots(), g.degrees());
  EXPECT_EQ(k.partner_slots(), g.partner_slots());
  EXPECT_EQ(k.bond_count(), 3);
  auto slots = g.partner_slots();
  auto degrees = g.degrees();
  slots[0] = 3;  // primary 0's bond now names 3, which does not name 0
  EXPECT_THROW(k.restore_slots(slots, degrees), InputError);
  EXPECT_THROW(h.restore(6, {{2, 2}}), InputError);
}

}  // namespace
}  // namespace afloc::flocs
