!> The state of one solver: grid, fluid, boundaries, fields, histories and work arrays.
!> Fortran owns it (style habit 6); the C layer hands out a pointer to it as an opaque handle.
!>
!> Array layout (Fortran column-major, first index along x; the C header repeats it):
!>   p, eps      (0:nx+1, 0:ny+1)  cell centres; index 0 and nx+1 (0 and ny+1) are ghost cells
!>   u, source_x, exchange_x (0:nx,   0:ny+1)  x-faces; u(0,j), u(nx,j) are the boundary faces, rows 0 and ny+1 ghosts
!>   v, source_y, exchange_y (0:nx+1, 0:ny)    y-faces; v(i,0), v(i,ny) are the boundary faces, columns 0 and nx+1 ghosts
!> For a periodic x pair, u(0,j) = u(nx,j) is one face (the unknown is u(nx,j)); likewise v in y.
module pf_state
  use pf_kinds, only: wp, ik
  use pf_errors, only: pf_error_t
  use pf_options, only: pf_options_t, PF_DRIVE_NONE
  use pf_grid, only: pf_grid_t
  use pf_multigrid, only: pf_mg_t
  implicit none
  private

  !> Coefficients of one momentum component on its faces: ap u_P = sum a_nb u_nb + b.
  type, public :: pf_momentum_system_t
    real(wp), allocatable :: ap(:,:), ae(:,:), aw(:,:), an(:,:), as(:,:), b(:,:)
    real(wp), allocatable :: d(:,:)       !< pressure-correction coefficient: A_f / a_P (SIMPLE) or SIMPLEC form
    real(wp), allocatable :: dvol(:,:)    !< driving-gradient response: velocity change per unit G (m3 s/kg)
    ! Line factorisations of the alternating line Gauss-Seidel, made once per assembly (pf_factor_momentum)
    ! and reused by every sweep and every right-hand side (the bulk-velocity response among them).
    ! Lines along x (one per j): xc = -ae/denom, xinv = 1/denom, xz periodic corner vector, xg, xden per j;
    ! lines along y (one per i): yc, yinv, yz, yg, yden per i (pf_tridiagonal, pf_factor_lines_*).
    real(wp), allocatable :: xc(:,:), xinv(:,:), xz(:,:), yc(:,:), yinv(:,:), yz(:,:)
    real(wp), allocatable :: xg(:), xden(:), yg(:), yden(:)
    real(wp), allocatable :: lr(:), lx(:)             !< one line's right-hand side and solution
    real(wp), allocatable :: r2(:,:)      !< right-hand sides of the lines of one zebra colour (face layout)
  end type pf_momentum_system_t

  !> Work arrays of the momentum assembly (pf_momentum), shared by u and v (assembled one after the
  !> other), all (-1:nx+2, -1:ny+2) in the component's face layout: the component's velocity with two
  !> padding layers (periodic images or copies that make the van Leer correction vanish), and per
  !> momentum-cell face (at cell centres along the component, at cell corners across it) the mass
  !> flux, the diffusion conductance and the deferred flux (viscous and van Leer parts). Each face
  !> of a momentum cell is shared by two cells, so it is evaluated once, not twice.
  type, public :: pf_assembly_work_t
    real(wp), allocatable :: c(:,:)
    real(wp), allocatable :: flux_n(:,:), cond_n(:,:), deferred_n(:,:)
    real(wp), allocatable :: flux_t(:,:), cond_t(:,:), deferred_t(:,:)
  end type pf_assembly_work_t

  !> Everything one solver needs. No module variable holds state: several solvers coexist.
  type, public :: pf_state_t
    logical :: valid = .false.             !< false when creation failed (only err is meaningful)
    type(pf_error_t) :: err                !< last code and message
    type(pf_grid_t) :: g
    type(pf_options_t) :: opt
    real(wp) :: rho_kg_per_m3 = 0          !< fluid density
    real(wp) :: mu_Pa_s = 0                !< fluid dynamic viscosity
    integer(ik) :: bc(4) = 0               !< boundary type per side (PF_SIDE_* order)
    real(wp) :: wall_speed_m_per_s(4) = 0  !< tangential speed of a moving wall (along +x or +y)
    real(wp) :: inlet_normal_m_per_s(4) = 0     !< inlet velocity component along +x (x sides) or +y (y sides)
    real(wp) :: inlet_tangential_m_per_s(4) = 0 !< inlet tangential component
    real(wp) :: outlet_pressure_Pa(4) = 0  !< outlet pressure (held at the ghost-cell centre)
    real(wp) :: gravity_m_per_s2(2) = 0    !< gravity vector (gx, gy)
    integer(ik) :: drive_mode = PF_DRIVE_NONE
    integer(ik) :: drive_direction = 1     !< 1: along x, 2: along y
    real(wp) :: drive_gradient_N_per_m3 = 0 !< G = -d(P)/dx of the mean pressure (force per unit volume)
    real(wp) :: bulk_target_m_per_s = 0    !< target superficial bulk velocity (mean of eps u)
    integer(ik) :: threads = 1             !< OpenMP threads of the momentum assembly (pf_set_threads)
    ! Fields (see the layout above).
    real(wp), allocatable :: u(:,:), v(:,:), p(:,:), eps(:,:), source_x(:,:), source_y(:,:)
    !> Linear part of the momentum source (N s/m4, >= 0; u-face and v-face layouts): the force per unit
    !> volume on a face is source - exchange * velocity^(n+1), the coefficient implicit on the diagonal
    !> (pf_set_momentum_exchange). A setting like gravity: kept until changed, not part of the checkpoint.
    real(wp), allocatable :: exchange_x(:,:), exchange_y(:,:)
    ! Histories: level n (old) and n-1 (old2) for the time derivatives.
    real(wp), allocatable :: u_old(:,:), v_old(:,:), u_old2(:,:), v_old2(:,:)
    real(wp), allocatable :: eps_old(:,:), eps_old2(:,:), p_old(:,:)
    real(wp), allocatable :: p_old2(:,:)   !< pressure of level n-1 (the predictor extrapolates p too)
    real(wp) :: dt_old_s = 0               !< previous step size (BDF2 needs a constant dt)
    integer(ik) :: steps_taken = 0
    logical :: have_old2 = .false.         !< level n-1 is available (BDF2)
    logical :: eps_history_set = .false.   !< eps_old holds a porosity from before the coming step
    real(wp) :: time_s = 0
    ! Outer contraction rate of the last transient step that took two or more outer iterations, for
    ! the one-iteration acceptance (options rate_reuse_steps); part of the checkpoint.
    real(wp) :: rate_step = 1              !< max|u^k - u^(k-1)| / max|u^(k-1) - u^(k-2)| at its last iteration
    real(wp) :: rate_dt_s = 0              !< dt / c0 of the step that measured it (the operator's time scale)
    integer(ik) :: rate_uses_left = 0      !< steps that may still use it (0: measure again)
    ! Work.
    type(pf_momentum_system_t) :: mu_sys, mv_sys
    type(pf_assembly_work_t) :: assembly
    real(wp), allocatable :: pc(:,:), mass_imbalance(:,:), cx(:,:), cy(:,:), rhs(:,:)
    real(wp), allocatable :: fu(:,:), fv(:,:)          !< continuity-face mass fluxes (u-, v-face layout)
    real(wp), allocatable :: u_iter(:,:), v_iter(:,:)  !< previous outer iterate (size of the outer correction)
    real(wp), allocatable :: divc(:,:)     !< (0:nx+1, 0:ny+1) cell divergence of the assembly's iterate
    real(wp), allocatable :: resp(:,:), resp_src(:,:)  !< bulk control: unit-G response and its source
    real(wp) :: resp_bulk = 0              !< bulk velocity of resp (m/s per N/m3); 0: not computed yet
    type(pf_mg_t) :: mg
    ! Diagnostics of the last step / steady solve.
    integer(ik) :: outer_iterations = 0
    integer(ik) :: linear_iterations = 0   !< PCG iterations summed over the outer iterations
    real(wp) :: residual_mass = 0          !< max |cell mass imbalance| / (rho U_ref h): normalised
    real(wp) :: residual_u = 0, residual_v = 0  !< normalised momentum residuals at the last outer iteration
    real(wp) :: iteration_error = -1       !< transient step: estimated remaining iteration error / U_ref (-1: n/a)
    real(wp) :: removed_mean_source = 0    !< mean d(eps)/dt removed in a closed domain (kg/s per cell)
  end type pf_state_t
end module pf_state
