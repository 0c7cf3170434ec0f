// Run folder reader and Eq 21-22 on snapshots with hand-computed answers.
#include <gtest/gtest.h>

#include <fstream>

#include "analysis/psd.hpp"
#include "analysis/run_folder.hpp"
#include "core/error.hpp"
#include "synthetic_run.hpp"

using namespace afloc;
using namespace afloc::analysis;

TEST(RunFolder, ReadsSceneTimeseriesAndSnapshotsByName) {
  const auto dir = test::unique_dir("read");
  test::SyntheticRun s;
  s.snapshots = 4;
  test::write_synthetic_run(dir, s);
  const RunFolder run = read_run_folder(dir);
  EXPECT_DOUBLE_EQ(run.scene_value("primary_radius_m"), 0.5e-6);
  EXPECT_DOUBLE_EQ(run.scene_value_or("missing_key", 3.0), 3.0);
  EXPECT_THROW(run.scene_value("missing_key"), InputError);
  ASSERT_EQ(run.psd.size(), 4u);
  EXPECT_EQ(run.psd[3].index, 3);
  EXPECT_NEAR(run.psd[3].time_s, s.duration_s, 1e-12);
  EXPECT_EQ(run.psd[0].flocs.size(), 150u);
  EXPECT_EQ(run.timeseries.rows(), 4u);
  // Eq 21 of each snapshot equals the mean the writer put in timeseries.csv (to its printed digits).
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_NEAR(measure_snapshot(run.psd[i]).mean_radius_over_Rp,
                run.timeseries.at("mean_floc_radius_over_Rp")[i], 1e-5 * run.timeseries.at("mean_floc_radius_over_Rp")[i]);
  EXPECT_THROW(run.timeseries.at("no_such_column"), InputError);
}

TEST(RunFolder, BadFoldersAndFilesAreNamedInTheError) {
  EXPECT_THROW(read_run_folder("/nonexistent/afloc"), InputError);
  const auto dir = test::unique_dir("bad");
  EXPECT_THROW(read_run_folder(dir), InputError);  // no scene.txt
  test::write_synthetic_run(dir, test::SyntheticRun{});
  std::ofstream(std::filesystem::path(dir) / "psd" / "psd_000099.csv") << "time = 3\nfloc_id, primaries\n";
  try {
    read_run_folder(dir);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("psd_000099.csv"), std::string::npos) << e.what();
  }
}

TEST(Psd, Eq21And22CountSingletsAsFlocs) {
  PsdSnapshot s;
  s.time_s = 1;
  const long np[] = {1, 1, 3, 9};
  const Real r[] = {1, 1, 2, 4};
  for (int i = 0; i < 4; ++i) s.flocs.push_back({i, np[i], r[i] * 0.5e-6, r[i]});
  const auto m = measure_snapshot(s);
  EXPECT_EQ(m.floc_count, 4);
  EXPECT_DOUBLE_EQ(m.mean_radius_over_Rp, 2.0);       // (1+1+2+4)/4
  EXPECT_DOUBLE_EQ(m.mean_primaries_per_floc, 3.5);   // (1+1+3+9)/4
  EXPECT_EQ(m.max_primaries, 9);
  EXPECT_EQ(measure_snapshot(PsdSnapshot{}).floc_count, 0);
}

TEST(Psd, HistogramCountsAndNormalises) {
  const auto h = make_histogram({0.5, 1.5, 1.6, 2.5, 9.0}, 3, 0.0, 3.0);
  EXPECT_EQ(h.counts, (std::vector<long>{1, 2, 2}));  // 9.0 falls in the last bin
  Real integral = 0;
  for (int b = 0; b < 3; ++b) integral += h.density[b] * (h.edges[b + 1] - h.edges[b]);
  EXPECT_NEAR(integral, 1.0, 1e-15);
  EXPECT_NEAR(h.frequency_percent[1], 40.0, 1e-12);
}

TEST(Psd, ChooseSnapshotsSpreadsOrPicksNearest) {
  std::vector<PsdSnapshot> psd(11);
  for (int i = 0; i < 11; ++i) psd[i].time_s = 0.1 * i;
  EXPECT_EQ(choose_snapshots(psd, 3, {}), (std::vector<std::size_t>{0, 5, 10}));
  EXPECT_EQ(choose_snapshots(psd, 3, {0.31, 0.69}), (std::vector<std::size_t>{3, 7}));
}
