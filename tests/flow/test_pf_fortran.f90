!> Fortran-side unit tests of the porous-flow library: the module API used as a Fortran code would.
!> Exit code 1 on any failure (ctest: flow.fortran_unit).
program test_pf_fortran
  use pf_api
  use pf_tridiagonal, only: pf_thomas_cyclic
  use pf_multigrid, only: pf_mg_t, pf_mg_init, pf_mg_set_coefficients, pf_mg_solve
  implicit none
  integer :: failures = 0
  call test_cyclic_thomas()
  call test_mg_grid_independent()
  call test_bad_arguments()
  call test_wall_wall_gradient()
  if (failures > 0) then
    print '(i0, a)', failures, ' check(s) failed'
    error stop 1
  end if
  print '(a)', 'all Fortran checks passed'

contains

  subroutine check(ok, what)
    logical, intent(in) :: ok
    character(len=*), intent(in) :: what
    if (.not. ok) then
      failures = failures + 1
      print '(2a)', 'FAILED: ', what
    else
      print '(2a)', 'ok: ', what
    end if
  end subroutine check

  !> Periodic tridiagonal solve: the residual of the cyclic system is at round-off (50 eps x |rhs|).
  subroutine test_cyclic_thomas()
    integer, parameter :: n = 7
    real(wp) :: aw(n), ap(n), ae(n), r(n), x(n), w1(n), w2(n), w3(n), res
    integer :: k
    aw = [(1.0_wp + 0.1_wp * k, k = 1, n)]; ae = [(0.5_wp + 0.05_wp * k, k = 1, n)]
    ap = aw + ae + 0.3_wp; r = [(real(k, wp)**2, k = 1, n)]
    call pf_thomas_cyclic(n, aw, ap, ae, r, x, w1, w2, w3)
    res = 0
    do k = 1, n
      res = max(res, abs(ap(k) * x(k) - aw(k) * x(modulo(k - 2, n) + 1) - ae(k) * x(modulo(k, n) + 1) - r(k)))
    end do
    call check(res <= 50 * epsilon(1.0_wp) * maxval(abs(r)), 'cyclic Thomas solves the periodic line')
  end subroutine test_cyclic_thomas

  !> MG-PCG on the singular periodic/Neumann Laplacian with a porosity-like coefficient contrast
  !> (0.4 to 1): the iteration count to a 1e-8 reduction does not grow from 144x24 to 1152x192.
  subroutine test_mg_grid_independent()
    integer :: its(2), k, nx, ny, i, j, st
    real(wp) :: res
    real(wp), allocatable :: cx(:,:), cy(:,:), b(:,:), x(:,:)
    type(pf_mg_t) :: mg
    do k = 1, 2
      nx = 144 * 4**(k - 1) * 2 / 2**(k - 1); ny = nx / 6
      if (k == 2) then
        nx = 1152; ny = 192
      end if
      allocate(cx(0:nx, 1:ny), cy(1:nx, 0:ny), b(nx, ny), x(nx, ny))
      do j = 1, ny
        do i = 0, nx
          cx(i, j) = 0.7_wp + 0.3_wp * sin(6.283_wp * i / nx) * cos(3.14_wp * j / ny)
        end do
      end do
      cx(0, :) = cx(nx, :)
      do j = 0, ny
        do i = 1, nx
          cy(i, j) = 0.7_wp + 0.3_wp * cos(6.283_wp * i / nx)
        end do
      end do
      cy(:, 0) = 0; cy(:, ny) = 0      ! walls
      do j = 1, ny
        do i = 1, nx
          b(i, j) = sin(6.283_wp * i / nx) * (j - 0.5_wp * ny)
        end do
      end do
      call pf_mg_init(mg, nx, ny, .true., .false.)
      call pf_mg_set_coefficients(mg, cx, cy, .true.)
      call pf_mg_solve(mg, b, x, 1.0e-8_wp, 0.0_wp, 200, its(k), res, st)
      call check(st == PF_OK, 'MG-PCG converges')
      deallocate(cx, cy, b, x)
    end do
    print '(a, i0, a, i0)', '  PCG iterations 144x24: ', its(1), ', 1152x192: ', its(2)
    call check(its(2) <= its(1) + 4 .and. its(1) <= 20, 'MG-PCG iteration count independent of the grid')
  end subroutine test_mg_grid_independent

  subroutine test_bad_arguments()
    type(pf_solver_t) :: s
    integer :: st
    st = pf_create(s, 2, 8, 1.0_wp, 1.0_wp, 1.0_wp, 1.0_wp, &
                   [PF_BC_PERIODIC, PF_BC_PERIODIC, PF_BC_WALL, PF_BC_WALL], pf_default_options())
    call check(st == PF_ERR_ARGUMENT .and. index(pf_last_error_message(s), 'nx and ny') > 0, &
               'nx < 3 refused with a message')
    st = pf_step(s, 1.0_wp)
    call check(st == PF_ERR_STATE, 'a failed solver refuses to step')
    st = pf_create(s, 8, 8, 1.0_wp, 1.0_wp, 1.0_wp, 1.0_wp, &
                   [PF_BC_PERIODIC, PF_BC_PERIODIC, PF_BC_WALL, PF_BC_WALL], pf_default_options())
    st = pf_set_porosity(s, reshape([(0.0_wp, st = 1, 64)], [8, 8]))
    call check(st == PF_ERR_ARGUMENT, 'zero porosity refused')
  end subroutine test_bad_arguments

  !> Wall-wall channel of width 2W at bulk U. The discrete solution is the parabola shifted by
  !> G dy^2 / (8 mu) (ghost-cell wall), so the discrete gradient is exactly G_h = 3 mu U / (W^2 + dy^2/2)
  !> (midpoint mean of the parabola); checked to 1e-7, the iteration error of a 1e-11 residual.
  subroutine test_wall_wall_gradient()
    type(pf_solver_t) :: s
    type(pf_options_t) :: o
    integer :: st
    real(wp), parameter :: W = 1.2e-4_wp, U = 0.75_wp, mu = 2.4e-4_wp
    o = pf_default_options(); o%relax_u = 0.99_wp; o%tolerance = 1.0e-11_wp; o%max_outer_steady = 20000
    st = pf_create(s, 4, 16, 4 * 2 * W / 16, 2 * W, 607.0_wp, mu, &
                   [PF_BC_PERIODIC, PF_BC_PERIODIC, PF_BC_WALL, PF_BC_WALL], o)
    st = pf_set_bulk_velocity(s, U, 1)
    st = pf_solve_steady(s)
    call check(st == PF_OK, 'steady wall-wall channel converges')
    call check(abs(s%drive_gradient_N_per_m3 / (3 * mu * U / (W**2 + (2 * W / 16)**2 / 2)) - 1) < 1.0e-7_wp, &
               'wall-wall driving gradient = 3 mu U / (W^2 + dy^2/2), the discrete closed form')
    call check(abs(pf_bulk_velocity(s) - U) < 1.0e-9_wp, 'bulk velocity held')
  end subroutine test_wall_wall_gradient
end program test_pf_fortran
