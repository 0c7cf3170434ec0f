#include "flocs/rigid_floc.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "dem/body_merge.hpp"

namespace afloc::flocs {
namespace {

// 2D cross product a x b (out-of-plane component).
inline Real cross(Real ax, Real ay, Real bx, Real by) { return ax * by - ay * bx; }

// Sets the body-frame orientation to zero: offsets are the world offsets from now on.
void reset_orientation(dem::BodyStore& b, Index k) {
  b.theta_rad[k] = 0;
  b.cos_theta[k] = 1;
  b.sin_theta[k] = 0;
}

// Throws if a floc spans half the period: the minimum image could not place its primaries.
void check_extent(const dem::DemSystem& dem, Real extent_x_m) {
  if (extent_x_m >= 0.5 * dem.domain().length_m) {
    std::ostringstream msg;
    msg << "floc spans " << extent_x_m << " m along the periodic axis, half the period "
        << 0.5 * dem.domain().length_m
        << " m or more: its primaries cannot be placed by the minimum image";
    throw NumericalFailure(msg.str());
  }
}

}  // namespace

MergeResult merge_bodies(dem::DemSystem& dem, Index a, Index b) {
  if (a == b) throw InputError("merge_bodies: a body cannot merge with itself");
  dem::BodyStore& B = dem.bodies();
  dem::PrimaryStore& P = dem.primaries();
  const Index keep = std::min(a, b), gone = std::max(a, b);
  const Real mk = B.mass_kg[keep], mg = B.mass_kg[gone], m = mk + mg;
  // Centre of gone relative to keep (minimum image), and the new centre relative to keep.
  const Real dx = dem.domain().min_image_dx(B.x_m[gone] - B.x_m[keep]);
  const Real dy = B.y_m[gone] - B.y_m[keep];
  const Real cx = mg / m * dx, cy = mg / m * dy;  // Eq 8
  // Lever arms of the two old centres about the new one.
  const Real rkx = -cx, rky = -cy, rgx = dx - cx, rgy = dy - cy;

  // New offsets and I_zz (Eq 9, zz component: sum of I_p + m_p (x^2 + y^2)).
  Real inertia = 0, min_x = 0, max_x = 0;
  auto shift = [&](Index body, Real sx, Real sy) {
    for (Index i = B.first[body]; i != kNone; i = P.next[i]) {
      P.rx_m[i] += sx;
      P.ry_m[i] += sy;
      P.ox_m[i] = P.rx_m[i];
      P.oy_m[i] = P.ry_m[i];
      inertia += dem::sphere_inertia(P.mass_kg[i], P.radius_m[i]) +
                 P.mass_kg[i] * (P.rx_m[i] * P.rx_m[i] + P.ry_m[i] * P.ry_m[i]);
      min_x = std::min(min_x, P.rx_m[i]);
      max_x = std::max(max_x, P.rx_m[i]);
    }
  };
  shift(keep, rkx, rky);
  shift(gone, rgx, rgy);
  check_extent(dem, max_x - min_x);

  // Linear momentum, then angular momentum about the new centre (relative velocities for
  // round-off: the m_k r_k terms sum to zero), for the velocities and their predictions.
  auto merged = [&](const std::vector<Real>& vx, const std::vector<Real>& vy,
                    const std::vector<Real>& w, Real& out_vx, Real& out_vy, Real& out_w) {
    out_vx = (mk * vx[keep] + mg * vx[gone]) / m;
    out_vy = (mk * vy[keep] + mg * vy[gone]) / m;
    const Real l = B.inertia_kg_m2[keep] * w[keep] + B.inertia_kg_m2[gone] * w[gone] +
                   mk * cross(rkx, rky, vx[keep] - out_vx, vy[keep] - out_vy) +
                   mg * cross(rgx, rgy, vx[gone] - out_vx, vy[gone] - out_vy);
    out_w = l / inertia;
  };
  Real vx, vy, w, pvx, pvy, pw;
  merged(B.vx_m_per_s, B.vy_m_per_s, B.omega_rad_per_s, vx, vy, w);
  merged(B.vx_pred_m_per_s, B.vy_pred_m_per_s, B.omega_pred_rad_per_s, pvx, pvy, pw);

  // Forces and torques summed about the new centre (sum_forces_on_bodies recomputes them when
  // the merge happens inside the force evaluation; after it they must already be right).
  const Real fx = B.fx_N[keep] + B.fx_N[gone], fy = B.fy_N[keep] + B.fy_N[gone];
  const Real torque = B.torque_Nm[keep] + B.torque_Nm[gone] +
                      cross(rkx, rky, B.fx_N[keep], B.fy_N[keep]) +
                      cross(rgx, rgy, B.fx_N[gone], B.fy_N[gone]);

  B.x_m[keep] = dem.domain().wrap_x(B.x_m[keep] + cx);
  B.y_m[keep] += cy;
  B.vx_m_per_s[keep] = vx;
  B.vy_m_per_s[keep] = vy;
  B.omega_rad_per_s[keep] = w;
  B.vx_pred_m_per_s[keep] = pvx;
  B.vy_pred_m_per_s[keep] = pvy;
  B.omega_pred_rad_per_s[keep] = pw;
  B.set_mass_properties(keep, m, inertia);  // Eq 7, Eq 9 zz
  B.fx_N[keep] = fx;
  B.fy_N[keep] = fy;
  B.torque_Nm[keep] = torque;
  B.reset_force_history(keep);
  reset_orientation(B, keep);

  // The DEM's own primitive joins the primaries lists and refills gone's slot (keep < gone:
  // keep does not move).
  const dem::BodyJoin join = dem::join_bodies(dem, keep, gone);
  MergeResult result;
  result.body = join.body;
  result.removed = gone;
  result.moved = join.moved;
  dem.place_body_primaries(keep);
  return result;
}

void rebuild_body_from_primaries(dem::DemSystem& dem, Index b) {
  dem::BodyStore& B = dem.bodies();
  dem::PrimaryStore& P = dem.primaries();
  Real m = 0, sx = 0, sy = 0;
  for (Index i = B.first[b]; i != kNone; i = P.next[i]) {
    m += P.mass_kg[i];
    sx += P.mass_kg[i] * P.rx_m[i];
    sy += P.mass_kg[i] * P.ry_m[i];
  }
  // Eq 8 relative to the old centre; a single primary is its own centre exactly.
  Real cx = sx / m, cy = sy / m;
  if (B.count[b] == 1) {
    const Index i = B.first[b];
    cx = P.rx_m[i];
    cy = P.ry_m[i];
  }
  Real inertia = 0, fx = 0, fy = 0, torque = 0, min_x = 0, max_x = 0;
  for (Index i = B.first[b]; i != kNone; i = P.next[i]) {
    P.rx_m[i] = B.count[b] == 1 ? Real(0) : P.rx_m[i] - cx;
    P.ry_m[i] = B.count[b] == 1 ? Real(0) : P.ry_m[i] - cy;
    P.ox_m[i] = P.rx_m[i];
    P.oy_m[i] = P.ry_m[i];
    inertia += dem::sphere_inertia(P.mass_kg[i], P.radius_m[i]) +
               P.mass_kg[i] * (P.rx_m[i] * P.rx_m[i] + P.ry_m[i] * P.ry_m[i]);
    fx += P.fx_N[i];
    fy += P.fy_N[i];
    torque += P.torque_Nm[i] + cross(P.rx_m[i], P.ry_m[i], P.fx_N[i], P.fy_N[i]);
    min_x = std::min(min_x, P.rx_m[i]);
    max_x = std::max(max_x, P.rx_m[i]);
  }
  check_extent(dem, max_x - min_x);
  // Rigid motion carried to the new centre: v + omega x c (2D: omega x c = (-w c_y, w c_x)).
  const Real w = B.omega_rad_per_s[b], pw = B.omega_pred_rad_per_s[b];
  B.vx_m_per_s[b] -= w * cy;
  B.vy_m_per_s[b] += w * cx;
  B.vx_pred_m_per_s[b] -= pw * cy;
  B.vy_pred_m_per_s[b] += pw * cx;
  B.x_m[b] = dem.domain().wrap_x(B.x_m[b] + cx);
  B.y_m[b] += cy;
  B.set_mass_properties(b, m, inertia);
  B.fx_N[b] = fx;
  B.fy_N[b] = fy;
  B.torque_Nm[b] = torque;
  B.reset_force_history(b);
  reset_orientation(B, b);
  dem.place_body_primaries(b);
}

Index split_body(dem::DemSystem& dem, Index b, std::span<const Index> part) {
  // The DEM's own primitive: a new body with b's state, the primaries lists relinked.
  const Index n = dem::split_off_primaries(dem, b, part);
  rebuild_body_from_primaries(dem, b);
  rebuild_body_from_primaries(dem, n);
  return n;
}

Real body_angular_momentum(const dem::DemSystem& dem, Index b, Real x0_m, Real y0_m) {
  const dem::BodyStore& B = dem.bodies();
  const Real rx = dem.domain().min_image_dx(B.x_m[b] - x0_m), ry = B.y_m[b] - y0_m;
  return B.inertia_kg_m2[b] * B.omega_rad_per_s[b] +
         B.mass_kg[b] * cross(rx, ry, B.vx_m_per_s[b], B.vy_m_per_s[b]);
}

}  // namespace afloc::flocs
