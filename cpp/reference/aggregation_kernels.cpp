#include "reference/aggregation_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/registry.hpp"
#include "reference/size_table_file.hpp"

namespace afloc::reference {

Real KernelContext::collision_radius_m(Real size) const {
  return primary_radius_m * std::pow(size, 1.0 / fractal_dimension);
}

// ---------------------------------------------------------------------------------------------
// PairTable

PairTable::PairTable(std::vector<Real> sizes, std::vector<Real> values)
    : sizes_(std::move(sizes)), values_(std::move(values)) {
  const std::size_t m = sizes_.size();
  if (m == 0) throw InputError("pair table: no sizes");
  if (values_.size() != m * m)
    throw InputError("pair table: " + std::to_string(values_.size()) + " values for " + std::to_string(m) +
                     " sizes (expected " + std::to_string(m * m) + ")");
  for (std::size_t a = 0; a < m; ++a) {
    if (!(sizes_[a] >= 1) || (a > 0 && !(sizes_[a] > sizes_[a - 1])))
      throw InputError("pair table: sizes must be >= 1 primary and strictly ascending");
    log_sizes_.push_back(std::log(sizes_[a]));
    for (std::size_t b = 0; b < m; ++b) {
      const Real v = values_[a * m + b];
      if (!(v >= 0) || !std::isfinite(v)) throw InputError("pair table: values must be finite and >= 0");
      if (v != values_[b * m + a]) throw InputError("pair table: values must be symmetric in the two sizes");
    }
  }
}

PairTable PairTable::from_file(const std::string& path, const std::string& value_column, Real max_value) {
  const SizeTable t = read_size_table(path, {"size_i", "size_j", value_column});
  std::map<std::pair<long, long>, std::pair<Real, std::size_t>> pairs;  // (i <= j) -> value, row
  std::vector<Real> sizes;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    long i = size_at(t, r, "size_i"), j = size_at(t, r, "size_j");
    const Real v = nonnegative_at(t, r, value_column);
    if (v > max_value)
      throw InputError(t.where(r) + ": column '" + value_column + "': " + std::to_string(v) + " is above " +
                       std::to_string(max_value));
    if (i > j) std::swap(i, j);
    const auto [it, fresh] = pairs.emplace(std::make_pair(i, j), std::make_pair(v, r));
    if (!fresh && it->second.first != v)
      throw InputError(t.where(r) + ": pair (" + std::to_string(i) + ", " + std::to_string(j) +
                       ") given again with a different value (first at " + t.where(it->second.second) + ")");
    sizes.push_back(static_cast<Real>(i));
    sizes.push_back(static_cast<Real>(j));
  }
  std::sort(sizes.begin(), sizes.end());
  sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
  const std::size_t m = sizes.size();
  std::vector<Real> values(m * m);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = a; b < m; ++b) {
      const auto it = pairs.find({static_cast<long>(sizes[a]), static_cast<long>(sizes[b])});
      if (it == pairs.end())
        throw InputError(path + ": the pair (" + std::to_string(static_cast<long>(sizes[a])) + ", " +
                         std::to_string(static_cast<long>(sizes[b])) +
                         ") is missing: the table must list every pair of the sizes it names");
      values[a * m + b] = values[b * m + a] = it->second.first;
    }
  return PairTable(std::move(sizes), std::move(values));
}

namespace {
// Bracket of ln x among the table's log sizes: index a and weight w of log_sizes[a+1].
void bracket(const std::vector<Real>& log_sizes, Real x, std::size_t& a, Real& w) {
  const std::size_t m = log_sizes.size();
  const Real lx = std::log(std::max<Real>(x, 1));
  if (m == 1 || lx <= log_sizes.front()) {
    a = 0;
    w = 0;
    return;
  }
  if (lx >= log_sizes.back()) {
    a = m - 2;
    w = 1;
    return;
  }
  a = static_cast<std::size_t>(std::upper_bound(log_sizes.begin(), log_sizes.end(), lx) - log_sizes.begin()) - 1;
  w = (lx - log_sizes[a]) / (log_sizes[a + 1] - log_sizes[a]);
}
}  // namespace

Real PairTable::at(Real x, Real y) const {
  const std::size_t m = sizes_.size();
  std::size_t a = 0, b = 0;
  Real wa = 0, wb = 0;
  bracket(log_sizes_, x, a, wa);
  bracket(log_sizes_, y, b, wb);
  const auto v = [&](std::size_t p, std::size_t q) { return values_[std::min(p, m - 1) * m + std::min(q, m - 1)]; };
  return (1 - wa) * (1 - wb) * v(a, b) + wa * (1 - wb) * v(a + 1, b) + (1 - wa) * wb * v(a, b + 1) +
         wa * wb * v(a + 1, b + 1);
}

// ---------------------------------------------------------------------------------------------
// Kernels

namespace {

class NoKernel final : public AggregationKernel {
 public:
  std::string name() const override { return "none"; }
  Real rate_m3_per_s(Real, Real) const override { return 0; }
};

class ConstantKernel final : public AggregationKernel {
 public:
  explicit ConstantKernel(Real k0) : k0_(k0) {}
  std::string name() const override { return "constant"; }
  Real rate_m3_per_s(Real, Real) const override { return k0_; }

 private:
  Real k0_;
};

class SumKernel final : public AggregationKernel {
 public:
  explicit SumKernel(Real k0) : k0_(k0) {}
  std::string name() const override { return "sum"; }
  Real rate_m3_per_s(Real x, Real y) const override { return k0_ * (x + y); }

 private:
  Real k0_;
};

class ProductKernel final : public AggregationKernel {
 public:
  explicit ProductKernel(Real k0) : k0_(k0) {}
  std::string name() const override { return "product"; }
  Real rate_m3_per_s(Real x, Real y) const override { return k0_ * x * y; }

 private:
  Real k0_;
};

// Orthokinetic (shear) collisions in a simple shear gamma: (4/3) gamma (R_x + R_y)^3 per pair
// (Smoluchowski 1917); Levich's Eq 16 count is twice that (docs/reference_models.md).
class OrthokineticKernel final : public AggregationKernel {
 public:
  OrthokineticKernel(const KernelContext& c, CollisionCount count)
      : c_(c), factor_((count == CollisionCount::levich ? 2.0 : 1.0) * (4.0 / 3.0) * c.shear_rate_1_per_s) {}
  std::string name() const override { return "orthokinetic"; }
  Real rate_m3_per_s(Real x, Real y) const override {
    const Real r = c_.collision_radius_m(x) + c_.collision_radius_m(y);
    return factor_ * r * r * r;
  }

 private:
  KernelContext c_;
  Real factor_;
};

// Brownian (perikinetic) collisions, Smoluchowski: 2 k_B T / (3 mu) (1/R_x + 1/R_y)(R_x + R_y).
class PerikineticKernel final : public AggregationKernel {
 public:
  explicit PerikineticKernel(const KernelContext& c)
      : c_(c), factor_(2 * kBoltzmann_J_per_K * c.temperature_K / (3 * c.viscosity_Pa_s)) {}
  std::string name() const override { return "perikinetic"; }
  Real rate_m3_per_s(Real x, Real y) const override {
    const Real rx = c_.collision_radius_m(x), ry = c_.collision_radius_m(y);
    return factor_ * (1 / rx + 1 / ry) * (rx + ry);
  }

 private:
  KernelContext c_;
  Real factor_;
};

class TabulatedKernel final : public AggregationKernel {
 public:
  explicit TabulatedKernel(PairTable t) : t_(std::move(t)) {}
  std::string name() const override { return "tabulated"; }
  Real rate_m3_per_s(Real x, Real y) const override { return t_.at(x, y); }

 private:
  PairTable t_;
};

class ConstantEfficiency final : public CollisionEfficiency {
 public:
  explicit ConstantEfficiency(Real a) : a_(a) {}
  std::string name() const override { return "constant"; }
  Real efficiency(Real, Real) const override { return a_; }

 private:
  Real a_;
};

class TabulatedEfficiency final : public CollisionEfficiency {
 public:
  explicit TabulatedEfficiency(PairTable t) : t_(std::move(t)) {}
  std::string name() const override { return "tabulated"; }
  Real efficiency(Real x, Real y) const override { return t_.at(x, y); }

 private:
  PairTable t_;
};

Real checked_rate_constant(const AggregationKernelSpec& s) {
  if (!(s.rate_constant_m3_per_s >= 0) || !std::isfinite(s.rate_constant_m3_per_s))
    throw InputError("aggregation kernel '" + s.name + "': rate_constant_m3_per_s must be finite and >= 0");
  return s.rate_constant_m3_per_s;
}

void check_context(const KernelContext& c, const std::string& name) {
  auto bad = [&](const std::string& what) { throw InputError("aggregation kernel '" + name + "': " + what); };
  if (!(c.primary_radius_m > 0)) bad("primary_radius_m must be > 0");
  if (!(c.fractal_dimension >= 1 && c.fractal_dimension <= 3)) bad("fractal_dimension must be in [1, 3]");
  if (!(c.shear_rate_1_per_s >= 0)) bad("shear_rate_1_per_s must be >= 0");
  if (!(c.temperature_K > 0)) bad("temperature_K must be > 0");
  if (!(c.viscosity_Pa_s > 0)) bad("viscosity_Pa_s must be > 0");
}

using KernelFactory = std::function<std::unique_ptr<AggregationKernel>(const AggregationKernelSpec&, const KernelContext&)>;

const Registry<KernelFactory>& kernel_registry() {
  static const Registry<KernelFactory> r("aggregation kernel", {
      {"none", [](const auto&, const auto&) { return std::make_unique<NoKernel>(); }},
      {"constant", [](const auto& s, const auto&) { return std::make_unique<ConstantKernel>(checked_rate_constant(s)); }},
      {"sum", [](const auto& s, const auto&) { return std::make_unique<SumKernel>(checked_rate_constant(s)); }},
      {"product", [](const auto& s, const auto&) { return std::make_unique<ProductKernel>(checked_rate_constant(s)); }},
      {"orthokinetic",
       [](const auto& s, const auto& c) {
         check_context(c, s.name);
         return std::make_unique<OrthokineticKernel>(c, s.collision_count);
       }},
      {"perikinetic",
       [](const auto& s, const auto& c) {
         check_context(c, s.name);
         return std::make_unique<PerikineticKernel>(c);
       }},
      {"tabulated",
       [](const auto& s, const auto&) {
         if (s.table_file.empty()) throw InputError("aggregation kernel 'tabulated': no table_file given");
         return std::make_unique<TabulatedKernel>(
             PairTable::from_file(s.table_file, "kernel_m3_per_s", std::numeric_limits<Real>::max()));
       }},
  });
  return r;
}

using EfficiencyFactory = std::function<std::unique_ptr<CollisionEfficiency>(const CollisionEfficiencySpec&)>;

const Registry<EfficiencyFactory>& efficiency_registry() {
  static const Registry<EfficiencyFactory> r("collision efficiency", {
      {"constant",
       [](const auto& s) {
         if (!(s.value >= 0 && s.value <= 1))
           throw InputError("collision efficiency 'constant': value " + std::to_string(s.value) + " is not in [0, 1]");
         return std::make_unique<ConstantEfficiency>(s.value);
       }},
      {"tabulated",
       [](const auto& s) {
         if (s.table_file.empty()) throw InputError("collision efficiency 'tabulated': no table_file given");
         return std::make_unique<TabulatedEfficiency>(PairTable::from_file(s.table_file, "efficiency", 1.0));
       }},
  });
  return r;
}

}  // namespace

std::unique_ptr<AggregationKernel> make_aggregation_kernel(const AggregationKernelSpec& spec,
                                                           const KernelContext& context) {
  return kernel_registry().at(spec.name)(spec, context);
}

std::unique_ptr<CollisionEfficiency> make_collision_efficiency(const CollisionEfficiencySpec& spec) {
  return efficiency_registry().at(spec.name)(spec);
}

std::vector<std::string> aggregation_kernel_names() {
  return kernel_registry().names();
}

std::vector<std::string> collision_efficiency_names() {
  return efficiency_registry().names();
}

std::unique_ptr<AggregationKernel> make_tabulated_kernel(PairTable table) {
  return std::make_unique<TabulatedKernel>(std::move(table));
}

std::unique_ptr<CollisionEfficiency> make_tabulated_efficiency(PairTable table) {
  return std::make_unique<TabulatedEfficiency>(std::move(table));
}

}  // namespace afloc::reference
