// Bond forces by Eq 14-15 and the minimum-norm solution (physics notes item 7).
// * A straight chain of n primaries pulled at one end by F accelerates uniformly at F/(n m);
//   the bond between primaries k and k+1 pulls the n-1-k primaries beyond it:
//   tension (n-1-k) F / n, the sub-tree sum.
// * A triangle (one loop): its Laplacian is 3 I - J, so for any residuals r with sum zero
//   phi = r/3 and the force on a from b is (r_a - r_b)/3 (for a pure translation with F on
//   primary 0: F/3 on the bonds to primary 0, none on the bond (1, 2)).
// * A hexagonal cluster (7 primaries, 12 bonds, loops) under arbitrary loads and spin: the
//   forces balance each primary (B F = r) and equal the pseudo-inverse solution B^+ r, the
//   minimum-norm one, computed independently by a dense complete orthogonal decomposition.
// Tolerances: sums of at most n terms of size |F|: 16 n eps |F|; for the Laplacian solves,
// eps times its condition number (< 50 for these graphs) times |r|: 1e-13 |r|.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <map>

#include "floc_test_scene.hpp"
#include "flocs/fragmentation_bond_strength.hpp"

namespace afloc::flocs {
namespace {

using namespace testing;

std::map<Bond, BondLoad> by_pair(std::span<const BondLoad> loads) {
  std::map<Bond, BondLoad> out;
  for (const BondLoad& l : loads) out[{std::min(l.i, l.j), std::max(l.i, l.j)}] = l;
  return out;
}

TEST(BondForces, ChainUnderUniformAccelerationCarriesTheSubTreeSums) {
  const int n = 6;
  const Real f = 1e-9;
  dem::DemSystem dem(quiet_parameters());
  add_at(dem, chain(n, 20e-6, 10e-6));  // along +x, primary 0 at the -x end
  dem.set_drag(std::make_unique<PrescribedForces>(std::vector<Vec2>{Vec2(-f, 0)}));
  dem.initialise();
  FlocState state;
  for (int k = 0; k + 1 < n; ++k) state.bond_and_merge(dem, k, k + 1);
  dem.compute_forces(dem.parameters().time_step_s);
  dem.step(dem.parameters().time_step_s);  // the check sees the state after a step
  const auto loads = by_pair(state.solver().solve(dem, state.bonds(), 0));
  EXPECT_TRUE(state.solver().is_tree(0));
  ASSERT_EQ(loads.size(), static_cast<std::size_t>(n - 1));
  for (int k = 0; k + 1 < n; ++k) {
    const BondLoad& l = loads.at({k, k + 1});
    const Real expected = f * (n - 1 - k) / n;
    EXPECT_NEAR(l.tension_N, expected, 16 * n * kEps * f) << "bond " << k;
    EXPECT_NEAR(l.shear_N, 0, 16 * n * kEps * f);
  }
}

TEST(BondForces, TriangleLoopGetsTheMinimumNormClosedForm) {
  const Real f = 1e-9, d = 2 * kRadius;
  dem::DemSystem dem(quiet_parameters());
  add_at(dem, {{20e-6, 10e-6}, {20e-6 + d, 10e-6}, {20e-6 + 0.5 * d, 10e-6 + d * std::sqrt(0.75)}});
  const Vec2 load(0.6 * f, -0.8 * f);
  dem.set_drag(std::make_unique<PrescribedForces>(std::vector<Vec2>{load}));
  dem.initialise();
  FlocState state;
  state.bond_and_merge(dem, 0, 1);
  state.bond_and_merge(dem, 1, 2, BondRule::within_distance, 1 + 1e-9);
  dem.compute_forces(dem.parameters().time_step_s);
  const auto loads = by_pair(state.solver().solve(dem, state.bonds(), 0));
  EXPECT_FALSE(state.solver().is_tree(0));
  ASSERT_EQ(loads.size(), 3u);
  // The angular part: F on primary 0 has a torque about the CG, so Eq 14's alpha x r adds
  // residuals too; compute r from Eq 14-15 here and compare with (r_a - r_b)/3.
  const auto& B = dem.bodies();
  const auto& P = dem.primaries();
  const Real ax = B.fx_N[0] / B.mass_kg[0], ay = B.fy_N[0] / B.mass_kg[0];
  const Real alpha = B.torque_Nm[0] / B.inertia_kg_m2[0];
  auto residual = [&](Index i) {
    const Real m = P.mass_kg[i];
    return Vec2(m * (ax - alpha * P.ry_m[i]) - P.fx_N[i], m * (ay + alpha * P.rx_m[i]) - P.fy_N[i]);
  };
  for (const auto& [pair, l] : loads) {
    const Vec2 expected = (residual(l.i) - residual(l.j)) / 3;
    EXPECT_NEAR(l.fx_N, expected.x(), 1e-13 * f);
    EXPECT_NEAR(l.fy_N, expected.y(), 1e-13 * f);
  }
}

TEST(BondForces, HexagonalClusterBalancesEachPrimaryWithTheMinimumNorm) {
  const Real f = 1e-9, d = 2 * kRadius;
  dem::DemSystem dem(quiet_parameters());
  std::vector<Vec2> c{{20e-6, 10e-6}};
  for (int k = 0; k < 6; ++k) {
    c.emplace_back(20e-6 + d * std::cos(k * kPi / 3), 10e-6 + d * std::sin(k * kPi / 3));
  }
  add_at(dem, c);
  std::vector<Vec2> loads_in;
  for (int k = 0; k < 7; ++k) loads_in.emplace_back(f * std::sin(1.0 + 2 * k), f * std::cos(3.0 * k));
  dem.set_drag(std::make_unique<PrescribedForces>(loads_in));
  dem.initialise();
  FlocState state;
  for (int k = 1; k <= 6; ++k) state.bond_and_merge(dem, 0, k, BondRule::within_distance, 1 + 1e-9);
  ASSERT_EQ(state.bonds().bond_count(), 12);
  dem.bodies().omega_rad_per_s[0] = 2e5;  // adds the centripetal part of Eq 14
  dem.compute_forces(dem.parameters().time_step_s);
  const auto loads = state.solver().solve(dem, state.bonds(), 0);
  ASSERT_EQ(loads.size(), 12u);

  const auto& B = dem.bodies();
  const auto& P = dem.primaries();
  const Real ax = B.fx_N[0] / B.mass_kg[0], ay = B.fy_N[0] / B.mass_kg[0];
  const Real alpha = B.torque_Nm[0] / B.inertia_kg_m2[0], w2 = 2e5 * 2e5;
  Eigen::MatrixXd incidence = Eigen::MatrixXd::Zero(7, 12);
  Eigen::MatrixXd r(7, 2), forces(12, 2);
  for (Index i = 0; i < 7; ++i) {
    const Real m = P.mass_kg[i];
    r(i, 0) = m * (ax - alpha * P.ry_m[i] - w2 * P.rx_m[i]) - P.fx_N[i];
    r(i, 1) = m * (ay + alpha * P.rx_m[i] - w2 * P.ry_m[i]) - P.fy_N[i];
  }
  Real r_max = r.cwiseAbs().maxCoeff();
  for (std::size_t e = 0; e < loads.size(); ++e) {
    incidence(loads[e].i, static_cast<Index>(e)) = 1;   // force on i
    incidence(loads[e].j, static_cast<Index>(e)) = -1;  // its opposite on j
    forces(static_cast<Index>(e), 0) = loads[e].fx_N;
    forces(static_cast<Index>(e), 1) = loads[e].fy_N;
  }
  // Each primary's balance, Eq 15.
  const Eigen::MatrixXd balance = incidence * forces - r;
  EXPECT_LT(balance.cwiseAbs().maxCoeff(), 1e-13 * r_max);
  // Minimum norm: the pseudo-inverse solution.
  const Eigen::MatrixXd reference = incidence.completeOrthogonalDecomposition().solve(r);
  EXPECT_LT((forces - reference).cwiseAbs().maxCoeff(), 1e-13 * r_max);
}

// The per-step check (worst_bond: no list, cached bond lengths) finds the same bond and ratio
// as the full solution, on a tree (random tree of 12 under spin and loads) and with loops.
TEST(BondForces, WorstBondAgreesWithTheFullSolution) {
  const Real f = 1e-9, d = 2 * kRadius;
  for (const BondRule rule : {BondRule::touching_pair, BondRule::within_distance}) {
    dem::DemSystem dem(quiet_parameters());
    std::vector<Vec2> c{{20e-6, 10e-6}};
    for (int k = 0; k < 6; ++k) {
      c.emplace_back(20e-6 + d * std::cos(k * kPi / 3), 10e-6 + d * std::sin(k * kPi / 3));
    }
    for (int k = 0; k < 5; ++k) c.emplace_back(20e-6 + (2 + k) * d, 10e-6);  // a tail
    add_at(dem, c);
    std::vector<Vec2> loads_in;
    for (int k = 0; k < 12; ++k) loads_in.emplace_back(f * std::sin(1.0 + 2 * k), f * std::cos(3.0 * k));
    dem.set_drag(std::make_unique<PrescribedForces>(loads_in));
    dem.initialise();
    FlocState state;
    for (int k = 1; k <= 6; ++k) state.bond_and_merge(dem, 0, k, rule, 1 + 1e-9);
    state.bond_and_merge(dem, 1, 7);
    for (int k = 7; k < 11; ++k) state.bond_and_merge(dem, k, k + 1);
    EXPECT_EQ(state.bonds().bond_count(), rule == BondRule::touching_pair ? 11 : 17);
    dem.bodies().omega_rad_per_s[0] = 1e5;
    dem.compute_forces(dem.parameters().time_step_s);
    for (const bool tension_only : {true, false}) {
      const Real strength = 1e-10;
      BondRatio best;
      Bond best_pair{kNone, kNone};
      for (const BondLoad& l : state.solver().solve(dem, state.bonds(), 0)) {
        const BondRatio r = bond_ratio(l, strength, tension_only);
        if (r.ratio > best.ratio) {
          best = r;
          best_pair = {std::min(l.i, l.j), std::max(l.i, l.j)};
        }
      }
      const WorstBond w = state.solver().worst_bond(dem, state.bonds(), 0, strength, tension_only);
      EXPECT_EQ(state.solver().is_tree(0), rule == BondRule::touching_pair);
      EXPECT_EQ(Bond(std::min(w.i, w.j), std::max(w.i, w.j)), best_pair);
      EXPECT_NEAR(w.ratio, best.ratio, 1e-12 * best.ratio);  // a few roundings apart
      EXPECT_EQ(w.shearing, best.shearing);
    }
  }
}

}  // namespace
}  // namespace afloc::flocs
