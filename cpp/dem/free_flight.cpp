#include "dem/free_flight.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "dem/parallel.hpp"

namespace afloc::dem {

namespace {
// 1/n! for n = 0 ... 21.
constexpr std::array<Real, 22> kInverseFactorial = [] {
  std::array<Real, 22> c{};
  long double f = 1;
  for (int n = 0; n < 22; ++n) {
    if (n > 0) f *= n;
    c[static_cast<std::size_t>(n)] = static_cast<Real>(1.0L / f);
  }
  return c;
}();
// Terms j = 0 ... n of the series. The first term left out of phi_k, z^(n+1)/(n+1+k)!, is
// largest for k = 1: below 9.6e-18 for z < 1/4 with n = 11, 4.7e-17 for z < 1/2 with n = 13 and
// 8.2e-18 for z < 1 with n = 17; phi_k decreases in z, and phi_1(1) = 0.63, so every sum is
// exact to below 2^-53 of its value (tests/dem/test_multirate.cpp, against long double).
constexpr int series_terms(Real z) { return z < 0.25 ? 11 : z < 0.5 ? 13 : 17; }
}  // namespace

// phi_k(z) = sum_j (-z)^j / (j + k)! for z < 1 (the closed forms cancel there), by Horner's
// rule, the four sums side by side; for z >= 1 the closed forms and
// phi_k(z) = (1/(k-1)! - phi_(k-1)(z)) / z, without cancellation there. One call costs about
// what one term-by-term series cost: every free flight needs all four (linear_flight).
PhiValues phi_values(Real z) {
  PhiValues r;
  if (z < 1) {
    const Real w = -z;
    const auto c = [](int n) { return kInverseFactorial[static_cast<std::size_t>(n)]; };
    const int n = series_terms(z);
    Real s1 = c(n + 1), s2 = c(n + 2), s3 = c(n + 3), s4 = c(n + 4);
    for (int j = n - 1; j >= 0; --j) {
      s1 = s1 * w + c(j + 1);
      s2 = s2 * w + c(j + 2);
      s3 = s3 * w + c(j + 3);
      s4 = s4 * w + c(j + 4);
    }
    r.phi1 = s1;
    r.phi2 = s2;
    r.phi3 = s3;
    r.phi4 = s4;
    return r;
  }
  const Real e = std::expm1(-z);
  r.phi1 = -e / z;
  r.phi2 = (z + e) / (z * z);
  r.phi3 = (Real(0.5) - r.phi2) / z;
  r.phi4 = (Real(1) / 6 - r.phi3) / z;
  return r;
}

Real phi1(Real z) { return phi_values(z).phi1; }
Real phi2(Real z) { return phi_values(z).phi2; }
Real phi3(Real z) { return phi_values(z).phi3; }
Real phi4(Real z) { return phi_values(z).phi4; }

// A is positive semi-definite, so trace(A) bounds its eigenvalues. Below 1 (a piece of a floc
// flight: about 0.05) the phi series applied to the vector converges as fast as the scalar one,
// with a matrix-vector product a term instead of an eigen decomposition; above, the
// eigenvectors of A.
PhiVectors phi_apply(const Eigen::Matrix<Real, 3, 3>& A, const Eigen::Matrix<Real, 3, 1>& w) {
  using Vec3 = Eigen::Matrix<Real, 3, 1>;
  PhiVectors r;
  const Real z_bound = A.trace();
  if (z_bound < 1) {
    const Eigen::Matrix<Real, 3, 3> minus_a = -A;
    const int n = series_terms(z_bound);
    Vec3 t = w;
    r.phi1_w = kInverseFactorial[1] * t;
    r.phi2_w = kInverseFactorial[2] * t;
    for (int j = 1; j <= n; ++j) {
      t = minus_a * t;
      r.phi1_w += kInverseFactorial[static_cast<std::size_t>(j + 1)] * t;
      r.phi2_w += kInverseFactorial[static_cast<std::size_t>(j + 2)] * t;
    }
    return r;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Real, 3, 3>> eig(A);
  const auto& V = eig.eigenvectors();
  Vec3 p1, p2;
  for (int k = 0; k < 3; ++k) {
    const PhiValues phi = phi_values(std::max(Real(0), eig.eigenvalues()(k)));
    p1(k) = phi.phi1;
    p2(k) = phi.phi2;
  }
  const Vec3 va = V.transpose() * w;
  r.phi1_w = V * p1.cwiseProduct(va);
  r.phi2_w = V * p2.cwiseProduct(va);
  return r;
}

void FreeFlight::size(Index np, Index nb) {
  const auto m = static_cast<std::size_t>(nb), n = static_cast<std::size_t>(np);
  for (auto* v : {&vx_m_per_s, &vy_m_per_s, &omega_rad_per_s, &dx_m, &dy_m, &dtheta_rad,
                  &drag_torque_impulse_N_m_s}) {
    v->resize(m);
  }
  for (auto* v : {&primary_dx_m, &primary_dy_m, &chord_deviation_m, &impulse_x_N_s,
                  &impulse_y_N_s, &drag_coefficient_N_s_per_m, &slip_m_per_s_, &fluid_rate_x_,
                  &fluid_rate_y_, &fluid_curvature_x_, &fluid_curvature_y_, &mid_coefficient_,
                  &slip_end_m_per_s_, &start_ux_, &start_uy_, &mid_ux_, &mid_uy_, &end_ux_,
                  &end_uy_, &start_porosity_, &start_coefficient_, &slip_end_c_, &start_slip_,
                  &flight_rotation_,
                  &x_start_m_, &y_start_m_}) {
    v->resize(n);
  }
  if (all_primaries_.size() != n) {
    all_primaries_.resize(n);
    std::iota(all_primaries_.begin(), all_primaries_.end(), Index(0));
  }
  if (all_bodies_.size() != m) {
    all_bodies_.resize(m);
    std::iota(all_bodies_.begin(), all_bodies_.end(), Index(0));
  }
}

namespace {

// m dv/dt = c (U0 + U1 t + U2 t^2 - v) + m_g g over h, U(t) the fluid velocity along the
// path (Duhamel with integral_0^h e^(-(h-s)c/m) s^k/k! ds = h^(k+1) phi_(k+1)(z)):
//   v(h) = v0 + h phi1 a0 + z h phi2 U1 + 2 z h^2 phi3 U2,
//   x(h) = x0 + h v0 + h^2 phi2 a0 + z h^2 phi3 U1 + 2 z h^3 phi4 U2,
// z = ch/m, a0 = (c (U0 - v0) + m_g g)/m.
struct LinearFlight {
  Vec2 dv, dx;
  Real accel_bound;  // >= |a(t)| on [0, h]
};

LinearFlight linear_flight(Real m, Real mg, Vec2 g, Real c, Vec2 v0, Vec2 u0, Vec2 u1, Vec2 u2,
                           Real h) {
  const Vec2 a0 = (c * (u0 - v0) + mg * g) / m;
  const Real z = c * h / m;
  const PhiValues phi = phi_values(z);
  LinearFlight f;
  f.dv = h * phi.phi1 * a0 + h * z * phi.phi2 * u1 + 2 * z * h * h * phi.phi3 * u2;
  f.dx = h * v0 + h * h * phi.phi2 * a0 + h * h * z * phi.phi3 * u1 + 2 * z * h * h * h * phi.phi4 * u2;
  // a(t) = a0 e^(-ct/m) + (1 - e^(-ct/m)) dU/dt-like terms: |a| <= |a0| + |U1| + 2 h |U2|
  f.accel_bound = a0.norm() + u1.norm() + 2 * h * u2.norm();
  return f;
}

}  // namespace

void FreeFlight::predict(PrimaryStore& p, const BodyStore& b, FluidSampler* fluid, DragLaw* drag,
                         const std::vector<Real>& gravity_mass_kg, Vec2 g, Real period_m,
                         Real time_s, Real H) {
  size(p.size(), b.size());
  predict_over(p, b, all_bodies_, all_primaries_, true, fluid, drag, gravity_mass_kg, g, period_m,
               time_s, H);
}

void FreeFlight::predict_selected(PrimaryStore& p, const BodyStore& b,
                                  std::span<const Index> bodies, std::span<const Index> primaries,
                                  FluidSampler* fluid, DragLaw* drag,
                                  const std::vector<Real>& gravity_mass_kg, Vec2 g, Real period_m,
                                  Real time_s, Real H) {
  size(p.size(), b.size());
  predict_over(p, b, bodies, primaries, false, fluid, drag, gravity_mass_kg, g, period_m, time_s,
               H);
}

void FreeFlight::predict_over(PrimaryStore& p, const BodyStore& b, std::span<const Index> bodies,
                              std::span<const Index> primaries, bool everything,
                              FluidSampler* fluid, DragLaw* drag,
                              const std::vector<Real>& gravity_mass_kg, Vec2 g, Real period_m,
                              Real time_s, Real H) {
  step_s = H;
  // Every pass below treats each primary (or body) on its own: threaded in blocks
  // (dem/parallel.hpp), with identical results for any thread count.
  const auto np = static_cast<Index>(primaries.size()), nb = static_cast<Index>(bodies.size());
  auto each_primary = [&](auto&& f) {
    parallel::blocks(np, [&](Index q0, Index q1) {
      for (Index q = q0; q < q1; ++q) f(primaries[static_cast<std::size_t>(q)]);
    });
  };
  auto each_body = [&](auto&& f) {
    parallel::blocks(nb, [&](Index q0, Index q1) {
      for (Index q = q0; q < q1; ++q) f(bodies[static_cast<std::size_t>(q)]);
    });
  };
  each_primary([&](Index i) {
    start_ux_[i] = p.fluid_ux_m_per_s[i];
    start_uy_[i] = p.fluid_uy_m_per_s[i];
    start_porosity_[i] = p.porosity[i];
  });
  const bool rotation = rotational_resistance_N_m_s != nullptr;
  if (rotation) {
    each_primary([&](Index i) { flight_rotation_[i] = p.fluid_rotation_rad_per_s[i]; });
  }
  // The passes below are the free primaries' (bodies of one). A floc's primaries get their
  // fluid samples, slips and drag coefficients in fly_floc, piece by piece: evaluating them
  // here too cost nearly half of the flights of a late state, whose primaries are almost all
  // in flocs (docs/multirate.md "Free flights of flocs").
  singles_.clear();
  for (const Index k : bodies) {
    if (b.count[k] == 1) singles_.push_back(b.first[k]);
  }
  const bool all_single = everything && singles_.size() == primaries.size();
  const auto ns = static_cast<Index>(singles_.size());
  auto each_single = [&](auto&& f) {
    parallel::blocks(ns, [&](Index q0, Index q1) {
      for (Index q = q0; q < q1; ++q) f(singles_[static_cast<std::size_t>(q)]);
    });
  };
  // Predictor: the fluid and the coefficient at the start, the fluid held.
  each_single([&](Index i) {
    const Index k = p.body[i];
    const Real w = b.omega_rad_per_s[k];
    const Real ux = p.fluid_ux_m_per_s[i] - (b.vx_m_per_s[k] - w * p.ry_m[i]);
    const Real uy = p.fluid_uy_m_per_s[i] - (b.vy_m_per_s[k] + w * p.rx_m[i]);
    slip_m_per_s_[i] = std::sqrt(ux * ux + uy * uy);
    fluid_rate_x_[i] = fluid_rate_y_[i] = fluid_curvature_x_[i] = fluid_curvature_y_[i] = 0;
  });
  if (drag == nullptr) {
    each_single([&](Index i) { drag_coefficient_N_s_per_m[i] = 0; });
  } else {
    drag->coefficients(p, singles_, slip_m_per_s_.data(), drag_coefficient_N_s_per_m.data());
  }
  each_single([&](Index i) { start_slip_[i] = slip_m_per_s_[i]; });
  auto fly_free_primaries = [&]() {
    each_body([&](Index k) {
      if (b.count[k] != 1) return;
      const Index i = b.first[k];
      fly_free_primary(b, k, gravity_mass_kg[static_cast<std::size_t>(i)], g);
    });
  };
  fly_free_primaries();
  if ((drag != nullptr || fluid != nullptr) && ns > 0) {
    // Corrector: the fluid at the end of each predicted path, varying linearly in time along
    // it (porosity held at its start value), and the drag coefficient averaged over the
    // predicted slip history by Simpson's rule, c = (c(s0) + 4 c(s_mid) + c(s_end)) / 6: the
    // decay of a slip is exp(-(1/m) integral of c dt), so the time average is what counts.
    if (fluid) {
      // the fluid at the predicted middle and end of each path: U(t) quadratic in time
      each_single([&](Index i) {
        x_start_m_[i] = p.x_m[i];
        y_start_m_[i] = p.y_m[i];
      });
      auto sample_along = [&](Real fraction, std::vector<Real>& ux, std::vector<Real>& uy) {
        each_single([&](Index i) {
          Real x = x_start_m_[i] + fraction * primary_dx_m[i];
          if (x >= period_m) x -= period_m;
          if (x < 0) x += period_m;
          p.x_m[i] = x;
          p.y_m[i] = y_start_m_[i] + fraction * primary_dy_m[i];
        });
        if (all_single) {
          fluid->sample(p, time_s + fraction * H);  // the whole store: one contiguous pass
        } else {
          fluid->sample_primaries(p, singles_, time_s + fraction * H);
        }
        each_single([&](Index i) {
          ux[i] = p.fluid_ux_m_per_s[i];
          uy[i] = p.fluid_uy_m_per_s[i];
        });
      };
      sample_along(Real(0.5), mid_ux_, mid_uy_);
      // a free primary's rotation relaxes toward the fluid's rotation at its path's middle
      if (rotation) {
        for (const Index i : singles_) flight_rotation_[i] = p.fluid_rotation_rad_per_s[i];
      }
      sample_along(Real(1), end_ux_, end_uy_);
      each_single([&](Index i) {
        p.x_m[i] = x_start_m_[i];
        p.y_m[i] = y_start_m_[i];
        fluid_rate_x_[i] = (4 * mid_ux_[i] - 3 * start_ux_[i] - end_ux_[i]) / H;
        fluid_rate_y_[i] = (4 * mid_uy_[i] - 3 * start_uy_[i] - end_uy_[i]) / H;
        fluid_curvature_x_[i] = 2 * (end_ux_[i] - 2 * mid_ux_[i] + start_ux_[i]) / (H * H);
        fluid_curvature_y_[i] = 2 * (end_uy_[i] - 2 * mid_uy_[i] + start_uy_[i]) / (H * H);
        p.porosity[i] = start_porosity_[i];
      });
    }
    if (drag) {
      each_single([&](Index i) { start_coefficient_[i] = drag_coefficient_N_s_per_m[i]; });
      each_body([&](Index k) {
        if (b.count[k] != 1) return;
        const Index i = b.first[k];
        const Real m = b.mass_kg[k], mg = gravity_mass_kg[static_cast<std::size_t>(i)];
        const Vec2 v0(b.vx_m_per_s[k], b.vy_m_per_s[k]), u0(start_ux_[i], start_uy_[i]);
        const Vec2 u1(fluid_rate_x_[i], fluid_rate_y_[i]);
        const Vec2 u2(fluid_curvature_x_[i], fluid_curvature_y_[i]);
        const Real c0 = start_coefficient_[i];
        const Vec2 v_mid = v0 + linear_flight(m, mg, g, c0, v0, u0, u1, u2, Real(0.5) * H).dv;
        const Vec2 v_end = v0 + linear_flight(m, mg, g, c0, v0, u0, u1, u2, H).dv;
        slip_m_per_s_[i] = (u0 + Real(0.5) * H * u1 + Real(0.25) * H * H * u2 - v_mid).norm();
        slip_end_m_per_s_[i] = (u0 + H * u1 + H * H * u2 - v_end).norm();
      });
      drag->coefficients(p, singles_, slip_m_per_s_.data(), mid_coefficient_.data());
      drag->coefficients(p, singles_, slip_end_m_per_s_.data(), drag_coefficient_N_s_per_m.data());
      each_single([&](Index i) {
        slip_end_c_[i] = drag_coefficient_N_s_per_m[i];
        drag_coefficient_N_s_per_m[i] =
            (start_coefficient_[i] + 4 * mid_coefficient_[i] + drag_coefficient_N_s_per_m[i]) / 6;
      });
    }
    fly_free_primaries();
    // A free primary whose slip relaxes fast while the drag coefficient changes (after a
    // collision; Schiller-Naumann) strays from the flight with one averaged coefficient, at
    // second order in that change: such a flight is taken in pieces, each with its own
    // predictor and corrector, when its estimated displacement error (change of c over the
    // step, times the slip, times H, times cH/m) exceeds displacement_tolerance_m.
    if (drag && std::isfinite(displacement_tolerance_m)) {
      for (const Index k : bodies) {  // serial: rare (off by default), and it counts pieces
        if (b.count[k] != 1) continue;
        const Index i = b.first[k];
        const Real change = std::abs(slip_end_c_[i] - start_coefficient_[i]) / start_coefficient_[i];
        const Real z = start_coefficient_[i] * H / b.mass_kg[k];
        const Real estimate = change * start_slip_[i] * H * z;
        if (!(estimate > displacement_tolerance_m)) continue;
        const int pieces = std::clamp(
            static_cast<int>(std::ceil(std::sqrt(estimate / displacement_tolerance_m))), 2, 16);
        ++pieced_primaries;
        pieces_flown += static_cast<std::uint64_t>(pieces);
        fly_free_primary_in_pieces(p, b, k, gravity_mass_kg[static_cast<std::size_t>(i)], g,
                                   fluid, drag, period_m, time_s, pieces);
      }
    }
  }
  // Flocs: pieces with their own fluid samples (a floc turns while it flies); each floc on
  // one thread, with that thread's scratch (its fluid samples and drag coefficients stay on it).
  floc_scratch_.resize(std::max(floc_scratch_.size(), static_cast<std::size_t>(parallel::threads_for(nb))));
  parallel::blocks_with_slot(nb, [&](Index q0, Index q1, int slot) {
    FlocScratch& scratch = floc_scratch_[static_cast<std::size_t>(slot)];
    for (Index q = q0; q < q1; ++q) {
      const Index k = bodies[static_cast<std::size_t>(q)];
      if (b.count[k] > 1) fly_floc(scratch, p, b, k, fluid, drag, gravity_mass_kg, g, period_m, time_s);
    }
  });
}


void FreeFlight::fly_free_primary(const BodyStore& b, Index k, Real mg, Vec2 g) {
  const Real H = step_s;
  const Index i = b.first[k];
  const Real m = b.mass_kg[k];
  const Vec2 v0(b.vx_m_per_s[k], b.vy_m_per_s[k]);
  const LinearFlight f =
      linear_flight(m, mg, g, drag_coefficient_N_s_per_m[i], v0, Vec2(start_ux_[i], start_uy_[i]),
                    Vec2(fluid_rate_x_[i], fluid_rate_y_[i]),
                    Vec2(fluid_curvature_x_[i], fluid_curvature_y_[i]), H);
  set_free_primary_flight(b, k, mg, g, f.dv, f.dx, f.accel_bound);
}

void FreeFlight::set_free_primary_flight(const BodyStore& b, Index k, Real mg, Vec2 g, Vec2 dv,
                                         Vec2 dx, Real accel_bound) {
  const Real H = step_s;
  const Index i = b.first[k];
  const Real m = b.mass_kg[k];
  vx_m_per_s[k] = b.vx_m_per_s[k] + dv.x();
  vy_m_per_s[k] = b.vy_m_per_s[k] + dv.y();
  const Real w0 = b.omega_rad_per_s[k];
  if (rotational_resistance_N_m_s == nullptr) {
    omega_rad_per_s[k] = w0;  // no torque on a free sphere (Eq 6)
    dtheta_rad[k] = w0 * H;
  } else {
    // I dw/dt = k (Omega - w), exact with Omega held (the fluid at the path's middle)
    const Real I = b.inertia_kg_m2[k], kr = (*rotational_resistance_N_m_s)[static_cast<std::size_t>(i)];
    const PhiValues phi = phi_values(kr * H / I);
    const Real alpha0 = kr * (flight_rotation_[i] - w0) / I;
    omega_rad_per_s[k] = w0 + H * phi.phi1 * alpha0;
    dtheta_rad[k] = H * w0 + H * H * phi.phi2 * alpha0;
  }
  dx_m[k] = dx.x();
  dy_m[k] = dx.y();
  primary_dx_m[i] = dx.x();
  primary_dy_m[i] = dx.y();
  drag_torque_impulse_N_m_s[k] = 0;
  // the path strays from its chord by at most H^2 max|a| / 8
  chord_deviation_m[i] = H * H * accel_bound / 8;
  // exact: m (v1 - v0) = J + m_g g H
  impulse_x_N_s[i] = m * dv.x() - mg * g.x() * H;
  impulse_y_N_s[i] = m * dv.y() - mg * g.y() * H;
}

void FreeFlight::fly_free_primary_in_pieces(PrimaryStore& p, const BodyStore& b, Index k, Real mg,
                                            Vec2 g, FluidSampler* fluid, DragLaw* drag,
                                            Real period_m, Real time_s, int pieces) {
  const Real H = step_s, h = H / pieces;
  const Index i = b.first[k];
  const Real m = b.mass_kg[k];
  const Real x0 = p.x_m[i], y0 = p.y_m[i];
  const Index one[1] = {i};
  auto fluid_at = [&](Vec2 offset) {
    Real x = x0 + offset.x();
    if (x >= period_m) x -= period_m;
    if (x < 0) x += period_m;
    p.x_m[i] = x;
    p.y_m[i] = y0 + offset.y();
    if (fluid) fluid->sample_primaries(p, one, time_s);
    return Vec2(p.fluid_ux_m_per_s[i], p.fluid_uy_m_per_s[i]);
  };
  auto coefficient_at = [&](Vec2 slip) {
    slip_m_per_s_[i] = slip.norm();
    if (drag) drag->coefficients(p, one, slip_m_per_s_.data(), drag_coefficient_N_s_per_m.data());
    return drag ? drag_coefficient_N_s_per_m[i] : Real(0);
  };
  Vec2 v(b.vx_m_per_s[k], b.vy_m_per_s[k]), disp(0, 0);
  Real accel_bound = 0;
  for (int s = 0; s < pieces; ++s) {
    const Vec2 u0 = fluid_at(disp);
    const LinearFlight pred =
        linear_flight(m, mg, g, coefficient_at(u0 - v), v, u0, Vec2(0, 0), Vec2(0, 0), h);
    const Vec2 u1 = (fluid_at(disp + pred.dx) - u0) / h;
    const Vec2 mean_slip = u0 + Real(0.5) * h * u1 - pred.dx / h;
    const LinearFlight corr =
        linear_flight(m, mg, g, coefficient_at(mean_slip), v, u0, u1, Vec2(0, 0), h);
    v += corr.dv;
    disp += corr.dx;
    accel_bound = std::max(accel_bound, corr.accel_bound);
  }
  p.x_m[i] = x0;
  p.y_m[i] = y0;
  set_free_primary_flight(b, k, mg, g, v - Vec2(b.vx_m_per_s[k], b.vy_m_per_s[k]), disp, accel_bound);
}

namespace {

using Mat3 = Eigen::Matrix<Real, 3, 3>;
using Vec3 = Eigen::Matrix<Real, 3, 1>;

// One flight of a floc over h with everything frozen: velocity change, integral of the
// velocity and |M^1/2 a0| (which bounds |M^1/2 dq/dt| over the flight).
struct FlocPiece {
  Vec3 dq, integral;
  Real accel_norm;
};

FlocPiece floc_piece(const PrimaryStore& p, const std::vector<Index>& members, const Real* c,
                     const Real* lx, const Real* ly, const std::vector<Real>& gravity_mass_kg,
                     const std::vector<Real>* rotational_resistance, Vec2 g, Real m, Real I,
                     const Vec3& q0, Real h) {
  Mat3 D = Mat3::Zero();
  Vec3 f = Vec3::Zero();
  for (std::size_t n = 0; n < members.size(); ++n) {
    const Index i = members[n];
    const Real rx = lx[n], ry = ly[n], ci = c[n];
    const Real ux = p.fluid_ux_m_per_s[i], uy = p.fluid_uy_m_per_s[i];
    const Real mg = gravity_mass_kg[static_cast<std::size_t>(i)];
    D(0, 0) += ci;
    D(0, 2) -= ci * ry;
    D(1, 2) += ci * rx;
    D(2, 2) += ci * (rx * rx + ry * ry);
    f(0) += ci * ux + mg * g.x();
    f(1) += ci * uy + mg * g.y();
    f(2) += ci * (rx * uy - ry * ux) + mg * (rx * g.y() - ry * g.x());
  }
  if (rotational_resistance != nullptr) {  // the hydrodynamic torque about each centre
    for (const Index i : members) {
      const Real kr = (*rotational_resistance)[static_cast<std::size_t>(i)];
      D(2, 2) += kr;
      f(2) += kr * p.fluid_rotation_rad_per_s[i];
    }
  }
  D(1, 1) = D(0, 0);
  D(2, 0) = D(0, 2);
  D(2, 1) = D(1, 2);
  const Vec3 sqrt_m(std::sqrt(m), std::sqrt(m), std::sqrt(I));
  const Vec3 a0 = (f - D * q0).cwiseQuotient(Vec3(m, m, I));
  // h M^-1 D = M^-1/2 (h S) M^1/2 with S = M^-1/2 D M^-1/2 symmetric positive semi-definite.
  const Mat3 S = sqrt_m.cwiseInverse().asDiagonal() * D * sqrt_m.cwiseInverse().asDiagonal();
  const Vec3 a0s = sqrt_m.cwiseProduct(a0);  // M^1/2 a0
  const PhiVectors w = phi_apply(h * S, a0s);
  const Vec3& w1 = w.phi1_w;
  const Vec3& w2 = w.phi2_w;
  FlocPiece out;
  out.dq = h * sqrt_m.cwiseInverse().cwiseProduct(w1);
  out.integral = h * q0 + h * h * sqrt_m.cwiseInverse().cwiseProduct(w2);
  out.accel_norm = a0s.norm();
  return out;
}

constexpr int kMaxPieces = 256;

}  // namespace

void FreeFlight::fly_floc(FlocScratch& scratch, PrimaryStore& p, const BodyStore& b, Index k,
                          FluidSampler* fluid, DragLaw* drag,
                          const std::vector<Real>& gravity_mass_kg, Vec2 g, Real period_m,
                          Real time_s) {
  const Real H = step_s;
  scratch.members.clear();
  for (Index i = b.first[k]; i != kNone; i = p.next[i]) scratch.members.push_back(i);
  const std::size_t n = scratch.members.size();
  for (auto* v : {&scratch.r0x, &scratch.r0y, &scratch.x0, &scratch.y0, &scratch.lx, &scratch.ly,
                  &scratch.c, &scratch.jx, &scratch.jy}) {
    v->assign(n, 0);
  }
  for (std::size_t a = 0; a < n; ++a) {
    const Index i = scratch.members[a];
    scratch.r0x[a] = p.rx_m[i];
    scratch.r0y[a] = p.ry_m[i];
    scratch.x0[a] = p.x_m[i];
    scratch.y0[a] = p.y_m[i];
  }
  const Real m = b.mass_kg[k], I = b.inertia_kg_m2[k];
  Vec3 q(b.vx_m_per_s[k], b.vy_m_per_s[k], b.omega_rad_per_s[k]);
  Real theta = 0, disp_x = 0, disp_y = 0, torque_impulse = 0;
  Real a_max = 0;

  // Places the floc's primaries at (displacement, turn) from the start, samples the fluid there
  // and takes the drag coefficients at the slip of the velocity (vx, vy, w).
  auto fluid_and_coefficients = [&](Real dx, Real dy, Real turn, Real vx, Real vy, Real w) {
    const Real ct = std::cos(turn), st = std::sin(turn);
    for (std::size_t a = 0; a < n; ++a) {
      const Index i = scratch.members[a];
      scratch.lx[a] = ct * scratch.r0x[a] - st * scratch.r0y[a];
      scratch.ly[a] = st * scratch.r0x[a] + ct * scratch.r0y[a];
      Real x = scratch.x0[a] + dx + scratch.lx[a] - scratch.r0x[a];
      if (x >= period_m) x -= period_m;
      if (x < 0) x += period_m;
      p.x_m[i] = x;
      p.y_m[i] = scratch.y0[a] + dy + scratch.ly[a] - scratch.r0y[a];
    }
    if (fluid) fluid->sample_primaries(p, scratch.members, time_s);
    for (const Index i : scratch.members) p.porosity[i] = start_porosity_[i];  // held over the flight
    for (std::size_t a = 0; a < n; ++a) {
      const Index i = scratch.members[a];
      const Real ux = p.fluid_ux_m_per_s[i] - (vx - w * scratch.ly[a]);
      const Real uy = p.fluid_uy_m_per_s[i] - (vy + w * scratch.lx[a]);
      slip_m_per_s_[i] = std::sqrt(ux * ux + uy * uy);
    }
    if (drag) {
      drag->coefficients(p, scratch.members, slip_m_per_s_.data(), drag_coefficient_N_s_per_m.data());
    }
    for (std::size_t a = 0; a < n; ++a) {
      scratch.c[a] = drag ? drag_coefficient_N_s_per_m[scratch.members[a]] : Real(0);
    }
  };
  auto piece = [&](const Vec3& q0, Real h) {
    return floc_piece(p, scratch.members, scratch.c.data(), scratch.lx.data(), scratch.ly.data(),
                      gravity_mass_kg, rotational_resistance_N_m_s, g, m, I, q0, h);
  };

  // How many pieces: the turn of a whole-step flight from the start.
  fluid_and_coefficients(0, 0, 0, q(0), q(1), q(2));
  const Real turn = std::abs(piece(q, H).integral(2));
  const int pieces =
      std::clamp(static_cast<int>(std::ceil(turn / turn_per_piece_rad)), 1, kMaxPieces);
#pragma omp atomic
  ++pieced_flocs;
#pragma omp atomic
  pieces_flown += static_cast<std::uint64_t>(pieces);
  const Real h = H / pieces;
  for (int s = 0; s < pieces; ++s) {
    // predictor from the piece's start, corrector at its predicted midpoint
    if (s > 0) fluid_and_coefficients(disp_x, disp_y, theta, q(0), q(1), q(2));
    const FlocPiece pred = piece(q, h);
    const Vec3 mean = pred.integral / h;
    fluid_and_coefficients(disp_x + Real(0.5) * pred.integral(0), disp_y + Real(0.5) * pred.integral(1),
                           theta + Real(0.5) * pred.integral(2), mean(0), mean(1), mean(2));
    const FlocPiece corr = piece(q, h);
    for (std::size_t a = 0; a < n; ++a) {
      const Index i = scratch.members[a];
      // J_i = c_i (U_i h - integral of v_i), v_i = v + omega x r_i
      const Real jx = scratch.c[a] * (p.fluid_ux_m_per_s[i] * h -
                                      (corr.integral(0) - scratch.ly[a] * corr.integral(2)));
      const Real jy = scratch.c[a] * (p.fluid_uy_m_per_s[i] * h -
                                      (corr.integral(1) + scratch.lx[a] * corr.integral(2)));
      scratch.jx[a] += jx;
      scratch.jy[a] += jy;
      torque_impulse += scratch.lx[a] * jy - scratch.ly[a] * jx;
    }
    a_max = std::max({a_max, pred.accel_norm, corr.accel_norm});
    q += corr.dq;
    theta += corr.integral(2);
    disp_x += corr.integral(0);
    disp_y += corr.integral(1);
  }

  vx_m_per_s[k] = q(0);
  vy_m_per_s[k] = q(1);
  omega_rad_per_s[k] = q(2);
  dx_m[k] = disp_x;
  dy_m[k] = disp_y;
  dtheta_rad[k] = theta;
  drag_torque_impulse_N_m_s[k] = torque_impulse;
  // |M^1/2 dq/dt| does not grow within a piece (M^-1 D is similar to a positive
  // semi-definite matrix); the largest over the pieces bounds the whole flight.
  const Real a_cg = a_max / std::sqrt(m), alpha = a_max / std::sqrt(I);
  const Real w_max = std::abs(b.omega_rad_per_s[k]) + H * alpha;
  const Real ct = std::cos(theta), st = std::sin(theta);
  for (std::size_t a = 0; a < n; ++a) {
    const Index i = scratch.members[a];
    p.x_m[i] = scratch.x0[a];
    p.y_m[i] = scratch.y0[a];
    const Real r = std::sqrt(scratch.r0x[a] * scratch.r0x[a] + scratch.r0y[a] * scratch.r0y[a]);
    primary_dx_m[i] = disp_x + (ct * scratch.r0x[a] - st * scratch.r0y[a]) - scratch.r0x[a];
    primary_dy_m[i] = disp_y + (st * scratch.r0x[a] + ct * scratch.r0y[a]) - scratch.r0y[a];
    chord_deviation_m[i] = H * H * (a_cg + r * (alpha + w_max * w_max)) / 8;
    impulse_x_N_s[i] = scratch.jx[a];
    impulse_y_N_s[i] = scratch.jy[a];
  }
}

}  // namespace afloc::dem
