#pragma once
// Precision and small vector types, defined once for the whole C++ code.
#include <Eigen/Core>

namespace afloc {

/// Floating-point type of every physical quantity (SI units throughout).
using Real = double;
/// In-plane vector (x streamwise, y cross-stream), SI units of the quantity it holds.
using Vec2 = Eigen::Matrix<Real, 2, 1>;

}  // namespace afloc
