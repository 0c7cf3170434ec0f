#pragma once
// Breakage of the population balance: the selection rate S_x (1/s) of a floc of x primaries
// and the distribution of its two fragments, each chosen by name from a registry
// (docs/reference_models.md "Breakage"). Every break is binary: a floc of x primaries splits
// into s and x - s, so number (two fragments) and mass (x primaries) are conserved exactly by
// construction, whatever the distribution. S_1 = 0 always (a primary does not break).
// Selection:
//   none          S = 0
//   power_law     S_x = A gamma^b (R_x/R_p)^c = A gamma^b x^(c/d_f)
//   linear_bonds  S_x = A gamma^b (x - 1)        (each of a tree floc's x - 1 bonds at rate A gamma^b)
//   tabulated     S from a file (size, rate_1_per_s), linear in ln x between listed sizes,
//                 held at the edge values outside them
// Daughters: probabilities p(s | x) of the smaller fragment s = 1..floor(x/2):
//   uniform       b(k|x) = 2/(x-1), k = 1..x-1 (the break point uniform along the x - 1 bonds)
//   equal_binary  s = floor(x/2)
//   erosion       s = 1 (one primary leaves)
//   tabulated     from a file (parent_size, fragment_size, weight), normalised per parent;
//                 a parent not in the table breaks uniformly
#include <memory>
#include <string>
#include <vector>

#include "core/real.hpp"
#include "reference/aggregation_kernels.hpp"

namespace afloc::reference {

/// Selection rate S_x, 1/s.
class BreakageSelection {
 public:
  virtual ~BreakageSelection() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  /// S_x in 1/s for a floc of `size` primaries (0 for size 1).
  [[nodiscard]] virtual Real rate_1_per_s(long size) const = 0;
};

/// Binary fragment distribution.
class DaughterDistribution {
 public:
  virtual ~DaughterDistribution() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  /// p[s-1] = probability that a floc of `parent` (>= 2) primaries splits into s and parent - s,
  /// s = 1..parent/2; p sums to 1.
  virtual void split_probabilities(long parent, std::vector<Real>& p) const = 0;
};

/// Which selection rate, by name.
struct BreakageSelectionSpec {
  std::string name = "none";      ///< one of breakage_selection_names()
  Real prefactor = 0;             ///< A, units 1/s^(1-b) (power_law, linear_bonds); >= 0
  Real shear_exponent = 1;        ///< b
  Real size_exponent = 1;         ///< c (power_law)
  std::string table_file;         ///< tabulated: CSV with size,rate_1_per_s
};

/// Which daughter distribution, by name.
struct DaughterSpec {
  std::string name = "uniform";   ///< one of daughter_distribution_names()
  std::string table_file;         ///< tabulated: CSV with parent_size,fragment_size,weight
};

std::unique_ptr<BreakageSelection> make_breakage_selection(const BreakageSelectionSpec& spec,
                                                           const KernelContext& context);
std::unique_ptr<DaughterDistribution> make_daughter_distribution(const DaughterSpec& spec);
std::vector<std::string> breakage_selection_names();
std::vector<std::string> daughter_distribution_names();

/// Selection rates given as a table (C++ API): sizes ascending (>= 2), rates >= 0 (1/s).
std::unique_ptr<BreakageSelection> make_tabulated_selection(std::vector<Real> sizes, std::vector<Real> rates_1_per_s);
/// Daughters given per parent: weights[parent] = unnormalised weights of s = 1..parent/2 (C++ API).
std::unique_ptr<DaughterDistribution> make_tabulated_daughters(std::vector<std::pair<long, std::vector<Real>>> weights);

}  // namespace afloc::reference
