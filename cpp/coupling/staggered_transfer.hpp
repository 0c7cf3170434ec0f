#pragma once
// Fluid velocity at a primary's centre from the staggered (MAC) grid, and the particles'
// reaction onto it, with one set of bilinear weights (docs/coupling.md):
//   u at the x-faces (i dx, (j - 1/2) dy), v at the y-faces ((i - 1/2) dx, j dy),
//   layout of include/porous_flow.h (column-major, ghosts included, x periodic).
// Interpolation reads the ghost rows the solver keeps (no-slip: mirrored with a sign change,
// symmetry: mirrored), so a linear field is reproduced exactly inside the domain. Deposition
// uses the same weights and folds a weight that falls on a ghost or boundary face onto the
// nearest unknown, so the sum of what is deposited is exactly the reaction (momentum is
// conserved) and its first moment is exact away from the boundaries.
#include <array>

#include "core/real.hpp"

namespace afloc::coupling {

/// Four (index, weight) pairs into a staggered field array.
struct Stencil {
  std::array<int, 4> index;
  std::array<Real, 4> weight;
};

class StaggeredTransfer {
 public:
  StaggeredTransfer(int nx, int ny, Real length_m, Real width_m);

  /// Weights of the u-field (x-faces) at (x, y); fold = true for deposition.
  [[nodiscard]] Stencil u_stencil(Real x_m, Real y_m, bool fold) const;
  /// Weights of the v-field (y-faces) at (x, y); fold = true for deposition.
  [[nodiscard]] Stencil v_stencil(Real x_m, Real y_m, bool fold) const;
  /// Weights of a cell-centred field (nx * ny, no ghosts) at (x, y), constant beyond the
  /// first and last cell centres across the width.
  [[nodiscard]] Stencil cell_stencil(Real x_m, Real y_m) const;

  [[nodiscard]] int nx() const { return nx_; }
  [[nodiscard]] int ny() const { return ny_; }

 private:
  int nx_, ny_;
  Real dx_, dy_;
};

}  // namespace afloc::coupling
