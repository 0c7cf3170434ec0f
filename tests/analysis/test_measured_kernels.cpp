// Kernels measured from an event log: a hand-made run of 4 primaries whose exposures and rates
// are worked out by hand, the replay checked against its PSD snapshots, bad logs refused with
// file:line, and the measured model handed to the population balance.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "analysis/measured_kernels.hpp"
#include "flocs/floc_event_log.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "synthetic_run.hpp"

using namespace afloc;
using namespace afloc::analysis;

namespace {

void write_psd(const std::string& dir, int index, Real t, const std::vector<long>& sizes) {
  char name[32];
  std::snprintf(name, sizeof name, "psd_%06d.csv", index);
  std::ofstream f(std::filesystem::path(dir) / "psd" / name);
  f << "# time_s = " << t << "\nfloc_id, primaries, radius_m, radius_over_Rp, gyration_radius_m, equivalent_area_radius_m\n";
  for (std::size_t k = 0; k < sizes.size(); ++k) f << k << ", " << sizes[k] << ", 1e-6, 2, 1e-6, 1e-6\n";
}

// 4 primaries: t = 1 two singlets coalesce, t = 2 two singlets bounce, t = 3 a singlet joins the
// doublet, t = 4 the triplet splits into 2 + 1 (straining); snapshots at 0, 2.5 and 5 s.
std::string hand_made_run(const std::string& name, const std::string& events) {
  const std::string dir = test::unique_dir(name);
  std::filesystem::create_directories(std::filesystem::path(dir) / "psd");
  std::ofstream(std::filesystem::path(dir) / "scene.txt")
      << "primary_radius_m = 0.5e-6\nprimary_count = 4\nvolume_fraction = 0.01\nmean_shear_rate_1_per_s = 100\n";
  std::ofstream(std::filesystem::path(dir) / "timeseries.csv")
      << "time_s,collision_attempts,collision_successes,breakages\n0,0,0,0\n5,3,2,1\n";
  write_psd(dir, 0, 0, {1, 1, 1, 1});
  write_psd(dir, 1, 2.5, {2, 1, 1});
  write_psd(dir, 2, 5, {2, 1, 1});
  std::ofstream(std::filesystem::path(dir) / "floc_events.csv") << events;
  return dir;
}

const char* kEvents =
    "time_s,event,size_i,size_j,fragment_i,fragment_j,outcome\n"
    "1,1,1,1,0,0,1\n2,1,1,1,0,0,0\n3,1,2,1,0,0,1\n4,2,3,0,2,1,1\n";

const MeasuredPair* pair(const MeasuredKernels& m, int a, int b) {
  for (const auto& q : m.pairs)
    if (q.bin_a == a && q.bin_b == b) return &q;
  return nullptr;
}

}  // namespace

TEST(MeasuredKernels, HandMadeLogGivesTheHandWorkedExposuresAndRates) {
  const RunFolder run = read_run_folder(hand_made_run("measured_hand", kEvents));
  const MeasuredKernels m = measure_kernels(run, 1.5);
  ASSERT_TRUE(m.ok) << m.message;
  EXPECT_EQ(m.bin_edges, (std::vector<long>{1, 2, 3, 5}));  // bins {1}, {2}, {3, 4}
  const Real V = 4 * (4.0 / 3.0) * kPi * std::pow(0.5e-6, 3) / 0.01;
  EXPECT_NEAR(m.volume_m3 / V, 1, 1e-15);
  // Pair exposures (distinct pairs x time): (1,1) 6x1 + 1x2 + 0x1 + 1x1 = 9 s; (1,2) 2x2 + 2x1 = 6 s;
  // (1,{3,4}) 1x1 = 1 s; like pairs of the larger bins never exist.
  const MeasuredPair* p11 = pair(m, 0, 0);
  const MeasuredPair* p12 = pair(m, 0, 1);
  const MeasuredPair* p13 = pair(m, 0, 2);
  ASSERT_TRUE(p11 && p12 && p13);
  EXPECT_EQ(pair(m, 1, 1), nullptr);
  EXPECT_DOUBLE_EQ(p11->exposure_s, 9);
  EXPECT_DOUBLE_EQ(p12->exposure_s, 6);
  EXPECT_DOUBLE_EQ(p13->exposure_s, 1);
  EXPECT_EQ(p11->attempts, 2u);
  EXPECT_EQ(p11->coalesced, 1u);
  EXPECT_NEAR(p11->collision_kernel_m3_per_s / (2 * V / 9), 1, 1e-15);
  EXPECT_DOUBLE_EQ(p11->efficiency, 0.5);
  EXPECT_NEAR(p11->efficiency_se, std::sqrt(0.25 / 2), 1e-15);
  EXPECT_NEAR(p12->coalescence_kernel_m3_per_s / (V / 6), 1, 1e-15);
  EXPECT_EQ(p13->attempts, 0u);
  EXPECT_NEAR(p13->collision_kernel_se / V, 1, 1e-15);  // no event: the one-count resolution V/E
  // Breakage: floc exposure of {3,4} is 1 s with one split: S = 1 1/s; the daughters (2, 1).
  ASSERT_EQ(m.breakage.size(), 2u);  // bins {2} and {3, 4}: singlets do not break
  EXPECT_DOUBLE_EQ(m.breakage[0].floc_exposure_s, 0 * 1 + 1 * 2 + 0 * 1 + 1 * 1);
  EXPECT_DOUBLE_EQ(m.breakage[1].rate_1_per_s, 1);
  EXPECT_EQ(m.breakage[1].straining, 1u);
  EXPECT_EQ(m.splits.at(3), (std::vector<Real>{1}));
  // Bookkeeping: log = DEM counters = kernels x exposures; the replay matches both later snapshots.
  EXPECT_EQ(m.attempts, 3u);
  EXPECT_EQ(static_cast<long>(m.attempts), m.dem_attempts);
  EXPECT_EQ(static_cast<long>(m.coalesced), m.dem_coalesced);
  EXPECT_EQ(static_cast<long>(m.breaks), m.dem_breaks);
  EXPECT_NEAR(m.kernel_attempts, 3, 1e-14);
  EXPECT_NEAR(m.kernel_coalesced, 2, 1e-14);
  EXPECT_NEAR(m.kernel_splits, 1, 1e-14);
  EXPECT_EQ(m.snapshots_checked, 2);
  EXPECT_EQ(m.snapshots_matched, 2) << m.first_mismatch;
}

TEST(MeasuredKernels, MeasuredModelReproducesTheRatesInThePopulationBalance) {
  const MeasuredKernels m = measure_kernels(read_run_folder(hand_made_run("measured_model", kEvents)), 1.5);
  const auto model = measured_model(m);
  const Real V = m.volume_m3;
  EXPECT_NEAR(model.kernel->rate_m3_per_s(1, 1) / (V / 9), 1, 1e-15);   // one coalescence in 9 s of pairs
  EXPECT_NEAR(model.kernel->rate_m3_per_s(2, 1) / (V / 6), 1, 1e-15);
  EXPECT_EQ(model.kernel->rate_m3_per_s(1, 3), 0);                      // exposed, never coalesced
  EXPECT_NEAR(model.kernel->rate_m3_per_s(2, 2) / (V / 6), 1, 1e-15);   // never exposed: nearest pair (1,2)
  EXPECT_DOUBLE_EQ(model.selection->rate_1_per_s(3), 1);
  EXPECT_DOUBLE_EQ(model.selection->rate_1_per_s(2), 0);
  EXPECT_EQ(model.selection->rate_1_per_s(1), 0);
  const MeasuredPrediction p = predict_from_measured(m, {0, 2.5, 5}, 2.0, 50);
  ASSERT_TRUE(p.ok) << p.message;
  EXPECT_DOUBLE_EQ(p.mean_primaries.front(), 1);  // the first population: singlets
  EXPECT_GT(p.mean_primaries.back(), 1);
}

TEST(MeasuredKernels, BadLogsAreRefusedWithFileAndLine) {
  const std::string dir = hand_made_run("measured_bad", "time_s,event,size_i,size_j,fragment_i,fragment_j,outcome\n"
                                                        "1,1,1,1,0,0,1\n2,2,3,0,2,2,1\n");
  try {
    (void)measure_kernels(read_run_folder(dir), 1.5);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("floc_events.csv:3: not a valid event"), std::string::npos) << e.what();
  }
  // A collision of flocs the replay does not have: not ok, and the message says which event.
  const std::string dir2 = hand_made_run("measured_noreplay", "time_s,event,size_i,size_j,fragment_i,fragment_j,outcome\n"
                                                              "1,1,2,2,0,0,1\n");
  const MeasuredKernels m = measure_kernels(read_run_folder(dir2), 1.5);
  EXPECT_FALSE(m.ok);
  EXPECT_NE(m.message.find("event 1 (t = 1"), std::string::npos) << m.message;
  // No log at all: not ok, a plain message.
  std::filesystem::remove(std::filesystem::path(dir2) / "floc_events.csv");
  EXPECT_NE(measure_kernels(read_run_folder(dir2), 1.5).message.find("no floc_events.csv"), std::string::npos);
}

TEST(MeasuredKernels, EventLogWritesRowsAndARestartDropsThoseAfterTheCheckpoint) {
  const std::string dir = test::unique_dir("event_log_writer");
  const std::string path = dir + "/floc_events.csv";
  {
    flocs::FlocEventLog log(path);
    log.on_collision(1e-7, 1, 2, true);
    log.on_break(2e-7, 3, 2, 1, true);
    log.on_collision(3e-7, 1, 1, false);
    log.flush();
    EXPECT_EQ(log.events(), 3u);
  }
  const auto all = read_floc_events(path);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[1].event, 2);
  EXPECT_EQ(all[1].fragment_i + all[1].fragment_j, all[1].size_i);
  EXPECT_EQ(all[1].outcome, flocs::kOutcomeShearing);
  EXPECT_EQ(all[2].outcome, 0);
  { flocs::FlocEventLog resumed(path, 2e-7); }  // a restart from a checkpoint at 2e-7 s
  const auto kept = read_floc_events(path);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept.back().time_s, 2e-7);  // %.17g round-trips the time exactly
}

TEST(MeasuredKernels, PoolingTwoCopiesDoublesCountsAndKeepsRates) {
  const MeasuredKernels one = measure_kernels(read_run_folder(hand_made_run("measured_pool", kEvents)), 1.5);
  const MeasuredKernels both = pool_measured({one, one});
  ASSERT_TRUE(both.ok) << both.message;
  EXPECT_DOUBLE_EQ(both.volume_m3, 2 * one.volume_m3);
  EXPECT_EQ(both.attempts, 2 * one.attempts);
  EXPECT_EQ(both.dem_breaks, 2 * one.dem_breaks);
  ASSERT_EQ(both.pairs.size(), one.pairs.size());
  for (std::size_t k = 0; k < one.pairs.size(); ++k) {
    EXPECT_NEAR(both.pairs[k].collision_kernel_m3_per_s, one.pairs[k].collision_kernel_m3_per_s,
                1e-15 * one.pairs[k].collision_kernel_m3_per_s);
    EXPECT_EQ(both.pairs[k].attempts, 2 * one.pairs[k].attempts);
  }
  EXPECT_DOUBLE_EQ(both.breakage.back().rate_1_per_s, one.breakage.back().rate_1_per_s);
  EXPECT_EQ(both.initial_counts[1], 2 * one.initial_counts[1]);
  // Members on different bins cannot be pooled.
  const MeasuredKernels coarse = measure_kernels(read_run_folder(hand_made_run("measured_pool2", kEvents)), 3.0);
  EXPECT_THROW((void)pool_measured({one, coarse}), InputError);
}
