#include "flocs/bond_forces.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace afloc::flocs {

// The factorised reduced Laplacian of a floc with loops. The node of local index 0 is grounded
// (phi_0 = 0): the Laplacian of a connected graph has the constant vector as its only null
// vector, and the forces F = B^T phi do not depend on that constant.
struct BondForceSolver::LoopFactor {
  std::vector<std::pair<Index, Index>> bonds;  // local indices (a, b), a < b
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<Real>> factor;
  Eigen::VectorXd rhs_x, rhs_y, phi_x, phi_y;
};

BondForceSolver::BondForceSolver() = default;
BondForceSolver::~BondForceSolver() = default;
BondForceSolver::BondForceSolver(BondForceSolver&&) noexcept = default;
BondForceSolver& BondForceSolver::operator=(BondForceSolver&&) noexcept = default;

void BondForceSolver::ensure_size(Index bodies, Index primaries) {
  const auto nb = static_cast<std::size_t>(bodies), np = static_cast<std::size_t>(primaries);
  if (valid_.size() < nb) {
    valid_.resize(nb, 0);
    tree_.resize(nb, 0);
    loop_.resize(nb);
  }
  if (local_.size() < np) {
    local_.resize(np, kNone);
    parent_local_.resize(np, kNone);
    inverse_bond_length_1_per_m_.resize(np, 0);
  }
}

void BondForceSolver::invalidate(Index b) {
  const auto k = static_cast<std::size_t>(b);
  if (k < valid_.size()) {
    valid_[k] = 0;
    loop_[k].reset();
  }
}

void BondForceSolver::on_merge(const MergeResult& merge, Index bodies_before) {
  ensure_size(bodies_before, 0);
  const auto removed = static_cast<std::size_t>(merge.removed);
  if (merge.moved.from != kNone) {
    const auto from = static_cast<std::size_t>(merge.moved.from);
    valid_[removed] = valid_[from];
    tree_[removed] = tree_[from];
    loop_[removed] = std::move(loop_[from]);
  }
  const auto n = static_cast<std::size_t>(bodies_before - 1);
  valid_.resize(n);
  tree_.resize(n);
  loop_.resize(n);
  invalidate(merge.body);
}

void BondForceSolver::renumber(const dem::Renumbering& r) {
  ensure_size(static_cast<Index>(r.body_order.size()), static_cast<Index>(r.primary_order.size()));
  r.permute_bodies(valid_);
  r.permute_bodies(tree_);
  r.permute_bodies(loop_);
  r.permute_primaries(local_);
  r.permute_primaries(parent_local_);
  r.permute_primaries(inverse_bond_length_1_per_m_);
}

void BondForceSolver::rebuild(dem::DemSystem& dem, const BondGraph& bonds, Index b) {
  dem::BodyStore& B = dem.bodies();
  dem::PrimaryStore& P = dem.primaries();
  const auto kb = static_cast<std::size_t>(b);
  for (Index i = B.first[b]; i != kNone; i = P.next[i]) local_[i] = kNone;
  // Breadth-first order from the list head; each primary's parent is met before it.
  order_.clear();
  const Index root = B.first[b];
  local_[root] = 0;
  parent_local_[root] = kNone;
  order_.push_back(root);
  std::int64_t degree_sum = 0;
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const Index p = order_[k];
    degree_sum += bonds.degree(p);
    for (const Index q : bonds.partners(p)) {
      if (local_[q] != kNone) continue;
      if (P.body[q] != b) {
        throw NumericalFailure("bond graph: a bond joins two different bodies");
      }
      local_[q] = static_cast<Index>(order_.size());
      parent_local_[q] = static_cast<Index>(k);
      order_.push_back(q);
    }
  }
  const auto n = static_cast<Index>(order_.size());
  if (n != B.count[b]) {
    std::ostringstream msg;
    msg << "bond graph: the bonds of body " << b << " reach " << n << " of its " << B.count[b]
        << " primaries (a floc must be connected by its bonds)";
    throw NumericalFailure(msg.str());
  }
  // The body's list in this order: the per-step pass walks it forwards and backwards.
  B.first[b] = order_[0];
  for (Index k = 0; k + 1 < n; ++k) P.next[order_[k]] = order_[k + 1];
  P.next[order_[n - 1]] = kNone;

  // Bond lengths are fixed in a rigid floc: one square root per bond per rebuild, not per step.
  for (Index k = 1; k < n; ++k) {
    const Index p = order_[k], q = order_[parent_local_[p]];
    inverse_bond_length_1_per_m_[p] =
        1 / std::hypot(P.ox_m[p] - P.ox_m[q], P.oy_m[p] - P.oy_m[q]);
  }
  const std::int64_t floc_bonds = degree_sum / 2;
  tree_[kb] = floc_bonds == n - 1 ? 1 : 0;
  loop_[kb].reset();
  if (!tree_[kb]) {
    auto f = std::make_unique<LoopFactor>();
    std::vector<Eigen::Triplet<Real>> entries;
    for (Index a = 0; a < n; ++a) {
      const Index p = order_[a];
      for (const Index q : bonds.partners(p)) {
        const Index c = local_[q];
        if (c > a) f->bonds.emplace_back(a, c);
      }
    }
    // Reduced Laplacian (rows and columns 1..n-1): degree on the diagonal, -1 per bond.
    for (const auto& [a, c] : f->bonds) {
      if (a > 0) entries.emplace_back(a - 1, a - 1, Real(1));
      entries.emplace_back(c - 1, c - 1, Real(1));
      if (a > 0) {
        entries.emplace_back(a - 1, c - 1, Real(-1));
        entries.emplace_back(c - 1, a - 1, Real(-1));
      }
    }
    Eigen::SparseMatrix<Real> laplacian(n - 1, n - 1);
    laplacian.setFromTriplets(entries.begin(), entries.end());
    f->factor.compute(laplacian);
    if (f->factor.info() != Eigen::Success) {
      throw NumericalFailure("bond graph: the reduced Laplacian of a floc is singular");
    }
    f->rhs_x.resize(n - 1);
    f->rhs_y.resize(n - 1);
    loop_[kb] = std::move(f);
  }
  valid_[kb] = 1;
  ++rebuilds_;
}

Index BondForceSolver::residuals(const dem::DemSystem& dem, Index b) {
  const dem::BodyStore& B = dem.bodies();
  const dem::PrimaryStore& P = dem.primaries();
  const auto n = static_cast<std::size_t>(B.count[b]);
  if (order_.size() < n) order_.resize(n);  // (rebuild uses order_ as its queue too)
  if (res_x_.size() < n) {
    res_x_.resize(n);
    res_y_.resize(n);
  }
  // Eq 14 with the body's accelerations of this step: a_CG = F/m, alpha = T/I.
  const Real ax = B.fx_N[b] * B.inverse_mass_1_per_kg[b], ay = B.fy_N[b] * B.inverse_mass_1_per_kg[b];
  const Real alpha = B.torque_Nm[b] * B.inverse_inertia_1_per_kg_m2[b];
  const Real w2 = B.omega_rad_per_s[b] * B.omega_rad_per_s[b];
  std::size_t k = 0;
  for (Index i = B.first[b]; i != kNone; i = P.next[i], ++k) {
    order_[k] = i;
    // Eq 15: r_p = m_p a_p - F_p.
    const Real apx = ax - alpha * P.ry_m[i] - w2 * P.rx_m[i];
    const Real apy = ay + alpha * P.rx_m[i] - w2 * P.ry_m[i];
    res_x_[k] = P.mass_kg[i] * apx - P.fx_N[i];
    res_y_[k] = P.mass_kg[i] * apy - P.fy_N[i];
  }
  n_ = n;
  return static_cast<Index>(n);
}

WorstBond BondForceSolver::worst_bond(dem::DemSystem& dem, const BondGraph& bonds, Index b,
                                      Real strength_N, bool tension_only) {
  ensure_size(dem.bodies().size(), dem.primaries().size());
  const auto kb = static_cast<std::size_t>(b);
  if (!valid_[kb]) rebuild(dem, bonds, b);
  WorstBond worst;
  const Real inverse_strength = 1 / strength_N;
  auto judge = [&](Index i, Real tension, Real shear, Index j) {
    const BondRatio r = bond_load_ratio(tension, shear, inverse_strength, tension_only);
    if (r.ratio > worst.ratio) worst = {r.ratio, i, j, r.shearing};
  };
  if (!tree_[kb]) {
    for (const BondLoad& l : solve(dem, bonds, b)) judge(l.i, l.tension_N, l.shear_N, l.j);
    return worst;
  }
  // Trees: sub-tree sums leaves first, as in solve(), with the bond's tension and shear from
  // the world offsets and the cached inverse bond length (no square root per step).
  const dem::PrimaryStore& P = dem.primaries();
  const Index n = residuals(dem, b);
  for (Index k = n - 1; k >= 1; --k) {
    const Index p = order_[k];
    const Index parent = parent_local_[p];
    const Index q = order_[parent];
    const Real fx = res_x_[k], fy = res_y_[k];
    const Real dx = P.rx_m[p] - P.rx_m[q], dy = P.ry_m[p] - P.ry_m[q];
    const Real inv = inverse_bond_length_1_per_m_[p];
    judge(p, -(fx * dx + fy * dy) * inv, std::abs(fx * dy - fy * dx) * inv, q);
    res_x_[parent] += fx;
    res_y_[parent] += fy;
  }
  n_ = 0;  // the residuals were summed in place: no longer the last_residual_x/y of a solve
  return worst;
}

std::span<const BondLoad> BondForceSolver::solve(dem::DemSystem& dem, const BondGraph& bonds,
                                                 Index b) {
  ensure_size(dem.bodies().size(), dem.primaries().size());
  const auto kb = static_cast<std::size_t>(b);
  if (!valid_[kb]) rebuild(dem, bonds, b);
  const dem::PrimaryStore& P = dem.primaries();
  const Index n = residuals(dem, b);

  loads_.clear();
  auto emit = [&](Index i, Index j, Real fx, Real fy) {
    BondLoad l;
    l.i = i;
    l.j = j;
    l.fx_N = fx;
    l.fy_N = fy;
    const Real dx = P.rx_m[i] - P.rx_m[j], dy = P.ry_m[i] - P.ry_m[j];
    const Real d = std::sqrt(dx * dx + dy * dy);
    const Real nx = dx / d, ny = dy / d;
    l.tension_N = -(fx * nx + fy * ny);
    l.shear_N = std::abs(fx * ny - fy * nx);
    loads_.push_back(l);
  };

  if (tree_[kb]) {
    // Sub-tree sums, leaves first: the force on p from its parent balances the residuals of
    // p's sub-tree (the only bond that sub-tree has to the rest).
    sum_x_.assign(res_x_.begin(), res_x_.begin() + n);
    sum_y_.assign(res_y_.begin(), res_y_.begin() + n);
    for (Index k = n - 1; k >= 1; --k) {
      const Index p = order_[k];
      const Index parent = parent_local_[p];
      emit(p, order_[parent], sum_x_[k], sum_y_[k]);
      sum_x_[parent] += sum_x_[k];
      sum_y_[parent] += sum_y_[k];
    }
  } else {
    LoopFactor& f = *loop_[kb];
    for (Index k = 1; k < n; ++k) {
      f.rhs_x[k - 1] = res_x_[k];
      f.rhs_y[k - 1] = res_y_[k];
    }
    f.phi_x = f.factor.solve(f.rhs_x);
    f.phi_y = f.factor.solve(f.rhs_y);
    auto phi = [&](const Eigen::VectorXd& v, Index a) { return a == 0 ? Real(0) : v[a - 1]; };
    // F = B^T phi: the force on the first end a from the second end c is phi_a - phi_c.
    for (const auto& [a, c] : f.bonds) {
      emit(order_[a], order_[c], phi(f.phi_x, a) - phi(f.phi_x, c),
           phi(f.phi_y, a) - phi(f.phi_y, c));
    }
  }
  return loads_;
}

}  // namespace afloc::flocs
