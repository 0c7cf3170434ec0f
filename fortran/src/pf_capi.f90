!> The C API (include/porous_flow.h): thin bind(c) wrappers, no physics (style habit 5).
!> A handle is c_loc of a Fortran-allocated pf_solver_t; pf_destroy frees it and nulls the handle.
!> All arrays are Fortran column-major, index base as in pf_state (lower bound 0 with the ghosts).
module pf_capi
  use, intrinsic :: iso_c_binding
  use pf_kinds, only: wp, ik
  use pf_errors
  use pf_options
  use pf_solver
  use pf_checkpoint, only: pf_state_size, pf_save_state, pf_load_state
  implicit none
  private

contains

  !> Resolve a handle; null handles give PF_ERR_STATE.
  function get(handle, s) result(stat)
    type(c_ptr), intent(in) :: handle
    type(pf_solver_t), pointer, intent(out) :: s
    integer(c_int) :: stat
    s => null()
    if (.not. c_associated(handle)) then
      stat = PF_ERR_STATE
    else
      call c_f_pointer(handle, s)
      stat = PF_OK
    end if
  end function get

  function c_default_options(opt) result(stat) bind(c, name='pf_default_options')
    type(pf_options_t), intent(out) :: opt
    integer(c_int) :: stat
    opt = pf_default_options()
    stat = PF_OK
  end function c_default_options

  function c_create(handle, nx, ny, lx_m, ly_m, density, viscosity, bc, opt) result(stat) &
      bind(c, name='pf_create')
    type(c_ptr), intent(out) :: handle
    integer(c_int), value :: nx, ny
    real(c_double), value :: lx_m, ly_m, density, viscosity
    integer(c_int), intent(in) :: bc(4)
    type(pf_options_t), intent(in) :: opt
    integer(c_int) :: stat, ierr
    type(pf_solver_t), pointer :: s
    handle = c_null_ptr
    allocate(s, stat=ierr)
    if (ierr /= 0) then
      stat = PF_ERR_ALLOC; return
    end if
    stat = pf_create(s, nx, ny, lx_m, ly_m, density, viscosity, bc, opt)
    handle = c_loc(s)   ! also on failure: the message stays readable until pf_destroy
  end function c_create

  function c_destroy(handle) result(stat) bind(c, name='pf_destroy')
    type(c_ptr), intent(inout) :: handle
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s)
    if (stat /= PF_OK) then
      stat = PF_OK; return   ! destroying a null handle is a no-op
    end if
    deallocate(s)
    handle = c_null_ptr
  end function c_destroy

  function c_get_last_error(handle, buffer, buffer_len) result(n) bind(c, name='pf_get_last_error')
    type(c_ptr), value :: handle
    character(kind=c_char), intent(out) :: buffer(*)
    integer(c_int), value :: buffer_len
    integer(c_int) :: n, k, m
    type(pf_solver_t), pointer :: s
    character(len=:), allocatable :: msg
    if (get(handle, s) /= PF_OK) then
      msg = 'null solver handle'
    else
      msg = pf_last_error_message(s)
    end if
    n = len(msg)
    if (buffer_len <= 0) return
    m = min(n, buffer_len - 1)
    do k = 1, m
      buffer(k) = msg(k:k)
    end do
    buffer(m + 1) = c_null_char
  end function c_get_last_error

  function c_get_last_code(handle) result(stat) bind(c, name='pf_get_last_code')
    type(c_ptr), value :: handle
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    stat = s%err%code
  end function c_get_last_code

  function c_set_wall_speed(handle, side, speed) result(stat) bind(c, name='pf_set_wall_speed')
    type(c_ptr), value :: handle
    integer(c_int), value :: side
    real(c_double), value :: speed
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    stat = pf_set_wall_speed(s, side, speed)
  end function c_set_wall_speed

  function c_set_inlet(handle, side, un, ut) result(stat) bind(c, name='pf_set_inlet')
    type(c_ptr), value :: handle
    integer(c_int), value :: side
    real(c_double), value :: un, ut
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    stat = pf_set_inlet(s, side, un, ut)
  end function c_set_inlet

  function c_set_outlet_pressure(handle, side, p) result(stat) bind(c, name='pf_set_outlet_pressure')
    type(c_ptr), value :: handle
    integer(c_int), value :: side
    real(c_double), value :: p
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    stat = pf_set_outlet_pressure(s, side, p)
  end function c_set_outlet_pressure

  function c_set_porosity(handle, eps, n) result(stat) bind(c, name='pf_set_porosity')
    type(c_ptr), value :: handle
    real(c_double), intent(in) :: eps(*)
    integer(c_int), value :: n
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    if (n /= s%g%nx * s%g%ny) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_set_porosity: n must be nx*ny'); return
    end if
    stat = pf_set_porosity(s, reshape(eps(1:n), [s%g%nx, s%g%ny]))
  end function c_set_porosity

  function c_set_momentum_source(handle, fx, nfx, fy, nfy) result(stat) bind(c, name='pf_set_momentum_source')
    type(c_ptr), value :: handle
    real(c_double), intent(in) :: fx(*), fy(*)
    integer(c_int), value :: nfx, nfy
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    if (nfx /= size(s%source_x) .or. nfy /= size(s%source_y)) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, &
                          'pf_set_momentum_source: sizes must be (nx+1)*(ny+2) and (nx+2)*(ny+1)')
      return
    end if
    stat = pf_set_momentum_source(s, reshape(fx(1:nfx), shape(s%source_x)), reshape(fy(1:nfy), shape(s%source_y)))
  end function c_set_momentum_source

  function c_set_momentum_exchange(handle, kx, nkx, ky, nky) result(stat) bind(c, name='pf_set_momentum_exchange')
    type(c_ptr), value :: handle
    real(c_double), intent(in) :: kx(*), ky(*)
    integer(c_int), value :: nkx, nky
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    if (nkx /= size(s%exchange_x) .or. nky /= size(s%exchange_y)) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, &
                          'pf_set_momentum_exchange: sizes must be (nx+1)*(ny+2) and (nx+2)*(ny+1)')
      return
    end if
    stat = pf_set_momentum_exchange(s, reshape(kx(1:nkx), shape(s%exchange_x)), &
                                    reshape(ky(1:nky), shape(s%exchange_y)))
  end function c_set_momentum_exchange

  function c_set_threads(handle, n) result(stat) bind(c, name='pf_set_threads')
    type(c_ptr), value :: handle
    integer(c_int), value :: n
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    stat = pf_set_threads(s, int(n, ik))
  end function c_set_threads

  function c_set_gravity(handle, gx, gy) result(stat) bind(c, name='pf_set_gravity')
    type(c_ptr), value :: handle
    real(c_double), value :: gx, gy
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    stat = pf_set_gravity(s, gx, gy)
  end function c_set_gravity

  function c_set_bulk_velocity(handle, ub, direction) result(stat) bind(c, name='pf_set_bulk_velocity')
    type(c_ptr), value :: handle
    real(c_double), value :: ub
    integer(c_int), value :: direction
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    stat = pf_set_bulk_velocity(s, ub, direction)
  end function c_set_bulk_velocity

  function c_set_pressure_gradient(handle, g, direction) result(stat) bind(c, name='pf_set_pressure_gradient')
    type(c_ptr), value :: handle
    real(c_double), value :: g
    integer(c_int), value :: direction
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    stat = pf_set_pressure_gradient(s, g, direction)
  end function c_set_pressure_gradient

  function c_reset_history(handle) result(stat) bind(c, name='pf_reset_history')
    type(c_ptr), value :: handle
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    stat = pf_reset_history(s)
  end function c_reset_history

  function c_set_options(handle, opt) result(stat) bind(c, name='pf_set_options')
    type(c_ptr), value :: handle
    type(pf_options_t), intent(in) :: opt
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    stat = pf_set_options(s, opt)
  end function c_set_options

  function c_step(handle, dt) result(stat) bind(c, name='pf_step')
    type(c_ptr), value :: handle
    real(c_double), value :: dt
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    stat = pf_step(s, dt)
  end function c_step

  function c_solve_steady(handle) result(stat) bind(c, name='pf_solve_steady')
    type(c_ptr), value :: handle
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    stat = pf_solve_steady(s)
  end function c_solve_steady

  function c_get_sizes(handle, nx, ny) result(stat) bind(c, name='pf_get_sizes')
    type(c_ptr), value :: handle
    integer(c_int), intent(out) :: nx, ny
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    nx = 0; ny = 0
    stat = get(handle, s); if (stat /= PF_OK) return
    nx = s%g%nx; ny = s%g%ny
  end function c_get_sizes

  !> Writable view of a field (pf_get_field); pf_get_field_view gives the same pointer for reading.
  function c_get_field(handle, field, data, n1, n2) result(stat) bind(c, name='pf_get_field')
    type(c_ptr), value :: handle
    integer(c_int), value :: field
    type(c_ptr), intent(out) :: data
    integer(c_int), intent(out) :: n1, n2
    integer(c_int) :: stat
    stat = field_pointer(handle, field, 'pf_get_field', data, n1, n2)
  end function c_get_field

  !> Read-only view of a field (const in the C header): the same pointer as pf_get_field.
  function c_get_field_view(handle, field, data, n1, n2) result(stat) bind(c, name='pf_get_field_view')
    type(c_ptr), value :: handle
    integer(c_int), value :: field
    type(c_ptr), intent(out) :: data
    integer(c_int), intent(out) :: n1, n2
    integer(c_int) :: stat
    stat = field_pointer(handle, field, 'pf_get_field_view', data, n1, n2)
  end function c_get_field_view

  !> Address and extents of one field of the solver behind handle (who: the C name, for the message).
  function field_pointer(handle, field, who, data, n1, n2) result(stat)
    type(c_ptr), value :: handle
    integer(c_int), value :: field
    character(len=*), intent(in) :: who
    type(c_ptr), intent(out) :: data
    integer(c_int), intent(out) :: n1, n2
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    data = c_null_ptr; n1 = 0; n2 = 0
    stat = get(handle, s); if (stat /= PF_OK) return
    if (.not. s%valid) then
      stat = PF_ERR_STATE; return
    end if
    select case (field)
    case (PF_FIELD_U); data = c_loc(s%u); n1 = size(s%u, 1); n2 = size(s%u, 2)
    case (PF_FIELD_V); data = c_loc(s%v); n1 = size(s%v, 1); n2 = size(s%v, 2)
    case (PF_FIELD_P); data = c_loc(s%p); n1 = size(s%p, 1); n2 = size(s%p, 2)
    case (PF_FIELD_EPS); data = c_loc(s%eps); n1 = size(s%eps, 1); n2 = size(s%eps, 2)
    case (PF_FIELD_SOURCE_X); data = c_loc(s%source_x); n1 = size(s%source_x, 1); n2 = size(s%source_x, 2)
    case (PF_FIELD_SOURCE_Y); data = c_loc(s%source_y); n1 = size(s%source_y, 1); n2 = size(s%source_y, 2)
    case (PF_FIELD_EXCHANGE_X); data = c_loc(s%exchange_x); n1 = size(s%exchange_x, 1); n2 = size(s%exchange_x, 2)
    case (PF_FIELD_EXCHANGE_Y); data = c_loc(s%exchange_y); n1 = size(s%exchange_y, 1); n2 = size(s%exchange_y, 2)
    case default
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, who // ': unknown field id')
    end select
  end function field_pointer

  function c_get_coordinates(handle, field, x, nxc, y, nyc) result(stat) bind(c, name='pf_get_coordinates')
    type(c_ptr), value :: handle
    integer(c_int), value :: field
    type(c_ptr), intent(out) :: x, y
    integer(c_int), intent(out) :: nxc, nyc
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    x = c_null_ptr; y = c_null_ptr; nxc = 0; nyc = 0
    stat = get(handle, s); if (stat /= PF_OK) return
    if (.not. s%valid) then
      stat = PF_ERR_STATE; return
    end if
    select case (field)
    case (PF_FIELD_U, PF_FIELD_SOURCE_X, PF_FIELD_EXCHANGE_X)
      x = c_loc(s%g%xf_m); nxc = size(s%g%xf_m); y = c_loc(s%g%yc_m); nyc = size(s%g%yc_m)
    case (PF_FIELD_V, PF_FIELD_SOURCE_Y, PF_FIELD_EXCHANGE_Y)
      x = c_loc(s%g%xc_m); nxc = size(s%g%xc_m); y = c_loc(s%g%yf_m); nyc = size(s%g%yf_m)
    case (PF_FIELD_P, PF_FIELD_EPS)
      x = c_loc(s%g%xc_m); nxc = size(s%g%xc_m); y = c_loc(s%g%yc_m); nyc = size(s%g%yc_m)
    case default
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_get_coordinates: unknown field id')
    end select
  end function c_get_coordinates

  function c_get_iterations(handle, outer, linear) result(stat) bind(c, name='pf_get_iterations')
    type(c_ptr), value :: handle
    integer(c_int), intent(out) :: outer, linear
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    outer = 0; linear = 0
    stat = get(handle, s); if (stat /= PF_OK) return
    outer = s%outer_iterations; linear = s%linear_iterations
  end function c_get_iterations

  function c_get_residuals(handle, mass, mom_u, mom_v) result(stat) bind(c, name='pf_get_residuals')
    type(c_ptr), value :: handle
    real(c_double), intent(out) :: mass, mom_u, mom_v
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    mass = 0; mom_u = 0; mom_v = 0
    stat = get(handle, s); if (stat /= PF_OK) return
    mass = s%residual_mass; mom_u = s%residual_u; mom_v = s%residual_v
  end function c_get_residuals

  function c_get_pressure_gradient(handle, g) result(stat) bind(c, name='pf_get_pressure_gradient')
    type(c_ptr), value :: handle
    real(c_double), intent(out) :: g
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    g = 0
    stat = get(handle, s); if (stat /= PF_OK) return
    g = s%drive_gradient_N_per_m3
  end function c_get_pressure_gradient

  function c_get_bulk_velocity(handle, ub) result(stat) bind(c, name='pf_get_bulk_velocity')
    type(c_ptr), value :: handle
    real(c_double), intent(out) :: ub
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    ub = 0
    stat = get(handle, s); if (stat /= PF_OK) return
    if (.not. s%valid) then
      stat = PF_ERR_STATE; return
    end if
    ub = pf_bulk_velocity(s)
  end function c_get_bulk_velocity

  function c_get_time(handle, t) result(stat) bind(c, name='pf_get_time')
    type(c_ptr), value :: handle
    real(c_double), intent(out) :: t
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    t = 0
    stat = get(handle, s); if (stat /= PF_OK) return
    t = s%time_s
  end function c_get_time
  function c_get_state_size(handle, n) result(stat) bind(c, name='pf_get_state_size')
    type(c_ptr), value :: handle
    integer(c_int), intent(out) :: n
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    n = 0
    stat = get(handle, s); if (stat /= PF_OK) return
    if (.not. s%valid) then
      stat = PF_ERR_STATE; return
    end if
    n = int(pf_state_size(s), c_int)
  end function c_get_state_size

  function c_save_state(handle, buf, n) result(stat) bind(c, name='pf_save_state')
    type(c_ptr), value :: handle
    integer(c_int), value :: n
    real(c_double), intent(out) :: buf(n)
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    if (.not. s%valid) then
      stat = PF_ERR_STATE; return
    end if
    if (n /= pf_state_size(s)) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_save_state: buffer size differs from pf_get_state_size')
      return
    end if
    call pf_save_state(s, buf)
    stat = PF_OK
  end function c_save_state

  function c_load_state(handle, buf, n) result(stat) bind(c, name='pf_load_state')
    type(c_ptr), value :: handle
    integer(c_int), value :: n
    real(c_double), intent(in) :: buf(n)
    integer(c_int) :: stat
    type(pf_solver_t), pointer :: s
    stat = get(handle, s); if (stat /= PF_OK) return
    if (.not. s%valid) then
      stat = PF_ERR_STATE; return
    end if
    if (n /= pf_state_size(s)) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, &
                          'pf_load_state: state size differs from this solver''s (another grid?)')
      return
    end if
    if (.not. all(ieee_finite(buf))) then
      stat = pf_set_error(s%err, PF_ERR_ARGUMENT, 'pf_load_state: the state holds non-finite values')
      return
    end if
    call pf_load_state(s, buf)
    stat = PF_OK
  end function c_load_state

  elemental logical function ieee_finite(x)
    real(c_double), intent(in) :: x
    ieee_finite = x == x .and. abs(x) <= huge(x)
  end function ieee_finite

end module pf_capi
