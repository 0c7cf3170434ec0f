#include "coupling/porosity.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "coupling/disc_cell_overlap.hpp"

namespace afloc::coupling {

Real porosity_3d_from_2d(Real eps_2d) {
  const Real solid = std::max(Real(0), 1 - eps_2d);
  return 1 - 2 / std::sqrt(kPi * std::sqrt(Real(3))) * solid * std::sqrt(solid);
}

void porosity_2d(const CellGrid& g, const dem::PrimaryStore& p, std::vector<Real>& eps) {
  const auto cells = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
  eps.assign(cells, Real(0));  // solid area first
  const Real dx = g.dx(), dy = g.dy();
  // the entry of cell (i, j), i unwrapped across the periodic seam
  const auto cell = [&g](int i, int j) {
    return static_cast<std::size_t>(((i % g.nx) + g.nx) % g.nx + g.nx * j);
  };
  for (dem::Index k = 0; k < p.size(); ++k) {
    const Real cx = p.x_m[k], cy = p.y_m[k], r = p.radius_m[k], disc = kPi * r * r;
    const int i_lo = static_cast<int>(std::floor((cx - r) / dx));
    const int i_hi = static_cast<int>(std::floor((cx + r) / dx));
    const int j_lo_raw = static_cast<int>(std::floor((cy - r) / dy));
    const int j_hi_raw = static_cast<int>(std::floor((cy + r) / dy));
    const int j_lo = std::max(0, j_lo_raw), j_hi = std::min(g.ny - 1, j_hi_raw);
    // A disc inside one cell (about (1 - d/dx)(1 - d/dy) of them: 64 % on 5 um cells) puts
    // all of its area there; only discs that cross a cell edge need the overlap's closed form.
    const bool inside_row = j_lo == j_hi && cy - r >= j_lo * dy && cy + r <= (j_lo + 1) * dy;
    if (i_lo == i_hi && inside_row) {
      eps[cell(i_lo, j_lo)] += disc;
      continue;
    }
    // A disc across one cell edge only (about 2 d/dx (1 - d/dx), another 32 %): the part below
    // the edge is twice the chord integral H (disc_cell_overlap.hpp; H covers the upper half),
    // one asin, where the rectangle formula takes several. Clamped to [0, pi r^2]: a disc that
    // touches an edge gives pi r^2 to an ulp either way, and neither cell may get less than 0.
    const auto below_edge = [r, disc](Real offset) {
      return std::clamp(2 * detail::chord_integral(std::clamp(offset, -r, r), r), Real(0), disc);
    };
    if (i_hi == i_lo + 1 && inside_row) {
      const Real below = below_edge(i_hi * dx - cx);
      eps[cell(i_lo, j_lo)] += below;
      eps[cell(i_hi, j_lo)] += disc - below;
      continue;
    }
    if (i_lo == i_hi && j_hi_raw == j_lo_raw + 1 && j_lo_raw >= 0 && j_hi_raw < g.ny) {
      const Real below = below_edge(j_hi_raw * dy - cy);
      eps[cell(i_lo, j_lo_raw)] += below;
      eps[cell(i_lo, j_hi_raw)] += disc - below;
      continue;
    }
    for (int i = i_lo; i <= i_hi; ++i) {
      // unwrapped cell bounds around the disc; the stored index is periodic
      const Real x1 = i * dx, x2 = x1 + dx;
      for (int j = j_lo; j <= j_hi; ++j) {
        eps[cell(i, j)] += disc_rectangle_overlap(cx, cy, r, x1, x2, j * dy, (j + 1) * dy);
      }
    }
  }
  const Real inv_area = 1 / (dx * dy);
  // Non-overlapping discs leave at least 1 - pi / (2 sqrt 3) = 0.093 of a cell a primary wide
  // or wider; only overlapping primaries (caught by the DEM's overlap check) can go lower. The
  // floor keeps the flow solver's porosity positive meanwhile.
  for (auto& e : eps) e = std::max(kMinimumPorosity2d, 1 - e * inv_area);
}

}  // namespace afloc::coupling
