#pragma once
// Exact area of a disc inside an axis-aligned rectangle: alpha_p^i A_p of Eq 3 (physics notes
// item 8: the area inside each cell, not the cell of the centre).
//
// With the disc of radius r at the origin, F(x, y) = area of the disc in the quarter plane
// {X < x, Y < y} has a closed form: with h(s) = sqrt(r^2 - s^2),
//   F(x, y) = H(x') + sign(y) M(x'),   x' = clamp(x, -r, r),
//   H(x) = int_{-r}^{x} h = (x h(x) + r^2 asin(x / r)) / 2 + pi r^2 / 4,
//   M(x) = int_{-r}^{x} min(h, c), c = min(|y|, r)   (h >= c on |s| <= s_c = sqrt(r^2 - c^2)).
// The rectangle's area is then F(x2, y2) - F(x1, y2) - F(x2, y1) + F(x1, y1).
#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "core/real.hpp"

namespace afloc::coupling {

namespace detail {

inline Real chord_integral(Real x, Real r) {  // H(x), x in [-r, r]
  const Real h = std::sqrt(std::max(Real(0), r * r - x * x));
  return Real(0.5) * (x * h + r * r * std::asin(std::clamp(x / r, Real(-1), Real(1)))) +
         kPi * r * r / 4;
}

inline Real quarter_plane_area(Real x, Real y, Real r) {  // F(x, y)
  const Real xc = std::clamp(x, -r, r);
  const Real c = std::min(std::abs(y), r);
  const Real sc = std::sqrt(std::max(Real(0), r * r - c * c));
  Real m = chord_integral(std::min(xc, -sc), r);          // s < -s_c: min = h
  m += c * std::max(Real(0), std::min(xc, sc) + sc);      // |s| <= s_c: min = c
  if (xc > sc) m += chord_integral(xc, r) - chord_integral(sc, r);  // s > s_c: min = h
  const Real sign = y >= 0 ? Real(1) : Real(-1);
  return chord_integral(xc, r) + sign * m;
}

}  // namespace detail

/// Area (m^2) of the disc of radius r centred at (cx, cy) inside [x1, x2] x [y1, y2].
inline Real disc_rectangle_overlap(Real cx, Real cy, Real r, Real x1, Real x2, Real y1, Real y2) {
  if (x2 <= cx - r || x1 >= cx + r || y2 <= cy - r || y1 >= cy + r) return 0;
  using detail::quarter_plane_area;
  const Real a = quarter_plane_area(x2 - cx, y2 - cy, r) - quarter_plane_area(x1 - cx, y2 - cy, r) -
                 quarter_plane_area(x2 - cx, y1 - cy, r) + quarter_plane_area(x1 - cx, y1 - cy, r);
  return std::max(Real(0), a);
}

}  // namespace afloc::coupling
