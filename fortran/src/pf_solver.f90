!> The Fortran API of the porous-flow library: create a solver, set porosity, sources, gravity and
!> driving, advance one transient step or solve for the steady state. Every procedure returns a
!> PF_* code (pf_errors) and keeps the message on the solver; none stops the program.
!> Fields are public components of pf_solver_t (zero-copy; layout in pf_state).
module pf_solver
  use, intrinsic :: ieee_arithmetic, only: ieee_is_finite
  use pf_kinds, only: wp, ik
  use pf_errors
  use pf_options
  use pf_grid, only: pf_grid_init
  use pf_state, only: pf_solver_t => pf_state_t
  use pf_multigrid, only: pf_mg_init, pf_mg_set_coefficients, pf_mg_solve
  use pf_boundary, only: pf_fill_velocity_ghosts, pf_fill_eps_ghosts, pf_fill_pressure_ghosts
  use pf_momentum, only: pf_time_weights_t, pf_mass_fluxes, pf_assemble_momentum, pf_factor_momentum, &
                         pf_cell_divergence, pf_solve_momentum, pf_u_range, pf_v_range, PF_COMPONENT_U, PF_COMPONENT_V
  use pf_pressure_correction, only: pf_mass_imbalance, pf_correction_coefficients, pf_apply_correction, &
                                    pf_is_singular
  implicit none
  private

  public :: pf_solver_t
  public :: pf_create, pf_set_wall_speed, pf_set_inlet, pf_set_outlet_pressure, pf_set_porosity, &
            pf_set_momentum_source, pf_set_momentum_exchange, pf_set_gravity, pf_set_threads, &
            pf_set_bulk_velocity, pf_set_pressure_gradient, &
            pf_reset_history, pf_set_options, pf_step, pf_solve_steady, pf_bulk_velocity, pf_last_error_message

  !> Speed above which a solution is declared diverged (m/s): no flow this library is meant for comes
  !> within orders of magnitude of it, and it is far below overflow.
  real(wp), parameter :: diverged_speed_m_per_s = 1.0e8_wp

contains

  !> Create a solver of nx x ny cells on [0, lx_m] x [0, ly_m].
  !> bc: boundary type per side (PF_SIDE_XLOW, XHIGH, YLOW, YHIGH order); a periodic side needs its pair.
  !> On a bad argument s%valid is false and the message says why.
  function pf_create(s, nx, ny, lx_m, ly_m, density_kg_per_m3, viscosity_Pa_s, bc, opt) result(stat)
    type(pf_solver_t), intent(out) :: s
    integer(ik), intent(in) :: nx, ny             !< cells along x, y
    real(wp), intent(in) :: lx_m, ly_m            !< domain size (m)
    real(wp), intent(in) :: density_kg_per_m3     !< fluid density
    real(wp), intent(in) :: viscosity_Pa_s        !< dynamic viscosity
    integer(ik), intent(in) :: bc(4)              !< boundary type per side
    type(pf_options_t), intent(in) :: opt         !< numerical options (pf_default_options)
    integer(ik) :: stat, k, ierr
    character(len=:), allocatable :: msg
    character(len=160) :: buf
    s%valid = .false.
    call pf_clear_error(s%err)
    if (nx < 3 .or. ny < 3) then
      write (buf, '(a, i0, a, i0, a)') 'pf_create: nx and ny must be >= 3 (got ', nx, ' x ', ny, ')'
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, trim(buf)); return
    end if
    if (.not. (lx_m > 0 .and. ly_m > 0 .and. ieee_is_finite(lx_m) .and. ieee_is_finite(ly_m))) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_create: lx_m and ly_m must be finite and > 0'); return
    end if
    if (.not. (density_kg_per_m3 > 0 .and. viscosity_Pa_s > 0 .and. ieee_is_finite(density_kg_per_m3) &
               .and. ieee_is_finite(viscosity_Pa_s))) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_create: density and viscosity must be finite and > 0')
      return
    end if
    do k = 1, 4
      if (bc(k) < PF_BC_WALL .or. bc(k) > PF_BC_OUTLET) then
        write (buf, '(a, i0, a, i0)') 'pf_create: unknown boundary type ', bc(k), ' on side ', k
        stat = pf_set_error(s%err, PF_ERR_ARGUMENT, trim(buf)); return
      end if
    end do
    if ((bc(1) == PF_BC_PERIODIC) .neqv. (bc(2) == PF_BC_PERIODIC)) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_create: periodic x-low needs periodic x-high'); return
    end if
    if ((bc(3) == PF_BC_PERIODIC) .neqv. (bc(4) == PF_BC_PERIODIC)) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_create: periodic y-low needs periodic y-high'); return
    end if
    msg = pf_check_options(opt)
    if (len(msg) > 0) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_create: ' // msg); return
    end if
    s%opt = opt
    s%bc = bc
    s%rho_kg_per_m3 = density_kg_per_m3
    s%mu_Pa_s = viscosity_Pa_s
    call pf_grid_init(s%g, nx, ny, lx_m, ly_m, ierr)
    if (ierr /= PF_OK) then
      stat = pf_set_error(s%err, PF_ERR_ALLOC, 'pf_create: out of memory (grid coordinates)'); return
    end if
    allocate(s%u(0:nx, 0:ny+1), s%v(0:nx+1, 0:ny), s%p(0:nx+1, 0:ny+1), s%eps(0:nx+1, 0:ny+1), &
             s%source_x(0:nx, 0:ny+1), s%source_y(0:nx+1, 0:ny), &
             s%exchange_x(0:nx, 0:ny+1), s%exchange_y(0:nx+1, 0:ny), &
             s%u_old(0:nx, 0:ny+1), s%v_old(0:nx+1, 0:ny), s%u_old2(0:nx, 0:ny+1), s%v_old2(0:nx+1, 0:ny), &
             s%eps_old(0:nx+1, 0:ny+1), s%eps_old2(0:nx+1, 0:ny+1), s%p_old(0:nx+1, 0:ny+1), &
             s%p_old2(0:nx+1, 0:ny+1), &
             s%pc(0:nx+1, 0:ny+1), s%mass_imbalance(nx, ny), s%rhs(nx, ny), &
             s%cx(0:nx, 1:ny), s%cy(1:nx, 0:ny), s%fu(0:nx, 0:ny+1), s%fv(0:nx+1, 0:ny), &
             s%u_iter(0:nx, 0:ny+1), s%v_iter(0:nx+1, 0:ny), s%divc(0:nx+1, 0:ny+1), stat=ierr)
    if (ierr == 0) call alloc_system(s%mu_sys, nx, ny + 1, ierr)
    if (ierr == 0) call alloc_system(s%mv_sys, nx + 1, ny, ierr)
    if (ierr == 0) allocate(s%assembly%c(-1:nx+2, -1:ny+2), s%assembly%flux_n(-1:nx+2, -1:ny+2), &
                            s%assembly%cond_n(-1:nx+2, -1:ny+2), s%assembly%deferred_n(-1:nx+2, -1:ny+2), &
                            s%assembly%flux_t(-1:nx+2, -1:ny+2), s%assembly%cond_t(-1:nx+2, -1:ny+2), &
                            s%assembly%deferred_t(-1:nx+2, -1:ny+2), stat=ierr)
    if (ierr /= 0) then
      stat = pf_set_error(s%err, PF_ERR_ALLOC, 'pf_create: out of memory (fields and work arrays)'); return
    end if
    s%u = 0; s%v = 0; s%p = 0; s%eps = 1; s%source_x = 0; s%source_y = 0; s%exchange_x = 0; s%exchange_y = 0
    s%u_old = 0; s%v_old = 0; s%u_old2 = 0; s%v_old2 = 0; s%p_old = 0; s%p_old2 = 0
    s%eps_old = 1; s%eps_old2 = 1; s%pc = 0; s%mass_imbalance = 0; s%rhs = 0; s%cx = 0; s%cy = 0
    s%fu = 0; s%fv = 0; s%u_iter = 0; s%v_iter = 0; s%divc = 0
    s%assembly%c = 0; s%assembly%flux_n = 0; s%assembly%cond_n = 0; s%assembly%deferred_n = 0
    s%assembly%flux_t = 0; s%assembly%cond_t = 0; s%assembly%deferred_t = 0
    call pf_mg_init(s%mg, nx, ny, bc(1) == PF_BC_PERIODIC, bc(3) == PF_BC_PERIODIC, ierr)
    if (ierr /= PF_OK) then
      stat = pf_set_error(s%err, PF_ERR_ALLOC, 'pf_create: out of memory (pressure multigrid)'); return
    end if
    s%valid = .true.
    stat = PF_OK
  contains
    subroutine alloc_system(m, n1, n2, ierr_)
      use pf_state, only: pf_momentum_system_t
      type(pf_momentum_system_t), intent(inout) :: m
      integer(ik), intent(in) :: n1, n2
      integer, intent(out) :: ierr_
      integer(ik) :: nl
      nl = max(n1, n2) + 1   ! longest line
      allocate(m%ap(0:n1, 0:n2), m%ae(0:n1, 0:n2), m%aw(0:n1, 0:n2), m%an(0:n1, 0:n2), m%as(0:n1, 0:n2), &
               m%b(0:n1, 0:n2), m%d(0:n1, 0:n2), m%dvol(0:n1, 0:n2), &
               m%xc(0:n1, 0:n2), m%xinv(0:n1, 0:n2), m%xz(0:n1, 0:n2), m%yc(0:n1, 0:n2), m%yinv(0:n1, 0:n2), &
               m%yz(0:n1, 0:n2), m%xg(0:n2), m%xden(0:n2), m%yg(0:n1), m%yden(0:n1), &
               m%lr(nl), m%lx(nl), m%r2(0:n1, 0:n2), stat=ierr_)
      if (ierr_ == 0) then
        m%ap = 1; m%ae = 0; m%aw = 0; m%an = 0; m%as = 0; m%b = 0; m%d = 0; m%dvol = 0
        m%xc = 0; m%xinv = 0; m%xz = 0; m%yc = 0; m%yinv = 0; m%yz = 0; m%xg = 0; m%xden = 0; m%yg = 0
        m%yden = 0; m%lr = 0; m%lx = 0; m%r2 = 0
      end if
    end subroutine alloc_system
  end function pf_create

  !> Common guard: the solver must have been created successfully.
  function check_valid(s, who) result(stat)
    type(pf_solver_t), intent(inout) :: s
    character(len=*), intent(in) :: who
    integer(ik) :: stat
    if (.not. s%valid) then
      stat = pf_set_error(s%err, PF_ERR_STATE, who // ': the solver was not created successfully')
    else
      call pf_clear_error(s%err)
      stat = PF_OK
    end if
  end function check_valid

  function check_side(s, side, who) result(stat)
    type(pf_solver_t), intent(inout) :: s
    integer(ik), intent(in) :: side
    character(len=*), intent(in) :: who
    integer(ik) :: stat
    stat = check_valid(s, who)
    if (stat /= PF_OK) return
    if (side < PF_SIDE_XLOW .or. side > PF_SIDE_YHIGH) &
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, who // ': side must be 1..4 (PF_SIDE_XLOW..PF_SIDE_YHIGH)')
  end function check_side

  !> Tangential speed of a moving wall (m/s, along +y on an x side, along +x on a y side).
  function pf_set_wall_speed(s, side, speed_m_per_s) result(stat)
    type(pf_solver_t), intent(inout) :: s
    integer(ik), intent(in) :: side
    real(wp), intent(in) :: speed_m_per_s
    integer(ik) :: stat
    stat = check_side(s, side, 'pf_set_wall_speed')
    if (stat /= PF_OK) return
    if (s%bc(side) /= PF_BC_WALL .or. .not. ieee_is_finite(speed_m_per_s)) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_set_wall_speed: side is not a wall, or speed not finite')
      return
    end if
    s%wall_speed_m_per_s(side) = speed_m_per_s
  end function pf_set_wall_speed

  !> Inlet velocity (m/s): normal component along +x (x sides) or +y (y sides), and the tangential one.
  function pf_set_inlet(s, side, normal_m_per_s, tangential_m_per_s) result(stat)
    type(pf_solver_t), intent(inout) :: s
    integer(ik), intent(in) :: side
    real(wp), intent(in) :: normal_m_per_s, tangential_m_per_s
    integer(ik) :: stat
    stat = check_side(s, side, 'pf_set_inlet')
    if (stat /= PF_OK) return
    if (s%bc(side) /= PF_BC_INLET .or. .not. (ieee_is_finite(normal_m_per_s) .and. &
        ieee_is_finite(tangential_m_per_s))) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_set_inlet: side is not an inlet, or velocity not finite')
      return
    end if
    s%inlet_normal_m_per_s(side) = normal_m_per_s
    s%inlet_tangential_m_per_s(side) = tangential_m_per_s
  end function pf_set_inlet

  !> Outlet pressure (Pa), held at the ghost-cell centre half a cell beyond the outlet face.
  function pf_set_outlet_pressure(s, side, pressure_Pa) result(stat)
    type(pf_solver_t), intent(inout) :: s
    integer(ik), intent(in) :: side
    real(wp), intent(in) :: pressure_Pa
    integer(ik) :: stat
    stat = check_side(s, side, 'pf_set_outlet_pressure')
    if (stat /= PF_OK) return
    if (s%bc(side) /= PF_BC_OUTLET .or. .not. ieee_is_finite(pressure_Pa)) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, &
                          'pf_set_outlet_pressure: side is not an outlet, or pressure not finite')
      return
    end if
    s%outlet_pressure_Pa(side) = pressure_Pa
  end function pf_set_outlet_pressure

  !> Copy the cell porosity eps(1:nx, 1:ny) (column-major, i along x fastest) for the coming step.
  !> The previous step's porosity is kept by the solver: d(eps)/dt of Eq 1 = (eps - eps_old)/dt.
  function pf_set_porosity(s, eps) result(stat)
    type(pf_solver_t), intent(inout) :: s
    real(wp), intent(in) :: eps(:, :)   !< (nx, ny) porosity in (0, 1]
    integer(ik) :: stat
    stat = check_valid(s, 'pf_set_porosity')
    if (stat /= PF_OK) return
    if (size(eps, 1) /= s%g%nx .or. size(eps, 2) /= s%g%ny) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_set_porosity: eps must be nx x ny'); return
    end if
    if (.not. all(eps > 0 .and. eps <= 1)) then   ! checked before the copy: a refused eps changes nothing
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_set_porosity: porosity must be in (0, 1] (NaN refused)')
      return
    end if
    s%eps(1:s%g%nx, 1:s%g%ny) = eps
  end function pf_set_porosity

  !> Copy the momentum source (force on the fluid per unit volume, N/m3; = -F_p^f of Eq 2) on the
  !> u-faces (0:nx, 0:ny+1) and v-faces (0:nx+1, 0:ny); ghost entries are ignored.
  function pf_set_momentum_source(s, source_x, source_y) result(stat)
    type(pf_solver_t), intent(inout) :: s
    real(wp), intent(in) :: source_x(:, :), source_y(:, :)
    integer(ik) :: stat
    stat = check_valid(s, 'pf_set_momentum_source')
    if (stat /= PF_OK) return
    if (any(shape(source_x) /= shape(s%source_x)) .or. any(shape(source_y) /= shape(s%source_y))) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, &
                          'pf_set_momentum_source: sources must be (nx+1) x (ny+2) and (nx+2) x (ny+1)')
      return
    end if
    s%source_x = source_x; s%source_y = source_y
    stat = check_sources(s, 'pf_set_momentum_source')
  end function pf_set_momentum_source

  !> Copy the linear momentum-exchange coefficients k >= 0 (N s/m4) on the u-faces (0:nx, 0:ny+1) and
  !> v-faces (0:nx+1, 0:ny); ghost entries are ignored. The force per unit volume on a face becomes
  !> source - k u^(n+1): k dV joins a_P of the face (implicit), the source keeps k times the target
  !> velocity (a linearised particle-fluid drag, docs/flow_library.md). A setting: kept until changed.
  function pf_set_momentum_exchange(s, exchange_x, exchange_y) result(stat)
    type(pf_solver_t), intent(inout) :: s
    real(wp), intent(in) :: exchange_x(:, :), exchange_y(:, :)
    integer(ik) :: stat
    stat = check_valid(s, 'pf_set_momentum_exchange')
    if (stat /= PF_OK) return
    if (any(shape(exchange_x) /= shape(s%exchange_x)) .or. any(shape(exchange_y) /= shape(s%exchange_y))) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, &
                          'pf_set_momentum_exchange: coefficients must be (nx+1) x (ny+2) and (nx+2) x (ny+1)')
      return
    end if
    ! Checked before the copy (false for NaN): a refused set changes nothing.
    if (.not. (all(exchange_x(:, 2:s%g%ny + 1) >= 0 .and. ieee_is_finite(exchange_x(:, 2:s%g%ny + 1))) .and. &
               all(exchange_y(2:s%g%nx + 1, :) >= 0 .and. ieee_is_finite(exchange_y(2:s%g%nx + 1, :))))) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, &
                          'pf_set_momentum_exchange: coefficients must be finite and >= 0 (NaN refused)')
      return
    end if
    s%exchange_x = exchange_x; s%exchange_y = exchange_y
  end function pf_set_momentum_exchange

  !> Gravity vector (m/s2); the body force rho eps g of Eq 2.
  function pf_set_gravity(s, gx_m_per_s2, gy_m_per_s2) result(stat)
    type(pf_solver_t), intent(inout) :: s
    real(wp), intent(in) :: gx_m_per_s2, gy_m_per_s2
    integer(ik) :: stat
    stat = check_valid(s, 'pf_set_gravity')
    if (stat /= PF_OK) return
    if (.not. (ieee_is_finite(gx_m_per_s2) .and. ieee_is_finite(gy_m_per_s2))) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_set_gravity: gravity must be finite'); return
    end if
    s%gravity_m_per_s2 = [gx_m_per_s2, gy_m_per_s2]
  end function pf_set_gravity

  !> Threads (OpenMP) of the momentum assembly, n >= 1; 1 (serial) after creation. The fields do
  !> not depend on it: every face's coefficients are its own, and the only reduction is a maximum.
  !> Without OpenMP in the build the setting is accepted and the assembly stays serial.
  function pf_set_threads(s, n) result(stat)
    type(pf_solver_t), intent(inout) :: s
    integer(ik), intent(in) :: n
    integer(ik) :: stat
    stat = check_valid(s, 'pf_set_threads')
    if (stat /= PF_OK) return
    if (n < 1) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_set_threads: the thread count must be at least 1'); return
    end if
    s%threads = n
  end function pf_set_threads

  !> Hold the superficial bulk velocity (domain mean of eps u along `direction`, 1 = x, 2 = y; m/s)
  !> by adjusting the driving gradient G every outer iteration. The direction must be periodic.
  function pf_set_bulk_velocity(s, bulk_m_per_s, direction) result(stat)
    type(pf_solver_t), intent(inout) :: s
    real(wp), intent(in) :: bulk_m_per_s
    integer(ik), intent(in) :: direction
    integer(ik) :: stat
    integer :: ierr
    stat = check_drive(s, direction, bulk_m_per_s, 'pf_set_bulk_velocity')
    if (stat /= PF_OK) return
    ! The unit-G response field lives on the faces of the drive direction (allocated here, not per step).
    if (allocated(s%resp)) deallocate(s%resp)
    if (allocated(s%resp_src)) deallocate(s%resp_src)
    if (direction == 2) then
      allocate(s%resp(0:s%g%nx+1, 0:s%g%ny), s%resp_src(0:s%g%nx+1, 0:s%g%ny), stat=ierr)
    else
      allocate(s%resp(0:s%g%nx, 0:s%g%ny+1), s%resp_src(0:s%g%nx, 0:s%g%ny+1), stat=ierr)
    end if
    if (ierr /= 0) then
      stat = pf_set_error(s%err, PF_ERR_ALLOC, 'pf_set_bulk_velocity: out of memory'); return
    end if
    s%resp = 0; s%resp_src = 0; s%resp_bulk = 0
    s%drive_mode = PF_DRIVE_BULK; s%drive_direction = direction; s%bulk_target_m_per_s = bulk_m_per_s
  end function pf_set_bulk_velocity

  !> Fixed driving gradient G = -dP/dx of the mean pressure (N/m3, force per unit volume along
  !> `direction`). The direction must be periodic. G = 0 with any direction switches driving off.
  function pf_set_pressure_gradient(s, gradient_N_per_m3, direction) result(stat)
    type(pf_solver_t), intent(inout) :: s
    real(wp), intent(in) :: gradient_N_per_m3
    integer(ik), intent(in) :: direction
    integer(ik) :: stat
    stat = check_drive(s, direction, gradient_N_per_m3, 'pf_set_pressure_gradient')
    if (stat /= PF_OK) return
    s%drive_mode = PF_DRIVE_FIXED; s%drive_direction = direction; s%drive_gradient_N_per_m3 = gradient_N_per_m3
  end function pf_set_pressure_gradient

  function check_drive(s, direction, value, who) result(stat)
    type(pf_solver_t), intent(inout) :: s
    integer(ik), intent(in) :: direction
    real(wp), intent(in) :: value
    character(len=*), intent(in) :: who
    integer(ik) :: stat
    stat = check_valid(s, who)
    if (stat /= PF_OK) return
    if (direction /= 1 .and. direction /= 2) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, who // ': direction must be 1 (x) or 2 (y)'); return
    end if
    if (s%bc(2 * direction - 1) /= PF_BC_PERIODIC) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, who // ': the driving direction must be periodic'); return
    end if
    if (.not. ieee_is_finite(value)) stat = pf_set_error(s%err, PF_ERR_ARGUMENT, who // ': value not finite')
  end function check_drive

  !> Forget the time history: the next step uses implicit Euler with d(eps)/dt = 0 at its start
  !> (call after a restart or after writing u, v or eps out of sequence).
  function pf_reset_history(s) result(stat)
    type(pf_solver_t), intent(inout) :: s
    integer(ik) :: stat
    stat = check_valid(s, 'pf_reset_history')
    if (stat /= PF_OK) return
    s%eps_history_set = .false.; s%have_old2 = .false.; s%rate_uses_left = 0
  end function pf_reset_history

  !> Replace the numerical options of a created solver (checked as by pf_create). The fields and the
  !> time history are kept; a stored outer contraction rate is forgotten (it belongs to the old options).
  function pf_set_options(s, opt) result(stat)
    type(pf_solver_t), intent(inout) :: s
    type(pf_options_t), intent(in) :: opt
    integer(ik) :: stat
    character(len=:), allocatable :: msg
    stat = check_valid(s, 'pf_set_options')
    if (stat /= PF_OK) return
    msg = pf_check_options(opt)
    if (len(msg) > 0) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_set_options: ' // msg); return
    end if
    s%opt = opt
    s%rate_uses_left = 0
  end function pf_set_options

  !> Superficial bulk velocity along the drive direction (m/s): domain mean of eps u (or eps v).
  function pf_bulk_velocity(s) result(ub)
    type(pf_solver_t), intent(in) :: s
    real(wp) :: ub
    integer(ik) :: nx, ny, ilo, ihi, jlo, jhi
    nx = s%g%nx; ny = s%g%ny
    if (s%drive_direction == 2) then
      call pf_v_range(s, jlo, jhi)
      ub = sum(0.5_wp * (s%eps(1:nx, jlo:jhi) + s%eps(1:nx, jlo+1:jhi+1)) * s%v(1:nx, jlo:jhi)) / (nx * ny)
    else
      call pf_u_range(s, ilo, ihi)
      ub = sum(0.5_wp * (s%eps(ilo:ihi, 1:ny) + s%eps(ilo+1:ihi+1, 1:ny)) * s%u(ilo:ihi, 1:ny)) / (nx * ny)
    end if
  end function pf_bulk_velocity

  !> Message of the last non-zero code (empty after success).
  function pf_last_error_message(s) result(msg)
    type(pf_solver_t), intent(in) :: s
    character(len=:), allocatable :: msg
    if (allocated(s%err%message)) then
      msg = s%err%message
    else
      msg = ''
    end if
  end function pf_last_error_message

  function check_porosity(s, who) result(stat)
    type(pf_solver_t), intent(inout) :: s
    character(len=*), intent(in) :: who
    integer(ik) :: stat, loc(2)
    character(len=200) :: buf
    associate (e => s%eps(1:s%g%nx, 1:s%g%ny))
      if (all(e > 0 .and. e <= 1)) then   ! false for NaN
        stat = PF_OK
      else
        loc = minloc(merge(0, 1, e > 0 .and. e <= 1))
        write (buf, '(a, a, i0, a, i0, a, es12.4)') who, ': porosity must be in (0, 1]; cell (', loc(1), ', ', &
          loc(2), ') has ', e(loc(1), loc(2))
        stat = pf_set_error(s%err, PF_ERR_ARGUMENT, trim(buf))
      end if
    end associate
  end function check_porosity

  function check_sources(s, who) result(stat)
    type(pf_solver_t), intent(inout) :: s
    character(len=*), intent(in) :: who
    integer(ik) :: stat
    stat = PF_OK
    if (.not. (all(ieee_is_finite(s%source_x(:, 1:s%g%ny))) .and. all(ieee_is_finite(s%source_y(1:s%g%nx, :))))) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, who // ': momentum source has a non-finite value'); return
    end if
    ! The exchange coefficients may be written in place (PF_FIELD_EXCHANGE_*): checked here too.
    if (.not. (all(s%exchange_x(:, 1:s%g%ny) >= 0 .and. ieee_is_finite(s%exchange_x(:, 1:s%g%ny))) .and. &
               all(s%exchange_y(1:s%g%nx, :) >= 0 .and. ieee_is_finite(s%exchange_y(1:s%g%nx, :))))) &
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, who // ': momentum-exchange coefficient negative or not finite')
  end function check_sources

  !> Advance one transient step of dt_s (s). Returns PF_OK, PF_WARN_NOT_CONVERGED (the step is kept),
  !> PF_WARN_INCOMPATIBLE, or a negative code (the fields are restored to the start of the step).
  function pf_step(s, dt_s) result(stat)
    type(pf_solver_t), intent(inout) :: s
    real(wp), intent(in) :: dt_s
    integer(ik) :: stat
    type(pf_time_weights_t) :: tw
    logical :: same_dt
    real(wp) :: dominance
    stat = check_valid(s, 'pf_step')
    if (stat /= PF_OK) return
    if (.not. (dt_s > 0 .and. ieee_is_finite(dt_s))) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_step: dt must be finite and > 0'); return
    end if
    stat = check_porosity(s, 'pf_step'); if (stat /= PF_OK) return
    stat = check_sources(s, 'pf_step'); if (stat /= PF_OK) return
    call pf_fill_eps_ghosts(s, s%eps)
    if (.not. s%eps_history_set) then
      s%eps_old = s%eps; s%eps_old2 = s%eps; s%eps_history_set = .true.; s%have_old2 = .false.
    end if
    s%u_old2 = s%u_old; s%v_old2 = s%v_old; s%p_old2 = s%p_old
    s%u_old = s%u; s%v_old = s%v; s%p_old = s%p
    same_dt = s%have_old2 .and. abs(dt_s - s%dt_old_s) <= 1.0e-12_wp * dt_s
    tw%inv_dt = 1 / dt_s
    ! BDF2 needs two levels of the same spacing; otherwise this step is implicit Euler.
    if (s%opt%time_scheme == PF_TIME_BDF2 .and. same_dt) then
      tw%c0 = 1.5_wp; tw%c1 = 2.0_wp; tw%c2 = 0.5_wp
    else
      tw%c0 = 1; tw%c1 = 1; tw%c2 = 0
    end if
    tw%relax_u = s%opt%relax_u
    tw%sweeps = s%opt%momentum_sweeps
    dominance = time_dominance(s, tw)
    tw%time_dominated = s%opt%algorithm == PF_SIMPLEC .and. dominance >= s%opt%time_dominance
    if (tw%time_dominated) then
      if (s%opt%relax_u_step > 0) tw%relax_u = s%opt%relax_u_step
      ! Lines along y only where the coupling along x is small against a_P (dominance >= 1); between
      ! time_dominance and 1 (e.g. dt = 1e-6 s in the paper's scene, CFL 0.2) the full alternating sweeps
      ! converge in fewer outer iterations (3.6 against 5.8 a step, measured).
      if (s%opt%momentum_sweeps_step > 0 .and. dominance >= 1) then
        tw%sweeps = s%opt%momentum_sweeps_step; tw%y_lines_only = .true.
      end if
    end if
    ! Predictor: the first outer iterate is the linear extrapolation 2 phi^n - phi^(n-1) of u, v and p
    ! (second order in dt), so that the iteration starts at O(dt^2) from level n+1 instead of O(dt).
    ! Only the start of the iteration changes, not the discrete equations it converges to. Used in
    ! time-dominated SIMPLEC steps only, where the outer iteration contracts fast and uniformly, so that
    ! the step-relative stop (step_tolerance) estimates the remaining error well from any start; with
    ! long steps a start close to the answer can make the first contraction ratios unrepresentative.
    if (s%opt%predictor == 1 .and. same_dt .and. tw%time_dominated) then
      s%u = 2 * s%u_old - s%u_old2; s%v = 2 * s%v_old - s%v_old2; s%p = 2 * s%p_old - s%p_old2
    end if
    ! The stored contraction rate belongs to one operator time scale dt / c0.
    if (abs(s%rate_dt_s - dt_s / tw%c0) > 1.0e-12_wp * dt_s) s%rate_uses_left = 0
    stat = outer_loop(s, tw, s%opt%max_outer)
    if (stat < 0) then
      s%u = s%u_old; s%v = s%v_old; s%p = s%p_old; s%u_old = s%u_old2; s%v_old = s%v_old2
      s%have_old2 = .false.
      return
    end if
    s%time_s = s%time_s + dt_s
    s%steps_taken = s%steps_taken + 1
    s%dt_old_s = dt_s
    s%have_old2 = .true.
    s%eps_old2 = s%eps_old; s%eps_old = s%eps
  end function pf_step

  !> Solve the steady equations (no time derivative; d(eps)/dt = 0) from the current fields.
  !> Afterwards the history is reset: the next transient step starts from this state with Euler.
  function pf_solve_steady(s) result(stat)
    type(pf_solver_t), intent(inout) :: s
    integer(ik) :: stat
    type(pf_time_weights_t) :: tw
    stat = check_valid(s, 'pf_solve_steady')
    if (stat /= PF_OK) return
    if (s%opt%algorithm == PF_SIMPLEC .and. s%opt%relax_u >= 1) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, &
                          'pf_solve_steady: SIMPLEC without a time term needs relax_u < 1 (a_P - sum a_nb > 0)')
      return
    end if
    stat = check_porosity(s, 'pf_solve_steady'); if (stat /= PF_OK) return
    stat = check_sources(s, 'pf_solve_steady'); if (stat /= PF_OK) return
    call pf_fill_eps_ghosts(s, s%eps)
    s%eps_old = s%eps; s%eps_old2 = s%eps
    s%u_old = s%u; s%v_old = s%v; s%p_old = s%p
    tw%inv_dt = 0; tw%c0 = 0; tw%c1 = 0; tw%c2 = 0; tw%relax_u = s%opt%relax_u
    tw%sweeps = s%opt%momentum_sweeps
    s%rate_uses_left = 0
    stat = outer_loop(s, tw, s%opt%max_outer_steady)
    if (stat < 0) then
      s%u = s%u_old; s%v = s%v_old; s%p = s%p_old
      return
    end if
    s%eps_history_set = .true.; s%have_old2 = .false.
  end function pf_solve_steady

  !> SIMPLE / SIMPLEC outer iterations at one time level (tw%inv_dt = 0: steady).
  !> Converged (from the second iteration on) when the mass residual is below tolerance and either
  !> (a) the momentum residuals are below tolerance (absolute, in units of the reference speed), or
  !> (b) transient steps only, step_tolerance > 0: the estimated remaining iteration error of the
  !>     velocity, c_k rho / (1 - rho) with c_k = max|u^k - u^(k-1)| the last outer correction and
  !>     rho = c_k / c_(k-1) the observed contraction, is below step_tolerance x max|u^k - u^n|,
  !>     the change of the velocity over the step (docs/flow_library.md, "Outer convergence").
  function outer_loop(s, tw, max_outer) result(stat)
    type(pf_solver_t), intent(inout) :: s
    type(pf_time_weights_t), intent(in) :: tw
    integer(ik), intent(in) :: max_outer
    integer(ik) :: stat, k, nx, ny, lin_it, lin_stat
    real(wp) :: ru, rv, uref, h, lin_res, mean_imb, mass_scale, corr, corr_prev, change, rate, err_est
    logical :: singular, transient, fluxes_current, converged, measured, mass_ok
    character(len=200) :: buf
    nx = s%g%nx; ny = s%g%ny
    h = min(s%g%dx_m, s%g%dy_m)
    singular = pf_is_singular(s)
    transient = tw%inv_dt > 0
    ! Outlet faces are re-extrapolated before each momentum solve, so the fluxes of the last residual
    ! evaluation are reusable at the next iteration only without an outlet.
    fluxes_current = .false.
    s%linear_iterations = 0
    s%removed_mean_source = 0
    s%resp_bulk = 0            ! the unit-G response is made afresh for this step (or every steady iteration)
    corr_prev = huge(1.0_wp); err_est = huge(1.0_wp); measured = .false.; change = 0; mass_ok = .false.
    stat = PF_OK
    do k = 1, max_outer
      s%outer_iterations = k
      uref = reference_speed(s)
      mass_scale = s%rho_kg_per_m3 * uref * h
      s%u_iter = s%u; s%v_iter = s%v
      call pf_fill_pressure_ghosts(s, s%p)
      call pf_fill_velocity_ghosts(s, s%u, s%v, .true.)
      if (.not. fluxes_current) call pf_mass_fluxes(s, s%fu, s%fv)
      call pf_cell_divergence(s)
      call pf_assemble_momentum(s, PF_COMPONENT_U, s%fu, s%fv, tw, ru)
      call pf_assemble_momentum(s, PF_COMPONENT_V, s%fu, s%fv, tw, rv)
      call pf_factor_momentum(s, PF_COMPONENT_U, tw%y_lines_only)
      call pf_factor_momentum(s, PF_COMPONENT_V, tw%y_lines_only)
      call pf_solve_momentum(s, PF_COMPONENT_U, tw%sweeps, tw%y_lines_only, s%mu_sys%b, s%u)
      call pf_solve_momentum(s, PF_COMPONENT_V, tw%sweeps, tw%y_lines_only, s%mv_sys%b, s%v)
      if (s%drive_mode == PF_DRIVE_BULK) then
        if (.not. transient) s%resp_bulk = 0   ! steady: the matrix changes much between iterations
        call adjust_drive(s, tw%sweeps, tw%y_lines_only)
      end if
      call pf_fill_velocity_ghosts(s, s%u, s%v, .false.)
      ! Pressure correction (Eq 1).
      call pf_mass_fluxes(s, s%fu, s%fv)
      call pf_mass_imbalance(s, s%fu, s%fv, tw, s%mass_imbalance)
      mean_imb = 0
      if (singular) mean_imb = sum(s%mass_imbalance) / (nx * ny)
      call pf_correction_coefficients(s, s%cx, s%cy)
      call pf_mg_set_coefficients(s%mg, s%cx, s%cy, singular)
      s%rhs = -s%mass_imbalance
      ! Absolute stop 0.1 tol x mass scale: the 2-norm bounds the max, so the mass residual meets tol.
      call pf_mg_solve(s%mg, s%rhs, s%pc(1:nx, 1:ny), s%opt%linear_tolerance, &
                       0.1_wp * s%opt%tolerance * mass_scale, s%opt%max_linear, lin_it, lin_res, lin_stat)
      s%linear_iterations = s%linear_iterations + lin_it
      if (lin_stat == PF_ERR_SINGULAR) then
        stat = pf_set_error(s%err, PF_ERR_SINGULAR, 'pressure correction: the system is singular or indefinite ' // &
                            '(PCG breakdown); check porosity and boundary types')
        return
      end if
      if (lin_stat == PF_ERR_LINEAR) then
        write (buf, '(a, i0, a, i0, a, es10.3, a)') 'pressure correction: PCG not converged in max_linear = ', &
          s%opt%max_linear, ' iterations at outer iteration ', k, ' (residual ', lin_res, &
          '); fields restored; raise max_linear or linear_tolerance'
        stat = pf_set_error(s%err, PF_ERR_LINEAR, trim(buf))
        return
      end if
      call pf_apply_correction(s, s%pc)
      call pf_fill_velocity_ghosts(s, s%u, s%v, .false.)
      call pf_fill_pressure_ghosts(s, s%p)
      if (singular) s%p(1:nx, 1:ny) = s%p(1:nx, 1:ny) - sum(s%p(1:nx, 1:ny)) / (nx * ny)
      ! Residuals of this iterate (recomputed from the corrected fields, not taken from the PCG).
      call pf_mass_fluxes(s, s%fu, s%fv)
      fluxes_current = .not. any(s%bc == PF_BC_OUTLET)
      call pf_mass_imbalance(s, s%fu, s%fv, tw, s%mass_imbalance)
      s%removed_mean_source = mean_imb
      s%residual_mass = maxval(abs(s%mass_imbalance - mean_imb)) / mass_scale
      s%residual_u = ru / uref; s%residual_v = rv / uref
      if (.not. fields_finite(s)) then
        write (buf, '(a, i0, a)') 'SIMPLE diverged at outer iteration ', k, &
          ': non-finite or runaway (> 1e8 m/s) velocity; fields restored; reduce dt or the relaxation factors'
        stat = pf_set_error(s%err, PF_ERR_DIVERGED, trim(buf))
        return
      end if
      ! The momentum residuals are those of the iterate entering this iteration (before G moved):
      ! iteration 1 cannot prove convergence.
      converged = k > 1 .and. s%residual_u <= s%opt%tolerance .and. s%residual_v <= s%opt%tolerance
      if (transient .and. s%opt%step_tolerance > 0) then
        corr = max(maxval(abs(s%u - s%u_iter)), maxval(abs(s%v - s%v_iter)))
        change = max(maxval(abs(s%u - s%u_old)), maxval(abs(s%v - s%v_old)))
        if (k > 1) then
          rate = corr / corr_prev
          err_est = huge(1.0_wp)
          if (rate < 1) err_est = corr * rate / (1 - rate)
          converged = converged .or. err_est <= s%opt%step_tolerance * change
          ! Kept for later steps only when the previous correction stood above round-off (1e-10 U):
          ! a ratio of round-off noise (a steady flow) says nothing about the operator's contraction.
          if (corr_prev >= 1.0e-10_wp * uref) then
            s%rate_step = rate; s%rate_dt_s = 1 / (tw%inv_dt * tw%c0); measured = .true.
          end if
        else if (tw%time_dominated .and. s%rate_uses_left > 0 .and. s%rate_step < 0.5_wp) then
          ! One iteration (time-dominated SIMPLEC steps only: there the contraction is small, ~sum a_nb /
          ! a_P, and the step's change is a small part of the field): the same contraction estimate with
          ! the rate measured on a recent step at this dt (a property of the linearised operator, which
          ! changes little per step).
          err_est = corr * s%rate_step / (1 - s%rate_step)
          converged = err_est <= s%opt%step_tolerance * change
        end if
        corr_prev = max(corr, tiny(1.0_wp))
      end if
      ! Mass: the absolute tolerance, or (transient steps) the continuity error as a face velocity,
      ! max|imbalance| / (rho h) = residual_mass x uref, within mass_tolerance_step of the step's change.
      mass_ok = s%residual_mass <= s%opt%tolerance .or. (transient .and. s%opt%step_tolerance > 0 .and. &
                s%residual_mass * uref <= s%opt%mass_tolerance_step * change)
      if (converged .and. mass_ok) exit
    end do
    s%iteration_error = merge(err_est / uref, -1.0_wp, transient .and. s%opt%step_tolerance > 0)
    if (measured) then
      s%rate_uses_left = s%opt%rate_reuse_steps
    else if (s%rate_uses_left > 0) then
      s%rate_uses_left = s%rate_uses_left - 1   ! a rate serves the rate_reuse_steps steps after it, at most
    end if
    converged = converged .or. (s%residual_u <= s%opt%tolerance .and. s%residual_v <= s%opt%tolerance)
    if (.not. converged .or. .not. mass_ok) then
      write (buf, '(a, i0, a, 3es10.2, a, es9.2)') 'SIMPLE not converged in ', max_outer, &
        ' outer iterations: residuals (mass, u, v) =', s%residual_mass, s%residual_u, s%residual_v, &
        ' > tolerance', s%opt%tolerance
      stat = pf_set_error(s%err, PF_WARN_NOT_CONVERGED, trim(buf))
    else if (singular .and. abs(mean_imb) > s%opt%tolerance * mass_scale) then
      write (buf, '(a, es10.3, a)') 'closed domain: the porosity change has a net mean (', mean_imb, &
        ' kg/(m s) per cell) that no velocity can balance; it was removed from the pressure correction'
      stat = pf_set_error(s%err, PF_WARN_INCOMPATIBLE, trim(buf))
    end if
  end function outer_loop

  !> Correct the driving gradient G so that the bulk velocity meets its target exactly.
  !> The momentum solve is linear in its source, so its response to a uniform change dG is dG w, with
  !> w the same line Gauss-Seidel (same factors) applied to the unit source from zero. w is made once
  !> per transient step, at the first outer iteration, and reused: within a step at CFL ~0.02 the
  !> matrix is dominated by the time term and hardly changes, and a slightly stale w changes only how
  !> fast G converges, never the converged state (u* + w dG has the target bulk by construction, and
  !> the next momentum solve removes the mismatch). A steady solve makes w afresh every iteration.
  !> (The local response dV/a_P alone underestimates w across a channel and makes G oscillate.)
  subroutine adjust_drive(s, sweeps, y_lines_only)
    type(pf_solver_t), intent(inout) :: s
    integer(ik), intent(in) :: sweeps   !< momentum sweeps of this solve (the response uses the same map)
    logical, intent(in) :: y_lines_only  !< lines along y only (as the momentum solve)
    integer(ik) :: nx, ny, ilo, ihi, jlo, jhi
    real(wp) :: ub, dg
    nx = s%g%nx; ny = s%g%ny
    ub = pf_bulk_velocity(s)
    if (s%drive_direction == 2) then
      call pf_v_range(s, jlo, jhi)
      if (s%resp_bulk == 0) then
        s%resp = 0; s%resp_src = 0
        s%resp_src(1:nx, jlo:jhi) = s%mv_sys%dvol(1:nx, jlo:jhi) * s%mv_sys%ap(1:nx, jlo:jhi)
        call pf_solve_momentum(s, PF_COMPONENT_V, sweeps, y_lines_only, s%resp_src, s%resp)
        s%resp_bulk = sum(0.5_wp * (s%eps(1:nx, jlo:jhi) + s%eps(1:nx, jlo+1:jhi+1)) * s%resp(1:nx, jlo:jhi)) &
                      / (nx * ny)
      end if
      dg = (s%bulk_target_m_per_s - ub) / s%resp_bulk
      s%v = s%v + s%resp * dg
    else
      call pf_u_range(s, ilo, ihi)
      if (s%resp_bulk == 0) then
        s%resp = 0; s%resp_src = 0
        s%resp_src(ilo:ihi, 1:ny) = s%mu_sys%dvol(ilo:ihi, 1:ny) * s%mu_sys%ap(ilo:ihi, 1:ny)
        call pf_solve_momentum(s, PF_COMPONENT_U, sweeps, y_lines_only, s%resp_src, s%resp)
        s%resp_bulk = sum(0.5_wp * (s%eps(ilo:ihi, 1:ny) + s%eps(ilo+1:ihi+1, 1:ny)) * s%resp(ilo:ihi, 1:ny)) &
                      / (nx * ny)
      end if
      dg = (s%bulk_target_m_per_s - ub) / s%resp_bulk
      s%u = s%u + s%resp * dg
    end if
    s%drive_gradient_N_per_m3 = s%drive_gradient_N_per_m3 + dg
  end subroutine adjust_drive

  !> Ratio of the time term of the momentum faces to the bound of their neighbour coefficients,
  !> c0 rho eps_min dV / dt / (2 mu (dy/dx + dx/dy) + 2 rho U_ref (dx + dy)). At 1 or more the step is
  !> short against a cell's viscous and convective times (diffusion number + CFL below about 1/2):
  !> a_P - sum a_nb >= a_P / 2 and SIMPLEC's d stays within twice SIMPLE's. The step counts as
  !> time-dominated (no velocity relaxation: relax_u_step) when the ratio is at least opt%time_dominance
  !> (default 1; 0.25: a_P - sum a_nb >= a_P / 5); longer steps keep relax_u.
  real(wp) function time_dominance(s, tw)
    type(pf_solver_t), intent(in) :: s
    type(pf_time_weights_t), intent(in) :: tw
    real(wp) :: dx, dy, eps_min
    dx = s%g%dx_m; dy = s%g%dy_m
    eps_min = minval(s%eps(1:s%g%nx, 1:s%g%ny))
    time_dominance = tw%c0 * s%rho_kg_per_m3 * eps_min * dx * dy * tw%inv_dt / &
                     (2 * s%mu_Pa_s * (dy / dx + dx / dy) + 2 * s%rho_kg_per_m3 * reference_speed(s) * (dx + dy))
  end function time_dominance

  !> Velocity scale of the residual norms (m/s): the largest speed in the field or the boundary data.
  pure function reference_speed(s) result(uref)
    type(pf_solver_t), intent(in) :: s
    real(wp) :: uref
    uref = max(maxval(abs(s%u)), maxval(abs(s%v)), abs(s%bulk_target_m_per_s), &
               maxval(abs(s%wall_speed_m_per_s)), maxval(abs(s%inlet_normal_m_per_s)), &
               maxval(abs(s%inlet_tangential_m_per_s)), tiny(1.0_wp))
  end function reference_speed

  logical function fields_finite(s)
    type(pf_solver_t), intent(in) :: s
    fields_finite = all(abs(s%u) < diverged_speed_m_per_s) .and. all(abs(s%v) < diverged_speed_m_per_s) &
                    .and. all(ieee_is_finite(s%p)) .and. ieee_is_finite(s%drive_gradient_N_per_m3)
  end function fields_finite
end module pf_solver
