// Fragmentation (Eq 14-15): a straight chain of four primaries spun up at omega with no other
// force. Eq 14 gives a_p = -omega^2 r_p, so each bond pulls the primaries beyond it inwards:
// tension m omega^2 sum |r| over the outer part, i.e. 1.5 m omega^2 d on the end bonds and
// 2 m omega^2 d on the central bond (d the spacing). omega is chosen so that the central bond
// is at 1.6 times the strength and the end bonds at 1.2: three bonds are over the strength, and
// only the central one, the most over, breaks in the step. The halves (tension
// 0.5 m omega^2 d = 0.4 strength) then hold. The split conserves linear and angular momentum
// (64 eps of the terms' magnitudes, as in test_rigid_floc), and the halves, which overlap
// at the broken bond, go on touching instead of colliding anew (a zero energy barrier would
// re-merge them at once otherwise).
#include <gtest/gtest.h>

#include <cmath>

#include "floc_test_scene.hpp"

namespace afloc::flocs {
namespace {

using namespace testing;

TEST(Fragmentation, SpunChainBreaksAtTheCentralBondOnlyAndConservesMomenta) {
  const Real strength = 2.76e-7, m = primary_mass();
  const Real d = 2 * kRadius * (1 - 1e-4);  // slightly overlapping primaries
  const Real omega = std::sqrt(1.6 * strength / (2 * m * d));
  dem::DemSystem dem(quiet_parameters());
  std::vector<Vec2> c;
  for (int k = 0; k < 4; ++k) c.emplace_back(20e-6 + (k - 1.5) * d, 10e-6);
  add_at(dem, c);
  CoalescenceParameters cq;
  cq.energy_barrier_J = 0;  // any new contact would merge
  FragmentationParameters fq;
  fq.bond_strength_N = strength;
  auto modules = make_floc_modules(&cq, &fq);
  FlocState& state = *modules.state;
  dem.set_coalescence(std::move(modules.coalescence));
  dem.set_fragmentation(std::move(modules.fragmentation));
  dem.initialise();
  for (int k = 0; k < 3; ++k) state.bond_and_merge(dem, k, k + 1);
  auto& B = dem.bodies();
  B.omega_rad_per_s[0] = B.omega_pred_rad_per_s[0] = omega;
  dem.compute_forces(dem.parameters().time_step_s);

  // The closed form of the tensions.
  for (const BondLoad& l : state.solver().solve(dem, state.bonds(), 0)) {
    const Index lo = std::min(l.i, l.j);
    const Real expected = (lo == 1 ? 2.0 : 1.5) * m * omega * omega * d;
    EXPECT_NEAR(l.tension_N, expected, 64 * kEps * expected) << "bond from " << lo;
    EXPECT_NEAR(l.shear_N, 0, 64 * kEps * expected);
  }

  // (the overlapping neighbours were judged at initialise, before they were bonded: at rest,
  // E_kin = 0 is not above the zero barrier)
  const auto attempts = state.statistics().collision_attempts;
  const auto collisions = dem.counters().collisions;
  const Momenta before = momenta(dem, 20e-6, 10e-6);
  dem.step(dem.parameters().time_step_s);
  EXPECT_EQ(state.statistics().breakages, 1u);
  EXPECT_EQ(state.statistics().breakages_straining, 1u);
  EXPECT_EQ(state.bonds().bond_count(), 2);
  EXPECT_FALSE(state.bonds().has_bond(1, 2));
  ASSERT_EQ(B.size(), 2);
  EXPECT_EQ(B.count[0], 2);
  EXPECT_EQ(B.count[1], 2);
  const Momenta after = momenta(dem, 20e-6, 10e-6);
  EXPECT_NEAR(after.px, before.px, 64 * kEps * before.scale_p);
  EXPECT_NEAR(after.py, before.py, 64 * kEps * before.scale_p);
  EXPECT_NEAR(after.l, before.l, 64 * kEps * before.scale_l);
  // Each half keeps spinning at omega.
  EXPECT_DOUBLE_EQ(B.omega_rad_per_s[0], omega);
  EXPECT_DOUBLE_EQ(B.omega_rad_per_s[1], omega);

  for (int k = 0; k < 3; ++k) dem.step(dem.parameters().time_step_s);
  EXPECT_EQ(state.statistics().breakages, 1u);  // the halves hold
  EXPECT_EQ(B.size(), 2);
  // The split is not a collision: the overlapping halves go on touching.
  EXPECT_EQ(state.statistics().collision_attempts, attempts);
  EXPECT_EQ(dem.counters().collisions, collisions);
}

TEST(Fragmentation, ShearModeAndCompressionChoice) {
  BondLoad l;
  l.tension_N = -3;  // compression
  l.shear_N = 2;
  BondRatio r = bond_ratio(l, 1, true);
  EXPECT_TRUE(r.shearing);
  EXPECT_DOUBLE_EQ(r.ratio, 2);
  r = bond_ratio(l, 1, false);
  EXPECT_FALSE(r.shearing);
  EXPECT_DOUBLE_EQ(r.ratio, 3);
  FragmentationParameters q;
  q.normal_mode = "both";
  EXPECT_THROW(make_floc_modules(nullptr, &q), InputError);
  q = {};
  q.bond_strength_N = 0;
  EXPECT_THROW(make_floc_modules(nullptr, &q), InputError);
}

}  // namespace
}  // namespace afloc::flocs
