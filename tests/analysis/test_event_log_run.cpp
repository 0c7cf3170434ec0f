// The DEM's event log of a small seeded run, replayed: its counts equal the DEM's own counters
// (timeseries.csv), the measured kernels times their exposures give those counts back, and the
// replayed population equals every PSD snapshot the run wrote, floc size by floc size.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include <unistd.h>

#include "analysis/measured_kernels.hpp"
#include "app/case_definition.hpp"
#include "app/run_driver.hpp"
#include "io/case_schema.hpp"

namespace afloc::analysis {
namespace {

// Weak bonds (1e-9 N instead of Table 2's 2.76e-7 N) so that flocs break within the short run.
// 300 primaries in 40 um x 20 um for 10 us (1e5 DEM steps, ~1.2 s): 56 collisions (42 coalesced)
// and 21 breaks at the time of writing.
const char* kScene = R"(&run name = 'events', end_time_s = 1e-5 /
&domain length_m = 4e-5, width_m = 2e-5 /
&fluid bulk_velocity_m_per_s = 0.5 /
&particles count = 300, seed = 5 /
&contact /
&drag /
&coalescence /
&fragmentation bond_strength_N = 1e-9 /
&output timeseries_interval_s = 1e-6, psd_interval_s = 1e-6 /
)";

TEST(EventLogRun, ReplayReproducesTheDemCountsAndSnapshots) {
  const auto dir = std::filesystem::temp_directory_path() / ("afloc_event_log_run_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const io::Case c = io::parse_case(kScene, "events.nml", app::case_schema());
  app::RunOptions o;
  o.output_directory = dir.string();
  o.quiet = true;
  std::ostringstream log;
  ASSERT_EQ(app::run_case(c, o, log), 0) << log.str();
  const RunFolder run = read_run_folder(app::last_run_folder());
  const MeasuredKernels m = measure_kernels(run, 1.5);
  ASSERT_TRUE(m.ok) << m.message;
  // The scene must exercise both sides, or the test would say nothing.
  EXPECT_GT(m.coalesced, 0u);
  EXPECT_GT(m.splitting_breaks, 0u);
  EXPECT_GT(m.attempts, m.coalesced);
  // The log's counts are the DEM's counters.
  EXPECT_EQ(static_cast<long>(m.attempts), m.dem_attempts);
  EXPECT_EQ(static_cast<long>(m.coalesced), m.dem_coalesced);
  EXPECT_EQ(static_cast<long>(m.breaks), m.dem_breaks);
  // Kernels x exposures give the counts back (sums of rounded quotients: 1e-12 relative).
  EXPECT_NEAR(m.kernel_attempts, static_cast<Real>(m.attempts), 1e-12 * static_cast<Real>(m.attempts));
  EXPECT_NEAR(m.kernel_coalesced, static_cast<Real>(m.coalesced), 1e-12 * static_cast<Real>(m.coalesced));
  EXPECT_NEAR(m.kernel_splits, static_cast<Real>(m.splitting_breaks), 1e-12 * static_cast<Real>(m.splitting_breaks));
  // The replay is the DEM's population at every snapshot after the first.
  EXPECT_EQ(m.snapshots_checked, static_cast<int>(run.psd.size()) - 1);
  EXPECT_EQ(m.snapshots_matched, m.snapshots_checked) << m.first_mismatch;
  // And the population balance runs on the measured kernels.
  std::vector<Real> times;
  for (const auto& s : run.psd) times.push_back(s.time_s);
  const MeasuredPrediction p = predict_from_measured(m, times, 2.0, 300);
  EXPECT_TRUE(p.ok) << p.message;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace afloc::analysis
