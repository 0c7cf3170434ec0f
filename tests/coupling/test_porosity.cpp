// Eq 3 with the exact disc-cell overlap: the solid area of a disc summed over the cells it
// touches is the disc's area, wherever it sits (cell corners, the periodic seam, a wall);
// one cell's share against a closed form; Eq 4's limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/constants.hpp"
#include "coupling/disc_cell_overlap.hpp"
#include "coupling/porosity.hpp"

namespace afloc::coupling {
namespace {

Real solid_area(const CellGrid& g, const std::vector<Real>& eps) {
  Real a = 0;
  for (const Real e : eps) a += (1 - e) * g.dx() * g.dy();
  return a;
}

dem::PrimaryStore one_disc(Real x, Real y, Real r) {
  dem::PrimaryStore p;
  p.resize(1);
  p.x_m[0] = x;
  p.y_m[0] = y;
  p.radius_m[0] = r;
  return p;
}

TEST(Porosity, DiscAreaIsConservedAcrossCellCornersAndTheSeam) {
  const CellGrid g{10, 6, 50e-6, 30e-6};  // 5 um cells
  const Real r = 0.5e-6, area = kPi * r * r;
  std::vector<Real> eps;
  for (const auto& [x, y] : std::vector<std::pair<Real, Real>>{
           {10e-6, 10e-6},             // on a cell corner: four equal quarters
           {12.3e-6, 10.2e-6},         // on an edge
           {0.2e-6, 17.5e-6},          // across the periodic seam
           {49.9e-6, 5.0e-6},          // across the seam and on an edge
           {22.0e-6, 23.7e-6}}) {      // inside one cell
    porosity_2d(g, one_disc(x, y, r), eps);
    EXPECT_NEAR(solid_area(g, eps), area, 1e-13 * area) << x << " " << y;
  }
  // The corner disc puts a quarter in each of its four cells.
  porosity_2d(g, one_disc(10e-6, 10e-6, r), eps);
  const Real quarter = 1 - 0.25 * area / (g.dx() * g.dy());
  EXPECT_NEAR(eps[1 + 10 * 1], quarter, 1e-15);
  EXPECT_NEAR(eps[2 + 10 * 1], quarter, 1e-15);
  EXPECT_NEAR(eps[1 + 10 * 2], quarter, 1e-15);
  EXPECT_NEAR(eps[2 + 10 * 2], quarter, 1e-15);
}

// porosity_2d takes discs across one cell edge by one chord integral: each cell's share equals
// the rectangle overlap of disc_cell_overlap.hpp, for discs across a vertical edge, a horizontal
// edge, the periodic seam, touching an edge, next to the wall, and across a corner (the general
// path), 2000 seeded positions.
TEST(Porosity, OneEdgeDiscsAgreeWithTheRectangleOverlap) {
  const CellGrid g{10, 6, 50e-6, 30e-6};
  const Real r = 0.5e-6, dx = g.dx(), dy = g.dy(), cell = dx * dy;
  std::vector<std::pair<Real, Real>> centres{
      {10e-6 + 0.3e-6, 12.5e-6}, {12.5e-6, 15e-6 - 0.2e-6},                       // one edge
      {0.1e-6, 7.5e-6},          {49.8e-6, 7.5e-6},                               // the seam
      {10e-6 + r, 12.5e-6},      {10e-6 - r, 12.5e-6},      {12.5e-6, 15e-6 - r},  // touching
      {12.5e-6, 0.3e-6},         {12.5e-6, 30e-6 - 0.4e-6},                       // the walls
      {10e-6 + 0.2e-6, 15e-6 - 0.3e-6}};                                          // a corner
  std::uint64_t state = 12345;
  auto uniform = [&state] {  // splitmix64 to [0, 1)
    state += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<Real>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  for (int k = 0; k < 2000; ++k) centres.emplace_back(uniform() * 50e-6, r + uniform() * (30e-6 - 2 * r));
  std::vector<Real> eps;
  int one_edge = 0;
  for (const auto& [x, y] : centres) {
    porosity_2d(g, one_disc(x, y, r), eps);
    for (const Real e : eps) EXPECT_LE(e, 1.0) << x << " " << y;  // no cell gets a negative area
    const int i_lo = static_cast<int>(std::floor((x - r) / dx)), i_hi = static_cast<int>(std::floor((x + r) / dx));
    const int j_lo = static_cast<int>(std::floor((y - r) / dy)), j_hi = static_cast<int>(std::floor((y + r) / dy));
    if ((i_hi - i_lo) + (j_hi - j_lo) == 1) ++one_edge;
    for (int i = i_lo; i <= i_hi; ++i) {
      for (int j = std::max(0, j_lo); j <= std::min(g.ny - 1, j_hi); ++j) {
        const Real expected = disc_rectangle_overlap(x, y, r, i * dx, (i + 1) * dx, j * dy, (j + 1) * dy);
        const int iw = ((i % g.nx) + g.nx) % g.nx;
        EXPECT_NEAR((1 - eps[static_cast<std::size_t>(iw + g.nx * j)]) * cell, expected, 1e-13 * kPi * r * r)
            << x << " " << y << " cell " << i << " " << j;
      }
    }
  }
  EXPECT_GT(one_edge, 500);  // the fast path was taken
}

TEST(Porosity, HalfDiscAndCircularSegmentClosedForms) {
  const Real r = 1.0;
  // rectangle cutting the disc through its centre: half the disc
  EXPECT_NEAR(disc_rectangle_overlap(0, 0, r, 0, 5, -5, 5), kPi / 2, 1e-14);
  // circular segment beyond x = a: r^2 acos(a/r) - a sqrt(r^2 - a^2)
  const Real a = 0.3;
  EXPECT_NEAR(disc_rectangle_overlap(0, 0, r, a, 5, -5, 5), std::acos(a) - a * std::sqrt(1 - a * a), 1e-14);
  // the quarter below-left of the centre, shifted corner: the four quadrants add up to pi r^2
  const Real b = 0.2, c = -0.45;
  const Real sum = disc_rectangle_overlap(0, 0, r, -5, b, -5, c) + disc_rectangle_overlap(0, 0, r, b, 5, -5, c) +
                   disc_rectangle_overlap(0, 0, r, -5, b, c, 5) + disc_rectangle_overlap(0, 0, r, b, 5, c, 5);
  EXPECT_NEAR(sum, kPi, 1e-14);
}

TEST(Porosity, ThreeDimensionalConversionOfEq4) {
  EXPECT_DOUBLE_EQ(porosity_3d_from_2d(1.0), 1.0);
  // hexagonal close packing of discs, eps_2D = 1 - pi / (2 sqrt 3): eps_3D = 1 - 0.9069^1.5 * 1.0746
  const Real hex = 1 - kPi / (2 * std::sqrt(3.0));
  const Real expected = 1 - 2 / std::sqrt(kPi * std::sqrt(3.0)) * std::pow(1 - hex, 1.5);
  EXPECT_NEAR(porosity_3d_from_2d(hex), expected, 1e-15);
  EXPECT_GT(porosity_3d_from_2d(hex), 0.0);  // a dense floc keeps a positive porosity
}

}  // namespace
}  // namespace afloc::coupling
