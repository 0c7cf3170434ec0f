// Coalescence by the energy barrier (Eq 10-13).
// * Table 3 with C2 = -4.562 gives U_bar = 1.654e-20 J (to the table's 4 digits) and
//   beta = exp(-U_bar / k_B T) = 0.053 (physics notes item 1).
// * A primary meeting a primary at rest head-on merges just above and bounces just below the
//   speed of Eq 10: E_kin = 1/2 (m + m) v^2 = U_bar, v* = sqrt(U_bar / m) = 5.1e-3 m/s
//   (reduced-mass option: 1/2 (m/2) v^2 = U_bar, v* = 2 sqrt(U_bar / m)).
//   Before the contact nothing acts, so the velocity the model sees is exactly the initial one
//   and a margin of 1e-6 in speed is decided without ambiguity.
#include <gtest/gtest.h>

#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "floc_test_scene.hpp"

namespace afloc::flocs {
namespace {

using namespace testing;

TEST(EnergyBarrier, TableThreeGivesThePaperValue) {
  CoalescenceParameters q;
  const Real u = energy_barrier_J(q);
  EXPECT_NEAR(u, 1.654e-20, 0.0005e-20);
  // Eq 13 exactly as written.
  const Real d = 18620.0 - 9490.0;
  EXPECT_DOUBLE_EQ(u, (6.25e8 / (d * d) - 4.562) * kBoltzmann_J_per_K * 408);
  EXPECT_NEAR(model_collision_efficiency(q), 0.053, 0.0005);
  // With +4.562 the table's value is not reproduced (physics notes item 1).
  q.c2 = 4.562;
  EXPECT_NEAR(energy_barrier_J(q), 6.79e-20, 0.005e-20);
  // Given directly.
  q.energy_barrier_J = 2e-20;
  EXPECT_EQ(energy_barrier_J(q), 2e-20);
}

TEST(EnergyBarrier, BadParametersAreRefused) {
  CoalescenceParameters q;
  q.solution_solubility_Pa05 = q.asphaltene_solubility_Pa05;
  EXPECT_THROW(energy_barrier_J(q), InputError);
  q = {};
  q.c2 = -100;
  EXPECT_THROW(energy_barrier_J(q), InputError);
  q = {};
  q.kinetic_energy = "relative";
  EXPECT_THROW(make_floc_modules(&q, nullptr), InputError);
  q = {};
  q.bond_rule = "all";
  EXPECT_THROW(make_floc_modules(&q, nullptr), InputError);
  q = {};
  q.bond_distance_factor = 0.5;
  EXPECT_THROW(make_floc_modules(&q, nullptr), InputError);
}

struct HeadOnOutcome {
  Index bodies;
  Real vx0, vx1;  // final velocities of the bodies of primaries 0 and 1
  FlocStatistics stats;
  std::int64_t bonds;
};

// Two primaries 1 nm apart, the first closing on the second at `speed`, with coalescence q;
// the DEM initialised. Returns the floc modules' state (the DEM holds the module).
constexpr Real kHeadOnGap = 1e-9;
std::shared_ptr<FlocState> head_on_pair(dem::DemSystem& dem, Real speed, const CoalescenceParameters& q) {
  dem.add_primary(20e-6 - kRadius - kHeadOnGap, 10e-6, kRadius, kDensity, speed, 0);
  dem.add_primary(20e-6 + kRadius, 10e-6, kRadius, kDensity, 0, 0);
  auto modules = make_floc_modules(&q, nullptr);
  dem.set_coalescence(std::move(modules.coalescence));
  dem.initialise();
  return modules.state;
}

HeadOnOutcome head_on(Real speed, const std::string& form) {
  dem::DemSystem dem(quiet_parameters());
  CoalescenceParameters q;
  q.kinetic_energy = form;
  const auto state = head_on_pair(dem, speed, q);
  dem.advance_to(kHeadOnGap / speed + 5e-8);  // closing, then 25 contact durations
  const auto& P = dem.primaries();
  const auto& B = dem.bodies();
  return {B.size(), B.vx_m_per_s[P.body[0]], B.vx_m_per_s[P.body[1]], state->statistics(),
          state->bonds().bond_count()};
}

TEST(Coalescence, HeadOnPrimariesMergeAboveAndBounceBelowTheEq10Speed) {
  const Real u = energy_barrier_J(CoalescenceParameters{});
  const Real m = primary_mass();
  for (const std::string form : {"paper", "reduced_mass"}) {
    const Real v_star = form == "paper" ? std::sqrt(u / m) : 2 * std::sqrt(u / m);
    if (form == "paper") EXPECT_NEAR(v_star, 5.1e-3, 0.05e-3);  // physics notes
    const HeadOnOutcome above = head_on(v_star * (1 + 1e-6), form);
    EXPECT_EQ(above.bodies, 1) << form;
    EXPECT_EQ(above.stats.collision_attempts, 1u);
    EXPECT_EQ(above.stats.collision_successes, 1u);
    EXPECT_EQ(above.bonds, 1);
    EXPECT_DOUBLE_EQ(above.stats.collision_efficiency(), 1.0);
    // Linear momentum of the merge: m v = 2 m V (the contact force is internal).
    EXPECT_NEAR(above.vx0, 0.5 * v_star * (1 + 1e-6), 16 * kEps * v_star);

    const HeadOnOutcome below = head_on(v_star * (1 - 1e-6), form);
    EXPECT_EQ(below.bodies, 2) << form;
    EXPECT_EQ(below.stats.collision_attempts, 1u);
    EXPECT_EQ(below.stats.collision_successes, 0u);
    EXPECT_EQ(below.bonds, 0);
    EXPECT_DOUBLE_EQ(below.stats.collision_efficiency(), 0.0);
    EXPECT_GT(below.vx1, below.vx0);  // bounced apart
  }
}

TEST(Coalescence, WithinDistanceBondsEveryCloseEnoughPair) {
  // Triangle of touching primaries: the third joins a bonded pair and touches both.
  dem::DemSystem dem(quiet_parameters());
  const Real d = 2 * kRadius;
  add_at(dem, {{20e-6, 10e-6}, {20e-6 + d, 10e-6}, {20e-6 + 0.5 * d, 10e-6 + d * std::sqrt(0.75)}});
  dem.initialise();
  FlocState state;
  state.bond_and_merge(dem, 0, 1, BondRule::touching_pair);
  state.bond_and_merge(dem, 1, 2, BondRule::within_distance, 1 + 1e-9);
  EXPECT_EQ(state.bonds().bond_count(), 3);
  EXPECT_TRUE(state.bonds().has_bond(0, 2));
  // touching_pair alone would have made a tree.
  dem::DemSystem dem2(quiet_parameters());
  add_at(dem2, {{20e-6, 10e-6}, {20e-6 + d, 10e-6}, {20e-6 + 0.5 * d, 10e-6 + d * std::sqrt(0.75)}});
  dem2.initialise();
  FlocState tree;
  tree.bond_and_merge(dem2, 0, 1);
  tree.bond_and_merge(dem2, 1, 2);
  EXPECT_EQ(tree.bonds().bond_count(), 2);
}

// rejoin_delay_s: a merged pair split by hand, pulled apart and driven back together above the
// Eq 10 speed. Without a delay the re-touch merges them again (Eq 10-13 alone); within the delay
// it is a bounce that is not counted as a collision attempt; past it, a collision again.
struct RejoinOutcome {
  Index bodies;
  FlocStatistics stats;
};

RejoinOutcome rejoin(Real delay_s, Real wait_s) {
  dem::DemSystem dem(quiet_parameters());
  const Real v = 2 * std::sqrt(energy_barrier_J(CoalescenceParameters{}) / primary_mass());
  CoalescenceParameters q;
  q.rejoin_delay_s = delay_s;
  const auto state = head_on_pair(dem, v, q);
  dem.advance_to(kHeadOnGap / v + 2e-8);
  EXPECT_EQ(dem.bodies().size(), 1);  // merged
  state->break_bond(dem, 0, 1);
  EXPECT_EQ(dem.bodies().size(), 2);
  auto& B = dem.bodies();
  const auto& P = dem.primaries();
  // apart at 0.1 m/s each, long enough to separate (the carried contact ends), then held
  B.vx_m_per_s[P.body[0]] = -0.1;
  B.vx_m_per_s[P.body[1]] = 0.1;
  dem.advance_to(dem.time_s() + 1e-7);
  B.vx_m_per_s[P.body[0]] = 0;
  B.vx_m_per_s[P.body[1]] = 0;
  dem.advance_to(dem.time_s() + wait_s);
  // back together at 0.05 m/s, ten times the Eq 10 speed: a new contact 0.4 us later
  const Real gap_now = P.x_m[1] - P.x_m[0] - 2 * kRadius, back = 0.05;
  EXPECT_GT(gap_now, 0);
  B.vx_m_per_s[P.body[0]] = back;
  dem.advance_to(dem.time_s() + gap_now / back + 2e-8);
  return {dem.bodies().size(), state->statistics()};
}

TEST(Coalescence, FragmentsOfASplitRejoinOnlyAfterTheRejoinDelay) {
  const RejoinOutcome at_once = rejoin(0, 0);
  EXPECT_EQ(at_once.bodies, 1);  // Eq 10-13 alone: merged again
  EXPECT_EQ(at_once.stats.collision_attempts, 2u);
  const RejoinOutcome within = rejoin(1e-6, 0);
  EXPECT_EQ(within.bodies, 2);   // a bounce
  EXPECT_EQ(within.stats.collision_attempts, 1u);  // the first merge only
  const RejoinOutcome after = rejoin(2e-7, 3e-7);
  EXPECT_EQ(after.bodies, 1);    // the delay has passed: a collision again
  EXPECT_EQ(after.stats.collision_attempts, 2u);
}

TEST(Coalescence, RecentSplitsGoThroughTheCheckpoint) {
  dem::DemSystem dem(quiet_parameters());
  add_at(dem, chain(2, 20e-6, 10e-6));
  CoalescenceParameters q;
  q.rejoin_delay_s = 1e-6;
  auto modules = make_floc_modules(&q, nullptr);
  dem.set_coalescence(std::move(modules.coalescence));
  dem.initialise();
  ASSERT_TRUE(modules.state->bond_and_merge(dem, 0, 1));
  modules.state->break_bond(dem, 0, 1);
  const auto& P = dem.primaries();
  ASSERT_TRUE(modules.state->rejoins_recent_split(dem, P.body[0], P.body[1]));
  const std::string bytes = modules.state->checkpoint_state();
  FlocState restored;
  restored.set_rejoin_delay(1e-6);
  restored.restore_state(bytes);
  EXPECT_TRUE(restored.rejoins_recent_split(dem, P.body[0], P.body[1]));
  EXPECT_EQ(restored.checkpoint_state(), bytes);
  // a state without recent splits writes the layout of earlier checkpoints
  FlocState none;
  none.restore_state(bytes);
  none.set_rejoin_delay(1e-6);
  dem.advance_to(2e-6);  // past the delay: forgotten
  EXPECT_FALSE(none.rejoins_recent_split(dem, P.body[0], P.body[1]));
  EXPECT_LT(none.checkpoint_state().size(), bytes.size());
}

}  // namespace
}  // namespace afloc::flocs
