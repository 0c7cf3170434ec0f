!> Fortran-side unit tests of the porous-flow library: the module API used as a Fortran code would.
!> Exit code 1 on any failure (ctest: flow.fortran_unit).
program test_pf_fortran
  use pf_api
  use pf_tridiagonal, only: pf_thomas_cyclic
  use pf_multigrid, only: pf_mg_t, pf_mg_init, pf_mg_set_coefficients, pf_mg_solve, pf_mg_level_cells
  implicit none
  integer :: failures = 0
  call test_cyclic_thomas()
  call test_mg_grid_independent()
  call test_mg_odd_sizes()
  call test_mg_alloc_failure()
  call test_bad_arguments()
  call test_wall_wall_gradient()
  call test_wall_wall_gradient_odd()
  call test_linear_failure_propagated()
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
      call pf_mg_init(mg, nx, ny, .true., .false., st)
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
  !> Odd and even cell counts coarsen alike (cell-centred agglomeration, docs/performance_flow.md):
  !> on n x n grids with n = 64, 65, 127, 128, 129, 255 and on 144x24, 145x25, 143x23, periodic or
  !> Dirichlet in x, MG-PCG reaches a 1e-10 reduction in a bounded, near-constant number of
  !> iterations; the hierarchy ends at most 4 x 4 coarse cells and holds at most 4/3 + 2 % of the fine
  !> cell count over all levels (the cost per cell is size-independent); and the solution is that of
  !> the system: its true residual, recomputed here by an independent 5-point loop, is within the
  !> PCG tolerance, and it equals the manufactured solution to the same relative accuracy times
  !> the condition number bound (checked loosely: 1e-5).
  subroutine test_mg_odd_sizes()
    integer, parameter :: ncase = 12
    integer :: sizes(2, ncase), its(ncase), k, nx, ny, i, j, st, nlev
    logical :: per(ncase)
    real(wp) :: res, true_res, err, cells
    real(wp), allocatable :: cx(:,:), cy(:,:), b(:,:), x(:,:), xe(:,:), ax(:,:)
    type(pf_mg_t) :: mg
    character(len=120) :: what
    sizes = reshape([64, 64, 65, 65, 127, 127, 128, 128, 129, 129, 255, 255, 144, 24, 145, 25, 143, 23, &
                     129, 129, 65, 33, 144, 24], [2, ncase])
    per = [.true., .true., .true., .true., .true., .true., .true., .true., .true., .false., .false., .false.]
    do k = 1, ncase
      nx = sizes(1, k); ny = sizes(2, k)
      allocate(cx(0:nx, 1:ny), cy(1:nx, 0:ny), b(nx, ny), x(nx, ny), xe(nx, ny), ax(nx, ny))
      do j = 1, ny
        do i = 0, nx
          cx(i, j) = 0.7_wp + 0.3_wp * sin(6.283_wp * i / nx) * cos(3.14_wp * j / ny)
        end do
      end do
      if (per(k)) then
        cx(0, :) = cx(nx, :)
      end if                            ! else: faces 0 and nx are Dirichlet faces (outlets)
      do j = 0, ny
        do i = 1, nx
          cy(i, j) = 0.7_wp + 0.3_wp * cos(6.283_wp * i / nx)
        end do
      end do
      cy(:, 0) = 0; cy(:, ny) = 0      ! walls
      do j = 1, ny
        do i = 1, nx
          xe(i, j) = sin(6.283_wp * i / nx) * cos(3.1416_wp * (j - 0.5_wp) / ny) + 0.01_wp * modulo(7 * i + 13 * j, 17)
        end do
      end do
      if (per(k)) xe = xe - sum(xe) / (nx * ny)
      call apply5(nx, ny, per(k), cx, cy, xe, b)
      call pf_mg_init(mg, nx, ny, per(k), .false., st)
      call check(st == PF_OK, 'MG hierarchy allocated')
      call pf_mg_set_coefficients(mg, cx, cy, per(k))
      call pf_mg_solve(mg, b, x, 1.0e-10_wp, 0.0_wp, 200, its(k), res, st)
      call apply5(nx, ny, per(k), cx, cy, x, ax)
      true_res = sqrt(sum((b - ax)**2)) / sqrt(sum(b**2))
      err = sqrt(sum((x - xe)**2) / sum(xe**2))
      nlev = 1; cells = 0
      do while (pf_mg_level_cells(mg, nlev) > 0)
        cells = cells + pf_mg_level_cells(mg, nlev); nlev = nlev + 1
      end do
      write (what, '(a, i0, a, i0, a, l1, a, i0, a, es9.2, a, i0)') 'MG-PCG ', nx, ' x ', ny, ' periodic ', per(k), &
        ': converges (its ', its(k), ', true residual ', true_res, ', coarsest cells ', &
        pf_mg_level_cells(mg, nlev - 1)
      call check(st == PF_OK .and. true_res <= 1.5e-10_wp .and. err <= 1.0e-5_wp, trim(what) // ')')
      call check(pf_mg_level_cells(mg, nlev - 1) <= 16 .and. cells <= (4.0_wp / 3 + 0.02_wp) * nx * ny, &
                 trim(what) // ') coarsens to <= 16 cells with <= 4/3 work')
      deallocate(cx, cy, b, x, xe, ax)
    end do
    print '(a, 12(1x, i0))', '  PCG iterations:', its
    ! Bounded: at most 16 iterations for a 1e-10 reduction on every grid up to 255 x 255 (a contraction
    ! of about 0.2 per V-cycle preconditioned step); near-constant: an odd size needs at most 4 more
    ! than its even neighbour (the uneven last aggregate), and doubling n adds at most 4.
    call check(maxval(its) <= 16 .and. abs(its(2) - its(1)) <= 4 .and. abs(its(5) - its(4)) <= 4 &
               .and. abs(its(3) - its(4)) <= 4 .and. its(6) <= its(3) + 4 .and. abs(its(8) - its(7)) <= 4 &
               .and. abs(its(9) - its(7)) <= 4, &
               'MG-PCG iterations bounded and near-constant for odd and even sizes')
  end subroutine test_mg_odd_sizes

  !> y = A x for the 5-point operator with face coefficients (reference loop of the test, not the library's).
  subroutine apply5(nx, ny, periodic_x, cx, cy, x, y)
    integer, intent(in) :: nx, ny
    logical, intent(in) :: periodic_x
    real(wp), intent(in) :: cx(0:, 1:), cy(1:, 0:), x(:, :)
    real(wp), intent(out) :: y(:, :)
    integer :: i, j, iw, ie
    real(wp) :: xw, xe_
    do j = 1, ny
      do i = 1, nx
        iw = i - 1; ie = i + 1
        if (periodic_x) then
          if (iw < 1) iw = nx
          if (ie > nx) ie = 1
          xw = x(iw, j); xe_ = x(ie, j)
        else
          xw = 0; xe_ = 0                       ! Dirichlet zero beyond faces 0 and nx
          if (iw >= 1) xw = x(iw, j)
          if (ie <= nx) xe_ = x(ie, j)
        end if
        y(i, j) = cx(i, j) * (x(i, j) - xe_) + cx(i - 1, j) * (x(i, j) - xw)
        if (j < ny) y(i, j) = y(i, j) + cy(i, j) * (x(i, j) - x(i, j + 1))
        if (j > 1) y(i, j) = y(i, j) + cy(i, j - 1) * (x(i, j) - x(i, j - 1))
      end do
    end do
  end subroutine apply5

  !> An MG hierarchy too large for memory (1e5 x 1e5 cells: 80 GB per array, refused by the allocator
  !> at once, nothing touched) returns PF_ERR_ALLOC instead of stopping the program.
  subroutine test_mg_alloc_failure()
    type(pf_mg_t) :: mg
    integer :: st
    call pf_mg_init(mg, 100000, 100000, .true., .false., st)
    call check(st == PF_ERR_ALLOC, 'MG allocation failure returns PF_ERR_ALLOC')
  end subroutine test_mg_alloc_failure

  !> A failed pressure correction (max_linear = 1, too few PCG iterations for the first step of a
  !> flow through a porous block) is an error the caller gets back, PF_ERR_LINEAR with a message,
  !> and the fields are restored to the start of the step.
  subroutine test_linear_failure_propagated()
    type(pf_solver_t) :: s
    type(pf_options_t) :: o
    integer :: st, i, j
    real(wp) :: eps(24, 8)
    real(wp), allocatable :: u0(:,:)
    o = pf_default_options(); o%max_linear = 1
    st = pf_create(s, 24, 8, 3.6e-4_wp, 1.2e-4_wp, 607.0_wp, 2.4e-4_wp, &
                   [PF_BC_PERIODIC, PF_BC_PERIODIC, PF_BC_WALL, PF_BC_SYMMETRY], o)
    eps = 1
    do j = 1, 4
      do i = 9, 14
        eps(i, j) = 0.5_wp
      end do
    end do
    st = pf_set_porosity(s, eps)
    st = pf_set_bulk_velocity(s, 0.1_wp, 1)
    u0 = s%u
    st = pf_step(s, 1.0e-6_wp)
    call check(st == PF_ERR_LINEAR .and. index(pf_last_error_message(s), 'max_linear') > 0, &
               'PCG failure returns PF_ERR_LINEAR with a message')
    call check(all(s%u == u0), 'fields restored after PF_ERR_LINEAR')
  end subroutine test_linear_failure_propagated

  !> The wall-wall closed form of test_wall_wall_gradient on an odd grid (5 x 17 cells): odd counts
  !> coarsen in both directions and the steady solve keeps the discrete closed form to 1e-7.
  subroutine test_wall_wall_gradient_odd()
    type(pf_solver_t) :: s
    type(pf_options_t) :: o
    integer :: st
    real(wp), parameter :: W = 1.2e-4_wp, U = 0.75_wp, mu = 2.4e-4_wp
    o = pf_default_options(); o%relax_u = 0.99_wp; o%tolerance = 1.0e-11_wp; o%max_outer_steady = 20000
    st = pf_create(s, 5, 17, 5 * 2 * W / 17, 2 * W, 607.0_wp, mu, &
                   [PF_BC_PERIODIC, PF_BC_PERIODIC, PF_BC_WALL, PF_BC_WALL], o)
    st = pf_set_bulk_velocity(s, U, 1)
    st = pf_solve_steady(s)
    call check(st == PF_OK, 'steady wall-wall channel on 5 x 17 converges')
    call check(abs(s%drive_gradient_N_per_m3 / (3 * mu * U / (W**2 + (2 * W / 17)**2 / 2)) - 1) < 1.0e-7_wp, &
               'odd grid: wall-wall driving gradient = 3 mu U / (W^2 + dy^2/2)')
  end subroutine test_wall_wall_gradient_odd
end program test_pf_fortran
