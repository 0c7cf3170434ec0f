/* porous_flow.h: C API of the porous-flow library (asphaltene-floc, fortran/).
 *
 * Solves the volume-averaged incompressible Navier-Stokes equations (paper Eq 1-2)
 *   d(eps)/dt + div(eps u) = 0
 *   d(rho eps u)/dt + div(rho eps u u) = -grad P + f + div(eps tau) + rho eps g
 * on a uniform 2D staggered (MAC) grid by SIMPLE / SIMPLEC. f is the caller's momentum source, the
 * force on the fluid per unit volume (N/m3; -F_p^f of Eq 2). See docs/flow_library.md.
 *
 * Handles: pf_create allocates a solver (owned by the library) and pf_destroy frees it and sets the
 * handle to NULL. There is no global state; solvers are independent (not thread-safe per handle).
 *
 * Return codes: 0 success; > 0 warning (the result is usable); < 0 error. The message of the last
 * non-zero code is read with pf_get_last_error. A call that takes a const handle changes no field;
 * it may still record its error code and message on the handle. After a failed pf_create the handle is still
 * returned (unless allocation failed) so the message can be read; every other call on it returns
 * PF_ERR_STATE; destroy it with pf_destroy.
 *
 * Layout of every array: Fortran column-major, x index fastest, lower bound 0 (ghosts included).
 *   field           size (n1 x n2)       element (i, j) at data[i + n1*j]       location
 *   PF_FIELD_P      (nx+2) x (ny+2)      cell (i, j), i = 1..nx, j = 1..ny      ((i-1/2)dx, (j-1/2)dy)
 *   PF_FIELD_EPS    (nx+2) x (ny+2)      same; i = 0, nx+1 and j = 0, ny+1 are ghost cells
 *   PF_FIELD_U      (nx+1) x (ny+2)      x-face (i, j), i = 0..nx, j = 1..ny    (i dx, (j-1/2)dy)
 *   PF_FIELD_V      (nx+2) x (ny+1)      y-face (i, j), i = 1..nx, j = 0..ny    ((i-1/2)dx, j dy)
 *   PF_FIELD_SOURCE_X  as U (N/m3)       PF_FIELD_SOURCE_Y  as V (N/m3)
 *   PF_FIELD_EXCHANGE_X  as U (N s/m4)   PF_FIELD_EXCHANGE_Y  as V (N s/m4)
 * u(0, j), u(nx, j) are the boundary faces (for a periodic x pair the same face; the unknown is
 * u(nx, j)); rows j = 0 and ny+1 of u are ghosts. Likewise for v with x and y exchanged.
 * Ghost values are written by the solver; the caller writes interior values only.
 */
#ifndef POROUS_FLOW_H
#define POROUS_FLOW_H

#ifdef __cplusplus
extern "C" {
#endif

/* Return codes. */
#define PF_OK 0                  /* success */
#define PF_WARN_NOT_CONVERGED 1  /* SIMPLE stopped at the outer-iteration limit; fields kept */
#define PF_WARN_INCOMPATIBLE 2   /* closed domain: net d(eps)/dt removed from the pressure correction */
#define PF_ERR_ARGUMENT (-1)     /* bad argument: size, range, non-finite value, wrong side type */
#define PF_ERR_STATE (-2)        /* null handle, or a handle whose creation failed */
#define PF_ERR_DIVERGED (-3)     /* NaN or runaway velocity; fields restored to the start of the step */
#define PF_ERR_SINGULAR (-4)     /* pressure-correction system singular or indefinite */
#define PF_ERR_LINEAR (-5)       /* pressure-correction PCG not converged in max_linear iterations;
                                    fields restored to the start of the step */
#define PF_ERR_ALLOC (-6)        /* out of memory */

/* Sides, in the order of the bc[4] array of pf_create. */
#define PF_SIDE_XLOW 1
#define PF_SIDE_XHIGH 2
#define PF_SIDE_YLOW 3
#define PF_SIDE_YHIGH 4

/* Boundary types. A periodic side needs its opposite side periodic. */
#define PF_BC_WALL 1      /* no-slip wall; tangential speed by pf_set_wall_speed (default 0) */
#define PF_BC_SYMMETRY 2  /* mirror plane: zero normal velocity and zero shear */
#define PF_BC_PERIODIC 3  /* periodic pair */
#define PF_BC_INLET 4     /* prescribed uniform velocity, pf_set_inlet */
#define PF_BC_OUTLET 5    /* prescribed pressure (pf_set_outlet_pressure), zero-gradient eps*u_n */

/* Option values. */
#define PF_TIME_EULER 1       /* implicit Euler */
#define PF_TIME_BDF2 2        /* BDF2 (second order; Euler on the first step and when dt changes) */
#define PF_SIMPLE 1           /* SIMPLE: d = A / a_P; use relax_p about 1 - relax_u */
#define PF_SIMPLEC 2          /* SIMPLEC: d = A / (a_P - sum a_nb); relax_p = 1 */
#define PF_CONV_UPWIND 1      /* first-order upwind */
#define PF_CONV_VANLEER 2     /* upwind + deferred correction to the van Leer TVD face value */
#define PF_PRESSURE_PAPER 1   /* -grad P as in Eq 2 */
#define PF_PRESSURE_EPS 2     /* -eps grad P */

/* Fields for pf_get_field and pf_get_coordinates. */
#define PF_FIELD_U 1
#define PF_FIELD_V 2
#define PF_FIELD_P 3
#define PF_FIELD_EPS 4
#define PF_FIELD_SOURCE_X 5
#define PF_FIELD_SOURCE_Y 6
#define PF_FIELD_EXCHANGE_X 7  /* linear momentum-exchange coefficient k on the u-faces, N s/m4 */
#define PF_FIELD_EXCHANGE_Y 8  /* the same on the v-faces */

/* Numerical options; fill with pf_default_options, then change fields. Same layout as the
 * Fortran bind(c) type pf_options_t. */
typedef struct pf_options {
  int time_scheme;          /* PF_TIME_EULER (default) or PF_TIME_BDF2 */
  int algorithm;            /* PF_SIMPLEC (default) or PF_SIMPLE */
  int convection;           /* PF_CONV_VANLEER (default) or PF_CONV_UPWIND */
  int pressure_model;       /* PF_PRESSURE_PAPER (default) or PF_PRESSURE_EPS */
  int max_outer;            /* max outer iterations per transient step (50) */
  int max_outer_steady;     /* max outer iterations of a steady solve (5000) */
  int momentum_sweeps;      /* alternating line Gauss-Seidel sweeps per momentum solve (2) */
  int max_linear;           /* max PCG iterations per pressure correction (200) */
  double relax_u;           /* velocity under-relaxation in (0, 1] (0.8): steady solves, SIMPLE steps */
  double relax_p;           /* pressure under-relaxation in (0, 1] (1.0) */
  double tolerance;         /* outer tolerance on the normalised residuals (1e-8) */
  double linear_tolerance;  /* relative residual reduction of each pressure correction (1e-3) */
  double step_tolerance;    /* transient steps also stop when the estimated remaining iteration error
                               of the velocity is below step_tolerance x the step's velocity change
                               (1e-3; 0 = absolute tolerance only); the mass residual must still meet
                               tolerance. See docs/flow_library.md, "Outer convergence". */
  double relax_u_step;      /* velocity under-relaxation of SIMPLEC transient steps whose time term
                               dominates (c0 rho eps_min dV/dt >= 2 mu (dy/dx + dx/dy) + 2 rho U (dx+dy),
                               i.e. diffusion number + CFL below ~1/2): 1.0, none, since the time term
                               makes it unnecessary; 0 = use relax_u. Other steps, SIMPLE steps and
                               steady solves use relax_u. */
  int predictor;            /* 1 (default): a time-dominated SIMPLEC step (see relax_u_step) at the
                               previous step's dt starts from u, v, p extrapolated linearly from levels n
                               and n-1; 0: every step starts from level n */
  int momentum_sweeps_step; /* SIMPLEC steps whose time term dominates (see relax_u_step): sweeps of the
                               lines along y only (one TDMA per column, for u and v), the coupling along
                               x being ~1 % of a_P there (1; 0 = momentum_sweeps full alternating
                               sweeps) */
  int rate_reuse_steps;     /* a time-dominated SIMPLEC step may stop after one outer iteration when the
                               remaining iteration error, estimated with the outer contraction rate
                               measured at the same dt within the last rate_reuse_steps steps, meets
                               step_tolerance (16; 0 = every step needs two outer iterations). See
                               docs/flow_library.md. */
  double mass_tolerance_step; /* transient steps with step_tolerance > 0: the mass residual may instead
                               meet, as a face velocity max|imbalance| / (rho h), mass_tolerance_step x
                               the step's velocity change max|u^k - u^n| (0, default: the absolute
                               tolerance only; 1e-4 with time_dominance 0.25 halves the coupled outer
                               iterations at some cost in momentum conservation, docs/performance_flow.md).
                               Steady flows: the change vanishes and tolerance governs. */
  double time_dominance;    /* a SIMPLEC step counts as time-dominated (relax_u_step, predictor,
                               momentum_sweeps_step, rate_reuse_steps apply) when its time term
                               c0 rho eps_min dV/dt is at least time_dominance x the neighbour bound
                               2 mu (dy/dx + dx/dy) + 2 rho U_ref (dx + dy) (1, default: a_P - sum a_nb
                               >= a_P/2; 0.25: a_P - sum a_nb >= a_P/5, reaches dt_f = 1e-6 s in the paper's
                               scene; lines along y only where the ratio is >= 1) */
} pf_options;

/* Opaque solver. */
typedef struct pf_solver pf_solver;

/* Fill opts with the defaults above. Returns PF_OK. */
int pf_default_options(pf_options* opts);

/* Create a solver of nx x ny cells (>= 3 each) on [0, lx_m] x [0, ly_m] (m), fluid density
 * (kg/m3) and dynamic viscosity (Pa s), boundary type per side bc[PF_SIDE_* - 1]. Fields start at
 * u = v = p = 0, eps = 1, no source, no gravity, no driving. *solver receives the handle. */
int pf_create(pf_solver** solver, int nx, int ny, double lx_m, double ly_m, double density_kg_per_m3,
              double viscosity_Pa_s, const int bc[4], const pf_options* opts);

/* Free the solver and set *solver to NULL (no-op on NULL). */
int pf_destroy(pf_solver** solver);

/* Copy the last message (NUL-terminated, truncated to buffer_len - 1 characters) into buffer;
 * returns the full message length. Empty after a successful call. */
int pf_get_last_error(const pf_solver* solver, char* buffer, int buffer_len);

/* Code of the last call on this solver. */
int pf_get_last_code(const pf_solver* solver);

/* Tangential speed (m/s) of a moving wall: along +y on an x side, along +x on a y side. */
int pf_set_wall_speed(pf_solver* solver, int side, double speed_m_per_s);

/* Uniform inlet velocity (m/s): normal component along +x (x sides) or +y (y sides), tangential. */
int pf_set_inlet(pf_solver* solver, int side, double normal_m_per_s, double tangential_m_per_s);

/* Outlet pressure (Pa), held at the ghost-cell centre half a cell beyond the outlet face. */
int pf_set_outlet_pressure(pf_solver* solver, int side, double pressure_Pa);

/* Copy the porosity of the coming step: n = nx*ny values eps[(i-1) + nx*(j-1)], in (0, 1].
 * The solver keeps the previous step's porosity itself: d(eps)/dt in Eq 1 = (eps - eps_old)/dt
 * (BDF2: (1.5 eps - 2 eps_old + 0.5 eps_old2)/dt). The first step after pf_create,
 * pf_reset_history or pf_solve_steady sees d(eps)/dt = 0. Alternatively write the interior of the
 * PF_FIELD_EPS array in place. */
int pf_set_porosity(pf_solver* solver, const double* eps, int n);

/* Copy the momentum source (force on the fluid per unit volume, N/m3) on the u-faces
 * (nfx = (nx+1)*(ny+2), layout of PF_FIELD_U) and v-faces (nfy = (nx+2)*(ny+1)). Ghost entries are
 * ignored. Or write PF_FIELD_SOURCE_X / _Y in place. */
int pf_set_momentum_source(pf_solver* solver, const double* fx, int nfx, const double* fy, int nfy);

/* Copy the linear part of the momentum source: coefficients k >= 0 (N s/m4) on the u-faces
 * (nkx = (nx+1)*(ny+2), layout of PF_FIELD_U) and v-faces (nky = (nx+2)*(ny+1)). The force per unit
 * volume on a face is then f = source - k u^(n+1), with k dV added to the diagonal a_P of the face's
 * momentum equation (implicit; SIMPLEC's d and the bulk-velocity response include it). For a
 * linearised particle drag put k U_target into the source (pf_set_momentum_source): f = k (U_target - u).
 * Zero (none) after pf_create; a setting like gravity: kept until changed, not in the checkpoint state.
 * Negative or non-finite values: PF_ERR_ARGUMENT, nothing changed. Ghost entries are ignored. Or write
 * PF_FIELD_EXCHANGE_X / _Y in place (checked at the next step). See docs/flow_library.md. */
int pf_set_momentum_exchange(pf_solver* solver, const double* kx, int nkx, const double* ky, int nky);

/* Threads (OpenMP) of the momentum assembly, n >= 1 (1, serial, after pf_create). The fields do
 * not depend on it (bit for bit). Without OpenMP in the build the call succeeds and the assembly
 * stays serial. n < 1: PF_ERR_ARGUMENT. */
int pf_set_threads(pf_solver* solver, int n);

/* Gravity vector (m/s2): body force rho eps g of Eq 2. */
int pf_set_gravity(pf_solver* solver, double gx_m_per_s2, double gy_m_per_s2);

/* Hold the superficial bulk velocity (domain mean of eps*u along direction 1 = x or 2 = y, m/s)
 * by adjusting the driving gradient every outer iteration. The direction must be periodic. */
int pf_set_bulk_velocity(pf_solver* solver, double bulk_m_per_s, int direction);

/* Fixed driving gradient G = -dP/dx of the mean pressure (N/m3) along direction 1 or 2 (periodic). */
int pf_set_pressure_gradient(pf_solver* solver, double gradient_N_per_m3, int direction);

/* Driving gradient G in force (N/m3): the fixed one, or the one found for the bulk target. */
int pf_get_pressure_gradient(const pf_solver* solver, double* gradient_N_per_m3);

/* Superficial bulk velocity along the drive direction (m/s). */
int pf_get_bulk_velocity(const pf_solver* solver, double* bulk_m_per_s);

/* Forget the time history: the next step uses Euler and d(eps)/dt = 0 (after a restart). */
int pf_reset_history(pf_solver* solver);

/* Replace the options of a created solver (checked as by pf_create: PF_ERR_ARGUMENT and nothing
 * changed when invalid). Fields and time history are kept; a stored outer contraction rate
 * (rate_reuse_steps) is forgotten. For comparing options on one state (bench/fluid_step). */
int pf_set_options(pf_solver* solver, const pf_options* opts);

/* Advance one transient step of dt_s seconds. PF_WARN_NOT_CONVERGED keeps the step; on an
 * error the fields are restored to the start of the step. */
int pf_step(pf_solver* solver, double dt_s);

/* Solve the steady equations from the current fields (d(eps)/dt = 0). SIMPLEC needs relax_u < 1. */
int pf_solve_steady(pf_solver* solver);

/* Grid size. */
int pf_get_sizes(const pf_solver* solver, int* nx, int* ny);

/* Zero-copy view of a field (PF_FIELD_*): *data points into the solver, n1 x n2 as in the table
 * above; valid until pf_destroy. Writes between steps are seen by the next step. */
int pf_get_field(pf_solver* solver, int field, double** data, int* n1, int* n2);

/* Read-only zero-copy view of a field: the same pointer and sizes as pf_get_field, for callers that
 * hold the solver as const (samplers, diagnostics, checkpoint writers). */
int pf_get_field_view(const pf_solver* solver, int field, const double** data, int* n1, int* n2);

/* Coordinates (m) of a field's locations, ghosts included: x[0..nxc-1] along i, y[0..nyc-1] along j. */
int pf_get_coordinates(const pf_solver* solver, int field, const double** x, int* nxc, const double** y,
                       int* nyc);

/* Outer iterations of the last step or steady solve, and PCG iterations summed over them. */
int pf_get_iterations(const pf_solver* solver, int* outer, int* linear);

/* Normalised residuals of the last outer iteration: mass = max |cell imbalance| / (rho U h),
 * momentum = max |residual / a_P| / U, with U the largest speed and h the smaller cell size. */
int pf_get_residuals(const pf_solver* solver, double* mass, double* momentum_u, double* momentum_v);

/* Simulated time (s): sum of the successful steps. */
int pf_get_time(const pf_solver* solver, double* time_s);

/* Checkpoints: the complete time-stepping state (fields, previous time levels and porosities,
 * driving gradient, clock) as n doubles, so that a solver re-created with the same grid, fluid,
 * boundaries and options continues bit for bit after pf_load_state. */
int pf_get_state_size(const pf_solver* solver, int* n);
int pf_save_state(const pf_solver* solver, double* buffer, int n);
int pf_load_state(pf_solver* solver, const double* buffer, int n);

#ifdef __cplusplus
}
#endif
#endif /* POROUS_FLOW_H */
