#pragma once
// Size grids of the population balance: integer pivots x_1 = 1 < x_2 < ... < x_M (primaries).
//   discrete    x_i = i, i = 1..N: one class per floc size (compares class by class with the DEM)
//   geometric   x_{i+1} = max(x_i + 1, round(r x_i)) up to the largest size: the fixed-pivot
//               sectional grid of Kumar & Ramkrishna (1996) for flocs of thousands of primaries
// A particle of v primaries between pivots x_i <= v <= x_{i+1} is shared between them by the
// fixed-pivot weights eta = (x_{i+1} - v)/(x_{i+1} - x_i) and 1 - eta, which keep number and
// mass (primaries) exactly. On the discrete grid every v is a pivot and eta = 1: the sectional
// equations reduce to the discrete ones. Pivots are integers so that the breakage fragments
// (integer sizes) and the DEM's sizes map onto the grid without approximation.
#include <string>
#include <vector>

#include "core/real.hpp"

namespace afloc::reference {

/// Which grid, by name (see above).
struct SizeGridSpec {
  std::string kind = "discrete";   ///< "discrete" or "geometric"
  long largest_size = 100;         ///< x_M, primaries (discrete: N)
  Real ratio = 2;                  ///< r > 1 of the geometric grid
};

class SizeGrid {
 public:
  /// InputError on an unknown kind, largest_size < 1 or ratio <= 1.
  explicit SizeGrid(const SizeGridSpec& spec);
  /// Pivots x_i (primaries), ascending, x_1 = 1.
  [[nodiscard]] const std::vector<long>& pivots() const { return pivots_; }
  /// Number of sections M.
  [[nodiscard]] int size() const { return static_cast<int>(pivots_.size()); }
  /// Largest pivot x_M.
  [[nodiscard]] long largest() const { return pivots_.back(); }
  /// Lower pivot (0-based) of 1 <= v <= x_M and the weight eta given to it (1 - eta to the next).
  void locate(long v, int& lower, Real& eta) const;
  /// True for the discrete grid (every size a pivot).
  [[nodiscard]] bool is_discrete() const { return discrete_; }
  [[nodiscard]] const SizeGridSpec& spec() const { return spec_; }

 private:
  SizeGridSpec spec_;
  std::vector<long> pivots_;
  std::vector<int> lower_;  // lower_[v] for v = 0..x_M
  bool discrete_ = true;
};

}  // namespace afloc::reference
