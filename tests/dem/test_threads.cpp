// Threads of the DEM passes (dem/parallel.hpp): a run on two threads gives the same state as
// on one, bit for bit. The scenes are small (150 primaries), so the threshold below which a
// pass stays serial is lowered to 8 elements: every threaded pass runs on two threads here.
// Compared: the whole checkpoint of the DEM (every primary and body array, the contact list
// with its histories, the clock and counters) and of its modules (fluid state, drag caches,
// bond graph), and the floc counters.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>

#include <unistd.h>

#include "app/case_definition.hpp"
#include "app/run_driver.hpp"
#include "app/scene_setup.hpp"
#include "coupling/coupled_flow.hpp"
#include "coupling/scene_stepper.hpp"
#include "dem/dem_checkpoint.hpp"
#include "dem/parallel.hpp"
#include "flocs/floc_state.hpp"
#include "io/binary_archive.hpp"
#include "io/case_schema.hpp"
#include "io/csv_reader.hpp"

namespace afloc::dem {
namespace {

// Restores the process-wide settings whatever a test does.
struct ThreadSettings {
  int threads = parallel::threads();
  Index min_items = parallel::min_items();
  ~ThreadSettings() {
    parallel::set_threads(threads);
    parallel::set_min_items(min_items);
  }
};

constexpr Index kLowThreshold = 8;

// 300 primaries at an area fraction of 0.3 in a strong uniform shear (1e6 1/s) between two
// walls: contacts, wall contacts, merges and breakages within 1 us.
const char* kShearScene = R"(&run end_time_s = 1e-6 /
&domain length_m = 4e-5, width_m = 2e-5, lower_boundary = 'wall', upper_boundary = 'wall' /
&fluid prescribed_profile = 'uniform_shear', shear_rate_1_per_s = 1e6 /
&particles count = 300, seed = 7, integrator = 'uniform' /
&contact /
&drag /
&coalescence /
&fragmentation /
)";

// The same primaries in the two-way coupled half channel (the paper's setup, scaled down).
const char* kCoupledScene = R"(&run end_time_s = 1e-6 /
&domain length_m = 4e-5, width_m = 2e-5 /
&fluid bulk_velocity_m_per_s = 3.0 /
&particles count = 300, seed = 7, integrator = 'uniform' /
&contact /
&drag /
&coalescence /
&fragmentation /
&coupling cells_x = 8, cells_y = 4 /
)";

std::string with_integrator(const char* scene, const std::string& integrator) {
  std::string s = scene;
  const std::string key = "integrator = 'uniform'";
  s.replace(s.find(key), key.size(), "integrator = '" + integrator + "', macro_step_s = 1e-7");
  return s;
}

struct Outcome {
  std::string state;  // the checkpoint sections of the DEM and its modules
  DemCounters dem;
  flocs::FlocStatistics flocs;
  Index bodies = 0;
};

Outcome run_scene(const std::string& text, int threads) {
  parallel::set_threads(threads);
  parallel::set_min_items(kLowThreshold);
  const io::Case c = io::parse_case(text, "threads.nml", app::case_schema());
  app::Scene scene = app::build_scene(c);
  DemSystem& dem = *scene.dem;
  const Real end = app::read_case_config(c).run.end_time_s;
  coupling::SceneStepper stepper(dem, scene.coupled_flow, scene.fluid_time_step_s, end);
  stepper.start();
  stepper.advance_to(end);
  io::BinaryArchive a;
  write_checkpoint_sections(dem, a);
  auto put = [&](const char* name, const CheckpointedModule* m) {
    if (m != nullptr) a.add_payload(name, m->checkpoint_state());
  };
  put("fluid", dem.fluid());
  put("drag", dem.drag());
  put("coalescence", dem.coalescence());
  put("fragmentation", dem.fragmentation());
  Outcome o;
  o.state = a.serialise();
  o.dem = dem.counters();
  if (scene.flocs) o.flocs = scene.flocs->statistics();
  o.bodies = dem.bodies().size();
  return o;
}

void expect_identical(const Outcome& one, const Outcome& two) {
  EXPECT_EQ(one.bodies, two.bodies);
  EXPECT_EQ(one.dem.steps, two.dem.steps);
  EXPECT_EQ(one.dem.collisions, two.dem.collisions);
  EXPECT_EQ(one.dem.wall_collisions, two.dem.wall_collisions);
  EXPECT_EQ(one.dem.touching, two.dem.touching);
  EXPECT_EQ(one.dem.macro_steps, two.dem.macro_steps);
  EXPECT_EQ(one.dem.fine_body_steps, two.dem.fine_body_steps);
  EXPECT_EQ(one.dem.fine_body_macro_steps, two.dem.fine_body_macro_steps);
  EXPECT_EQ(one.dem.sub_step_flights, two.dem.sub_step_flights);
  EXPECT_EQ(one.dem.missed_contacts, two.dem.missed_contacts);
  EXPECT_EQ(one.flocs.collision_attempts, two.flocs.collision_attempts);
  EXPECT_EQ(one.flocs.collision_successes, two.flocs.collision_successes);
  EXPECT_EQ(one.flocs.breakages, two.flocs.breakages);
  ASSERT_EQ(one.state.size(), two.state.size());
  if (one.state != two.state) {
    std::size_t k = 0;
    while (one.state[k] == two.state[k]) ++k;
    ADD_FAILURE() << "the states differ from byte " << k << " of " << one.state.size();
  }
}

// The scene did what the threaded passes must get right: contacts (the serial contact pass
// between threaded ones), merges and splits (bodies renumbered between passes).
void expect_busy(const Outcome& o, bool walls_and_breakages) {
  std::cout << "collisions " << o.dem.collisions << ", wall collisions " << o.dem.wall_collisions
            << ", merges " << o.flocs.collision_successes << ", breakages " << o.flocs.breakages
            << ", bodies " << o.bodies << ", fine body-steps " << o.dem.fine_body_steps << "\n";
  EXPECT_GT(o.dem.collisions, 20u);
  EXPECT_GT(o.flocs.collision_successes, 5u);
  if (walls_and_breakages) {
    EXPECT_GT(o.dem.wall_collisions, 0u);
    EXPECT_GT(o.flocs.breakages, 0u);
  }
}

TEST(Threads, TwoThreadsShareABlockedPass) {
  if (!parallel::available()) GTEST_SKIP() << "built without OpenMP: one thread only";
  ThreadSettings keep;
  EXPECT_EQ(parallel::set_threads(2), 2);
  parallel::set_min_items(kLowThreshold);
  std::vector<int> owner(1000, -1);
  parallel::blocks_with_slot(1000, [&](Index b, Index e, int slot) {
    for (Index i = b; i < e; ++i) owner[static_cast<std::size_t>(i)] = slot;
    // a pass called from inside a threaded pass stays on its thread
    EXPECT_FALSE(parallel::on(1000));
  });
  // two contiguous blocks, thread 0 first: the partition is fixed
  EXPECT_EQ(owner.front(), 0);
  EXPECT_EQ(owner.back(), 1);
  EXPECT_EQ(std::set<int>(owner.begin(), owner.end()).size(), 2u);
  for (std::size_t i = 1; i < owner.size(); ++i) EXPECT_LE(owner[i - 1], owner[i]);
  // below the threshold, one thread
  parallel::set_min_items(2000);
  EXPECT_FALSE(parallel::on(1000));
  // 0 is every core
  EXPECT_EQ(parallel::set_threads(0), parallel::cores());
}

TEST(Threads, MaxOverBlocksIsTheSerialMax) {
  ThreadSettings keep;
  std::vector<Real> v(5001);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::sin(Real(0.37) * static_cast<Real>(i));
  auto max_of = [&](Index b, Index e) {
    Real m = -INFINITY;
    for (Index i = b; i < e; ++i) m = std::max(m, v[static_cast<std::size_t>(i)]);
    return m;
  };
  parallel::set_min_items(kLowThreshold);
  parallel::set_threads(1);
  const Real one = parallel::max_over_blocks(5001, Real(-3), max_of);
  parallel::set_threads(2);
  EXPECT_EQ(parallel::max_over_blocks(5001, Real(-3), max_of), one);
  EXPECT_EQ(parallel::max_over_blocks(0, Real(-3), max_of), Real(-3));
}

// Runs the scene on one and on two threads: both busy enough and identical; returns the first.
Outcome expect_identical_on_two_threads(const std::string& scene, bool walls_and_breakages) {
  const Outcome one = run_scene(scene, 1);
  const Outcome two = run_scene(scene, 2);
  expect_busy(one, walls_and_breakages);
  expect_identical(one, two);
  return one;
}

TEST(Threads, UniformStepWithFlocsIsIdenticalOnTwoThreads) {
  ThreadSettings keep;
  const Outcome one = expect_identical_on_two_threads(kShearScene, true);
}

TEST(Threads, MultirateWithFlocsIsIdenticalOnTwoThreads) {
  ThreadSettings keep;
  const std::string scene = with_integrator(kShearScene, "multirate");
  const Outcome one = expect_identical_on_two_threads(scene, true);
  EXPECT_GE(one.dem.macro_steps, 10u);
  EXPECT_GT(one.dem.fine_body_steps, 1000u);  // fine-step groups above the threshold
  EXPECT_EQ(one.dem.missed_contacts, 0u);
}

// The options for late states (docs/multirate.md): the held fluid sample of flocs, the scaled
// sub-step margin and the heavy clusters' pass, which runs whenever its option is on (here its
// clusters all keep dt_p: the flocs of this scene are small).
TEST(Threads, MultirateWithTheLateStateOptionsIsIdenticalOnTwoThreads) {
  ThreadSettings keep;
  std::string scene = with_integrator(kShearScene, "multirate");
  const std::string key = "macro_step_s = 1e-7";
  scene.replace(scene.find(key), key.size(),
                key + ", fine_step_fluid_hold = 10, fine_step_multiple_max = 20, sub_step_margin = 'scaled'");
  const Outcome one = expect_identical_on_two_threads(scene, true);
  EXPECT_GT(one.dem.fine_body_steps, 1000u);
  EXPECT_EQ(one.dem.missed_contacts, 0u);
}

TEST(Threads, CoupledRunIsIdenticalOnTwoThreads) {
  ThreadSettings keep;
  const Outcome one = expect_identical_on_two_threads(kCoupledScene, false);
}

TEST(Threads, CoupledMultirateRunIsIdenticalOnTwoThreads) {
  ThreadSettings keep;
  const std::string scene = with_integrator(kCoupledScene, "multirate");
  const Outcome one = expect_identical_on_two_threads(scene, false);
}

// Re-sorts of the stores (&particles resort_interval_rebuilds): the renumbered state of every
// module and the selections rebuilt after them are the same on two threads.
std::string with_resorts(std::string s) {
  const std::string key = "&particles ";
  s.insert(s.find(key) + key.size(), "resort_interval_rebuilds = 2, ");
  return s;
}

TEST(Threads, UniformStepWithResortsIsIdenticalOnTwoThreads) {
  ThreadSettings keep;
  const Outcome one = expect_identical_on_two_threads(with_resorts(kShearScene), true);
  EXPECT_GT(one.dem.resorts, 5u);
}

TEST(Threads, MultirateWithResortsIsIdenticalOnTwoThreads) {
  ThreadSettings keep;
  const Outcome one = expect_identical_on_two_threads(with_resorts(with_integrator(kShearScene, "multirate")), true);
  EXPECT_GT(one.dem.resorts, 5u);
}

TEST(Threads, CoupledRunWithResortsIsIdenticalOnTwoThreads) {
  ThreadSettings keep;
  const Outcome one = expect_identical_on_two_threads(with_resorts(kCoupledScene), false);
  EXPECT_GT(one.dem.resorts, 5u);
}

// The hydrodynamic torque (&drag hydrodynamic_torque) adds the fluid's rotation to the threaded
// sampling (the range samplers) and its torque to the threaded dense force sums.
std::string with_torque(std::string s) {
  const std::string from = "&drag /";
  s.replace(s.find(from), from.size(), "&drag hydrodynamic_torque = 'stokes_rotlet' /");
  return s;
}

TEST(Threads, CoupledRunWithHydrodynamicTorqueIsIdenticalOnTwoThreads) {
  ThreadSettings keep;
  const std::string scene = with_torque(kCoupledScene);
  const Outcome one = expect_identical_on_two_threads(scene, false);
  // and the torque changed the run (it is on)
  const Outcome without = run_scene(kCoupledScene, 1);
  EXPECT_NE(one.state, without.state);
}

TEST(Threads, MultirateWithHydrodynamicTorqueIsIdenticalOnTwoThreads) {
  ThreadSettings keep;
  const std::string scene = with_torque(with_integrator(kShearScene, "multirate"));
  const Outcome one = expect_identical_on_two_threads(scene, true);
}

// A run checkpointed on one thread and resumed on two equals the uninterrupted run on one:
// the thread count is not part of the checkpoint's case identity.
TEST(Threads, CheckpointOnOneThreadResumesOnTwo) {
  ThreadSettings keep;
  parallel::set_min_items(kLowThreshold);  // run_case sets the thread count, not the threshold
  const auto root = std::filesystem::temp_directory_path() /
                    ("afloc_test_threads_" + std::to_string(::getpid()));
  std::filesystem::remove_all(root);
  std::string text = kCoupledScene;
  text += "&output timeseries_interval_s = 1e-7, snapshot_interval_s = 5e-7, psd_interval_s = 5e-7 /\n"
          "&checkpoint interval_s = 4e-7 /\n";
  auto run = [&](app::RunOptions o, const std::string& dir, int status) {
    o.output_directory = dir;
    o.quiet = true;
    const io::Case c = o.restart_folder
                           ? io::load_case(*o.restart_folder + "/case_resolved.nml", app::case_schema())
                           : io::parse_case(text, "threads.nml", app::case_schema());
    std::ostringstream log;
    EXPECT_EQ(app::run_case(c, o, log), status) << log.str();
    return app::last_run_folder();
  };
  app::RunOptions whole;
  whole.threads = 1;
  const io::CsvTable a = io::read_csv(run(whole, (root / "whole").string(), 0) + "/timeseries.csv");

  app::RunOptions first;
  first.threads = 1;
  first.stop_at_s = 0.53e-6;  // between outputs and checkpoints
  const std::string folder = run(first, (root / "split").string(), 2);
  app::RunOptions second;
  second.threads = 2;
  second.restart_folder = folder;
  run(second, (root / "split").string(), 0);
  EXPECT_EQ(parallel::threads(), parallel::available() ? 2 : 1);
  const io::CsvTable b = io::read_csv(folder + "/timeseries.csv");
  // the manifest records the threads of the (resumed) run
  std::ifstream manifest(folder + "/manifest.json");
  std::stringstream m;
  m << manifest.rdbuf();
  EXPECT_NE(m.str().find(parallel::available() ? "\"threads\": 2" : "\"threads\": 1"), std::string::npos);

  ASSERT_EQ(a.rows.size(), b.rows.size());
  const std::size_t wall = a.column("wall_time_s");
  int compared = 0;
  for (std::size_t r = 0; r < a.rows.size(); ++r) {
    for (std::size_t k = 0; k < a.columns.size(); ++k) {
      if (k == wall || (std::isnan(a.rows[r][k]) && std::isnan(b.rows[r][k]))) continue;
      EXPECT_EQ(a.rows[r][k], b.rows[r][k]) << a.columns[k] << " at row " << r;
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(a.values("collision_successes").back(), 0.0);
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace afloc::dem
