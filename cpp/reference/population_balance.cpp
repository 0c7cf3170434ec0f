#include "reference/population_balance.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace afloc::reference {

namespace {
constexpr int kMaxPivots = 3000;  // dense Jacobian: M^2 doubles
}

PopulationBalanceModel make_population_balance_model(const PopulationBalanceParameters& p) {
  PopulationBalanceModel m;
  m.kernel = make_aggregation_kernel(p.aggregation, p.physics);
  m.efficiency = make_collision_efficiency(p.efficiency);
  m.selection = make_breakage_selection(p.breakage, p.physics);
  m.daughters = make_daughter_distribution(p.daughters);
  return m;
}

PopulationBalance::PopulationBalance(const PopulationBalanceParameters& p)
    : grid_(p.grid), model_(make_population_balance_model(p)) {
  build();
}

PopulationBalance::PopulationBalance(const SizeGrid& grid, const PopulationBalanceModel& model)
    : grid_(grid), model_(model) {
  build();
}

void PopulationBalance::build() {
  const int M = grid_.size();
  if (M > kMaxPivots)
    throw InputError("population balance: " + std::to_string(M) + " pivots is too many for a dense Jacobian (at most " +
                     std::to_string(kMaxPivots) + "): use the geometric grid");
  const auto& x = grid_.pivots();
  const auto X = [&](int a) { return static_cast<Real>(x[static_cast<std::size_t>(a)]); };
  const auto at = [M](int a, int b) { return static_cast<std::size_t>(a) * M + b; };
  K_.assign(static_cast<std::size_t>(M) * M, 0.0);
  if (model_.kernel)
    for (int a = 0; a < M; ++a)
      for (int b = a; b < M; ++b) {
        const Real alpha = model_.efficiency ? model_.efficiency->efficiency(X(a), X(b)) : 1.0;
        const Real k = alpha * model_.kernel->rate_m3_per_s(X(a), X(b));
        if (!(k >= 0) || !std::isfinite(k))
          throw InputError("population balance: the kernel '" + model_.kernel->name() + "' gives " + std::to_string(k) +
                           " m^3/s for sizes " + std::to_string(x[a]) + ", " + std::to_string(x[b]) +
                           " (expected finite and >= 0)");
        K_[at(a, b)] = K_[at(b, a)] = k;
      }
  S_.assign(static_cast<std::size_t>(M), 0.0);
  F_.assign(static_cast<std::size_t>(M) * M, 0.0);
  std::vector<Real> p;
  for (int k = 0; k < M; ++k) {
    if (x[k] < 2 || !model_.selection) continue;
    const Real s = model_.selection->rate_1_per_s(x[k]);
    if (!(s >= 0) || !std::isfinite(s))
      throw InputError("population balance: the breakage rate '" + model_.selection->name() + "' gives " +
                       std::to_string(s) + " 1/s for size " + std::to_string(x[k]));
    S_[k] = s;
    if (s == 0) continue;
    if (model_.daughters) {
      model_.daughters->split_probabilities(x[k], p);
    } else {
      p.assign(static_cast<std::size_t>(x[k] / 2), 2.0 / static_cast<Real>(x[k] - 1));
      if (x[k] % 2 == 0) p.back() = 1.0 / static_cast<Real>(x[k] - 1);
    }
    if (static_cast<long>(p.size()) != x[k] / 2)
      throw InputError("population balance: daughter distribution gave " + std::to_string(p.size()) +
                       " probabilities for a parent of " + std::to_string(x[k]) + " primaries");
    // Each binary split (s, x - s): both fragments shared by the fixed-pivot weights. Number
    // and primaries are kept split by split, so F conserves them for any p (mass by construction).
    for (long sm = 1; sm <= x[k] / 2; ++sm) {
      const Real prob = p[static_cast<std::size_t>(sm - 1)];
      if (prob == 0) continue;
      for (long f : {sm, x[k] - sm}) {
        int i = 0;
        Real eta = 1;
        grid_.locate(f, i, eta);
        F_[at(i, k)] += prob * eta;
        if (eta < 1) F_[at(i + 1, k)] += prob * (1 - eta);
      }
    }
  }
}

Real PopulationBalance::kernel_m3_per_s(int i, int j) const {
  return K_[static_cast<std::size_t>(i - 1) * grid_.size() + (j - 1)];
}

Real PopulationBalance::fragmentation_rate_1_per_s(int i) const { return S_[static_cast<std::size_t>(i - 1)]; }

Real PopulationBalance::fragments(int i, int k) const {
  return F_[static_cast<std::size_t>(i - 1) * grid_.size() + (k - 1)];
}

// y = N / scale; dy/dt = f(N)/scale, so the (quadratic) kernel acts with K * scale.
void PopulationBalance::rhs_scaled(const Real* y, Real* dy, Real scale) const {
  const int M = grid_.size();
  const auto& x = grid_.pivots();
  const long top = grid_.largest();
  for (int a = 0; a < M; ++a) dy[a] = 0;
  for (int a = 0; a < M; ++a) {
    if (y[a] == 0) continue;
    const Real* Ka = &K_[static_cast<std::size_t>(a) * M];
    for (int b = a; b < M; ++b) {
      const long v = x[a] + x[b];
      if (v > top) break;  // pivots ascend: every later b is beyond x_M too
      const Real rate = (a == b ? 0.5 : 1.0) * scale * Ka[b] * y[a] * y[b];
      dy[a] -= rate;
      dy[b] -= rate;
      int i = 0;
      Real eta = 1;
      grid_.locate(v, i, eta);
      dy[i] += eta * rate;
      if (eta < 1) dy[i + 1] += (1 - eta) * rate;
    }
  }
  for (int k = 0; k < M; ++k) {
    if (S_[k] == 0) continue;
    const Real r = S_[k] * y[k];
    dy[k] -= r;
    for (int i = 0; i <= k; ++i) dy[i] += F_[static_cast<std::size_t>(i) * M + k] * r;
  }
}

void PopulationBalance::jacobian_scaled(const Real* y, Real* J, Real scale) const {
  const int M = grid_.size();
  const auto& x = grid_.pivots();
  const long top = grid_.largest();
  const auto add = [&](int row, int col, Real v) { J[static_cast<std::size_t>(row) + static_cast<std::size_t>(col) * M] += v; };
  for (int a = 0; a < M; ++a) {
    const Real* Ka = &K_[static_cast<std::size_t>(a) * M];
    for (int b = a; b < M; ++b) {
      const long v = x[a] + x[b];
      if (v > top) break;
      const Real c = (a == b ? 0.5 : 1.0) * scale * Ka[b];
      // rate = c y_a y_b: d/dy_a = c y_b, d/dy_b = c y_a (a = b: both into one column, 2 c y_a).
      int i = 0;
      Real eta = 1;
      grid_.locate(v, i, eta);
      const int rows[4] = {a, b, i, i + 1};
      const Real w[4] = {-1, -1, eta, 1 - eta};
      for (int r = 0; r < 4; ++r) {
        if (w[r] == 0) continue;
        add(rows[r], a, w[r] * c * y[b]);
        add(rows[r], b, w[r] * c * y[a]);
      }
    }
  }
  for (int k = 0; k < M; ++k) {
    if (S_[k] == 0) continue;
    add(k, k, -S_[k]);
    for (int i = 0; i <= k; ++i) add(i, k, F_[static_cast<std::size_t>(i) * M + k] * S_[k]);
  }
}

void PopulationBalance::rhs(const Real* n, Real* dndt) const { rhs_scaled(n, dndt, 1.0); }
void PopulationBalance::jacobian(const Real* n, Real* jac) const { jacobian_scaled(n, jac, 1.0); }

PopulationHistory PopulationBalance::solve(const std::vector<Real>& n0, const std::vector<Real>& times_s,
                                           const CvodeOptions& options) const {
  const int M = grid_.size();
  if (static_cast<int>(n0.size()) != M)
    throw InputError("population balance: initial state has " + std::to_string(n0.size()) + " classes, expected " +
                     std::to_string(M));
  for (Real v : n0)
    if (!(v >= 0) || !std::isfinite(v))
      throw InputError("population balance: initial number densities must be finite and >= 0");
  for (std::size_t i = 0; i < times_s.size(); ++i)
    if (!(times_s[i] >= 0) || (i > 0 && times_s[i] < times_s[i - 1]))
      throw InputError("population balance: output times must be >= 0 and ascending");
  const Real mass = moment(n0, 1);
  const Real scale = mass > 0 ? mass : 1.0;  // no particles: any scale, the state stays zero
  auto rhs = [this, scale](Real, const Real* y, Real* dy) { rhs_scaled(y, dy, scale); };
  DenseJacobianFunction jac;
  if (options.linear_solver != LinearSolverKind::band)
    jac = [this, scale](Real, const Real* y, Real* J) { jacobian_scaled(y, J, scale); };
  CvodeIntegrator integrator(static_cast<std::size_t>(M), rhs, jac, options);
  std::vector<Real> y(n0.size());
  for (int k = 0; k < M; ++k) y[k] = n0[k] / scale;
  integrator.initialize(0.0, y);
  PopulationHistory out;
  for (Real t : times_s) {
    integrator.advance_to(t, y);
    std::vector<Real> n(y.size());
    for (int k = 0; k < M; ++k) n[k] = y[k] * scale;
    out.time_s.push_back(t);
    out.number_density.push_back(std::move(n));
  }
  out.stats = integrator.stats();
  return out;
}

std::vector<Real> PopulationBalance::monodisperse(Real primaries_per_m3) const {
  std::vector<Real> n(static_cast<std::size_t>(grid_.size()), 0.0);
  n[0] = primaries_per_m3;
  return n;
}

Real PopulationBalance::moment(const std::vector<Real>& n, int order) const {
  Real s = 0;
  const auto& x = grid_.pivots();
  for (std::size_t k = 0; k < n.size() && k < x.size(); ++k) s += std::pow(static_cast<Real>(x[k]), order) * n[k];
  return s;
}

Real PopulationBalance::mean_primaries(const std::vector<Real>& n) const {
  const Real m0 = moment(n, 0);
  return m0 > 0 ? moment(n, 1) / m0 : 0.0;
}

Real PopulationBalance::mean_radius_over_primary(const std::vector<Real>& n, Real fractal_dimension) const {
  Real num = 0, den = 0;
  const auto& x = grid_.pivots();
  for (std::size_t k = 0; k < n.size() && k < x.size(); ++k) {
    num += n[k] * std::pow(static_cast<Real>(x[k]), 1.0 / fractal_dimension);
    den += n[k];
  }
  return den > 0 ? num / den : 0.0;
}

std::vector<Real> monodisperse_state(int class_count, Real primaries_per_m3) {
  if (class_count < 1) throw InputError("monodisperse_state: class_count must be >= 1");
  std::vector<Real> n(static_cast<std::size_t>(class_count), 0.0);
  n[0] = primaries_per_m3;
  return n;
}

Real total_number_density(const std::vector<Real>& n) {
  Real s = 0;
  for (Real v : n) s += v;
  return s;
}

Real primary_number_density(const std::vector<Real>& n) {
  Real s = 0;
  for (std::size_t k = 0; k < n.size(); ++k) s += static_cast<Real>(k + 1) * n[k];
  return s;
}

Real mean_radius_over_primary(const std::vector<Real>& n, Real fractal_dimension) {
  Real num = 0, den = 0;
  for (std::size_t k = 0; k < n.size(); ++k) {
    num += n[k] * std::pow(static_cast<Real>(k + 1), 1.0 / fractal_dimension);
    den += n[k];
  }
  return den > 0 ? num / den : 0.0;
}

Real mean_primaries_per_floc(const std::vector<Real>& n) {
  const Real total = total_number_density(n);
  return total > 0 ? primary_number_density(n) / total : 0.0;
}

}  // namespace afloc::reference
