// A run stopped and restarted from its checkpoint gives the same time series as the
// uninterrupted run, bit for bit (every column but the wall time).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>
#include <sstream>

#include "app/case_definition.hpp"
#include "app/run_driver.hpp"
#include "io/case_schema.hpp"
#include "io/csv_reader.hpp"

namespace afloc::app {
namespace {

const char* kScene = R"(&run end_time_s = 3e-6 /
&domain length_m = 4e-5, width_m = 2e-5 /
&fluid bulk_velocity_m_per_s = 1.0 /
&particles count = 150, integrator = 'uniform' /
&contact /
&drag /
&coalescence /
&fragmentation /
&coupling cells_x = 8, cells_y = 4 /
&output timeseries_interval_s = 2e-7, snapshot_interval_s = 1e-6, psd_interval_s = 1e-6 /
&checkpoint interval_s = 1e-6 /
)";

io::CsvTable run(const RunOptions& base, const std::string& dir, int expected_status,
                 std::string* folder = nullptr, const char* scene = kScene) {
  RunOptions o = base;
  o.output_directory = dir;
  o.quiet = true;
  const io::Case c = o.restart_folder ? io::load_case(*o.restart_folder + "/case_resolved.nml", case_schema())
                                      : io::parse_case(scene, "restart.nml", case_schema());
  std::ostringstream log;
  EXPECT_EQ(run_case(c, o, log), expected_status) << log.str();
  if (folder) *folder = last_run_folder();
  return io::read_csv(last_run_folder() + "/timeseries.csv");
}

// Every value of every row but the wall time, bit for bit.
void expect_same_series(const io::CsvTable& whole, const io::CsvTable& resumed) {
  ASSERT_EQ(resumed.rows.size(), whole.rows.size());
  const std::size_t wall = whole.column("wall_time_s");
  int compared = 0;
  for (std::size_t r = 0; r < whole.rows.size(); ++r) {
    for (std::size_t k = 0; k < whole.columns.size(); ++k) {
      if (k == wall) continue;
      const Real a = whole.rows[r][k], b = resumed.rows[r][k];
      if (std::isnan(a) && std::isnan(b)) continue;
      EXPECT_EQ(a, b) << whole.columns[k] << " at row " << r;
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(Restart, StoppedAndResumedRunEqualsTheUninterruptedRun) {
  const auto root = std::filesystem::temp_directory_path() / ("afloc_test_restart_" + std::to_string(::getpid()));
  std::filesystem::remove_all(root);
  const io::CsvTable whole = run({}, (root / "whole").string(), 0);

  RunOptions first;
  first.stop_at_s = 1.3e-6;  // between outputs and fluid steps' multiples of 2e-7
  std::string folder;
  run(first, (root / "split").string(), 2, &folder);
  RunOptions second;
  second.restart_folder = folder;
  const io::CsvTable resumed = run(second, (root / "split").string(), 0);

  expect_same_series(whole, resumed);
  // and the scene did something worth restarting: collisions and merges happened
  EXPECT_GT(whole.values("collision_successes").back(), 0.0);

  // A run that ended (as after a crash) at a periodic checkpoint, which falls on output times
  // (a time-series row, a snapshot, a PSD), resumed from that checkpoint to the end.
  RunOptions shorter;
  shorter.end_time_s = 1e-6;
  std::string folder2;
  run(shorter, (root / "periodic").string(), 0, &folder2);
  RunOptions resume;
  resume.restart_folder = folder2;
  resume.end_time_s = 3e-6;
  expect_same_series(whole, run(resume, (root / "periodic").string(), 0));
  // the resumed run continued the PSD numbering instead of overwriting the snapshot at 1e-6
  EXPECT_TRUE(std::filesystem::exists(folder2 + "/psd/psd_000003.csv"));
  std::filesystem::remove_all(root);
}

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A branch of the same case (docs/checkpoint.md "Branches") is the uninterrupted run in a new
// folder: its time series, its PSD files (the source's up to the checkpoint, copied, then its
// own) and its floc event log, so that `compare` on a branch reads the whole history.
TEST(Restart, BranchCarriesThePsdFilesAndTheEventLogOfItsSource) {
  namespace fs = std::filesystem;
  const auto root = fs::temp_directory_path() / ("afloc_test_branch_history_" + std::to_string(::getpid()));
  fs::remove_all(root);
  std::string whole_folder, source, branch;
  const io::CsvTable whole = run({}, (root / "whole").string(), 0, &whole_folder);
  RunOptions first;
  first.stop_at_s = 1.3e-6;  // between PSD times (1e-6 s apart)
  run(first, (root / "source").string(), 2, &source);
  const std::string source_events = file_text(fs::path(source) / "floc_events.csv");
  RunOptions from;
  from.branch_from = source;
  const io::CsvTable branched = run(from, (root / "branch").string(), 0, &branch);
  ASSERT_NE(branch, source);
  expect_same_series(whole, branched);
  const auto psd_files = [](const std::string& folder) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(fs::path(folder) / "psd")) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  };
  const std::vector<std::string> names = psd_files(whole_folder);
  ASSERT_EQ(names.size(), 4u);  // t = 0, 1, 2, 3 us
  EXPECT_EQ(psd_files(branch), names);
  for (const auto& n : names) {
    EXPECT_EQ(file_text(fs::path(branch) / "psd" / n), file_text(fs::path(whole_folder) / "psd" / n)) << n;
  }
  const std::string events = file_text(fs::path(whole_folder) / "floc_events.csv");
  const auto lines = [](const std::string& text) { return std::count(text.begin(), text.end(), '\n'); };
  // collisions were logged before the checkpoint and after it
  EXPECT_GT(lines(source_events), 1);
  EXPECT_GT(lines(events), lines(source_events));
  EXPECT_EQ(file_text(fs::path(branch) / "floc_events.csv"), events);
  // the source is left as it was
  EXPECT_EQ(psd_files(source).size(), 2u);
  EXPECT_EQ(file_text(fs::path(source) / "floc_events.csv"), source_events);
  fs::remove_all(root);
}

// The same with the multi-rate integrator: a checkpoint at a macro-step boundary carries all
// of its state.
std::string multirate_scene() {
  std::string s = kScene;
  const std::string from = "integrator = 'uniform'";
  s.replace(s.find(from), from.size(), "integrator = 'multirate'");
  return s;
}

// A run of `scene` stopped at 1.3e-6 s and resumed equals the uninterrupted run; returns the latter.
io::CsvTable expect_restart_equals_whole_run(const std::string& scene, const std::string& name) {
  const auto root = std::filesystem::temp_directory_path() / ("afloc_test_restart_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(root);
  const io::CsvTable whole = run({}, (root / "whole").string(), 0, nullptr, scene.c_str());
  RunOptions first;
  first.stop_at_s = 1.3e-6;
  std::string folder;
  run(first, (root / "split").string(), 2, &folder, scene.c_str());
  RunOptions second;
  second.restart_folder = folder;
  const io::CsvTable resumed = run(second, (root / "split").string(), 0, nullptr, scene.c_str());
  expect_same_series(whole, resumed);
  EXPECT_GT(whole.values("collision_successes").back(), 0.0);
  std::filesystem::remove_all(root);
  return whole;
}

TEST(Restart, MultirateRunStoppedAndResumedEqualsTheUninterruptedRun) {
  const io::CsvTable whole = expect_restart_equals_whole_run(multirate_scene(), "multirate");
  EXPECT_GT(whole.values("macro_steps").back(), 0.0);
  EXPECT_EQ(whole.values("missed_contacts").back(), 0.0);
}

// The semi-implicit exchange and the BDF2 fluid scheme (docs/coupling.md) carry more state
// across a checkpoint: the exchange's velocity history and drag caches, the fluid's second
// time level.
std::string with_coupling_keys(const std::string& keys) {
  std::string scene = kScene;
  const std::string from = "&coupling cells_x = 8, cells_y = 4 /";
  scene.replace(scene.find(from), from.size(), "&coupling cells_x = 8, cells_y = 4, " + keys + " /");
  return scene;
}

TEST(Restart, Bdf2FluidStoppedAndResumedEqualsTheUninterruptedRun) {
  expect_restart_equals_whole_run(with_coupling_keys("fluid_time_scheme = 'bdf2'"), "bdf2");
}

TEST(Restart, SemiImplicitExchangeStoppedAndResumedEqualsTheUninterruptedRun) {
  expect_restart_equals_whole_run(with_coupling_keys("exchange = 'semi_implicit'"), "semi_implicit");
}

// The hydrodynamic torque (&drag hydrodynamic_torque) samples the fluid's rotation before each
// use, so it carries no state of its own: both integrators still resume bit for bit.
std::string with_torque(std::string scene) {
  const std::string from = "&drag /";
  scene.replace(scene.find(from), from.size(), "&drag hydrodynamic_torque = 'stokes_rotlet' /");
  return scene;
}

TEST(Restart, HydrodynamicTorqueUniformRunStoppedAndResumedEqualsTheUninterruptedRun) {
  expect_restart_equals_whole_run(with_torque(kScene), "torque_uniform");
}

TEST(Restart, HydrodynamicTorqueMultirateRunStoppedAndResumedEqualsTheUninterruptedRun) {
  expect_restart_equals_whole_run(with_torque(multirate_scene()), "torque_multirate");
}

}  // namespace
}  // namespace afloc::app
