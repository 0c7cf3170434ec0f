// Short runs of whole scenes through the driver: extreme scenes run cleanly, and the reduced
// default scene flocculates (primaries conserved, no NaN, mean floc size rising, a measured
// collision efficiency between 0 and 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>

#include <unistd.h>
#include <sstream>

#include "app/case_definition.hpp"
#include "app/run_driver.hpp"
#include "io/case_schema.hpp"
#include "io/csv_reader.hpp"

namespace afloc::app {
namespace {

io::CsvTable run_text(const std::string& text, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("afloc_test_runs_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const io::Case c = io::parse_case(text, name + ".nml", case_schema());
  RunOptions o;
  o.output_directory = dir.string();
  o.quiet = true;
  std::ostringstream log;
  EXPECT_EQ(run_case(c, o, log), 0) << log.str();
  io::CsvTable t = io::read_csv(last_run_folder() + "/timeseries.csv");
  std::filesystem::remove_all(dir);
  return t;
}

void expect_finite(const io::CsvTable& t) {
  for (const auto& row : t.rows) {
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (t.columns[k] == "collision_efficiency" || t.columns[k] == "pressure_gradient_N_per_m3") continue;
      EXPECT_TRUE(std::isfinite(row[k])) << t.columns[k];
    }
  }
}

const char* kCoupledScene = R"(&run end_time_s = 1e-6 /
&domain length_m = 4e-5, width_m = 2e-5 /
&fluid bulk_velocity_m_per_s = 0.5 /
&particles count = COUNT /
&contact /
&drag /
&coalescence /
&fragmentation /
&coupling cells_x = 8, cells_y = 4 /
&output timeseries_interval_s = 2e-7 /
)";

std::string with_count(int n) {
  std::string s = kCoupledScene;
  s.replace(s.find("COUNT"), 5, std::to_string(n));
  return s;
}

TEST(SceneRuns, NoPrimariesRunsTheFlowAlone) {
  const io::CsvTable t = run_text(with_count(0), "none");
  ASSERT_EQ(t.rows.size(), 6u);
  expect_finite(t);
  for (const Real u : t.values("fluid_bulk_velocity_m_per_s")) EXPECT_NEAR(u, 0.5, 1e-6);
}

// An output interval that is not a multiple of dt_f (1e-7 s): each row is written at the end
// of the fluid step its time falls in, none is skipped, and no fluid step is cut.
TEST(SceneRuns, OutputsBetweenFluidStepsComeAtTheEndOfTheirStep) {
  std::string text = with_count(20);
  text.replace(text.find("timeseries_interval_s = 2e-7"), 28, "timeseries_interval_s = 2.5e-7");
  const io::CsvTable t = run_text(text, "offgrid");
  const std::size_t tc = t.column("time_s");
  // due at 0, 2.5, 5, 7.5, 10 (x 1e-7 s): written at 0, 3, 5, 8, 10
  const std::vector<Real> expected{0, 3e-7, 5e-7, 8e-7, 1e-6};
  ASSERT_EQ(t.rows.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(t.rows[k][tc], expected[k], 1e-18) << "row " << k;
}

// &coupling fluid_max_outer_iterations reaches the flow library: with 1 every fluid step takes one
// outer iteration; with the default the same scene's steps take more (the second is what checks
// convergence), so the column shows which limit ran.
TEST(SceneRuns, FluidMaxOuterIterationsLimitsEveryFluidStep) {
  std::string one = with_count(40);
  one.replace(one.find("cells_y = 4 /"), 13, "cells_y = 4, fluid_max_outer_iterations = 1 /");
  const io::CsvTable limited = run_text(one, "outer1");
  const io::CsvTable free = run_text(with_count(40), "outer50");
  expect_finite(limited);
  const std::vector<Real> n1 = limited.values("fluid_outer_iterations");
  const std::vector<Real> n50 = free.values("fluid_outer_iterations");
  ASSERT_EQ(n1.size(), 6u);
  for (std::size_t k = 1; k < n1.size(); ++k) EXPECT_EQ(n1[k], 1.0) << "row " << k;
  EXPECT_GT(*std::max_element(n50.begin() + 1, n50.end()), 1.0);
}

TEST(SceneRuns, OnePrimaryRuns) {
  const io::CsvTable t = run_text(with_count(1), "one");
  expect_finite(t);
  for (const Real n : t.values("floc_count")) EXPECT_EQ(n, 1.0);
}

TEST(SceneRuns, ReducedDefaultSceneFlocculates) {
  // the built-in default case, its first 30 us (of 400)
  const io::Case c = io::parse_case(default_case_text(), "default", case_schema());
  const auto dir = std::filesystem::temp_directory_path() / ("afloc_test_runs_default_short_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  RunOptions o;
  o.output_directory = dir.string();
  o.quiet = true;
  o.end_time_s = 3e-5;
  std::ostringstream log;
  ASSERT_EQ(run_case(c, o, log), 0) << log.str();
  const io::CsvTable t = io::read_csv(last_run_folder() + "/timeseries.csv");
  expect_finite(t);
  const auto flocs = t.values("floc_count");
  const auto mean = t.values("mean_primaries_per_floc");
  const auto radius = t.values("mean_floc_radius_over_Rp");
  const auto beta = t.values("collision_efficiency");
  // primaries conserved: flocs x mean primaries per floc = the primary count
  const Real n0 = flocs.front() * mean.front();
  EXPECT_EQ(n0, static_cast<Real>(c.integer("particles", "count")));
  for (std::size_t k = 0; k < flocs.size(); ++k) EXPECT_NEAR(flocs[k] * mean[k], n0, 1e-9 * n0);
  // mean floc size rising (about 1 -> 1.09 by 30 us)
  EXPECT_GT(mean.back(), 1.05 * mean.front());
  EXPECT_GT(radius.back(), radius.front());
  // measured collision efficiency: successes over attempts, in (0, 1]
  EXPECT_GT(beta.back(), 0.0);
  EXPECT_LE(beta.back(), 1.0);
  // Every success merged two flocs into one; a breakage splits one floc into two, or none
  // when the broken bond closed a loop. So the floc count lies between the primaries less
  // the successes and that plus the breakages; the weak bond of this scene breaks already.
  const Real successes = t.values("collision_successes").back();
  const Real breakages = t.values("breakages").back();
  EXPECT_GT(breakages, 0.0);
  EXPECT_GE(flocs.back(), flocs.front() - successes);
  EXPECT_LE(flocs.back(), flocs.front() - successes + breakages);
  std::filesystem::remove_all(dir);
}

// Missed contacts (docs/multirate.md) on the default scene, whose weak bonds break thousands of
// times per 0.1 ms. Two defects made it count some, each caught by one of these runs:
// - seed 14 to 70 us: a floc that split in the fine steps under a sub-step, at a bond whose
//   primaries overlap, left two touching fragments whose pair enters the contact list only at
//   its next rebuild (ContactList::carry_touching); the next sub-step's reach test ran on that
//   incomplete list, the fragments flew on as free bodies and ended in contact (one missed
//   contact at 66.94 us). The sub-steps now rebuild an invalid list before their reach test.
// - seed 1 to 65 us: the count ran after the end state's fragmentation, so the touching parts
//   of a floc split there, still listed as a pair since a merge, counted as missed (one at
//   59.2 us; 55 over the case's 0.4 ms). It now counts the flights' contacts, before the split.
TEST(SceneRuns, DefaultSceneWithSplitsInSubStepsMissesNoContact) {
  for (const auto& [seed, end] : {std::pair<std::string, std::string>{"14", "7.0e-5"}, {"1", "6.5e-5"}}) {
    SCOPED_TRACE("seed " + seed);
    std::string text = default_case_text();
    for (const auto& [from, to] :
         {std::pair<std::string, std::string>{"count = 600, seed = 1", "count = 600, seed = " + seed},
          {"end_time_s = 4.0e-4", "end_time_s = " + end}}) {
      ASSERT_NE(text.find(from), std::string::npos) << from;
      text.replace(text.find(from), from.size(), to);
    }
    const io::CsvTable t = run_text(text, "default_seed" + seed);
    EXPECT_GT(t.values("breakages").back(), 500.0);  // the splits happen, by the hundred
    EXPECT_GT(t.values("macro_steps").back(), 0.0);  // the multi-rate integrator ran
    EXPECT_EQ(t.values("missed_contacts").back(), 0.0);
  }
}

}  // namespace
}  // namespace afloc::app
