// The contact list across merges (dem/contact_list.hpp): a merge leaves the list valid (the
// pairs between the two bodies become pairs inside one, which its users skip) and no rebuild
// follows; a split still rebuilds it. Checked:
//   - a run that keeps its list across merges gives, bit for bit, a run with fresh lists (the
//     uniform step: rebuilt after every step in which bodies merged, what the code did before;
//     the multi-rate integrator: rebuilt at every macro step): the same motion and the same
//     floc counters, with fewer rebuilds;
//   - a split starts the listed pairs between its parts afresh, and the rebuild then lists
//     the pairs it exposed, with carry_touching's pairs in contact;
//   - the count of merged primaries that triggers a rebuild survives a checkpoint.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "app/case_config.hpp"
#include "app/case_definition.hpp"
#include "app/scene_setup.hpp"
#include "dem/body_merge.hpp"
#include "dem/dem_checkpoint.hpp"
#include "dem/dem_system.hpp"
#include "flocs/floc_state.hpp"
#include "io/binary_archive.hpp"
#include "io/case_schema.hpp"

namespace afloc::dem {
namespace {

// The shear scene of test_threads.cpp (300 primaries, area fraction 0.3, 1e6 1/s between two
// walls): 111 merges and 9 breakages in 1 us. No re-sorts, so that the stores keep one order.
std::string shear_scene(const std::string& integrator) {
  return R"(&run end_time_s = 1e-6 /
&domain length_m = 4e-5, width_m = 2e-5, lower_boundary = 'wall', upper_boundary = 'wall' /
&fluid prescribed_profile = 'uniform_shear', shear_rate_1_per_s = 1e6 /
&particles count = 300, seed = 7, resort_interval_rebuilds = 0, integrator = ')" +
         integrator + R"(' /
&contact /
&drag /
&coalescence /
&fragmentation /
)";
}

struct Outcome {
  // the motion: every primary's position and every body's state (the checkpoint's primaries
  // section also holds the list's build positions, which differ by design)
  std::vector<Real> primaries, bodies;
  DemCounters dem;
  flocs::FlocStatistics flocs;
  std::uint64_t rebuilds = 0;
};

// Runs the scene to its end in steps of the integrator (dt_p or the macro step). With
// `fresh_lists`, the uniform step marks its list stale after every step that merged (what the
// code did before: a split marks it so itself), and the multi-rate integrator after every
// macro step (every macro step then starts from a list built afresh).
Outcome run(const std::string& text, bool fresh_lists) {
  const io::Case c = io::parse_case(text, "merges.nml", app::case_schema());
  app::Scene scene = app::build_scene(c);
  DemSystem& dem = *scene.dem;
  const app::CaseConfig config = app::read_case_config(c);
  const bool multirate = dem.parameters().integrator == Integrator::multirate;
  const Real dt = multirate ? dem.parameters().multirate.macro_step_s : dem.parameters().time_step_s;
  const int steps = static_cast<int>(std::lround(config.run.end_time_s / dt));
  dem.initialise();
  for (int k = 0; k < steps; ++k) {
    const std::uint64_t generation = dem.bodies().generation();
    if (multirate) {
      dem.macro_step(dt);
    } else {
      dem.step(dt);
    }
    if (fresh_lists && (multirate || dem.bodies().generation() != generation)) dem.contacts().invalidate();
  }
  Outcome o;
  const PrimaryStore& p = dem.primaries();
  for (Index i = 0; i < p.size(); ++i) o.primaries.insert(o.primaries.end(), {p.x_m[i], p.y_m[i]});
  const BodyStore& b = dem.bodies();
  for (Index k = 0; k < b.size(); ++k) {
    o.bodies.insert(o.bodies.end(), {b.x_m[k], b.y_m[k], b.vx_m_per_s[k], b.vy_m_per_s[k],
                                     b.omega_rad_per_s[k], static_cast<Real>(b.count[k]),
                                     static_cast<Real>(b.first[k])});
  }
  o.dem = dem.counters();
  o.flocs = scene.flocs->statistics();
  o.rebuilds = dem.contacts().rebuilds();
  return o;
}

void expect_same_run(const Outcome& kept, const Outcome& rebuilt) {
  EXPECT_EQ(kept.dem.collisions, rebuilt.dem.collisions);
  EXPECT_EQ(kept.dem.encounters, rebuilt.dem.encounters);
  EXPECT_EQ(kept.dem.wall_collisions, rebuilt.dem.wall_collisions);
  EXPECT_EQ(kept.dem.touching, rebuilt.dem.touching);
  EXPECT_EQ(kept.dem.missed_contacts, rebuilt.dem.missed_contacts);
  EXPECT_EQ(kept.dem.fine_body_steps, rebuilt.dem.fine_body_steps);
  EXPECT_EQ(kept.flocs.collision_attempts, rebuilt.flocs.collision_attempts);
  EXPECT_EQ(kept.flocs.collision_successes, rebuilt.flocs.collision_successes);
  EXPECT_EQ(kept.flocs.breakages, rebuilt.flocs.breakages);
  EXPECT_EQ(kept.flocs.splits, rebuilt.flocs.splits);
  EXPECT_TRUE(kept.primaries == rebuilt.primaries) << "the primaries differ";
  EXPECT_TRUE(kept.bodies == rebuilt.bodies) << "the bodies differ";
  // the scene does merge and split, and keeping the list saves the rebuilds that followed
  EXPECT_GT(kept.flocs.collision_successes, 50u);
  EXPECT_GT(kept.flocs.splits, 3u);
  EXPECT_LT(kept.rebuilds, rebuilt.rebuilds);
}

TEST(ContactListAcrossMerges, UniformStepKeepsTheListAndTheRun) {
  const Outcome kept = run(shear_scene("uniform"), false);
  const Outcome rebuilt = run(shear_scene("uniform"), true);
  expect_same_run(kept, rebuilt);
}

// The multi-rate integrator merges inside its fine steps, where a test cannot mark the list
// stale; the reference run instead starts every macro step from a fresh list (18 rebuilds in
// 10 macro steps against 15), which takes the pairs inside bodies out at each of them.
TEST(ContactListAcrossMerges, MultirateKeepsTheListAndTheRun) {
  const Outcome kept = run(shear_scene("multirate"), false);
  const Outcome rebuilt = run(shear_scene("multirate"), true);
  expect_same_run(kept, rebuilt);
}

// Three primaries in a row, touching pairwise, joined into one body and split again.
struct Row {
  DemSystem dem;
  explicit Row(const DemParameters& q) : dem(q) {
    for (int k = 0; k < 3; ++k) dem.add_primary(10e-6 + 1.9e-6 * k, 10e-6, 1e-6, 1200, 0, 0);
    dem.initialise();
  }
  const ContactCandidate* pair(Index i, Index j) const {
    for (const ContactCandidate& c : dem.contacts().candidates())
      if (c.i == i && c.j == j) return &c;
    return nullptr;
  }
};

DemParameters row_parameters() {
  DemParameters q;
  q.domain.length_m = 4e-5;
  q.domain.width_m = 2e-5;
  return q;
}

TEST(ContactListAcrossMerges, AMergeKeepsTheListAndASplitStartsItsPairsAfresh) {
  Row row(row_parameters());
  DemSystem& dem = row.dem;
  ASSERT_TRUE(dem.contacts().valid());
  const std::uint64_t rebuilds = dem.contacts().rebuilds();
  (void)join_bodies(dem, 0, 1);
  (void)join_bodies(dem, 0, 1);  // one body of the three primaries
  ASSERT_EQ(dem.bodies().count[0], 3);
  EXPECT_TRUE(dem.contacts().valid());
  EXPECT_EQ(dem.contacts().rebuilds(), rebuilds);
  // the pairs that the merges put inside the body are still listed: give them a history
  for (ContactCandidate& c : dem.contacts().candidates()) {
    c.touching = true;
    c.tangential_overlap_m = 1e-9;
    c.encounter_contacts = 5;
  }
  const Index part[] = {2};
  const Index n = split_off_primaries(dem, 0, part);
  EXPECT_FALSE(dem.contacts().valid());
  EXPECT_EQ(dem.primaries().body[2], n);
  const ContactCandidate* inside = row.pair(0, 1);  // still inside body 0: left as it was
  const ContactCandidate* across = row.pair(1, 2);  // between body 0 and the new body n
  ASSERT_NE(inside, nullptr);
  ASSERT_NE(across, nullptr);
  EXPECT_EQ(inside->encounter_contacts, 5u);
  EXPECT_FALSE(across->touching);
  EXPECT_EQ(across->tangential_overlap_m, 0);
  EXPECT_EQ(across->encounter_contacts, 0u);
  // The primaries overlap (1.9 um apart, radii 1 um): the split carries their contact, and
  // the rebuild lists the pair in contact, in an encounter begun, and drops the pair inside.
  dem.contacts().carry_touching(2, 1);
  dem.contacts().rebuild(dem.primaries(), dem.domain());
  EXPECT_EQ(row.pair(0, 1), nullptr);
  across = row.pair(1, 2);
  ASSERT_NE(across, nullptr);
  EXPECT_TRUE(across->touching);
  EXPECT_EQ(across->encounter_contacts, 1u);
  EXPECT_EQ(across->tangential_overlap_m, 0);
  EXPECT_TRUE(dem.contacts().carried().empty());
}

// The count of primaries merged since the last rebuild decides when the list is rebuilt, and
// so (with re-sorts on) the order of the force sums: a restart must resume it.
TEST(ContactListAcrossMerges, TheMergedCountSurvivesACheckpoint) {
  Row row(row_parameters());
  (void)join_bodies(row.dem, 0, 1);
  (void)join_bodies(row.dem, 0, 1);
  ASSERT_EQ(row.dem.contacts().merged_since_rebuild(), 2u);  // one primary at each merge
  io::BinaryArchive a;
  write_checkpoint_sections(row.dem, a);
  Row resumed(row_parameters());
  ASSERT_EQ(resumed.dem.contacts().merged_since_rebuild(), 0u);
  read_checkpoint_sections(resumed.dem, a, "merged.ckpt");
  EXPECT_EQ(resumed.dem.contacts().merged_since_rebuild(), 2u);
  // and 2 of 3 primaries is more than a sixteenth: the next step rebuilds
  EXPECT_TRUE(resumed.dem.contacts().crowded(resumed.dem.primaries().size()));
  resumed.dem.step(resumed.dem.parameters().time_step_s);
  EXPECT_EQ(resumed.dem.contacts().merged_since_rebuild(), 0u);
}

}  // namespace
}  // namespace afloc::dem
