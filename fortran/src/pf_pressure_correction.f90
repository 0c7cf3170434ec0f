!> Pressure correction of SIMPLE / SIMPLEC from the continuity equation with porosity (paper Eq 1):
!>   d(rho eps)/dt + div(rho eps u) = 0,
!> discretised per cell as  rho dV inv_dt (c0 eps - c1 eps_old + c2 eps_old2) + sum_faces rho eps_f u_f A_f = 0.
!> With u_f = u_f* + d_f (p'_P - p'_nb), this is the symmetric system  sum_f c_f (p'_P - p'_nb) = -imbalance,
!> c_f = rho eps_f A_f d_f, solved by MG-PCG (pf_multigrid). Outlet faces couple to a ghost p' = 0
!> (Dirichlet); walls, symmetry planes and inlets have c_f = 0.
module pf_pressure_correction
  use pf_kinds, only: wp, ik
  use pf_options, only: PF_BC_PERIODIC, PF_BC_OUTLET, PF_SIDE_XLOW, PF_SIDE_XHIGH, PF_SIDE_YLOW, PF_SIDE_YHIGH
  use pf_state, only: pf_state_t
  use pf_momentum, only: pf_time_weights_t, pf_u_range, pf_v_range
  implicit none
  private
  public :: pf_mass_imbalance, pf_correction_coefficients, pf_apply_correction, pf_is_singular

contains

  !> True when no side holds a pressure (no outlet): p is then defined up to a constant.
  pure logical function pf_is_singular(s)
    type(pf_state_t), intent(in) :: s
    pf_is_singular = .not. any(s%bc == PF_BC_OUTLET)
  end function pf_is_singular

  !> Mass imbalance of every cell (kg/(m s) per unit depth: positive = net loss of mass).
  pure subroutine pf_mass_imbalance(s, fu, fv, tw, imb)
    type(pf_state_t), intent(in) :: s
    real(wp), intent(in) :: fu(0:, 0:), fv(0:, 0:)
    type(pf_time_weights_t), intent(in) :: tw
    real(wp), intent(out) :: imb(:, :)
    integer(ik) :: i, j
    real(wp) :: dv
    dv = s%g%dx_m * s%g%dy_m
    do j = 1, s%g%ny
      do i = 1, s%g%nx
        imb(i, j) = fu(i, j) - fu(i - 1, j) + fv(i, j) - fv(i, j - 1) &
                    + s%rho_kg_per_m3 * dv * tw%inv_dt &
                      * (tw%c0 * s%eps(i, j) - tw%c1 * s%eps_old(i, j) + tw%c2 * s%eps_old2(i, j))
      end do
    end do
  end subroutine pf_mass_imbalance

  !> Face coefficients c_f of the correction equation, in the layout pf_multigrid expects.
  pure subroutine pf_correction_coefficients(s, cx, cy)
    type(pf_state_t), intent(in) :: s
    real(wp), intent(out) :: cx(0:, 1:), cy(1:, 0:)
    integer(ik) :: nx, ny, i, j, ilo, ihi, jlo, jhi
    real(wp) :: rho
    nx = s%g%nx; ny = s%g%ny; rho = s%rho_kg_per_m3
    call pf_u_range(s, ilo, ihi); call pf_v_range(s, jlo, jhi)
    cx = 0; cy = 0
    do j = 1, ny
      do i = ilo, ihi
        cx(i, j) = rho * epsu(s, i, j) * s%g%dy_m * s%mu_sys%d(i, j)
      end do
      if (s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC) then
        cx(0, j) = cx(nx, j)
      else
        if (s%bc(PF_SIDE_XLOW) == PF_BC_OUTLET) cx(0, j) = rho * epsu(s, 0, j) * s%g%dy_m * s%mu_sys%d(1, j)
        if (s%bc(PF_SIDE_XHIGH) == PF_BC_OUTLET) &
          cx(nx, j) = rho * epsu(s, nx, j) * s%g%dy_m * s%mu_sys%d(nx - 1, j)
      end if
    end do
    do j = jlo, jhi
      do i = 1, nx
        cy(i, j) = rho * epsv(s, i, j) * s%g%dx_m * s%mv_sys%d(i, j)
      end do
    end do
    if (s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC) then
      cy(:, 0) = cy(:, ny)
    else
      if (s%bc(PF_SIDE_YLOW) == PF_BC_OUTLET) then
        do i = 1, nx
          cy(i, 0) = rho * epsv(s, i, 0) * s%g%dx_m * s%mv_sys%d(i, 1)
        end do
      end if
      if (s%bc(PF_SIDE_YHIGH) == PF_BC_OUTLET) then
        do i = 1, nx
          cy(i, ny) = rho * epsv(s, i, ny) * s%g%dx_m * s%mv_sys%d(i, ny - 1)
        end do
      end if
    end if
  end subroutine pf_correction_coefficients

  !> u += d (p'_P - p'_E), v likewise, with the same d as the coefficients (so that the corrected field
  !> conserves mass to the linear solver's residual); p += relax_p p'. pc has ghosts (0:nx+1, 0:ny+1).
  subroutine pf_apply_correction(s, pc)
    type(pf_state_t), intent(inout) :: s
    real(wp), intent(inout) :: pc(0:, 0:)
    integer(ik) :: nx, ny, i, j, ilo, ihi, jlo, jhi
    nx = s%g%nx; ny = s%g%ny
    call pf_u_range(s, ilo, ihi); call pf_v_range(s, jlo, jhi)
    ! Ghosts of p': periodic copies, zero beyond an outlet (Dirichlet); never used across walls.
    if (s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC) then
      pc(0, 1:ny) = pc(nx, 1:ny); pc(nx + 1, 1:ny) = pc(1, 1:ny)
    else
      pc(0, :) = 0; pc(nx + 1, :) = 0
    end if
    if (s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC) then
      pc(:, 0) = pc(:, ny); pc(:, ny + 1) = pc(:, 1)
    else
      pc(:, 0) = 0; pc(:, ny + 1) = 0
    end if
    do j = 1, ny
      do i = ilo, ihi
        s%u(i, j) = s%u(i, j) + s%mu_sys%d(i, j) * (pc(i, j) - pc(i + 1, j))
      end do
      if (s%bc(PF_SIDE_XLOW) == PF_BC_OUTLET) s%u(0, j) = s%u(0, j) + s%mu_sys%d(1, j) * (0 - pc(1, j))
      if (s%bc(PF_SIDE_XHIGH) == PF_BC_OUTLET) s%u(nx, j) = s%u(nx, j) + s%mu_sys%d(nx - 1, j) * pc(nx, j)
    end do
    do i = 1, nx
      do j = jlo, jhi
        s%v(i, j) = s%v(i, j) + s%mv_sys%d(i, j) * (pc(i, j) - pc(i, j + 1))
      end do
      if (s%bc(PF_SIDE_YLOW) == PF_BC_OUTLET) s%v(i, 0) = s%v(i, 0) + s%mv_sys%d(i, 1) * (0 - pc(i, 1))
      if (s%bc(PF_SIDE_YHIGH) == PF_BC_OUTLET) s%v(i, ny) = s%v(i, ny) + s%mv_sys%d(i, ny - 1) * pc(i, ny)
    end do
    s%p(1:nx, 1:ny) = s%p(1:nx, 1:ny) + s%opt%relax_p * pc(1:nx, 1:ny)
  end subroutine pf_apply_correction

  pure real(wp) function epsu(s, i, j)
    type(pf_state_t), intent(in) :: s
    integer(ik), intent(in) :: i, j
    epsu = 0.5_wp * (s%eps(i, j) + s%eps(i + 1, j))
  end function epsu

  pure real(wp) function epsv(s, i, j)
    type(pf_state_t), intent(in) :: s
    integer(ik), intent(in) :: i, j
    epsv = 0.5_wp * (s%eps(i, j) + s%eps(i, j + 1))
  end function epsv
end module pf_pressure_correction
