!> Lid-driven cavity at Re = 100 (pure Fortran, `use pf_api`).
!> Steady incompressible Navier-Stokes (eps = 1: Eq 1-2 reduce to them) in the unit square, walls on
!> all sides, the lid y = 1 moving at U = 1 m/s; rho = 1 kg/m3, mu = 0.01 Pa s.
!> Check: the minimum of u on the vertical centre line is -0.211 in Ghia, Ghia & Shin (1982); a 32x32
!> grid with the bounded van Leer scheme gives it within 0.03. Exit code 1 when it does not.
program lid_driven_cavity
  use pf_api
  implicit none
  integer, parameter :: n = 32
  type(pf_solver_t) :: s
  type(pf_options_t) :: opt
  integer :: stat, j
  real(wp) :: umin
  opt = pf_default_options()
  opt%relax_u = 0.8_wp
  opt%max_outer_steady = 20000
  opt%tolerance = 1.0e-7_wp
  stat = pf_create(s, n, n, 1.0_wp, 1.0_wp, 1.0_wp, 0.01_wp, [PF_BC_WALL, PF_BC_WALL, PF_BC_WALL, PF_BC_WALL], opt)
  if (stat /= PF_OK) call fail(stat)
  stat = pf_set_wall_speed(s, PF_SIDE_YHIGH, 1.0_wp)
  if (stat /= PF_OK) call fail(stat)
  stat = pf_solve_steady(s)
  if (stat /= PF_OK) call fail(stat)
  ! u faces i = n/2 lie on x = 0.5.
  umin = minval(s%u(n / 2, 1:n))
  print '(a, i0, a, es10.3)', 'outer iterations ', s%outer_iterations, ', mass residual ', s%residual_mass
  print '(a, f8.4, a)', 'min u on the centre line: ', umin, ' (Ghia et al.: -0.2109)'
  do j = n, 1, -4
    print '(f8.4, f10.4)', s%g%yc_m(j), s%u(n / 2, j)
  end do
  if (abs(umin + 0.2109_wp) > 0.03_wp) error stop 1
contains
  subroutine fail(code)
    integer, intent(in) :: code
    print '(a, i0, 2a)', 'error ', code, ': ', pf_last_error_message(s)
    error stop 1
  end subroutine fail
end program lid_driven_cavity
