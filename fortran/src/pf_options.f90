!> Options of the solver and the named constants (boundary types, schemes) shared with the C header.
!> pf_options_t is bind(c): C fills the same struct (include/porous_flow.h, pf_options).
module pf_options
  use, intrinsic :: iso_c_binding, only: c_int, c_double
  use pf_kinds, only: wp, ik
  implicit none
  private

  ! Sides of the rectangle, in the order of the bc(4) array.
  integer(ik), parameter, public :: PF_SIDE_XLOW = 1, PF_SIDE_XHIGH = 2, PF_SIDE_YLOW = 3, PF_SIDE_YHIGH = 4
  ! Boundary types per side.
  integer(ik), parameter, public :: PF_BC_WALL = 1      !< no-slip wall, stationary or moving (tangential speed)
  integer(ik), parameter, public :: PF_BC_SYMMETRY = 2  !< mirror plane: zero normal velocity, zero shear
  integer(ik), parameter, public :: PF_BC_PERIODIC = 3  !< periodic pair: both sides of a direction
  integer(ik), parameter, public :: PF_BC_INLET = 4     !< prescribed velocity (normal and tangential)
  integer(ik), parameter, public :: PF_BC_OUTLET = 5    !< prescribed pressure, zero-gradient velocity
  ! Time schemes.
  integer(ik), parameter, public :: PF_TIME_EULER = 1   !< implicit (backward) Euler, first order
  integer(ik), parameter, public :: PF_TIME_BDF2 = 2    !< second-order backward differences (constant dt)
  ! Pressure-velocity coupling.
  integer(ik), parameter, public :: PF_SIMPLE = 1       !< Patankar's SIMPLE, d = A / a_P
  integer(ik), parameter, public :: PF_SIMPLEC = 2      !< van Doormaal-Raithby SIMPLEC, d = A / (a_P - sum a_nb)
  ! Convection schemes.
  integer(ik), parameter, public :: PF_CONV_UPWIND = 1  !< first-order upwind only (bounded, diffusive)
  integer(ik), parameter, public :: PF_CONV_VANLEER = 2 !< upwind + deferred correction to the van Leer TVD face value
  ! Pressure term of the momentum equation (Eq 2).
  integer(ik), parameter, public :: PF_PRESSURE_PAPER = 1 !< -grad P as written in Eq 2 (Anderson-Jackson model B)
  integer(ik), parameter, public :: PF_PRESSURE_EPS = 2   !< -eps grad P (model A)
  ! Driving of a periodic channel.
  integer(ik), parameter, public :: PF_DRIVE_NONE = 0   !< no driving pressure gradient
  integer(ik), parameter, public :: PF_DRIVE_FIXED = 1  !< fixed driving gradient G (N/m3)
  integer(ik), parameter, public :: PF_DRIVE_BULK = 2   !< G adjusted each outer iteration to hold a bulk velocity
  ! Fields for zero-copy access.
  integer(ik), parameter, public :: PF_FIELD_U = 1, PF_FIELD_V = 2, PF_FIELD_P = 3, PF_FIELD_EPS = 4
  integer(ik), parameter, public :: PF_FIELD_SOURCE_X = 5, PF_FIELD_SOURCE_Y = 6
  !> Linear momentum-exchange coefficients k (N s/m4) on the u- and v-faces (pf_set_momentum_exchange).
  integer(ik), parameter, public :: PF_FIELD_EXCHANGE_X = 7, PF_FIELD_EXCHANGE_Y = 8

  !> Numerical options. Fill with pf_default_options, then change what you need.
  type, bind(c), public :: pf_options_t
    integer(c_int) :: time_scheme       !< PF_TIME_EULER or PF_TIME_BDF2
    integer(c_int) :: algorithm         !< PF_SIMPLE or PF_SIMPLEC
    integer(c_int) :: convection        !< PF_CONV_UPWIND or PF_CONV_VANLEER
    integer(c_int) :: pressure_model    !< PF_PRESSURE_PAPER or PF_PRESSURE_EPS
    integer(c_int) :: max_outer         !< max SIMPLE outer iterations per transient step
    integer(c_int) :: max_outer_steady  !< max SIMPLE outer iterations of a steady solve
    integer(c_int) :: momentum_sweeps   !< alternating line Gauss-Seidel sweeps per momentum solve
    integer(c_int) :: max_linear        !< max PCG iterations of the pressure correction
    real(c_double) :: relax_u           !< velocity under-relaxation in (0, 1]
    real(c_double) :: relax_p           !< pressure under-relaxation in (0, 1] (1 for SIMPLEC)
    real(c_double) :: tolerance         !< outer tolerance on the normalised mass and momentum residuals
    real(c_double) :: linear_tolerance  !< relative residual reduction of the pressure-correction PCG
    real(c_double) :: step_tolerance    !< transient steps: estimated iteration error / step change (0: off)
    real(c_double) :: relax_u_step      !< SIMPLEC transient steps: velocity under-relaxation (0: use relax_u)
    integer(c_int) :: predictor         !< 1: start a step from u, v, p extrapolated from levels n, n-1; 0: from n
    integer(c_int) :: momentum_sweeps_step  !< time-dominated SIMPLEC steps: sweeps of the lines along y only
                                            !< (0: momentum_sweeps full alternating sweeps)
    integer(c_int) :: rate_reuse_steps  !< accept a step after one outer iteration with the contraction rate
                                        !< measured within the last rate_reuse_steps steps (0: never)
    real(c_double) :: mass_tolerance_step  !< transient steps with step_tolerance > 0: the mass residual as a
                                           !< face velocity, max|imbalance| / (rho h), may instead be below
                                           !< mass_tolerance_step x max|u^k - u^n| (0: tolerance only)
    real(c_double) :: time_dominance    !< a SIMPLEC step is time-dominated (relax_u_step, predictor, y lines,
                                        !< one-iteration acceptance) when its time term is at least
                                        !< time_dominance x the neighbour bound (1: a_P - sum a_nb >= a_P / 2)
  end type pf_options_t

  public :: pf_default_options, pf_check_options

contains

  !> Defaults tuned for the transient channel of the paper (dt = 1e-7 s, CFL about 0.02):
  !> SIMPLEC, no velocity relaxation in steps, relax_p = 1: 2 outer iterations per step there.
  pure function pf_default_options() result(opt)
    type(pf_options_t) :: opt
    opt%time_scheme = PF_TIME_EULER
    opt%algorithm = PF_SIMPLEC
    opt%convection = PF_CONV_VANLEER
    opt%pressure_model = PF_PRESSURE_PAPER
    opt%max_outer = 50
    opt%max_outer_steady = 5000
    opt%momentum_sweeps = 2
    opt%max_linear = 200
    opt%relax_u = 0.8_wp
    opt%relax_p = 1.0_wp
    opt%tolerance = 1.0e-8_wp
    opt%linear_tolerance = 1.0e-3_wp
    opt%step_tolerance = 1.0e-3_wp
    ! With a time term, a_P - sum a_nb > 0 and SIMPLEC needs no velocity relaxation; 0.8 would cap the
    ! outer contraction at about 0.2 per iteration (measured: 4-5 outer iterations instead of 2).
    opt%relax_u_step = 1.0_wp
    ! At CFL ~0.02 the field changes by about 1e-3 U per step and smoothly: extrapolated from the last
    ! two levels it starts within a few per cent of the step's change, so one outer iteration (outer
    ! contraction ~0.02, re-measured every 17th step) meets step_tolerance (docs/flow_library.md).
    opt%predictor = 1
    ! Time-dominated steps: the momentum matrix has sum a_nb / a_P ~ 0.02 and the coupling along x
    ! ~0.01, so one zebra sweep of the lines along y (exact in the short direction of the paper's
    ! channel; contiguous inner loops) leaves a momentum error well below the outer contraction.
    opt%momentum_sweeps_step = 1
    opt%rate_reuse_steps = 16
    ! Both off by default (the iteration of 2026-12-15). For the coupled scene 1e-4 and 0.25 halve the
    ! cost of a fluid step at dt_f = 1e-7 s and 1e-6 s, but the fluid then takes up the particles' drag
    ! impulse only to 6e-5 of it instead of 1e-5 (tests/coupling/test_momentum_exchange.cpp) and the bulk
    ! of a fast-moving porosity field drifts by 1e-4: docs/performance_flow.md, "Fourth session".
    opt%mass_tolerance_step = 0
    opt%time_dominance = 1
  end function pf_default_options

  !> Empty string when the options are valid, else what is wrong.
  pure function pf_check_options(opt) result(msg)
    type(pf_options_t), intent(in) :: opt
    character(len=:), allocatable :: msg
    msg = ''
    if (opt%time_scheme /= PF_TIME_EULER .and. opt%time_scheme /= PF_TIME_BDF2) then
      msg = 'options: time_scheme must be PF_TIME_EULER (1) or PF_TIME_BDF2 (2)'
    else if (opt%algorithm /= PF_SIMPLE .and. opt%algorithm /= PF_SIMPLEC) then
      msg = 'options: algorithm must be PF_SIMPLE (1) or PF_SIMPLEC (2)'
    else if (opt%convection /= PF_CONV_UPWIND .and. opt%convection /= PF_CONV_VANLEER) then
      msg = 'options: convection must be PF_CONV_UPWIND (1) or PF_CONV_VANLEER (2)'
    else if (opt%pressure_model /= PF_PRESSURE_PAPER .and. opt%pressure_model /= PF_PRESSURE_EPS) then
      msg = 'options: pressure_model must be PF_PRESSURE_PAPER (1) or PF_PRESSURE_EPS (2)'
    else if (opt%max_outer < 1 .or. opt%max_outer_steady < 1 .or. opt%momentum_sweeps < 1 &
             .or. opt%max_linear < 1) then
      msg = 'options: max_outer, max_outer_steady, momentum_sweeps and max_linear must be >= 1'
    else if (.not. (opt%relax_u > 0.0_wp .and. opt%relax_u <= 1.0_wp)) then
      msg = 'options: relax_u must be in (0, 1]'
    else if (.not. (opt%relax_p > 0.0_wp .and. opt%relax_p <= 1.0_wp)) then
      msg = 'options: relax_p must be in (0, 1]'
    else if (.not. (opt%tolerance > 0.0_wp .and. opt%tolerance < 1.0_wp)) then
      msg = 'options: tolerance must be in (0, 1)'
    else if (.not. (opt%linear_tolerance > 0.0_wp .and. opt%linear_tolerance < 1.0_wp)) then
      msg = 'options: linear_tolerance must be in (0, 1)'
    else if (.not. (opt%relax_u_step >= 0.0_wp .and. opt%relax_u_step <= 1.0_wp)) then
      msg = 'options: relax_u_step must be in [0, 1] (0: transient steps use relax_u)'
    else if (.not. (opt%step_tolerance >= 0.0_wp .and. opt%step_tolerance < 1.0_wp)) then
      msg = 'options: step_tolerance must be in [0, 1) (0 switches the step-relative criterion off)'
    else if (opt%predictor /= 0 .and. opt%predictor /= 1) then
      msg = 'options: predictor must be 0 (start from level n) or 1 (extrapolate from n, n-1)'
    else if (opt%momentum_sweeps_step < 0 .or. opt%rate_reuse_steps < 0) then
      msg = 'options: momentum_sweeps_step and rate_reuse_steps must be >= 0'
    else if (.not. (opt%mass_tolerance_step >= 0.0_wp .and. opt%mass_tolerance_step < 1.0_wp)) then
      msg = 'options: mass_tolerance_step must be in [0, 1) (0: the absolute tolerance only)'
    else if (.not. (opt%time_dominance > 0.0_wp .and. opt%time_dominance <= 1.0e6_wp)) then
      msg = 'options: time_dominance must be in (0, 1e6] (1: time term >= the neighbour bound)'
    end if
  end function pf_check_options
end module pf_options
