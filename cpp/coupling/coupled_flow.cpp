#include "coupling/coupled_flow.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <span>

#include "core/error.hpp"
#include "dem/parallel.hpp"
#include "io/binary_archive.hpp"

namespace afloc::coupling {

CoupledFlow::CoupledFlow(flow::PorousFlowSolver solver, const CellGrid& grid,
                         const CoupledFlowParameters& q)
    : solver_(std::move(solver)),
      grid_(grid),
      mode_(q.mode),
      exchange_(q.exchange),
      cell_volume_m3_(grid.dx() * grid.dy() * q.thickness_m),
      density_kg_per_m3_(q.fluid_density_kg_per_m3),
      transfer_(grid.nx, grid.ny, grid.length_m, grid.width_m) {
  const auto cells = static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny);
  eps_2d_.assign(cells, 1);
  eps_3d_.assign(cells, 1);
}

// The bilinear interpolation of StaggeredTransfer (u_stencil, v_stencil, cell_stencil without
// folding) written out for the per-step loop: one pair of cell coordinates per primary.
struct FieldSampler {
  const Real* ud;
  const Real* vd;
  const Real* ed;
  int nx, ny;
  Real inv_dx, inv_dy;

  void operator()(dem::PrimaryStore& p, dem::Index i) const {
    const int nu = nx + 1, nv = nx + 2;
    const Real fx_max = static_cast<Real>(nx);
    const Real fx = std::clamp(p.x_m[i] * inv_dx, Real(0), fx_max);
    const Real fy = std::clamp(p.y_m[i] * inv_dy, Real(0), static_cast<Real>(ny));
    // u at x-faces (i, j - 1/2): columns i0, i0 + 1 (face 0 is face nx), rows with ghosts
    int iu = std::min(static_cast<int>(fx), nx - 1);
    const Real tx = fx - iu;
    const Real gy = fy + Real(0.5);
    int ju = std::min(static_cast<int>(gy), ny);
    const Real ty = gy - ju;
    const int iu0 = iu == 0 ? nx : iu;
    const Real uu = (1 - ty) * ((1 - tx) * ud[iu0 + nu * ju] + tx * ud[iu + 1 + nu * ju]) +
                    ty * ((1 - tx) * ud[iu0 + nu * (ju + 1)] + tx * ud[iu + 1 + nu * (ju + 1)]);
    // v at y-faces (i - 1/2, j): columns with periodic ghosts, rows 0..ny
    const Real gx = fx + Real(0.5);
    const int iv = std::min(static_cast<int>(gx), nx);
    const Real sx = gx - iv;
    const int jv = std::min(static_cast<int>(fy), ny - 1);
    const Real sy = fy - jv;
    const int iv0 = iv == 0 ? nx : iv, iv1 = iv + 1 == nx + 1 ? 1 : iv + 1;
    const Real vv = (1 - sy) * ((1 - sx) * vd[iv0 + nv * jv] + sx * vd[iv1 + nv * jv]) +
                    sy * ((1 - sx) * vd[iv0 + nv * (jv + 1)] + sx * vd[iv1 + nv * (jv + 1)]);
    // porosity at cell centres ((i + 1/2) dx, (j + 1/2) dy), periodic in x, constant beyond
    // the first and last centres across the width
    const int ic = static_cast<int>(gx) - 1;  // in [-1, nx - 1]
    const Real cx = gx - (ic + 1);
    const int ic0 = ic < 0 ? nx - 1 : ic, ic1 = ic + 1 >= nx ? 0 : ic + 1;
    const Real hy = fy - Real(0.5);
    int jc = hy < 0 ? 0 : std::min(static_cast<int>(hy), ny - 2);
    Real cy = hy < 0 ? Real(0) : std::min(hy - jc, Real(1));
    if (ny == 1) {
      jc = 0;
      cy = 0;
    }
    const int jc1 = std::min(jc + 1, ny - 1);
    const Real ee = (1 - cy) * ((1 - cx) * ed[ic0 + nx * jc] + cx * ed[ic1 + nx * jc]) +
                    cy * ((1 - cx) * ed[ic0 + nx * jc1] + cx * ed[ic1 + nx * jc1]);
    p.fluid_ux_m_per_s[i] = uu;
    p.fluid_uy_m_per_s[i] = vv;
    p.porosity[i] = ee;
  }

  // The fluid's rotation rate, half the vorticity (dv/dx - du/dy)/2, at the centre: the
  // derivatives of the same bilinear interpolants (du/dy of the u one is constant between its
  // two face rows, dv/dx of the v one between its two columns; at the wall the ghost row of
  // the no-slip condition gives the wall gradient). Only a hydrodynamic torque asks for it.
  [[nodiscard]] Real rotation(const dem::PrimaryStore& p, dem::Index i) const {
    const int nu = nx + 1, nv = nx + 2;
    const Real fx = std::clamp(p.x_m[i] * inv_dx, Real(0), static_cast<Real>(nx));
    const Real fy = std::clamp(p.y_m[i] * inv_dy, Real(0), static_cast<Real>(ny));
    const int iu = std::min(static_cast<int>(fx), nx - 1);
    const Real tx = fx - iu;
    const int ju = std::min(static_cast<int>(fy + Real(0.5)), ny);
    const int iu0 = iu == 0 ? nx : iu;
    const Real dudy = ((1 - tx) * (ud[iu0 + nu * (ju + 1)] - ud[iu0 + nu * ju]) +
                       tx * (ud[iu + 1 + nu * (ju + 1)] - ud[iu + 1 + nu * ju])) * inv_dy;
    const Real gx = fx + Real(0.5);
    const int iv = std::min(static_cast<int>(gx), nx);
    const int jv = std::min(static_cast<int>(fy), ny - 1);
    const Real sy = fy - jv;
    const int iv0 = iv == 0 ? nx : iv, iv1 = iv + 1 == nx + 1 ? 1 : iv + 1;
    const Real dvdx = ((1 - sy) * (vd[iv1 + nv * jv] - vd[iv0 + nv * jv]) +
                       sy * (vd[iv1 + nv * (jv + 1)] - vd[iv0 + nv * (jv + 1)])) * inv_dx;
    return Real(0.5) * (dvdx - dudy);
  }
};

FieldSampler CoupledFlow::field_sampler() {
  return {solver_.field(flow::Field::U).data(), solver_.field(flow::Field::V).data(),
          eps_3d_.data(), grid_.nx, grid_.ny, 1 / grid_.dx(), 1 / grid_.dy()};
}

void CoupledFlow::sample(dem::PrimaryStore& p, Real /*time_s*/) {
  // The fluid is held over the DEM sub-steps of a fluid step (docs/coupling.md).
  const FieldSampler at = field_sampler();
  // per primary (threaded: dem/parallel.hpp)
  const bool rotation = rotation_wanted_;
  dem::parallel::blocks(p.size(), [&](dem::Index i0, dem::Index i1) {
    for (dem::Index i = i0; i < i1; ++i) at(p, i);
    if (rotation) {
      for (dem::Index i = i0; i < i1; ++i) p.fluid_rotation_rad_per_s[i] = at.rotation(p, i);
    }
  });
}

void CoupledFlow::sample_range(dem::PrimaryStore& p, dem::Index begin, dem::Index end,
                               Real /*time_s*/) {
  const FieldSampler at = field_sampler();  // reads the solver's fields only
  for (dem::Index i = begin; i < end; ++i) at(p, i);
  if (rotation_wanted_) {
    for (dem::Index i = begin; i < end; ++i) p.fluid_rotation_rad_per_s[i] = at.rotation(p, i);
  }
}

void CoupledFlow::sample_primaries(dem::PrimaryStore& p, std::span<const dem::Index> primaries,
                                   Real /*time_s*/) {
  const FieldSampler at = field_sampler();
  const bool rotation = rotation_wanted_;
  dem::parallel::blocks(static_cast<dem::Index>(primaries.size()), [&](dem::Index q0, dem::Index q1) {
    for (dem::Index q = q0; q < q1; ++q) at(p, primaries[static_cast<std::size_t>(q)]);
    if (rotation) {
      for (dem::Index q = q0; q < q1; ++q) {
        const dem::Index i = primaries[static_cast<std::size_t>(q)];
        p.fluid_rotation_rad_per_s[i] = at.rotation(p, i);
      }
    }
  });
}

Real CoupledFlow::velocity_at(Real x, Real y) const {
  const auto u = solver_.field(flow::Field::U);
  const Stencil su = transfer_.u_stencil(x, y, false);
  Real uu = 0;
  for (int k = 0; k < 4; ++k) uu += su.weight[k] * u.data()[su.index[k]];
  return uu;
}

Real CoupledFlow::shear_rate_at(Real /*x*/, Real y) const {
  // du/dy of the streamwise mean profile, between the two face rows around y.
  const auto u = solver_.field(flow::Field::U);
  const int nx = grid_.nx;
  const Real dy = grid_.dy();
  const int j = std::clamp(static_cast<int>(std::floor(y / dy + Real(0.5))), 0, grid_.ny);
  Real lo = 0, hi = 0;
  for (int i = 1; i <= nx; ++i) {
    lo += u(i, j);
    hi += u(i, j + 1);
  }
  return (hi - lo) / (nx * dy);
}

void CoupledFlow::attach_exchange_inputs(const dem::BodyStore& bodies, std::unique_ptr<dem::DragLaw> drag) {
  if (!drag || !drag->has_scalar_coefficient()) {
    throw InputError("the semi-implicit exchange needs a drag law of the form F = c slip (" +
                     std::string(drag ? drag->name() : "none") + " is not)");
  }
  bodies_ = &bodies;
  drag_ = std::move(drag);
}

void CoupledFlow::primary_velocities(const dem::PrimaryStore& p, std::vector<Real>& vx,
                                     std::vector<Real>& vy) const {
  const auto n = static_cast<std::size_t>(p.size());
  vx.resize(n);
  vy.resize(n);
  const dem::BodyStore& b = *bodies_;
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(p.body[i]);
    vx[i] = b.vx_m_per_s[k] - b.omega_rad_per_s[k] * p.ry_m[i];
    vy[i] = b.vy_m_per_s[k] + b.omega_rad_per_s[k] * p.rx_m[i];
  }
}

void CoupledFlow::prime(const dem::PrimaryStore& p) {
  last_drag_x_ = p.drag_x_N;
  last_drag_y_ = p.drag_y_N;
  impulse_x_.assign(p.drag_x_N.size(), 0);
  impulse_y_.assign(p.drag_y_N.size(), 0);
  accumulated_time_s_ = 0;
  if (mode_ == CouplingMode::two_way && exchange_ == ExchangeScheme::semi_implicit) {
    if (bodies_ == nullptr) {
      throw InputError("the semi-implicit exchange needs attach_exchange_inputs before prime");
    }
    primary_velocities(p, v_prev_x_, v_prev_y_);
  }
}

void CoupledFlow::after_forces(const dem::PrimaryStore& p, Real dt_s) {
  if (mode_ != CouplingMode::two_way) return;
  const auto n = static_cast<dem::Index>(p.drag_x_N.size());
  dem::parallel::blocks(n, [&](dem::Index i0, dem::Index i1) { exchange_range(p, i0, i1, dt_s); });
  finish_exchange(dt_s);
}

void CoupledFlow::exchange_range(const dem::PrimaryStore& p, dem::Index begin, dem::Index end,
                                 Real dt_s) {
  if (mode_ != CouplingMode::two_way) return;
  // The drag's part of the two half kicks of this step: dt/2 (F_n + F_n+1), per primary.
  const Real h = Real(0.5) * dt_s;
  for (dem::Index i = begin; i < end; ++i) {
    impulse_x_[i] += h * (last_drag_x_[i] + p.drag_x_N[i]);
    impulse_y_[i] += h * (last_drag_y_[i] + p.drag_y_N[i]);
    last_drag_x_[i] = p.drag_x_N[i];
    last_drag_y_[i] = p.drag_y_N[i];
  }
}

void CoupledFlow::finish_exchange(Real dt_s) {
  if (mode_ == CouplingMode::two_way) accumulated_time_s_ += dt_s;
}

void CoupledFlow::accumulate_step_impulse(const dem::PrimaryStore& p,
                                          std::span<const dem::Index> primaries, Real dt_s) {
  if (mode_ != CouplingMode::two_way) return;
  const Real h = Real(0.5) * dt_s;
  dem::parallel::blocks(static_cast<dem::Index>(primaries.size()), [&](dem::Index q0, dem::Index q1) {
    for (dem::Index q = q0; q < q1; ++q) {
      const dem::Index i = primaries[static_cast<std::size_t>(q)];
      impulse_x_[i] += h * (last_drag_x_[i] + p.drag_x_N[i]);
      impulse_y_[i] += h * (last_drag_y_[i] + p.drag_y_N[i]);
      last_drag_x_[i] = p.drag_x_N[i];
      last_drag_y_[i] = p.drag_y_N[i];
    }
  });
}

void CoupledFlow::accumulate_flight_impulse(const dem::PrimaryStore& p,
                                            std::span<const dem::Index> primaries,
                                            const Real* jx, const Real* jy) {
  if (mode_ != CouplingMode::two_way) return;
  // The exact impulse of the free flight; the drag at its end starts the trapezoid of the
  // fine steps that may follow.
  dem::parallel::blocks(static_cast<dem::Index>(primaries.size()), [&](dem::Index q0, dem::Index q1) {
    for (dem::Index q = q0; q < q1; ++q) {
      const dem::Index i = primaries[static_cast<std::size_t>(q)];
      impulse_x_[i] += jx[i];
      impulse_y_[i] += jy[i];
      last_drag_x_[i] = p.drag_x_N[i];
      last_drag_y_[i] = p.drag_y_N[i];
    }
  });
}

void CoupledFlow::advance_exchange_time(Real dt_s) {
  if (mode_ == CouplingMode::two_way) accumulated_time_s_ += dt_s;
}

flow::StepReport CoupledFlow::start(const dem::PrimaryStore& p) {
  porosity_2d(grid_, p, eps_2d_);
  for (std::size_t k = 0; k < eps_2d_.size(); ++k) eps_3d_[k] = porosity_3d_from_2d(eps_2d_[k]);
  solver_.set_porosity(eps_2d_.data(), static_cast<int>(eps_2d_.size()));
  return solver_.solve_steady();
}

flow::StepReport CoupledFlow::fluid_step(const dem::PrimaryStore& p, Real dt_f) {
  // The flow library's assembly takes the run's thread count (&run threads); its fields do
  // not depend on it.
  if (const int threads = dem::parallel::threads(); threads != solver_threads_) {
    solver_.set_threads(threads);
    solver_threads_ = threads;
  }
  auto sx = solver_.field(flow::Field::SourceX);
  auto sy = solver_.field(flow::Field::SourceY);
  sx.setZero();
  sy.setZero();
  if (mode_ == CouplingMode::two_way && accumulated_time_s_ > 0) {
    // Eq 2's -F_p^f: the reaction of the drag, averaged over the step, per unit volume.
    const Real scale = -1 / (dt_f * cell_volume_m3_);
    Real* x = sx.data();
    Real* y = sy.data();
    for (dem::Index i = 0; i < p.size(); ++i) {
      const Stencil su = transfer_.u_stencil(p.x_m[i], p.y_m[i], true);
      const Stencil sv = transfer_.v_stencil(p.x_m[i], p.y_m[i], true);
      for (int k = 0; k < 4; ++k) {
        x[su.index[k]] += scale * su.weight[k] * impulse_x_[i];
        y[sv.index[k]] += scale * sv.weight[k] * impulse_y_[i];
      }
      deposited_.x() += impulse_x_[i];
      deposited_.y() += impulse_y_[i];
    }
  }
  const bool semi = mode_ == CouplingMode::two_way && exchange_ == ExchangeScheme::semi_implicit &&
                    accumulated_time_s_ > 0;
  if (semi) {
    deposit_semi_implicit(p, dt_f);
  } else if (exchange_ == ExchangeScheme::semi_implicit) {
    solver_.field(flow::Field::ExchangeX).setZero();
    solver_.field(flow::Field::ExchangeY).setZero();
  }
  std::fill(impulse_x_.begin(), impulse_x_.end(), Real(0));
  std::fill(impulse_y_.begin(), impulse_y_.end(), Real(0));
  accumulated_time_s_ = 0;

  porosity_2d(grid_, p, eps_2d_);
  for (std::size_t k = 0; k < eps_2d_.size(); ++k) eps_3d_[k] = porosity_3d_from_2d(eps_2d_[k]);
  solver_.set_porosity(eps_2d_.data(), static_cast<int>(eps_2d_.size()));
  const flow::StepReport report = solver_.step(dt_f);
  if (semi) {
    // The implicit part the fluid received: sum over the faces of V dt k (u^{n+1} - u^n).
    const Real vdt = cell_volume_m3_ * dt_f;
    const auto u = solver_.field(flow::Field::U), v = solver_.field(flow::Field::V);
    const auto kx = solver_.field(flow::Field::ExchangeX), ky = solver_.field(flow::Field::ExchangeY);
    Real cx = 0, cy = 0;
    for (Eigen::Index k = 0; k < u.size(); ++k) cx += kx.data()[k] * (u.data()[k] - u_before_[k]);
    for (Eigen::Index k = 0; k < v.size(); ++k) cy += ky.data()[k] * (v.data()[k] - v_before_[k]);
    correction_.x() += vdt * cx;
    correction_.y() += vdt * cy;
  }
  return report;
}

CoupledFlow::FastestFace CoupledFlow::fastest_face() const {
  FastestFace out;
  for (const flow::Field f : {flow::Field::U, flow::Field::V}) {
    const auto a = solver_.field(f);
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      for (Eigen::Index i = 0; i < a.rows(); ++i)
        if (std::abs(a(i, j)) > std::abs(out.velocity_m_per_s)) {
          out = {a(i, j), f == flow::Field::U ? 'u' : 'v', static_cast<int>(i), static_cast<int>(j)};
        }
  }
  return out;
}

void CoupledFlow::deposit_semi_implicit(const dem::PrimaryStore& p, Real dt_f) {
  if (bodies_ == nullptr || !drag_) {
    throw InputError("the semi-implicit exchange needs attach_exchange_inputs (bodies and drag law)");
  }
  const auto n = static_cast<std::size_t>(p.size());
  primary_velocities(p, vx_, vy_);
  if (v_prev_x_.size() != n) {  // not primed (a scene without particles at prime): no history
    v_prev_x_ = vx_;
    v_prev_y_ = vy_;
  }
  // c of F = c slip at each primary's current slip against the held field (p.fluid_u*).
  slip_.resize(n);
  coeff_.resize(n);
  all_.resize(n);
  std::iota(all_.begin(), all_.end(), dem::Index(0));
  for (std::size_t i = 0; i < n; ++i) {
    slip_[i] = std::hypot(p.fluid_ux_m_per_s[i] - vx_[i], p.fluid_uy_m_per_s[i] - vy_[i]);
  }
  drag_->coefficients(p, all_, slip_.data(), coeff_.data());
  auto kx = solver_.field(flow::Field::ExchangeX), ky = solver_.field(flow::Field::ExchangeY);
  auto sx = solver_.field(flow::Field::SourceX), sy = solver_.field(flow::Field::SourceY);
  kx.setZero();
  ky.setZero();
  const Real inv_vdt = 1 / (cell_volume_m3_ * dt_f);
  for (std::size_t i = 0; i < n; ++i) {
    // K_eff dt = c tau (1 - exp(-dt/tau)) = m (1 - exp(-dt/tau)), tau = m / c: the impulse per unit
    // slip change a primary takes over the step (c dt when dt << tau, m when dt >> tau).
    const Real keff_dt = -p.mass_kg[i] * std::expm1(-dt_f * coeff_[i] / p.mass_kg[i]);
    const Real dvx = vx_[i] - v_prev_x_[i], dvy = vy_[i] - v_prev_y_[i];
    const Stencil su = transfer_.u_stencil(p.x_m[i], p.y_m[i], true);
    const Stencil sv = transfer_.v_stencil(p.x_m[i], p.y_m[i], true);
    for (int k = 0; k < 4; ++k) {
      kx.data()[su.index[k]] += su.weight[k] * keff_dt * inv_vdt;
      sx.data()[su.index[k]] += su.weight[k] * keff_dt * dvx * inv_vdt;
      ky.data()[sv.index[k]] += sv.weight[k] * keff_dt * inv_vdt;
      sy.data()[sv.index[k]] += sv.weight[k] * keff_dt * dvy * inv_vdt;
    }
    correction_.x() -= keff_dt * dvx;
    correction_.y() -= keff_dt * dvy;
  }
  // k u^n: with -k u^{n+1} on the diagonal the face force is -k (u^{n+1} - u^n).
  const auto u = solver_.field(flow::Field::U), v = solver_.field(flow::Field::V);
  sx += kx * u;
  sy += ky * v;
  u_before_.assign(u.data(), u.data() + u.size());
  v_before_.assign(v.data(), v.data() + v.size());
  v_prev_x_ = vx_;
  v_prev_y_ = vy_;
}

Real CoupledFlow::fluid_momentum_x_kg_m_per_s() {
  const auto u = solver_.field(flow::Field::U);
  const auto eps = solver_.field(flow::Field::Eps);
  Real m = 0;
  for (int j = 1; j <= grid_.ny; ++j) {
    for (int i = 1; i <= grid_.nx; ++i) {
      const int right = i == grid_.nx ? 1 : i + 1;  // face i lies between cells i and i+1
      m += Real(0.5) * (eps(i, j) + eps(right, j)) * u(i, j);
    }
  }
  return density_kg_per_m3_ * m * cell_volume_m3_;
}

void CoupledFlow::cell_fields(std::vector<Real>& uc, std::vector<Real>& vc, std::vector<Real>& pc,
                              std::vector<Real>& ec) {
  const auto u = solver_.field(flow::Field::U);
  const auto v = solver_.field(flow::Field::V);
  const auto pr = solver_.field(flow::Field::P);
  const int nx = grid_.nx, ny = grid_.ny;
  const auto cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  uc.resize(cells);
  vc.resize(cells);
  pc.resize(cells);
  ec = eps_2d_;
  for (int j = 1; j <= ny; ++j) {
    for (int i = 1; i <= nx; ++i) {
      const auto k = static_cast<std::size_t>((i - 1) + nx * (j - 1));
      uc[k] = Real(0.5) * (u(i - 1 == 0 ? nx : i - 1, j) + u(i, j));
      vc[k] = Real(0.5) * (v(i, j - 1) + v(i, j));
      pc[k] = pr(i, j);
    }
  }
}

std::string CoupledFlow::checkpoint_state() const {
  io::SectionWriter w;
  w.put_vector(solver_.save_state());
  w.put_vector(eps_2d_);
  w.put_vector(eps_3d_);
  w.put_vector(impulse_x_);
  w.put_vector(impulse_y_);
  w.put_vector(last_drag_x_);
  w.put_vector(last_drag_y_);
  w.put(accumulated_time_s_);
  w.put(deposited_.x());
  w.put(deposited_.y());
  if (exchange_ == ExchangeScheme::semi_implicit) {  // appended: explicit checkpoints keep their layout
    w.put_vector(v_prev_x_);
    w.put_vector(v_prev_y_);
    w.put(correction_.x());
    w.put(correction_.y());
    // the exchange's own drag law: its power caches decide between a cached and a fresh
    // pow, which differ in the last bit (a resumed run must take the same ones)
    w.put_string(drag_ ? drag_->checkpoint_state() : std::string());
  }
  return std::string(w.bytes().begin(), w.bytes().end());
}

void CoupledFlow::renumber(const dem::Renumbering& r) {
  for (auto* v : {&impulse_x_, &impulse_y_, &last_drag_x_, &last_drag_y_, &v_prev_x_, &v_prev_y_}) {
    r.permute_primaries(*v);
  }
  if (drag_) drag_->renumber(r);
}

void CoupledFlow::restore_state(const std::string& bytes) {
  io::SectionReader r("coupled_flow", bytes);
  solver_.load_state(r.get_vector<Real>());
  eps_2d_ = r.get_vector<Real>();
  eps_3d_ = r.get_vector<Real>();
  impulse_x_ = r.get_vector<Real>();
  impulse_y_ = r.get_vector<Real>();
  last_drag_x_ = r.get_vector<Real>();
  last_drag_y_ = r.get_vector<Real>();
  accumulated_time_s_ = r.get<Real>();
  deposited_.x() = r.get<Real>();
  deposited_.y() = r.get<Real>();
  if (exchange_ == ExchangeScheme::semi_implicit && !r.done()) {
    v_prev_x_ = r.get_vector<Real>();
    v_prev_y_ = r.get_vector<Real>();
    correction_.x() = r.get<Real>();
    correction_.y() = r.get<Real>();
    const std::string drag_state = r.get_string();
    if (drag_ && !drag_state.empty()) drag_->restore_state(drag_state);
  }  // (an explicit run's checkpoint continued semi-implicitly: no history, the first step takes dv = 0)
}

}  // namespace afloc::coupling
