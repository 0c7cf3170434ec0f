// Contacts, encounters and Levich's rate from a run folder (analysis/collision_rates.hpp): a
// time series with known running totals gives back the rates per primary, Eq 16 in the pair
// convention (16/3) n R_p^3 gamma, beta per contact and per encounter, and the window of rows
// while the floc count stays >= 90 % of the primaries.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "analysis/collision_rates.hpp"

namespace afloc::analysis {
namespace {

namespace fs = std::filesystem;

// N_p = 1000 primaries of R_p = 0.5 um in V = 1e-13 m^3 at gamma = 1e4 1/s; rows every 1e-5 s
// with 900 new contacts and 100 encounters each; the floc count falls to 850 at row `drop`.
fs::path write_run(const std::string& name, int rows, int drop) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "scene.txt") << "primary_radius_m = 5e-07\nprimary_count = 1000\n"
                                      "domain_volume_m3 = 1e-13\nmean_shear_rate_1_per_s = 10000\n"
                                      "volume_fraction = 0.005\n";
  std::ofstream ts(dir / "timeseries.csv");
  ts << "time_s,floc_count,collision_successes,collisions_total,encounters_total\n";
  for (int k = 0; k < rows; ++k)
    ts << k * 1e-5 << "," << (k >= drop ? 850 : 1000) << "," << 5 * k << "," << 900 * k << "," << 100 * k << "\n";
  return dir;
}

TEST(CollisionRates, RatesPerPrimaryAgainstEq16AndBetaPerContactAndEncounter) {
  const fs::path dir = write_run("afloc_rates", 11, 1000);
  const CollisionRates r = measure_collision_rates(read_run_folder(dir.string()));
  fs::remove_all(dir);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_DOUBLE_EQ(r.window_end_s, 1e-4);
  EXPECT_NEAR(r.contacts_per_primary_per_s, 9000.0 / (1000 * 1e-4), 1e-9);   // 9e4 1/s
  EXPECT_NEAR(r.encounters_per_primary_per_s, 1000.0 / (1000 * 1e-4), 1e-9); // 1e4 1/s
  EXPECT_NEAR(r.contacts_per_encounter, 9.0, 1e-12);
  // (16/3) n R^3 gamma with n = 1e16 m^-3: 16/3 x 1e16 x 1.25e-19 x 1e4 = 66.67 1/s
  EXPECT_NEAR(r.levich_per_primary_per_s, 16.0 / 3 * 1e16 * 1.25e-19 * 1e4, 1e-9);
  EXPECT_NEAR(r.beta_per_contact, 50.0 / 9000, 1e-15);
  EXPECT_NEAR(r.beta_per_encounter, 50.0 / 1000, 1e-15);
}

TEST(CollisionRates, WindowEndsWhenTheFlocsFormAndOldRunsAreNotMeasured) {
  const fs::path dir = write_run("afloc_rates_window", 11, 4);
  const CollisionRates r = measure_collision_rates(read_run_folder(dir.string()));
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_DOUBLE_EQ(r.window_end_s, 3e-5);  // the last row with >= 900 flocs
  EXPECT_NEAR(r.contacts_per_primary_per_s, 2700.0 / (1000 * 3e-5), 1e-6);
  EXPECT_NE(r.message.find("90 %"), std::string::npos) << r.message;
  // a time series without the encounter columns (written before they existed)
  std::ofstream(dir / "timeseries.csv") << "time_s,floc_count\n0,1000\n1e-5,1000\n";
  const CollisionRates old = measure_collision_rates(read_run_folder(dir.string()));
  fs::remove_all(dir);
  EXPECT_FALSE(old.ok);
  EXPECT_NE(old.message.find("encounters_total"), std::string::npos) << old.message;
}

}  // namespace
}  // namespace afloc::analysis
