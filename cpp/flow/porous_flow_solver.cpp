// C++ wrapper of the porous-flow C API: error codes become exceptions in check(), in one place.
#include "flow/porous_flow_solver.hpp"

#include <utility>

#include "core/error.hpp"

namespace afloc::flow {

pf_options default_options() {
  pf_options o{};
  pf_default_options(&o);
  return o;
}

std::string last_error(const pf_solver* h) {
  const int n = pf_get_last_error(h, nullptr, 0);
  std::string msg(static_cast<std::size_t>(n) + 1, '\0');
  pf_get_last_error(h, msg.data(), n + 1);
  msg.resize(static_cast<std::size_t>(n));
  return msg;
}

PorousFlowSolver::PorousFlowSolver(const Grid& grid, const Fluid& fluid, const Boundaries& bc,
                                   const pf_options& options) {
  const int sides[4] = {static_cast<int>(bc.x_low), static_cast<int>(bc.x_high), static_cast<int>(bc.y_low),
                        static_cast<int>(bc.y_high)};
  const int code = pf_create(&h_, grid.nx, grid.ny, grid.lx_m, grid.ly_m, fluid.density_kg_per_m3,
                             fluid.viscosity_Pa_s, sides, &options);
  if (code < 0) {
    const std::string msg = h_ ? last_error(h_) : std::string("pf_create: out of memory");
    pf_destroy(&h_);
    if (code == PF_ERR_ARGUMENT) throw InputError("porous flow: " + msg);
    throw NumericalFailure("porous flow: " + msg);
  }
  pf_get_sizes(h_, &nx_, &ny_);
}

PorousFlowSolver::~PorousFlowSolver() { pf_destroy(&h_); }

PorousFlowSolver::PorousFlowSolver(PorousFlowSolver&& other) noexcept
    : h_(std::exchange(other.h_, nullptr)), nx_(other.nx_), ny_(other.ny_) {}

PorousFlowSolver& PorousFlowSolver::operator=(PorousFlowSolver&& other) noexcept {
  if (this != &other) {
    pf_destroy(&h_);
    h_ = std::exchange(other.h_, nullptr);
    nx_ = other.nx_;
    ny_ = other.ny_;
  }
  return *this;
}

void PorousFlowSolver::check(int code) const {
  if (code >= 0) return;
  const std::string msg = "porous flow: " + last_error(h_);
  if (code == PF_ERR_ARGUMENT || code == PF_ERR_STATE) throw InputError(msg);
  throw NumericalFailure(msg);
}

StepReport PorousFlowSolver::report(int code) const {
  check(code);
  StepReport r;
  r.code = code;
  r.converged = code != PF_WARN_NOT_CONVERGED;
  pf_get_iterations(h_, &r.outer_iterations, &r.linear_iterations);
  pf_get_residuals(h_, &r.residual_mass, &r.residual_u, &r.residual_v);
  if (code > 0) r.warning = last_error(h_);
  return r;
}

void PorousFlowSolver::set_wall_speed(Side side, Real speed) { check(pf_set_wall_speed(h_, static_cast<int>(side), speed)); }
void PorousFlowSolver::set_inlet(Side side, Real un, Real ut) { check(pf_set_inlet(h_, static_cast<int>(side), un, ut)); }
void PorousFlowSolver::set_outlet_pressure(Side side, Real p) {
  check(pf_set_outlet_pressure(h_, static_cast<int>(side), p));
}
void PorousFlowSolver::set_porosity(const Real* eps, int n) { check(pf_set_porosity(h_, eps, n)); }
void PorousFlowSolver::set_gravity(Real gx, Real gy) { check(pf_set_gravity(h_, gx, gy)); }
void PorousFlowSolver::set_threads(int n) { check(pf_set_threads(h_, n)); }
void PorousFlowSolver::set_momentum_exchange(const Real* kx, int nkx, const Real* ky, int nky) {
  check(pf_set_momentum_exchange(h_, kx, nkx, ky, nky));
}
void PorousFlowSolver::set_bulk_velocity(Real ub, int direction) { check(pf_set_bulk_velocity(h_, ub, direction)); }
void PorousFlowSolver::set_pressure_gradient(Real g, int direction) {
  check(pf_set_pressure_gradient(h_, g, direction));
}
Real PorousFlowSolver::pressure_gradient() const {
  Real g = 0;
  check(pf_get_pressure_gradient(h_, &g));
  return g;
}
Real PorousFlowSolver::bulk_velocity() const {
  Real ub = 0;
  check(pf_get_bulk_velocity(h_, &ub));
  return ub;
}
Real PorousFlowSolver::time() const {
  Real t = 0;
  check(pf_get_time(h_, &t));
  return t;
}
void PorousFlowSolver::reset_history() { check(pf_reset_history(h_)); }
void PorousFlowSolver::set_options(const pf_options& options) { check(pf_set_options(h_, &options)); }
StepReport PorousFlowSolver::step(Real dt_s) { return report(pf_step(h_, dt_s)); }
StepReport PorousFlowSolver::solve_steady() { return report(pf_solve_steady(h_)); }

FieldMap PorousFlowSolver::field(Field f) {
  double* data = nullptr;
  int n1 = 0, n2 = 0;
  check(pf_get_field(h_, static_cast<int>(f), &data, &n1, &n2));
  return FieldMap(data, n1, n2);
}

ConstFieldMap PorousFlowSolver::field(Field f) const {
  const double* data = nullptr;
  int n1 = 0, n2 = 0;
  check(pf_get_field_view(h_, static_cast<int>(f), &data, &n1, &n2));
  return ConstFieldMap(data, n1, n2);
}

std::pair<Eigen::Map<const Eigen::ArrayXd>, Eigen::Map<const Eigen::ArrayXd>> PorousFlowSolver::coordinates(
    Field f) const {
  const double* x = nullptr;
  const double* y = nullptr;
  int nxc = 0, nyc = 0;
  check(pf_get_coordinates(h_, static_cast<int>(f), &x, &nxc, &y, &nyc));
  return {Eigen::Map<const Eigen::ArrayXd>(x, nxc), Eigen::Map<const Eigen::ArrayXd>(y, nyc)};
}

std::vector<Real> PorousFlowSolver::save_state() const {
  int n = 0;
  check(pf_get_state_size(h_, &n));
  std::vector<Real> state(static_cast<std::size_t>(n));
  check(pf_save_state(h_, state.data(), n));
  return state;
}

void PorousFlowSolver::load_state(const std::vector<Real>& state) {
  check(pf_load_state(h_, state.data(), static_cast<int>(state.size())));
}

}  // namespace afloc::flow
