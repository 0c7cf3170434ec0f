// Interpolation from the staggered grid reproduces linear fields exactly; deposition with the
// same weights conserves the deposited quantity exactly and keeps its first moment.
#include <gtest/gtest.h>

#include <vector>

#include "coupling/staggered_transfer.hpp"
#include "dem/placement.hpp"

namespace afloc::coupling {
namespace {

constexpr int kNx = 12, kNy = 6;
constexpr Real kL = 60e-6, kW = 30e-6;

TEST(StaggeredTransfer, InterpolationReproducesLinearFields) {
  const StaggeredTransfer t(kNx, kNy, kL, kW);
  const Real dx = kL / kNx, dy = kW / kNy;
  auto f = [](Real x, Real y) { return 0.3 + 2e4 * x - 7e3 * y; };
  // u array: (nx+1) x (ny+2) at (i dx, (j - 1/2) dy), ghost rows included
  std::vector<Real> u((kNx + 1) * (kNy + 2)), v((kNx + 2) * (kNy + 1));
  for (int j = 0; j <= kNy + 1; ++j)
    for (int i = 0; i <= kNx; ++i) u[i + (kNx + 1) * j] = f(i * dx, (j - 0.5) * dy);
  for (int j = 0; j <= kNy; ++j)
    for (int i = 0; i <= kNx + 1; ++i) v[i + (kNx + 2) * j] = f((i - 0.5) * dx, j * dy);
  dem::SeededUniform r(3);
  for (int k = 0; k < 1000; ++k) {
    // away from the periodic seam (a linear field is not periodic)
    const Real x = dx + (kL - 2 * dx) * r.next(), y = kW * r.next();
    const Stencil su = t.u_stencil(x, y, false), sv = t.v_stencil(x, y, false);
    Real iu = 0, iv = 0;
    for (int q = 0; q < 4; ++q) {
      iu += su.weight[q] * u[su.index[q]];
      iv += sv.weight[q] * v[sv.index[q]];
    }
    EXPECT_NEAR(iu, f(x, y), 1e-14);
    EXPECT_NEAR(iv, f(x, y), 1e-14);
  }
}

TEST(StaggeredTransfer, DepositionConservesAndKeepsTheFirstMoment) {
  const StaggeredTransfer t(kNx, kNy, kL, kW);
  const Real dx = kL / kNx, dy = kW / kNy;
  dem::SeededUniform r(4);
  for (int k = 0; k < 1000; ++k) {
    const Real x = kL * r.next(), y = kW * r.next();
    const Stencil su = t.u_stencil(x, y, true);
    Real sum = 0;
    for (int q = 0; q < 4; ++q) {
      sum += su.weight[q];
      const int i = su.index[q] % (kNx + 1), j = su.index[q] / (kNx + 1);
      EXPECT_GE(i, 1);  // only unknown faces receive (face 0 is face nx)
      EXPECT_GE(j, 1);
      EXPECT_LE(j, kNy);
    }
    EXPECT_NEAR(sum, 1.0, 1e-15);
    // first moment in y is exact away from the boundary rows and the seam
    if (y > dy && y < kW - dy && x > dx && x < kL - dx) {
      Real my = 0, mx = 0;
      for (int q = 0; q < 4; ++q) {
        const int i = su.index[q] % (kNx + 1), j = su.index[q] / (kNx + 1);
        mx += su.weight[q] * i * dx;
        my += su.weight[q] * (j - 0.5) * dy;
      }
      EXPECT_NEAR(mx, x, 1e-18);
      EXPECT_NEAR(my, y, 1e-18);
    }
  }
}

}  // namespace
}  // namespace afloc::coupling
