#pragma once
// The solved flow as the DEM's fluid sampler, and the particle-fluid exchange of the paper's
// algorithm (Figure 2, Eq 1-4):
// * each DEM sub-step samples the fluid velocity at every primary (held over the fluid step)
//   and the 3D porosity of Eq 4 for the drag, and accumulates the drag impulse of the step;
// * each fluid step deposits the time-averaged reaction (minus the drag, per unit volume) on
//   the staggered faces, computes the porosity of Eq 3 from the current discs, and advances
//   SIMPLE by dt_f with d(eps)/dt in continuity.
// The impulse accumulated is exactly the drag's share of the velocity-Verlet kicks
// (dt/2 (F_n + F_n+1) per step), so the momentum the particles gain from the drag is the
// momentum the fluid loses, to round-off (tests/coupling).
// Exchange schemes (&coupling exchange, docs/coupling.md):
// * explicit: the fluid gets the impulse J of the step just done as a fixed source;
// * semi_implicit: the fluid gets J plus the change of the particles' impulse that its own change
//   over the step implies, linearised with the particles' effective drag coefficient
//   K_eff = c (tau/dt)(1 - exp(-dt/tau)), tau = m/c, and implicit in the new fluid velocity:
//     f = -(1/dt) [J + K_eff dt ((u^{n+1} - u^n) - (v^{n+1} - v^n))]   (per primary, lumped on faces).
//   Per step the fluid receives J + K_eff dt (Delta u - Delta v); the sum of those corrections over a
//   run telescopes to K_eff dt times the change of the slip: first order in dt (tests/coupling).
#include <memory>
#include <string>
#include <vector>

#include "coupling/porosity.hpp"
#include "coupling/staggered_transfer.hpp"
#include "dem/modules.hpp"
#include "flow/porous_flow_solver.hpp"

namespace afloc::coupling {

struct FieldSampler;  // per-primary interpolation of the current fields (coupled_flow.cpp)

enum class CouplingMode { two_way, one_way };

/// How the fluid receives the particles' drag reaction (header comment, docs/coupling.md).
enum class ExchangeScheme { explicit_impulse, semi_implicit };

struct CoupledFlowParameters {
  CouplingMode mode = CouplingMode::two_way;
  ExchangeScheme exchange = ExchangeScheme::explicit_impulse;
  Real thickness_m = 1e-6;  ///< monolayer thickness: the fluid cells' depth
  Real fluid_density_kg_per_m3 = 607;  ///< for the fluid momentum diagnostic
};

class CoupledFlow final : public dem::FluidSampler {
 public:
  CoupledFlow(flow::PorousFlowSolver solver, const CellGrid& grid, const CoupledFlowParameters& q);

  [[nodiscard]] std::string name() const override {
    return mode_ == CouplingMode::two_way ? "two_way" : "one_way";
  }
  void sample(dem::PrimaryStore& p, Real time_s) override;
  [[nodiscard]] Real velocity_at(Real x_m, Real y_m) const override;
  [[nodiscard]] Real shear_rate_at(Real x_m, Real y_m) const override;
  void sample_primaries(dem::PrimaryStore& p, std::span<const dem::Index> primaries,
                        Real time_s) override;
  [[nodiscard]] bool samples_ranges() const override { return true; }
  void sample_range(dem::PrimaryStore& p, dem::Index begin, dem::Index end, Real time_s) override;
  void after_forces(const dem::PrimaryStore& p, Real dt_s) override;
  [[nodiscard]] bool exchanges_ranges() const override { return true; }
  void exchange_range(const dem::PrimaryStore& p, dem::Index begin, dem::Index end,
                      Real dt_s) override;
  void finish_exchange(Real dt_s) override;
  void accumulate_step_impulse(const dem::PrimaryStore& p, std::span<const dem::Index> primaries,
                               Real dt_s) override;
  void accumulate_flight_impulse(const dem::PrimaryStore& p,
                                 std::span<const dem::Index> primaries, const Real* jx_N_s,
                                 const Real* jy_N_s) override;
  void advance_exchange_time(Real dt_s) override;
  /// Solver state, porosities, reaction accumulators and the last drag (checkpoints).
  [[nodiscard]] std::string checkpoint_state() const override;
  void restore_state(const std::string& bytes) override;
  /// Moves the per-primary reaction accumulators, last drag and velocity history (and the
  /// exchange drag law's caches) with the primaries.
  void renumber(const dem::Renumbering& r) override;

  /// The inputs of the semi-implicit exchange: the bodies (primary velocities) and an instance of
  /// the DEM's drag law, for its coefficient c of F = c slip (has_scalar_coefficient() must hold).
  /// Required with ExchangeScheme::semi_implicit in two-way mode, before prime().
  void attach_exchange_inputs(const dem::BodyStore& bodies, std::unique_ptr<dem::DragLaw> drag);
  /// Porosity of the primaries as they are and a steady solve: the developed flow in which the
  /// particles are released. Call before DemSystem::initialise.
  flow::StepReport start(const dem::PrimaryStore& p);
  /// Remembers the drag of the initial force evaluation (call after DemSystem::initialise).
  void prime(const dem::PrimaryStore& p);
  /// One fluid step of dt_f with the reaction accumulated since the last one.
  flow::StepReport fluid_step(const dem::PrimaryStore& p, Real dt_f_s);

  flow::PorousFlowSolver& solver() { return solver_; }
  [[nodiscard]] const CellGrid& grid() const { return grid_; }
  /// Cell porosities of the last fluid step: Eq 3 (fluid) and Eq 4 (drag).
  [[nodiscard]] const std::vector<Real>& porosity_2d_cells() const { return eps_2d_; }
  [[nodiscard]] const std::vector<Real>& porosity_3d_cells() const { return eps_3d_; }
  /// x-momentum of the fluid, rho sum eps u V over the x-faces, kg m/s.
  [[nodiscard]] Real fluid_momentum_x_kg_m_per_s();
  /// Drag impulse handed to the fluid so far (with the opposite sign), N s.
  [[nodiscard]] Vec2 deposited_impulse_N_s() const { return deposited_; }
  /// Semi-implicit exchange: the sum of the corrections K_eff dt ((u^{n+1} - u^n) - (v^{n+1} - v^n))
  /// the fluid received besides the impulses (with the opposite sign), N s; zero when explicit.
  /// The fluid's momentum changes by -(deposited + correction).
  [[nodiscard]] Vec2 exchange_correction_N_s() const { return correction_; }
  [[nodiscard]] ExchangeScheme exchange() const { return exchange_; }
  [[nodiscard]] CouplingMode mode() const { return mode_; }
  /// The face of the largest fluid speed now: the symptom of an oscillating exchange, for the
  /// report of a failed run (docs/coupling.md, "Runs that diverged with the explicit exchange").
  struct FastestFace {
    Real velocity_m_per_s = 0;  ///< u (component 'u') or v ('v') on the face, signed
    char component = 'u';
    int i = 0, j = 0;           ///< face indices of the flow library's staggered layout (ghosts at 0)
  };
  [[nodiscard]] FastestFace fastest_face() const;
  /// Cell-centred u, v (face averages), p and porosity for the fluid snapshots.
  void cell_fields(std::vector<Real>& u, std::vector<Real>& v, std::vector<Real>& pressure,
                   std::vector<Real>& eps) ;

 private:
  /// The current fields as a per-primary interpolation kernel.
  [[nodiscard]] FieldSampler field_sampler();
  /// Primary velocities from their bodies (rigid motion), into vx, vy.
  void primary_velocities(const dem::PrimaryStore& p, std::vector<Real>& vx, std::vector<Real>& vy) const;
  /// Semi-implicit exchange: coefficients on the faces and the extra source (before the solve).
  void deposit_semi_implicit(const dem::PrimaryStore& p, Real dt_f_s);

  flow::PorousFlowSolver solver_;
  CellGrid grid_;
  int solver_threads_ = 1;  // the flow library's thread count as last set
  CouplingMode mode_;
  ExchangeScheme exchange_;
  const dem::BodyStore* bodies_ = nullptr;
  std::unique_ptr<dem::DragLaw> drag_;
  Real cell_volume_m3_;
  Real density_kg_per_m3_;
  StaggeredTransfer transfer_;
  std::vector<Real> eps_2d_, eps_3d_;
  std::vector<Real> impulse_x_, impulse_y_, last_drag_x_, last_drag_y_;
  Real accumulated_time_s_ = 0;
  Vec2 deposited_ = Vec2::Zero();
  // semi-implicit exchange: primary velocities at the last fluid step (checkpointed) and now, slip
  // speeds and drag coefficients, face values before the solve, the corrections' sum
  std::vector<Real> v_prev_x_, v_prev_y_, vx_, vy_, slip_, coeff_, u_before_, v_before_;
  std::vector<dem::Index> all_;
  Vec2 correction_ = Vec2::Zero();
};

}  // namespace afloc::coupling
