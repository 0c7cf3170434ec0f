#pragma once
// Porosity of each fluid cell from the primaries' discs (Eq 3), and its 3D equivalent for the
// drag correlations (Eq 4, Hoomans et al. 1996):
//   eps_2D = 1 - sum_i alpha_p^i A_p / A_cell,
//   eps_3D = 1 - 2 / sqrt(pi sqrt 3) (1 - eps_2D)^(3/2).
// The fluid equations (Eq 1-2) see eps_2D; the drag (Table 1) sees eps_3D (docs/coupling.md).
#include <vector>

#include "core/real.hpp"
#include "dem/particle_store.hpp"

namespace afloc::coupling {

/// Floor of eps_2D handed to the flow solver (see porosity_2d).
inline constexpr Real kMinimumPorosity2d = 0.01;

/// Eq 4.
Real porosity_3d_from_2d(Real eps_2d);

/// Uniform cell grid of the flow: nx cells over the periodic length, ny over the width.
struct CellGrid {
  int nx = 0, ny = 0;
  Real length_m = 0, width_m = 0;
  [[nodiscard]] Real dx() const { return length_m / nx; }
  [[nodiscard]] Real dy() const { return width_m / ny; }
};

/// Fills eps_2d (nx*ny, cell (i, j) at i + nx j) by Eq 3 with the exact area of each disc in each
/// cell; discs straddling the periodic seam count on both sides, area beyond y = 0 or y = W is
/// outside the fluid. Cost O(primaries).
void porosity_2d(const CellGrid& grid, const dem::PrimaryStore& p, std::vector<Real>& eps_2d);

}  // namespace afloc::coupling
