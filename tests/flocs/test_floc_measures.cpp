// Floc measures (Eq 21-22) and the PSD snapshot format of the run-folder contract.
// A singlet has R_F = R_p under both definitions. A straight chain of three touching primaries
// (offsets 0, +-2R): gyration radius sqrt((0 + 4R^2 + 4R^2)/3 + R^2) = R sqrt(11/3);
// equivalent-area radius sqrt(3) R.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "floc_test_scene.hpp"
#include "flocs/floc_measures.hpp"

namespace afloc::flocs {
namespace {

using namespace testing;

TEST(FlocMeasures, ChainAndSingletsUnderBothRadiusDefinitions) {
  dem::DemSystem dem(quiet_parameters());
  std::vector<Vec2> c = chain(3, 20e-6, 10e-6, 0.4);
  c.emplace_back(5e-6, 5e-6);
  c.emplace_back(30e-6, 15e-6);
  add_at(dem, c);
  dem.initialise();
  FlocState state;
  state.bond_and_merge(dem, 0, 1);
  state.bond_and_merge(dem, 1, 2);
  const FlocMeasures g = measure_flocs(dem, FlocRadius::gyration);
  ASSERT_EQ(g.floc_count, 3);
  EXPECT_EQ(g.primary_count, 5);
  EXPECT_DOUBLE_EQ(g.mean_primaries_per_floc, 5.0 / 3.0);  // Eq 22
  EXPECT_EQ(g.primary_radius_m, kRadius);  // exactly: singlets have R_F / R_p = 1
  const Real rg = kRadius * std::sqrt(11.0 / 3.0);
  for (const FlocSize& f : g.flocs) {
    if (f.primaries == 3) {
      EXPECT_NEAR(f.gyration_radius_m, rg, 16 * kEps * rg);
      EXPECT_NEAR(f.equivalent_area_radius_m, std::sqrt(3.0) * kRadius, 4 * kEps * kRadius);
    } else {
      EXPECT_NEAR(f.gyration_radius_m, kRadius, 4 * kEps * kRadius);
      EXPECT_NEAR(f.equivalent_area_radius_m, kRadius, 4 * kEps * kRadius);
    }
  }
  // Eq 21: number mean over flocs.
  EXPECT_NEAR(g.mean_floc_radius_over_Rp, (std::sqrt(11.0 / 3.0) + 2) / 3, 16 * kEps);
  const FlocMeasures a = measure_flocs(dem, FlocRadius::equivalent_area);
  EXPECT_NEAR(a.mean_floc_radius_over_Rp, (std::sqrt(3.0) + 2) / 3, 16 * kEps);
  EXPECT_EQ(parse_floc_radius("equivalent_area"), FlocRadius::equivalent_area);
  EXPECT_THROW(parse_floc_radius("feret"), InputError);
}

TEST(FlocMeasures, PsdSnapshotFollowsTheRunFolderContract) {
  dem::DemSystem dem(quiet_parameters());
  add_at(dem, chain(2, 20e-6, 10e-6));
  dem.initialise();
  FlocState state;
  state.bond_and_merge(dem, 0, 1);
  std::ostringstream out;
  write_psd_csv(out, 1.5e-3, measure_flocs(dem, FlocRadius::equivalent_area));
  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "# time_s = 0.0015");
  std::getline(in, line);
  EXPECT_EQ(line, "floc_id,primaries,radius_m,radius_over_Rp,gyration_radius_m,equivalent_area_radius_m");
  std::getline(in, line);
  std::istringstream row(line);
  std::string cell;
  std::vector<std::string> cells;
  while (std::getline(row, cell, ',')) cells.push_back(cell);
  ASSERT_EQ(cells.size(), 6u);
  EXPECT_EQ(cells[0], "0");
  EXPECT_EQ(cells[1], "2");
  EXPECT_DOUBLE_EQ(std::stod(cells[3]), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(std::stod(cells[2]), std::stod(cells[5]));  // radius = equivalent area
  EXPECT_FALSE(std::getline(in, line));
}

}  // namespace
}  // namespace afloc::flocs
