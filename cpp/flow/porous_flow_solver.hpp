#pragma once
// C++ wrapper of the porous-flow library (fortran/, C API include/porous_flow.h): RAII ownership of
// the handle, exceptions from negative codes (afloc::InputError for bad arguments,
// afloc::NumericalFailure for divergence / singular systems), zero-copy Eigen views of the fields.
// Warnings (positive codes, e.g. SIMPLE not converged) are returned in StepReport, not thrown.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/real.hpp"
#include "porous_flow.h"

namespace afloc::flow {

/// Boundary type of one side (values of PF_BC_*).
enum class Boundary : int { Wall = PF_BC_WALL, Symmetry = PF_BC_SYMMETRY, Periodic = PF_BC_PERIODIC,
                            Inlet = PF_BC_INLET, Outlet = PF_BC_OUTLET };
/// Side of the rectangle (values of PF_SIDE_*).
enum class Side : int { XLow = PF_SIDE_XLOW, XHigh = PF_SIDE_XHIGH, YLow = PF_SIDE_YLOW, YHigh = PF_SIDE_YHIGH };
/// Field for zero-copy access (values of PF_FIELD_*).
enum class Field : int { U = PF_FIELD_U, V = PF_FIELD_V, P = PF_FIELD_P, Eps = PF_FIELD_EPS,
                         SourceX = PF_FIELD_SOURCE_X, SourceY = PF_FIELD_SOURCE_Y,
                         ExchangeX = PF_FIELD_EXCHANGE_X, ExchangeY = PF_FIELD_EXCHANGE_Y };

/// Uniform grid of nx x ny cells on [0, lx_m] x [0, ly_m].
struct Grid {
  int nx = 0;        ///< cells along x (streamwise)
  int ny = 0;        ///< cells along y (cross-stream)
  Real lx_m = 0;     ///< domain length along x (m)
  Real ly_m = 0;     ///< domain width along y (m)
};

/// Fluid properties.
struct Fluid {
  Real density_kg_per_m3 = 0;  ///< rho_f
  Real viscosity_Pa_s = 0;     ///< mu_f
};

/// Boundary type per side, x-low, x-high, y-low, y-high.
struct Boundaries {
  Boundary x_low = Boundary::Periodic, x_high = Boundary::Periodic;
  Boundary y_low = Boundary::Wall, y_high = Boundary::Symmetry;
};

/// Options; defaults are pf_default_options (SIMPLEC, Euler, van Leer deferred correction).
pf_options default_options();

/// What one step or steady solve did.
struct StepReport {
  int code = PF_OK;              ///< PF_OK or a positive warning code
  bool converged = true;         ///< false on PF_WARN_NOT_CONVERGED
  int outer_iterations = 0;      ///< SIMPLE outer iterations
  int linear_iterations = 0;     ///< PCG iterations summed over the outer iterations
  Real residual_mass = 0;        ///< normalised mass residual (pf_get_residuals)
  Real residual_u = 0;           ///< normalised u-momentum residual
  Real residual_v = 0;           ///< normalised v-momentum residual
  std::string warning;           ///< message of a warning, empty otherwise
};

/// Column-major view (x index fastest) of one field, ghosts included; element (i, j) with i, j from 0.
using FieldMap = Eigen::Map<Eigen::Array<Real, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>>;
/// Read-only view of one field (the same layout as FieldMap), from a const solver.
using ConstFieldMap = Eigen::Map<const Eigen::Array<Real, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>>;

/// One solver of the volume-averaged Navier-Stokes equations (paper Eq 1-2). Move-only.
class PorousFlowSolver {
 public:
  PorousFlowSolver(const Grid& grid, const Fluid& fluid, const Boundaries& bc,
                   const pf_options& options = default_options());
  ~PorousFlowSolver();
  PorousFlowSolver(PorousFlowSolver&& other) noexcept;
  PorousFlowSolver& operator=(PorousFlowSolver&& other) noexcept;
  PorousFlowSolver(const PorousFlowSolver&) = delete;
  PorousFlowSolver& operator=(const PorousFlowSolver&) = delete;

  int nx() const { return nx_; }   ///< cells along x
  int ny() const { return ny_; }   ///< cells along y

  void set_wall_speed(Side side, Real speed_m_per_s);                      ///< moving wall
  void set_inlet(Side side, Real normal_m_per_s, Real tangential_m_per_s);  ///< inlet velocity
  void set_outlet_pressure(Side side, Real pressure_Pa);                    ///< outlet pressure
  /// Porosity of the coming step: nx*ny values, eps(i, j) at [(i-1) + nx (j-1)], in (0, 1].
  void set_porosity(const Real* eps, int n);
  void set_gravity(Real gx_m_per_s2, Real gy_m_per_s2);  ///< gravity vector (m/s2)
  void set_threads(int n);  ///< OpenMP threads of the momentum assembly (pf_set_threads)
  /// Linear momentum-exchange coefficients k >= 0 (N s/m4) on the u-faces (layout of Field::U) and
  /// v-faces: the face force becomes source - k u^(n+1), k implicit (pf_set_momentum_exchange). Or
  /// write Field::ExchangeX / ExchangeY in place.
  void set_momentum_exchange(const Real* kx_N_s_per_m4, int nkx, const Real* ky_N_s_per_m4, int nky);
  /// Hold the superficial bulk velocity (m/s) along direction 1 (x) or 2 (y).
  void set_bulk_velocity(Real bulk_m_per_s, int direction = 1);
  /// Fixed driving gradient G = -dP/dx (N/m3) along direction 1 or 2.
  void set_pressure_gradient(Real gradient_N_per_m3, int direction = 1);
  Real pressure_gradient() const;  ///< applied G (N/m3)
  Real bulk_velocity() const;      ///< superficial bulk velocity along the drive direction (m/s)
  Real time() const;               ///< simulated time (s)
  void reset_history();            ///< next step: Euler, d(eps)/dt = 0
  /// New numerical options (pf_set_options): fields and history kept; InputError when invalid.
  void set_options(const pf_options& options);

  StepReport step(Real dt_s);   ///< one transient step; throws on negative codes
  StepReport solve_steady();    ///< steady solve; throws on negative codes

  /// Zero-copy view of a field (layout in porous_flow.h): writes are seen by the next step.
  FieldMap field(Field f);
  /// Read-only zero-copy view of a field (pf_get_field_view).
  ConstFieldMap field(Field f) const;
  /// Coordinates (m) of the locations of a field along x (index i) and y (index j), ghosts included.
  std::pair<Eigen::Map<const Eigen::ArrayXd>, Eigen::Map<const Eigen::ArrayXd>> coordinates(Field f) const;

  /// The complete time-stepping state (checkpoints; pf_save_state).
  std::vector<Real> save_state() const;
  /// Restores a state saved from a solver of the same grid and options (pf_load_state).
  void load_state(const std::vector<Real>& state);

  pf_solver* handle() { return h_; }  ///< the C handle, for calls the wrapper does not cover

 private:
  void check(int code) const;          // throws on negative codes
  StepReport report(int code) const;
  pf_solver* h_ = nullptr;
  int nx_ = 0, ny_ = 0;
};

/// Message of the last error of a handle.
std::string last_error(const pf_solver* h);

}  // namespace afloc::flow
