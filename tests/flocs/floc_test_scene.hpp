#pragma once
// Small scenes for the floc tests: Table 2 primaries in a domain large enough that nothing but
// the particles under test interacts, no gravity, no drag unless a test sets one.
#include <cmath>
#include <limits>
#include <vector>

#include "core/error.hpp"
#include "dem/dem_system.hpp"
#include "flocs/floc_modules.hpp"
#include "flocs/rigid_floc.hpp"

namespace afloc::flocs::testing {

inline constexpr Real kRadius = 0.5e-6;   // Table 2 primary diameter 1e-6 m
inline constexpr Real kDensity = 1200;    // kg/m^3
inline constexpr Real kEps = std::numeric_limits<Real>::epsilon();

inline dem::DemParameters quiet_parameters(Real restitution = 0.5) {
  dem::DemParameters q;
  q.domain.length_m = 40e-6;
  q.domain.width_m = 20e-6;
  q.contact.normal_stiffness_N_per_m = 800;
  q.contact.normal_damping_ratio = dem::damping_ratio_from_restitution(restitution);
  q.contact.tangential = false;
  q.time_step_s = 1e-10;
  q.gravity_m_per_s2 = Vec2(0, 0);
  q.min_steps_per_contact = 1;
  return q;
}

/// quiet_parameters with the Table 2 tangential law: k_t = 2/7 k_n, the normal damping ratio,
/// sliding friction 0.64.
inline dem::DemParameters frictional_parameters(Real restitution = 0.5) {
  dem::DemParameters q = quiet_parameters(restitution);
  q.contact.tangential = true;
  q.contact.tangential_stiffness_N_per_m = 2.0 / 7.0 * q.contact.normal_stiffness_N_per_m;
  q.contact.tangential_damping_ratio = q.contact.normal_damping_ratio;
  q.contact.friction_coefficient = 0.64;
  return q;
}

inline Real primary_mass() { return kDensity * 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius; }

/// Adds primaries at rest at the given centres.
inline void add_at(dem::DemSystem& dem, const std::vector<Vec2>& centres) {
  for (const Vec2& c : centres) dem.add_primary(c.x(), c.y(), kRadius, kDensity, 0, 0);
}

/// Straight chain of n touching primaries along direction angle phi, centred at (x, y).
inline std::vector<Vec2> chain(int n, Real x, Real y, Real phi = 0) {
  std::vector<Vec2> out;
  for (int k = 0; k < n; ++k) {
    const Real s = (k - 0.5 * (n - 1)) * 2 * kRadius;
    out.emplace_back(x + s * std::cos(phi), y + s * std::sin(phi));
  }
  return out;
}

/// Linear momentum and angular momentum about (x0, y0) summed over all bodies.
struct Momenta {
  Real px = 0, py = 0, l = 0, scale_p = 0, scale_l = 0, mass = 0;
};
inline Momenta momenta(const dem::DemSystem& dem, Real x0, Real y0) {
  Momenta m;
  const auto& B = dem.bodies();
  for (dem::Index b = 0; b < B.size(); ++b) {
    m.px += B.mass_kg[b] * B.vx_m_per_s[b];
    m.py += B.mass_kg[b] * B.vy_m_per_s[b];
    m.l += body_angular_momentum(dem, b, x0, y0);
    m.mass += B.mass_kg[b];
    const Real rx = dem.domain().min_image_dx(B.x_m[b] - x0), ry = B.y_m[b] - y0;
    const Real v = std::hypot(B.vx_m_per_s[b], B.vy_m_per_s[b]);
    // the scale of the primaries' momenta, rotation included
    m.scale_p += B.mass_kg[b] * v;
    const auto& P = dem.primaries();
    for (dem::Index i = B.first[b]; i != dem::kNone; i = P.next[i]) {
      m.scale_p += P.mass_kg[i] * std::abs(B.omega_rad_per_s[b]) * std::hypot(P.rx_m[i], P.ry_m[i]);
    }
    m.scale_l += std::abs(B.inertia_kg_m2[b] * B.omega_rad_per_s[b]) +
                 B.mass_kg[b] * std::hypot(rx, ry) * v;
  }
  return m;
}

/// A drag law that applies given forces per primary (a test double for external loads).
class PrescribedForces final : public dem::DragLaw {
 public:
  explicit PrescribedForces(std::vector<Vec2> f) : f_(std::move(f)) {}
  [[nodiscard]] std::string name() const override { return "prescribed_forces"; }
  void apply(dem::PrimaryStore& p, const dem::BodyStore&) override {
    for (dem::Index i = 0; i < p.size(); ++i) {
      const Vec2 f = static_cast<std::size_t>(i) < f_.size() ? f_[i] : Vec2(0, 0);
      p.drag_x_N[i] = f.x();
      p.drag_y_N[i] = f.y();
    }
  }

 private:
  std::vector<Vec2> f_;
};

/// Angle and angular velocity of a body turning by dw/dt = alpha(phi, w), dphi/dt = w, from
/// (phi0, w0) over t_end by classical RK4 in n steps: the reference of the rotation tests,
/// integrated far finer than they need.
struct Rotation {
  Real phi, w;
};
template <class Alpha>
Rotation integrate_rotation_rk4(Alpha&& alpha, Real phi0, Real w0, Real t_end, int n) {
  Real phi = phi0, w = w0;
  const Real h = t_end / n;
  for (int k = 0; k < n; ++k) {
    const Real k1p = w, k1w = alpha(phi, w);
    const Real k2p = w + 0.5 * h * k1w, k2w = alpha(phi + 0.5 * h * k1p, w + 0.5 * h * k1w);
    const Real k3p = w + 0.5 * h * k2w, k3w = alpha(phi + 0.5 * h * k2p, w + 0.5 * h * k2w);
    const Real k4p = w + h * k3w, k4w = alpha(phi + h * k3p, w + h * k3w);
    phi += h / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
    w += h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
  }
  return {phi, w};
}

}  // namespace afloc::flocs::testing
