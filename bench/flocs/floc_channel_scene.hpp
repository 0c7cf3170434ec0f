#pragma once
// The paper's scene with flocs: 5000 Table 2 primaries placed at random in the 7.2e-4 x 1.2e-4 m
// half channel (dem::Domain defaults), the laminar profile at 0.75 m/s bulk velocity, Gidaspow
// drag, Table 2 contacts (k = 800 N/m, e = 0.5, mu = 0.64, k_t = 2/7 k_n), dt = 1e-10 s,
// coalescence (Table 3 barrier) and fragmentation (Table 2 bond strength) on.
// The module calls are timed by thin wrappers (here, not in the library: no cost in a run).
#include <chrono>
#include <cmath>
#include <memory>
#include <random>

#include "dem/dem_system.hpp"
#include "dem/placement.hpp"
#include "drag/drag_law.hpp"
#include "flocs/floc_modules.hpp"
#include "flow/fluid_profiles.hpp"

namespace afloc::bench {

struct ModuleTimes {
  double coalescence_s = 0, fragmentation_s = 0;
};

class TimedCoalescence final : public dem::CoalescenceModel {
 public:
  TimedCoalescence(std::unique_ptr<dem::CoalescenceModel> m, std::shared_ptr<ModuleTimes> t)
      : m_(std::move(m)), t_(std::move(t)) {}
  [[nodiscard]] std::string name() const override { return m_->name(); }
  void on_new_contacts(dem::DemSystem& dem, std::span<const dem::Index> c) override {
    const auto t0 = std::chrono::steady_clock::now();
    m_->on_new_contacts(dem, c);
    t_->coalescence_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

 private:
  std::unique_ptr<dem::CoalescenceModel> m_;
  std::shared_ptr<ModuleTimes> t_;
};

class TimedFragmentation final : public dem::FragmentationModel {
 public:
  TimedFragmentation(std::unique_ptr<dem::FragmentationModel> m, std::shared_ptr<ModuleTimes> t)
      : m_(std::move(m)), t_(std::move(t)) {}
  [[nodiscard]] std::string name() const override { return m_->name(); }
  void check(dem::DemSystem& dem, Real dt) override {
    const auto t0 = std::chrono::steady_clock::now();
    m_->check(dem, dt);
    t_->fragmentation_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

 private:
  std::unique_ptr<dem::FragmentationModel> m_;
  std::shared_ptr<ModuleTimes> t_;
};

struct FlocChannel {
  std::unique_ptr<dem::DemSystem> dem;
  std::shared_ptr<flocs::FlocState> state;
  std::shared_ptr<ModuleTimes> times = std::make_shared<ModuleTimes>();
};

/// floc_size 1: primaries at random (the paper's start). floc_size n > 1: the primaries are
/// grown into random trees of n touching primaries (bonded, rigid) at random places, so that
/// every primary is in a floc and the fragmentation check has its full work.
inline FlocChannel make_floc_channel(std::int64_t count, int floc_size, std::uint64_t seed = 2024) {
  dem::DemParameters q;
  q.contact.normal_stiffness_N_per_m = 800;
  q.contact.normal_damping_ratio = dem::damping_ratio_from_restitution(0.5);
  q.contact.tangential = true;
  q.contact.tangential_stiffness_N_per_m = 800.0 * 2 / 7;
  q.contact.tangential_damping_ratio = q.contact.normal_damping_ratio;
  q.contact.friction_coefficient = 0.64;
  q.time_step_s = 1e-10;
  FlocChannel s;
  s.dem = std::make_unique<dem::DemSystem>(q);
  flow::ProfileParameters profile;
  profile.bulk_velocity_m_per_s = 0.75;
  profile.width_m = q.domain.width_m;
  auto fluid = flow::make_prescribed_flow("half_channel", profile);
  const Real r = 0.5e-6;
  std::vector<std::pair<dem::Index, dem::Index>> tree_edges;
  if (floc_size <= 1) {
    dem::PlacementRequest req;
    req.count = count;
    req.radius_m = r;
    req.seed = seed;
    for (const Vec2& c : dem::place_primaries_at_random(q.domain, req)) {
      s.dem->add_primary(c.x(), c.y(), r, 1200, fluid->velocity_at(c.x(), c.y()), 0);
    }
  } else {
    // Random trees: each new primary touches (gap 1e-6 R) a random member of its floc.
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<Real> u(0, 1);
    std::vector<Vec2> placed;
    const auto& d = q.domain;
    auto free_at = [&](const Vec2& c) {
      if (c.y() < 1.5 * r || c.y() > d.width_m - 1.5 * r) return false;
      for (const Vec2& o : placed) {
        const Real dx = d.min_image_dx(c.x() - o.x()), dy = c.y() - o.y();
        if (dx * dx + dy * dy < 4 * r * r * (1 + 1e-6)) return false;
      }
      return true;
    };
    while (static_cast<std::int64_t>(placed.size()) + floc_size <= count) {
      const auto start = static_cast<dem::Index>(placed.size());
      Vec2 c(u(rng) * d.length_m, u(rng) * d.width_m);
      if (!free_at(c)) continue;
      placed.push_back(c);
      int tries = 0;
      while (static_cast<int>(placed.size()) - start < floc_size && tries < 10000) {
        ++tries;
        const auto parent = start + static_cast<dem::Index>(u(rng) * (placed.size() - start));
        const Real a = 2 * kPi * u(rng);
        Vec2 n(placed[parent].x() + 2 * r * (1 + 1e-6) * std::cos(a),
               placed[parent].y() + 2 * r * (1 + 1e-6) * std::sin(a));
        n.x() = d.wrap_x(n.x());
        if (!free_at(n)) continue;
        tree_edges.emplace_back(static_cast<dem::Index>(placed.size()), parent);
        placed.push_back(n);
      }
    }
    for (const Vec2& c : placed) {
      s.dem->add_primary(c.x(), c.y(), r, 1200, fluid->velocity_at(c.x(), c.y()), 0);
    }
  }
  s.dem->set_fluid(std::move(fluid));
  s.dem->set_drag(drag::make_drag_law("gidaspow", {607, 2.4e-4}));
  flocs::CoalescenceParameters cq;
  flocs::FragmentationParameters fq;
  auto modules = flocs::make_floc_modules(&cq, &fq);
  s.state = modules.state;
  s.dem->set_coalescence(std::make_unique<TimedCoalescence>(std::move(modules.coalescence), s.times));
  s.dem->set_fragmentation(
      std::make_unique<TimedFragmentation>(std::move(modules.fragmentation), s.times));
  s.dem->initialise();
  for (const auto& [child, parent] : tree_edges) s.state->bond_and_merge(*s.dem, child, parent);
  // A rigid floc moves with the fluid at its centre, at rest relative to it otherwise.
  auto& B = s.dem->bodies();
  for (dem::Index b = 0; b < B.size(); ++b) {
    B.vx_m_per_s[b] = B.vx_pred_m_per_s[b] = s.dem->fluid()->velocity_at(B.x_m[b], B.y_m[b]);
    B.vy_m_per_s[b] = B.vy_pred_m_per_s[b] = 0;
    B.omega_rad_per_s[b] = B.omega_pred_rad_per_s[b] = 0;
  }
  s.dem->compute_forces(q.time_step_s);
  *s.times = {};
  return s;
}

}  // namespace afloc::bench
