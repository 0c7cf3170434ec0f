#include "coupling/staggered_transfer.hpp"

#include <algorithm>
#include <cmath>

namespace afloc::coupling {
namespace {

// Splits a coordinate in cell units into a lower index and a fraction, clamping to [lo, hi].
inline void split(Real f, int lo, int hi, int& i0, Real& t) {
  const Real fl = std::floor(f);
  i0 = static_cast<int>(fl);
  t = f - fl;
  if (i0 < lo) {
    i0 = lo;
    t = 0;
  } else if (i0 > hi) {
    i0 = hi;
    t = 1;
  }
}

}  // namespace

StaggeredTransfer::StaggeredTransfer(int nx, int ny, Real length_m, Real width_m)
    : nx_(nx), ny_(ny), dx_(length_m / nx), dy_(width_m / ny) {}

Stencil StaggeredTransfer::u_stencil(Real x, Real y, bool fold) const {
  // x-faces i = 0..nx (face 0 is face nx on the periodic axis), rows j = 0..ny+1 (0 and ny+1 ghosts)
  int i0, j0;
  Real tx, ty;
  split(x / dx_, 0, nx_ - 1, i0, tx);
  split(y / dy_ + Real(0.5), 0, ny_, j0, ty);
  const int n1 = nx_ + 1;
  auto face = [&](int i, int j) {
    if (i == 0) i = nx_;
    if (fold) j = std::clamp(j, 1, ny_);
    return i + n1 * j;
  };
  return {{face(i0, j0), face(i0 + 1, j0), face(i0, j0 + 1), face(i0 + 1, j0 + 1)},
          {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty}};
}

Stencil StaggeredTransfer::v_stencil(Real x, Real y, bool fold) const {
  // y-faces j = 0..ny (0 and ny on the boundaries), columns i = 0..nx+1 (0 and nx+1 ghosts)
  int i0, j0;
  Real tx, ty;
  split(x / dx_ + Real(0.5), 0, nx_, i0, tx);
  split(y / dy_, 0, ny_ - 1, j0, ty);
  const int n1 = nx_ + 2;
  auto face = [&](int i, int j) {
    if (i == 0) i = nx_;
    if (i == nx_ + 1) i = 1;
    if (fold) j = std::clamp(j, 1, std::max(1, ny_ - 1));
    return i + n1 * j;
  };
  return {{face(i0, j0), face(i0 + 1, j0), face(i0, j0 + 1), face(i0 + 1, j0 + 1)},
          {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty}};
}

Stencil StaggeredTransfer::cell_stencil(Real x, Real y) const {
  int i0, j0;
  Real tx, ty;
  split(x / dx_ - Real(0.5), -1, nx_ - 1, i0, tx);
  split(y / dy_ - Real(0.5), 0, ny_ - 2, j0, ty);
  auto cell = [&](int i, int j) {
    i = ((i % nx_) + nx_) % nx_;
    j = std::clamp(j, 0, ny_ - 1);
    return i + nx_ * j;
  };
  return {{cell(i0, j0), cell(i0 + 1, j0), cell(i0, j0 + 1), cell(i0 + 1, j0 + 1)},
          {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty}};
}

}  // namespace afloc::coupling
