#include "reference/breakage_models.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <utility>

#include "core/error.hpp"
#include "core/registry.hpp"
#include "reference/size_table_file.hpp"

namespace afloc::reference {

namespace {

class NoSelection final : public BreakageSelection {
 public:
  std::string name() const override { return "none"; }
  Real rate_1_per_s(long) const override { return 0; }
};

class PowerLawSelection final : public BreakageSelection {
 public:
  PowerLawSelection(const BreakageSelectionSpec& s, const KernelContext& c)
      : factor_(s.prefactor * std::pow(c.shear_rate_1_per_s, s.shear_exponent)),
        exponent_(s.size_exponent / c.fractal_dimension) {}
  std::string name() const override { return "power_law"; }
  Real rate_1_per_s(long x) const override {
    return x < 2 ? 0.0 : factor_ * std::pow(static_cast<Real>(x), exponent_);  // (R_x/R_p)^c
  }

 private:
  Real factor_, exponent_;
};

class LinearBondsSelection final : public BreakageSelection {
 public:
  LinearBondsSelection(const BreakageSelectionSpec& s, const KernelContext& c)
      : factor_(s.prefactor * std::pow(c.shear_rate_1_per_s, s.shear_exponent)) {}
  std::string name() const override { return "linear_bonds"; }
  Real rate_1_per_s(long x) const override { return x < 2 ? 0.0 : factor_ * static_cast<Real>(x - 1); }

 private:
  Real factor_;
};

class TabulatedSelection final : public BreakageSelection {
 public:
  TabulatedSelection(std::vector<Real> sizes, std::vector<Real> rates) : sizes_(std::move(sizes)), rates_(std::move(rates)) {
    if (sizes_.empty() || sizes_.size() != rates_.size())
      throw InputError("tabulated breakage rate: give as many rates as sizes (at least one)");
    for (std::size_t k = 0; k < sizes_.size(); ++k) {
      if (!(sizes_[k] >= 2) || (k > 0 && !(sizes_[k] > sizes_[k - 1])))
        throw InputError("tabulated breakage rate: sizes must be >= 2 primaries and strictly ascending");
      if (!(rates_[k] >= 0) || !std::isfinite(rates_[k]))
        throw InputError("tabulated breakage rate: rates must be finite and >= 0 (1/s)");
    }
  }
  std::string name() const override { return "tabulated"; }
  Real rate_1_per_s(long x) const override {
    if (x < 2) return 0;
    const Real v = static_cast<Real>(x);
    if (v <= sizes_.front()) return rates_.front();
    if (v >= sizes_.back()) return rates_.back();
    const std::size_t a = static_cast<std::size_t>(std::upper_bound(sizes_.begin(), sizes_.end(), v) - sizes_.begin()) - 1;
    const Real w = std::log(v / sizes_[a]) / std::log(sizes_[a + 1] / sizes_[a]);
    return (1 - w) * rates_[a] + w * rates_[a + 1];
  }

 private:
  std::vector<Real> sizes_, rates_;
};

void uniform_split(long parent, std::vector<Real>& p) {
  const long half = parent / 2;
  p.assign(static_cast<std::size_t>(half), 2.0 / static_cast<Real>(parent - 1));
  if (parent % 2 == 0) p[static_cast<std::size_t>(half - 1)] = 1.0 / static_cast<Real>(parent - 1);
}

class UniformDaughters final : public DaughterDistribution {
 public:
  std::string name() const override { return "uniform"; }
  void split_probabilities(long parent, std::vector<Real>& p) const override { uniform_split(parent, p); }
};

class EqualBinaryDaughters final : public DaughterDistribution {
 public:
  std::string name() const override { return "equal_binary"; }
  void split_probabilities(long parent, std::vector<Real>& p) const override {
    p.assign(static_cast<std::size_t>(parent / 2), 0.0);
    p.back() = 1;
  }
};

class ErosionDaughters final : public DaughterDistribution {
 public:
  std::string name() const override { return "erosion"; }
  void split_probabilities(long parent, std::vector<Real>& p) const override {
    p.assign(static_cast<std::size_t>(parent / 2), 0.0);
    p.front() = 1;
  }
};

class TabulatedDaughters final : public DaughterDistribution {
 public:
  explicit TabulatedDaughters(std::vector<std::pair<long, std::vector<Real>>> w) {
    for (auto& [parent, weights] : w) {
      if (parent < 2 || static_cast<long>(weights.size()) != parent / 2)
        throw InputError("tabulated daughters: parent " + std::to_string(parent) + " needs " +
                         std::to_string(parent / 2) + " weights (s = 1..parent/2)");
      Real sum = 0;
      for (Real v : weights) {
        if (!(v >= 0) || !std::isfinite(v)) throw InputError("tabulated daughters: weights must be finite and >= 0");
        sum += v;
      }
      if (!(sum > 0)) throw InputError("tabulated daughters: parent " + std::to_string(parent) + " has no weight");
      for (Real& v : weights) v /= sum;
      table_[parent] = std::move(weights);
    }
  }
  std::string name() const override { return "tabulated"; }
  void split_probabilities(long parent, std::vector<Real>& p) const override {
    const auto it = table_.find(parent);
    if (it == table_.end()) return uniform_split(parent, p);
    p = it->second;
  }

 private:
  std::map<long, std::vector<Real>> table_;
};

void check_prefactor(const BreakageSelectionSpec& s, const KernelContext& c) {
  if (!(s.prefactor >= 0) || !std::isfinite(s.prefactor))
    throw InputError("breakage '" + s.name + "': prefactor must be finite and >= 0");
  if (!(c.shear_rate_1_per_s >= 0)) throw InputError("breakage '" + s.name + "': shear_rate_1_per_s must be >= 0");
  if (!(c.fractal_dimension >= 1 && c.fractal_dimension <= 3))
    throw InputError("breakage '" + s.name + "': fractal_dimension must be in [1, 3]");
}

using SelectionFactory = std::function<std::unique_ptr<BreakageSelection>(const BreakageSelectionSpec&, const KernelContext&)>;

const Registry<SelectionFactory>& selection_registry() {
  static const Registry<SelectionFactory> r("breakage selection", {
      {"none", [](const auto&, const auto&) { return std::make_unique<NoSelection>(); }},
      {"power_law",
       [](const auto& s, const auto& c) {
         check_prefactor(s, c);
         return std::make_unique<PowerLawSelection>(s, c);
       }},
      {"linear_bonds",
       [](const auto& s, const auto& c) {
         check_prefactor(s, c);
         return std::make_unique<LinearBondsSelection>(s, c);
       }},
      {"tabulated",
       [](const auto& s, const auto&) {
         if (s.table_file.empty()) throw InputError("breakage 'tabulated': no table_file given");
         const SizeTable t = read_size_table(s.table_file, {"size", "rate_1_per_s"});
         std::vector<std::pair<Real, Real>> rows;
         for (std::size_t row = 0; row < t.rows.size(); ++row) {
           const long x = size_at(t, row, "size");
           if (x < 2) throw InputError(t.where(row) + ": column 'size': a primary (size 1) does not break; give sizes >= 2");
           if (!rows.empty() && !(static_cast<Real>(x) > rows.back().first))
             throw InputError(t.where(row) + ": column 'size': sizes must be strictly ascending");
           rows.emplace_back(static_cast<Real>(x), nonnegative_at(t, row, "rate_1_per_s"));
         }
         std::vector<Real> sizes, rates;
         for (const auto& [x, v] : rows) {
           sizes.push_back(x);
           rates.push_back(v);
         }
         return std::make_unique<TabulatedSelection>(std::move(sizes), std::move(rates));
       }},
  });
  return r;
}

using DaughterFactory = std::function<std::unique_ptr<DaughterDistribution>(const DaughterSpec&)>;

const Registry<DaughterFactory>& daughter_registry() {
  static const Registry<DaughterFactory> r("daughter distribution", {
      {"uniform", [](const auto&) { return std::make_unique<UniformDaughters>(); }},
      {"equal_binary", [](const auto&) { return std::make_unique<EqualBinaryDaughters>(); }},
      {"erosion", [](const auto&) { return std::make_unique<ErosionDaughters>(); }},
      {"tabulated",
       [](const auto& s) {
         if (s.table_file.empty()) throw InputError("daughter distribution 'tabulated': no table_file given");
         const SizeTable t = read_size_table(s.table_file, {"parent_size", "fragment_size", "weight"});
         std::map<long, std::vector<Real>> w;
         for (std::size_t row = 0; row < t.rows.size(); ++row) {
           const long x = size_at(t, row, "parent_size"), f = size_at(t, row, "fragment_size");
           if (x < 2 || f >= x)
             throw InputError(t.where(row) + ": a fragment_size must lie in 1..parent_size-1 (parent_size >= 2)");
           auto& v = w[x];
           v.resize(static_cast<std::size_t>(x / 2), 0.0);
           v[static_cast<std::size_t>(std::min(f, x - f) - 1)] += nonnegative_at(t, row, "weight");
         }
         std::vector<std::pair<long, std::vector<Real>>> list(w.begin(), w.end());
         return std::make_unique<TabulatedDaughters>(std::move(list));
       }},
  });
  return r;
}

}  // namespace

std::unique_ptr<BreakageSelection> make_breakage_selection(const BreakageSelectionSpec& spec,
                                                           const KernelContext& context) {
  return selection_registry().at(spec.name)(spec, context);
}

std::unique_ptr<DaughterDistribution> make_daughter_distribution(const DaughterSpec& spec) {
  return daughter_registry().at(spec.name)(spec);
}

std::vector<std::string> breakage_selection_names() {
  return selection_registry().names();
}

std::vector<std::string> daughter_distribution_names() {
  return daughter_registry().names();
}

std::unique_ptr<BreakageSelection> make_tabulated_selection(std::vector<Real> sizes, std::vector<Real> rates_1_per_s) {
  return std::make_unique<TabulatedSelection>(std::move(sizes), std::move(rates_1_per_s));
}

std::unique_ptr<DaughterDistribution> make_tabulated_daughters(std::vector<std::pair<long, std::vector<Real>>> weights) {
  return std::make_unique<TabulatedDaughters>(std::move(weights));
}

}  // namespace afloc::reference
