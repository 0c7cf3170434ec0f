#include "dem/fine_step_clusters.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace afloc::dem {
namespace {

Index find_root(std::vector<Index>& parent, Index a) {
  while (parent[static_cast<std::size_t>(a)] != a) {
    Index& up = parent[static_cast<std::size_t>(a)];
    up = parent[static_cast<std::size_t>(up)];  // path halving
    a = up;
  }
  return a;
}

}  // namespace

void find_fine_clusters(const StepSelection& set, const PrimaryStore& p, const BodyStore& b,
                        const ContactList& contacts, const Domain& d, Real span_s, Real margin_m,
                        Real mu_ref_kg, int max_multiple, std::vector<Index>& scratch,
                        FineClusters& out) {
  out.bodies.clear();
  out.multiple.clear();
  const std::size_t n = set.bodies.size();
  if (n == 0) return;
  // local numbering of the set's bodies through the per-body scratch
  scratch.resize(static_cast<std::size_t>(b.size()), kNone);
  for (std::size_t q = 0; q < n; ++q) scratch[static_cast<std::size_t>(set.bodies[q])] = static_cast<Index>(q);
  FineClusters::Scratch& w = out.scratch;
  std::vector<Real>& inv_mu = w.inv_mu;
  std::vector<Real>& mass = w.mass;
  std::vector<Real>& speed = w.speed;
  inv_mu.resize(n);
  mass.resize(n);
  speed.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    const Index k = set.bodies[q];
    Real rho = 0;
    for (Index i = b.first[k]; i != kNone; i = p.next[i]) {
      rho = std::max(rho, std::hypot(p.rx_m[i], p.ry_m[i]) + p.radius_m[i]);
    }
    mass[q] = b.mass_kg[k];
    inv_mu[q] = b.inverse_mass_1_per_kg[k] + rho * rho * b.inverse_inertia_1_per_kg_m2[k];
    speed[q] = std::hypot(b.vx_m_per_s[k], b.vy_m_per_s[k]) + std::abs(b.omega_rad_per_s[k]) * rho;
  }
  // the contacts that may act within the span: a contact strays at most twice the speeds
  // times the span from where the bodies are (restitution <= 1), plus the reach margin
  std::vector<Index>& parent = w.parent;
  parent.resize(n);
  std::iota(parent.begin(), parent.end(), Index(0));
  std::vector<std::pair<Index, Index>>& found = w.contacts;
  found.clear();
  const auto& cands = contacts.candidates();
  for (const Index c : set.pairs) {
    const ContactCandidate& cc = cands[static_cast<std::size_t>(c)];
    const Index ka = p.body[cc.i], kb = p.body[cc.j];
    if (ka == kb) continue;
    const Index qa = scratch[static_cast<std::size_t>(ka)], qb = scratch[static_cast<std::size_t>(kb)];
    const Real dx = d.min_image_dx(p.x_m[cc.i] - p.x_m[cc.j]), dy = p.y_m[cc.i] - p.y_m[cc.j];
    const Real gap = std::sqrt(dx * dx + dy * dy) - p.radius_m[cc.i] - p.radius_m[cc.j];
    if (!cc.touching &&
        gap > 2 * (speed[static_cast<std::size_t>(qa)] + speed[static_cast<std::size_t>(qb)]) * span_s + margin_m) {
      continue;
    }
    found.push_back({qa, qb});
    const Index ra = find_root(parent, qa), rb = find_root(parent, qb);
    if (ra != rb) parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
  }
  auto boundary = [&](const std::vector<Index>& near, bool lower) {
    for (const Index i : near) {
      const Index q = scratch[static_cast<std::size_t>(p.body[i])];
      const Real gap = lower ? p.y_m[i] - p.radius_m[i] : d.width_m - p.y_m[i] - p.radius_m[i];
      if (gap > 2 * speed[static_cast<std::size_t>(q)] * span_s + margin_m) continue;
      found.push_back({q, kNone});
    }
  };
  boundary(set.near_lower, true);
  boundary(set.near_upper, false);
  // per cluster (its root): the trace bounds of the stiffness and damping rates, per unit k
  // and per unit 2 zeta sqrt(k)
  std::vector<Real>& omega2 = w.omega2;
  std::vector<Real>& rate = w.rate;
  omega2.assign(n, 0);
  rate.assign(n, 0);
  for (const auto& [ca, cb] : found) {
    const auto a = static_cast<std::size_t>(ca);
    const Real inv = inv_mu[a] + (cb == kNone ? Real(0) : inv_mu[static_cast<std::size_t>(cb)]);
    const Real m = cb == kNone ? mass[a]
                               : mass[a] * mass[static_cast<std::size_t>(cb)] /
                                     (mass[a] + mass[static_cast<std::size_t>(cb)]);
    const auto r = static_cast<std::size_t>(find_root(parent, ca));
    omega2[r] += inv;
    rate[r] += std::sqrt(m) * inv;
  }
  std::vector<Index>& cluster_of_root = w.cluster_of_root;
  cluster_of_root.assign(n, kNone);
  for (std::size_t q = 0; q < n; ++q) {
    const auto r = static_cast<std::size_t>(find_root(parent, static_cast<Index>(q)));
    if (cluster_of_root[r] == kNone) {
      cluster_of_root[r] = static_cast<Index>(out.bodies.size());
      out.bodies.emplace_back();
      // steps per period: omega dt <= omega_ref dt_p, omega_ref^2 = k / mu_ref; damping per
      // step: rate dt <= rate_ref dt_p, rate_ref = 2 zeta sqrt(k) / sqrt(mu_ref)
      Real allowed = static_cast<Real>(max_multiple);
      if (omega2[r] > 0) allowed = std::min(allowed, std::sqrt(1 / (mu_ref_kg * omega2[r])));
      if (rate[r] > 0) allowed = std::min(allowed, 1 / (std::sqrt(mu_ref_kg) * rate[r]));
      out.multiple.push_back(std::max(1, static_cast<int>(std::floor(allowed))));
    }
    out.bodies[static_cast<std::size_t>(cluster_of_root[r])].push_back(set.bodies[q]);
  }
  for (const Index k : set.bodies) scratch[static_cast<std::size_t>(k)] = kNone;
}

}  // namespace afloc::dem
