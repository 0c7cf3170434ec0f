// Contacts and encounters (docs/model.md "Contacts and encounters"): a new contact of a primary
// pair is the first contact of an encounter unless the pair has not separated beyond the
// encounter gap g (0.1 R_p by default) since its last contact. Every count below is known
// exactly: either by construction (velocities reversed at a chosen gap) or by watching the
// overlap of the pair step by step in the test, independently of the DEM's counters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "dem/dem_checkpoint.hpp"
#include "encounter_scene.hpp"
#include "floc_test_scene.hpp"
#include "io/binary_archive.hpp"

namespace afloc::flocs {
namespace {

using testing::kDensity;
using testing::kRadius;

constexpr Real kGapOverRadius = 0.1;              // the default encounter gap
constexpr Real kGap = kGapOverRadius * kRadius;   // m, for equal primaries
constexpr Real kDt = 1e-10;                       // s

// Surface gap of primaries i and j, m (negative: overlap).
Real surface_gap(const dem::DemSystem& dem, Index i, Index j) {
  const auto& p = dem.primaries();
  const Real dx = dem.domain().min_image_dx(p.x_m[i] - p.x_m[j]), dy = p.y_m[i] - p.y_m[j];
  return std::hypot(dx, dy) - p.radius_m[i] - p.radius_m[j];
}

// Counts the steps at which a pair goes from apart to overlapping, and the largest gap between
// its first contact and the last step.
struct PairWatch {
  Index i, j;
  bool overlapping = false;
  int onsets = 0;
  Real widest_gap_after_first_m = 0;
  void look(const dem::DemSystem& dem) {
    const Real gap = surface_gap(dem, i, j);
    if (gap < 0 && !overlapping) ++onsets;
    overlapping = gap < 0;
    if (onsets > 0 && !overlapping) widest_gap_after_first_m = std::max(widest_gap_after_first_m, gap);
  }
};

// A head-on pair along x at height y, centres 2R + gap0 apart, closing at `speed` (m/s).
std::pair<Index, Index> add_head_on_pair(dem::DemSystem& dem, Real x, Real y, Real gap0, Real speed) {
  const Real half = kRadius + 0.5 * gap0;
  const Index a = dem.add_primary(x - half, y, kRadius, kDensity, 0.5 * speed, 0);
  const Index b = dem.add_primary(x + half, y, kRadius, kDensity, -0.5 * speed, 0);
  return {a, b};
}

// A push of F toward each other on every head-on pair (primaries 2k, 2k + 1 along x): the pair
// falls back after each rebound, as a ball bouncing on a floor, until it rests in contact.
std::unique_ptr<dem::DragLaw> push_pairs_together(int pairs, Real force_N) {
  std::vector<Vec2> f;
  for (int k = 0; k < pairs; ++k) {
    f.emplace_back(force_N, 0);
    f.emplace_back(-force_N, 0);
  }
  return std::make_unique<testing::PrescribedForces>(f);
}

// 1e-11 N on 6.3e-16 kg: a relative acceleration of 3.2e4 m/s^2, so a rebound of 0.01 m/s
// rises 1.6e-9 m (far below g = 5e-8 m) and falls back within 6.3e-7 s.
constexpr Real kPush_N = 1e-11;

TEST(Encounters, BouncingPairUnderAPushIsOneEncounterOfManyContacts) {
  dem::DemParameters q = testing::quiet_parameters(0.5);
  dem::DemSystem dem(q);
  const auto [a, b] = add_head_on_pair(dem, 20e-6, 10e-6, 2e-9, 0.02);
  dem.set_drag(push_pairs_together(1, kPush_N));
  dem.initialise();
  PairWatch watch{a, b};
  for (int s = 0; s < 30000; ++s) {  // 3 us: the bounces die out after about 1.3 us
    dem.step(kDt);
    watch.look(dem);
  }
  ASSERT_GE(watch.onsets, 4) << "the pair must re-touch several times for the test to mean anything";
  EXPECT_GT(watch.widest_gap_after_first_m, 0.0);
  EXPECT_LT(watch.widest_gap_after_first_m, kGap) << "the rebounds stay within the encounter gap";
  EXPECT_TRUE(watch.overlapping) << "the pair ends at rest in contact";
  EXPECT_EQ(dem.counters().collisions, static_cast<std::uint64_t>(watch.onsets));
  EXPECT_EQ(dem.counters().encounters, 1u);
}

TEST(Encounters, TwoSeparatePairsAreTwoEncounters) {
  dem::DemParameters q = testing::quiet_parameters(0.5);
  dem::DemSystem dem(q);
  const auto [a, b] = add_head_on_pair(dem, 10e-6, 5e-6, 2e-9, 0.02);
  const auto [c, d] = add_head_on_pair(dem, 30e-6, 15e-6, 5e-9, 0.012);
  dem.set_drag(push_pairs_together(2, kPush_N));
  dem.initialise();
  PairWatch first{a, b}, second{c, d};
  for (int s = 0; s < 30000; ++s) {
    dem.step(kDt);
    first.look(dem);
    second.look(dem);
  }
  ASSERT_GE(first.onsets, 4);
  ASSERT_GE(second.onsets, 4);
  EXPECT_LT(std::max(first.widest_gap_after_first_m, second.widest_gap_after_first_m), kGap);
  EXPECT_EQ(dem.counters().collisions, static_cast<std::uint64_t>(first.onsets + second.onsets));
  EXPECT_EQ(dem.counters().encounters, 2u);
}

// A pair that bounces apart without a push; once its gap reaches `turn_gap_m` the velocities are
// reversed, so that it touches again: exactly two contacts by construction, the same encounter
// below g, a new one beyond it. (The loop reads the DEM's contact count only to know when the
// first contact has happened: the multi-rate integrator's macro steps are longer than a contact.)
struct ReturnResult {
  std::uint64_t collisions = 0, encounters = 0, successes = 0, attempts = 0;
};
ReturnResult bounce_and_return(dem::Integrator integrator, Real turn_gap_m, Real return_speed = 0,
                               const CoalescenceParameters* coalescence = nullptr) {
  dem::DemParameters q = testing::quiet_parameters(0.5);
  q.integrator = integrator;
  q.multirate.macro_step_s = 1e-8;  // H: the gap grows by 2e-11 m per macro step at 2e-3 m/s
  dem::DemSystem dem(q);
  const auto [a, b] = add_head_on_pair(dem, 20e-6, 10e-6, 1e-9, 0.004);  // below the barrier
  FlocModules m;
  if (coalescence) {
    m = make_floc_modules(coalescence, nullptr);
    dem.set_coalescence(std::move(m.coalescence));
  }
  dem.initialise();
  const Real H = integrator == dem::Integrator::multirate ? q.multirate.macro_step_s : 10 * kDt;
  bool turned = false;
  for (int s = 0; s < 200000 && dem.counters().collisions < 2; ++s) {
    dem.advance_to(dem.time_s() + H);
    if (!turned && dem.counters().collisions == 1 && surface_gap(dem, a, b) >= turn_gap_m) {
      auto& B = dem.bodies();
      const Index ba = dem.primaries().body[a], bb = dem.primaries().body[b];
      // back toward each other, at the rebound speed or the given one
      const Real speed = return_speed > 0 ? return_speed : B.vx_m_per_s[bb] - B.vx_m_per_s[ba];
      B.vx_m_per_s[ba] = 0.5 * speed;
      B.vx_m_per_s[bb] = -0.5 * speed;
      turned = true;
    }
  }
  dem.advance_to(dem.time_s() + 1e-8);  // the second contact ends (or the merged pair moves on)
  EXPECT_TRUE(turned);
  ReturnResult r;
  r.collisions = dem.counters().collisions;
  r.encounters = dem.counters().encounters;
  if (m.state) {
    r.successes = m.state->statistics().collision_successes;
    r.attempts = m.state->statistics().collision_attempts;
  }
  return r;
}

class EncountersByIntegrator : public ::testing::TestWithParam<dem::Integrator> {};

TEST_P(EncountersByIntegrator, ReturnWithinTheGapIsTheSameEncounter) {
  const ReturnResult r = bounce_and_return(GetParam(), 0.5 * kGap);
  EXPECT_EQ(r.collisions, 2u);
  EXPECT_EQ(r.encounters, 1u);
}

TEST_P(EncountersByIntegrator, ReturnFromBeyondTheGapIsANewEncounter) {
  const ReturnResult r = bounce_and_return(GetParam(), 2 * kGap);
  EXPECT_EQ(r.collisions, 2u);
  EXPECT_EQ(r.encounters, 2u);
}

INSTANTIATE_TEST_SUITE_P(Integrators, EncountersByIntegrator,
                         ::testing::Values(dem::Integrator::uniform, dem::Integrator::multirate),
                         [](const ::testing::TestParamInfo<dem::Integrator>& info) {
                           return info.param == dem::Integrator::uniform ? "uniform" : "multirate";
                         });

// Eq 10-13 at every contact or at the first of an encounter: a pair first touches below the
// barrier (4e-3 m/s; the Table 3 barrier is passed above about 5e-3 m/s), then comes back fast
// (2e-2 m/s). Within the gap, every_contact merges it at the re-touch while
// first_contact_of_encounter lets it bounce; from beyond the gap both merge it.
TEST(Encounters, FirstContactOfEncounterSkipsTheCoalescenceTestOfRetouches) {
  CoalescenceParameters every;  // Table 3 barrier
  CoalescenceParameters first = every;
  first.test_at = "first_contact_of_encounter";
  const auto uniform = dem::Integrator::uniform;

  const ReturnResult every_near = bounce_and_return(uniform, 0.5 * kGap, 0.02, &every);
  EXPECT_EQ(every_near.attempts, 2u);
  EXPECT_EQ(every_near.successes, 1u) << "the fast re-touch is judged and merges";
  const ReturnResult first_near = bounce_and_return(uniform, 0.5 * kGap, 0.02, &first);
  EXPECT_EQ(first_near.encounters, 1u);
  EXPECT_EQ(first_near.attempts, 1u) << "the re-touch is not judged";
  EXPECT_EQ(first_near.successes, 0u) << "fewer merges: the re-touch of the encounter bounces";

  const ReturnResult first_far = bounce_and_return(uniform, 2 * kGap, 0.02, &first);
  EXPECT_EQ(first_far.encounters, 2u);
  EXPECT_EQ(first_far.attempts, 2u);
  EXPECT_EQ(first_far.successes, 1u) << "a new encounter is judged and merges";
}

TEST(Encounters, UniformAndMultirateCountTheSameContactsAndEncounters) {
  encounters::Settings uniform, multirate;
  multirate.integrator = dem::Integrator::multirate;
  const encounters::SceneResult u = encounters::run_encounters(uniform, 1000);
  const encounters::SceneResult m = encounters::run_encounters(multirate, 1000);
  std::printf("encounter scene 1000: %llu contacts, %llu encounters\n",
              static_cast<unsigned long long>(u.collisions), static_cast<unsigned long long>(u.encounters));
  ASSERT_GT(u.encounters, 5u);
  EXPECT_EQ(u.collisions, m.collisions);
  EXPECT_EQ(u.encounters, m.encounters);
  EXPECT_LE(u.encounters, u.collisions);
}

// A checkpoint taken between two bounces of an encounter (the pair apart, its encounter open)
// and restored into a fresh system continues bit for bit, counters included.
TEST(Encounters, RestartBetweenBouncesIsBitIdentical) {
  auto build = [](dem::DemSystem& dem) {
    add_head_on_pair(dem, 20e-6, 10e-6, 2e-9, 0.02);
    dem.set_drag(push_pairs_together(1, kPush_N));
    dem.initialise();
  };
  const dem::DemParameters q = testing::quiet_parameters(0.5);
  dem::DemSystem whole(q);
  build(whole);
  // run until the pair has bounced twice and is apart again
  PairWatch watch{0, 1};
  while (!(watch.onsets >= 2 && !watch.overlapping)) {
    whole.step(kDt);
    watch.look(whole);
  }
  const auto& c = whole.contacts().candidates();
  ASSERT_EQ(c.size(), 1u);
  ASSERT_FALSE(c[0].touching);
  ASSERT_EQ(c[0].encounter_contacts, 2u) << "the checkpoint holds an open encounter";
  io::BinaryArchive archive;
  dem::write_checkpoint_sections(whole, archive);
  const io::BinaryArchive read = io::BinaryArchive::parse(archive.serialise(), "memory");
  dem::DemSystem resumed(q);
  build(resumed);
  dem::read_checkpoint_sections(resumed, read, "memory");
  for (int s = 0; s < 20000; ++s) {
    whole.step(kDt);
    resumed.step(kDt);
  }
  EXPECT_GT(whole.counters().collisions, 3u);
  EXPECT_EQ(resumed.counters().collisions, whole.counters().collisions);
  EXPECT_EQ(resumed.counters().encounters, whole.counters().encounters);
  EXPECT_EQ(resumed.counters().encounters, 1u);
  for (Index i = 0; i < 2; ++i) {
    EXPECT_EQ(resumed.primaries().x_m[i], whole.primaries().x_m[i]);
    EXPECT_EQ(resumed.bodies().vx_m_per_s[i], whole.bodies().vx_m_per_s[i]);
  }
}

}  // namespace
}  // namespace afloc::flocs
