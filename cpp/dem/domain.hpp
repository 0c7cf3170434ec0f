#pragma once
// The computational domain of Figure 1: x streamwise and periodic (the paper's "height",
// 7.2e-4 m), y cross-stream from the lower boundary y = 0 (the no-slip wall) to the upper
// boundary y = W (the symmetry plane, 1.2e-4 m), a monolayer one primary diameter thick.
#include "core/real.hpp"

namespace afloc::dem {

/// What bounds the domain at y = 0 or y = W for the particles (section 2.1d).
enum class BoundaryKind {
  wall,      ///< an infinite-diameter sphere at rest, with the particle-particle contact law
  symmetry,  ///< a perfectly elastic, frictionless virtual wall
};

struct Domain {
  Real length_m = 7.2e-4;     ///< streamwise period L (x)
  Real width_m = 1.2e-4;      ///< cross-stream width W (y)
  Real thickness_m = 1e-6;    ///< monolayer thickness (one primary diameter)
  BoundaryKind lower = BoundaryKind::wall;
  BoundaryKind upper = BoundaryKind::symmetry;

  /// Minimum-image streamwise separation for |dx| < L (both ends wrapped into [0, L)).
  [[nodiscard]] Real min_image_dx(Real dx) const {
    if (dx > Real(0.5) * length_m) return dx - length_m;
    if (dx < Real(-0.5) * length_m) return dx + length_m;
    return dx;
  }
  /// Wraps x into [0, L) for a position at most one period outside.
  [[nodiscard]] Real wrap_x(Real x) const {
    if (x >= length_m) x -= length_m;
    if (x < 0) x += length_m;
    return x;
  }
  /// Volume of the domain, m^3 (the monolayer slab).
  [[nodiscard]] Real volume_m3() const { return length_m * width_m * thickness_m; }
};

}  // namespace afloc::dem
