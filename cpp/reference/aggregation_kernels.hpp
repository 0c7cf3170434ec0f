#pragma once
// Aggregation kernels of the population balance and the collision efficiency that multiplies
// them, each chosen by name from a registry (docs/reference_models.md "Aggregation kernels").
// Sizes are in primaries (x, y >= 1; real, so sectional pivots and tables can share them);
// rates in m^3/s. The kernel the population balance uses is K(x, y) = alpha(x, y) Q(x, y) with
// Q the collision frequency function of a family below and alpha the collision efficiency.
//   none          Q = 0
//   constant      Q = K0
//   sum           Q = K0 (x + y)
//   product       Q = K0 x y
//   orthokinetic  Q = c (4/3) gamma (R_x + R_y)^3, R_x = R_p x^(1/d_f); c = 1 strict pair count,
//                 c = 2 Levich's count of Eq 16 (Chimmili's Eq 17-18)
//   perikinetic   Q = (2 k_B T / (3 mu)) (1/R_x + 1/R_y)(R_x + R_y)  (Smoluchowski, Brownian)
//   tabulated     Q from a file of size pairs (size_table_file.hpp), interpolated bilinearly in
//                 (ln x, ln y) between listed sizes and held at the edge values outside them
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/real.hpp"

namespace afloc::reference {

/// How collisions are counted in the orthokinetic kernel.
enum class CollisionCount {
  strict_pairs,  ///< each pair collision once: (4/3) gamma (R_i+R_j)^3
  levich,        ///< Levich's Eq 16 count, twice the strict one (matches Eq 17-18)
};

/// The physical setting kernels and breakage rates may read (SI).
struct KernelContext {
  Real primary_radius_m = 0.5e-6;    ///< R_p
  Real fractal_dimension = 1.7;      ///< d_f of the collision radius R_x = R_p x^(1/d_f)
  Real shear_rate_1_per_s = 9375;    ///< gamma (orthokinetic, breakage power laws)
  Real temperature_K = 408;          ///< T (perikinetic; Table 3)
  Real viscosity_Pa_s = 1e-3;        ///< mu of the solvent (perikinetic)
  /// Collision radius R_x = R_p x^(1/d_f), m.
  [[nodiscard]] Real collision_radius_m(Real size) const;
};

/// A symmetric table over sizes s_1 < ... < s_m (primaries), looked up by bilinear
/// interpolation in (ln x, ln y) and held at the edges outside [s_1, s_m].
class PairTable {
 public:
  PairTable() = default;
  /// sizes ascending and >= 1; values row-major m x m, symmetric, finite, >= 0.
  PairTable(std::vector<Real> sizes, std::vector<Real> values);
  /// Reads columns size_i, size_j and `value_column` (docs/reference_models.md); every pair of
  /// the listed sizes must be present once (or twice with equal values). InputError with
  /// file:line otherwise. values above `max_value` are refused (efficiencies: 1).
  static PairTable from_file(const std::string& path, const std::string& value_column, Real max_value);
  /// The interpolated value at sizes x, y (primaries).
  [[nodiscard]] Real at(Real x, Real y) const;
  [[nodiscard]] const std::vector<Real>& sizes() const { return sizes_; }

 private:
  std::vector<Real> sizes_, log_sizes_, values_;
};

/// Collision frequency function Q(x, y), m^3/s.
class AggregationKernel {
 public:
  virtual ~AggregationKernel() = default;
  /// Registry name.
  [[nodiscard]] virtual std::string name() const = 0;
  /// Q(x, y) in m^3/s for flocs of x and y primaries; symmetric.
  [[nodiscard]] virtual Real rate_m3_per_s(Real x, Real y) const = 0;
};

/// Collision efficiency alpha(x, y) in [0, 1].
class CollisionEfficiency {
 public:
  virtual ~CollisionEfficiency() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  /// alpha(x, y), dimensionless, symmetric.
  [[nodiscard]] virtual Real efficiency(Real x, Real y) const = 0;
};

/// Which aggregation kernel, by name, with the inputs the families need.
struct AggregationKernelSpec {
  std::string name = "orthokinetic";  ///< one of aggregation_kernel_names()
  Real rate_constant_m3_per_s = 0;    ///< K0 of constant, sum and product (m^3/s; >= 0)
  CollisionCount collision_count = CollisionCount::strict_pairs;  ///< orthokinetic convention
  std::string table_file;             ///< tabulated: CSV with size_i,size_j,kernel_m3_per_s
};

/// Which collision efficiency, by name.
struct CollisionEfficiencySpec {
  std::string name = "constant";  ///< "constant" or "tabulated"
  Real value = 1;                 ///< constant: alpha in [0, 1]
  std::string table_file;         ///< tabulated: CSV with size_i,size_j,efficiency
};

/// Builds a kernel by name; InputError naming the valid names for an unknown one, or a bad input.
std::unique_ptr<AggregationKernel> make_aggregation_kernel(const AggregationKernelSpec& spec,
                                                           const KernelContext& context);
/// Builds a collision efficiency by name; InputError as above.
std::unique_ptr<CollisionEfficiency> make_collision_efficiency(const CollisionEfficiencySpec& spec);
/// Names of the registered kernels, in registry order.
std::vector<std::string> aggregation_kernel_names();
/// Names of the registered collision efficiencies.
std::vector<std::string> collision_efficiency_names();

/// A kernel given as a table (C++ API; the measured DEM kernels use it).
std::unique_ptr<AggregationKernel> make_tabulated_kernel(PairTable table);
/// An efficiency given as a table.
std::unique_ptr<CollisionEfficiency> make_tabulated_efficiency(PairTable table);

}  // namespace afloc::reference
