// Rigid multi-sphere flocs (Eq 7-9): merge and split conserve mass, primary count, linear and
// angular momentum to round-off; the bookkeeping stays consistent (contiguous bodies, each
// primary in its body's list); I_zz matches the closed form of the shape.
//
// Tolerances: the momenta are sums of O(10) products, each rounded once, and the new offsets
// are rounded once per primary: 64 eps of the sum of the magnitudes of the terms covers them.
#include <gtest/gtest.h>

#include <cmath>

#include "floc_test_scene.hpp"

namespace afloc::flocs {
namespace {

using namespace testing;

// Every primary is in exactly the list of its body; counts and masses agree.
void expect_consistent(const dem::DemSystem& dem) {
  const auto& B = dem.bodies();
  const auto& P = dem.primaries();
  Index total = 0;
  for (Index b = 0; b < B.size(); ++b) {
    Index n = 0;
    Real m = 0;
    for (Index i = B.first[b]; i != kNone; i = P.next[i]) {
      EXPECT_EQ(P.body[i], b);
      ++n;
      m += P.mass_kg[i];
    }
    EXPECT_EQ(n, B.count[b]);
    EXPECT_NEAR(m, B.mass_kg[b], 8 * kEps * m);
    total += n;
  }
  EXPECT_EQ(total, P.size());
}

// Gives bodies distinct velocities and spins (a rigid-motion state, predictions equal).
void stir(dem::DemSystem& dem) {
  auto& B = dem.bodies();
  for (Index b = 0; b < B.size(); ++b) {
    B.vx_m_per_s[b] = 0.01 * std::sin(1.0 + b);
    B.vy_m_per_s[b] = 0.007 * std::cos(2.0 + 3 * b);
    B.omega_rad_per_s[b] = 3e4 * std::sin(0.5 + 2 * b);
    B.vx_pred_m_per_s[b] = B.vx_m_per_s[b];
    B.vy_pred_m_per_s[b] = B.vy_m_per_s[b];
    B.omega_pred_rad_per_s[b] = B.omega_rad_per_s[b];
  }
}

void expect_conserved(const Momenta& a, const Momenta& b) {
  EXPECT_NEAR(b.mass, a.mass, 8 * kEps * a.mass);
  EXPECT_NEAR(b.px, a.px, 64 * kEps * a.scale_p);
  EXPECT_NEAR(b.py, a.py, 64 * kEps * a.scale_p);
  EXPECT_NEAR(b.l, a.l, 64 * kEps * a.scale_l);
}

void merge_and_split_conserve(Real x_centre) {
  dem::DemSystem dem(quiet_parameters());
  // Two short chains and a singlet, side by side, possibly straddling the periodic boundary.
  std::vector<Vec2> c = chain(3, x_centre - 2e-6, 10e-6, 0.3);
  for (const Vec2& v : chain(2, x_centre + 1.5e-6, 10.5e-6, 1.2)) c.push_back(v);
  c.emplace_back(x_centre + 1.5e-6, 8e-6);
  for (Vec2& v : c) v.x() = dem.domain().wrap_x(v.x());
  add_at(dem, c);
  dem.initialise();
  FlocState state;
  // Build the two chains (at rest), then stir every body and merge them.
  state.bond_and_merge(dem, 0, 1);
  state.bond_and_merge(dem, 1, 2);
  state.bond_and_merge(dem, 3, 4);
  ASSERT_EQ(dem.bodies().size(), 3);
  stir(dem);
  const Momenta before = momenta(dem, x_centre, 10e-6);
  state.bond_and_merge(dem, 2, 3);  // two flocs
  EXPECT_EQ(dem.bodies().size(), 2);
  expect_consistent(dem);
  expect_conserved(before, momenta(dem, x_centre, 10e-6));
  state.bond_and_merge(dem, 5, 4);  // floc and singlet
  EXPECT_EQ(dem.bodies().size(), 1);
  EXPECT_EQ(dem.bodies().count[0], 6);
  expect_consistent(dem);
  expect_conserved(before, momenta(dem, x_centre, 10e-6));
  EXPECT_EQ(state.bonds().bond_count(), 5);

  // Split at bond (2, 3): parts {0,1,2} and {3,4,5}; then at (4, 5): a singlet.
  EXPECT_NE(state.break_bond(dem, 2, 3), kNone);
  EXPECT_EQ(dem.bodies().size(), 2);
  expect_consistent(dem);
  expect_conserved(before, momenta(dem, x_centre, 10e-6));
  EXPECT_NE(state.break_bond(dem, 4, 5), kNone);
  EXPECT_EQ(dem.bodies().size(), 3);
  expect_consistent(dem);
  expect_conserved(before, momenta(dem, x_centre, 10e-6));
  // The singlet's centre is its primary's centre and it has no offset.
  const Index s = dem.primaries().body[5];
  EXPECT_EQ(dem.bodies().count[s], 1);
  EXPECT_EQ(dem.primaries().rx_m[5], 0);
  EXPECT_EQ(dem.primaries().ry_m[5], 0);
  EXPECT_NEAR(dem.bodies().inertia_kg_m2[s], dem::sphere_inertia(primary_mass(), kRadius),
              8 * kEps * dem::sphere_inertia(primary_mass(), kRadius));
  // The primaries did not move in the merge and split (to round-off of the offsets).
  for (Index i = 0; i < dem.primaries().size(); ++i) {
    EXPECT_NEAR(dem.domain().min_image_dx(dem.primaries().x_m[i] - c[i].x()), 0, 1e-20);
    EXPECT_NEAR(dem.primaries().y_m[i], c[i].y(), 1e-20);
  }
}

TEST(RigidFloc, MergeAndSplitConserveMassCountAndMomenta) { merge_and_split_conserve(20e-6); }

TEST(RigidFloc, MergeAndSplitConserveAcrossThePeriodicBoundary) {
  merge_and_split_conserve(0.2e-6);  // the flocs straddle x = 0
}

TEST(RigidFloc, SwapRemoveKeepsBodiesContiguousAndRenumbersTheMovedBody) {
  dem::DemSystem dem(quiet_parameters());
  add_at(dem, chain(6, 20e-6, 10e-6));
  dem.initialise();
  FlocState state;
  // Merging bodies 0 and 1 frees slot 1, refilled by the last body (5).
  state.bond_and_merge(dem, 0, 1);
  EXPECT_EQ(dem.bodies().size(), 5);
  EXPECT_EQ(dem.primaries().body[5], 1);
  expect_consistent(dem);
  state.bond_and_merge(dem, 4, 5);  // bodies 4 and 1
  state.bond_and_merge(dem, 1, 2);
  expect_consistent(dem);
  EXPECT_EQ(dem.bodies().size(), 3);
}

TEST(RigidFloc, InertiaOfAChainAndOfAHexagonalClusterMatchTheClosedForm) {
  const Real m = primary_mass(), ip = 0.4 * m * kRadius * kRadius, d = 2 * kRadius;
  for (const int n : {2, 5, 8}) {
    dem::DemSystem dem(quiet_parameters());
    add_at(dem, chain(n, 20e-6, 10e-6, 0.7));
    dem.initialise();
    FlocState state;
    for (int k = 0; k + 1 < n; ++k) state.bond_and_merge(dem, k, k + 1);
    // Eq 9 zz: n I_p + m d^2 sum (k - (n-1)/2)^2 = n I_p + m d^2 n (n^2 - 1) / 12.
    const Real expected = n * ip + m * d * d * n * (n * n - 1) / 12.0;
    EXPECT_NEAR(dem.bodies().inertia_kg_m2[0], expected, 16 * kEps * expected) << n;
    EXPECT_NEAR(dem.bodies().mass_kg[0], n * m, 8 * kEps * n * m);  // Eq 7
  }
  // Centre plus a ring of six at distance d: 7 I_p + 6 m d^2; CG at the centre (Eq 8).
  dem::DemSystem dem(quiet_parameters());
  std::vector<Vec2> c{{20e-6, 10e-6}};
  for (int k = 0; k < 6; ++k) {
    c.emplace_back(20e-6 + d * std::cos(k * kPi / 3), 10e-6 + d * std::sin(k * kPi / 3));
  }
  add_at(dem, c);
  dem.initialise();
  FlocState state;
  for (int k = 1; k <= 6; ++k) state.bond_and_merge(dem, 0, k);
  const Real expected = 7 * ip + 6 * m * d * d;
  EXPECT_NEAR(dem.bodies().inertia_kg_m2[0], expected, 16 * kEps * expected);
  EXPECT_NEAR(dem.bodies().x_m[0], 20e-6, 16 * kEps * 20e-6);
  EXPECT_NEAR(dem.bodies().y_m[0], 10e-6, 16 * kEps * 10e-6);
}

TEST(RigidFloc, SplitRejectsAnImproperPart) {
  dem::DemSystem dem(quiet_parameters());
  add_at(dem, chain(3, 20e-6, 10e-6));
  dem.initialise();
  FlocState state;
  state.bond_and_merge(dem, 0, 1);
  state.bond_and_merge(dem, 1, 2);
  const std::vector<Index> all{0, 1, 2};
  EXPECT_THROW(split_body(dem, 0, all), InputError);
  EXPECT_THROW(split_body(dem, 0, std::span<const Index>()), InputError);
  EXPECT_THROW(state.break_bond(dem, 0, 2), InputError);  // not bonded
}

}  // namespace
}  // namespace afloc::flocs
