!> Boundary conditions by ghost values (staggered grid): each side's type sets the boundary-face normal
!> velocity and the ghost row/column of the tangential velocity, porosity and pressure.
!>   wall      u_n = 0,        tangential ghost = 2 u_wall - interior   (no-slip at the face)
!>   symmetry  u_n = 0,        tangential ghost = interior               (zero shear, mirror)
!>   inlet     u_n = u_in,     tangential ghost = 2 u_t,in - interior
!>   outlet    u_n = zero-gradient of eps u_n (extrapolated before the momentum solve, then corrected
!>             by the pressure correction), tangential ghost = interior, ghost pressure = p_out
!>   periodic  ghosts are copies of the opposite side; the boundary face 0 equals face n.
!> Porosity ghosts mirror the interior (zero normal gradient) except for periodic copies.
module pf_boundary
  use pf_kinds, only: wp, ik
  use pf_options, only: PF_BC_WALL, PF_BC_SYMMETRY, PF_BC_PERIODIC, PF_BC_INLET, PF_BC_OUTLET, &
                        PF_SIDE_XLOW, PF_SIDE_XHIGH, PF_SIDE_YLOW, PF_SIDE_YHIGH
  use pf_state, only: pf_state_t
  implicit none
  private
  public :: pf_fill_velocity_ghosts, pf_fill_eps_ghosts, pf_fill_pressure_ghosts, pf_ghost_relation

contains

  !> Ghost of a tangential velocity across side `side`: ghost = alpha * interior + beta.
  pure subroutine pf_ghost_relation(s, side, alpha, beta)
    type(pf_state_t), intent(in) :: s
    integer(ik), intent(in) :: side
    real(wp), intent(out) :: alpha, beta
    select case (s%bc(side))
    case (PF_BC_WALL)
      alpha = -1; beta = 2 * s%wall_speed_m_per_s(side)
    case (PF_BC_INLET)
      alpha = -1; beta = 2 * s%inlet_tangential_m_per_s(side)
    case default   ! symmetry, outlet (zero gradient); periodic never asks
      alpha = 1; beta = 0
    end select
  end subroutine pf_ghost_relation

  !> Porosity ghosts (for eps and the histories passed as `e`).
  pure subroutine pf_fill_eps_ghosts(s, e)
    type(pf_state_t), intent(in) :: s
    real(wp), intent(inout) :: e(0:, 0:)
    integer(ik) :: nx, ny
    nx = s%g%nx; ny = s%g%ny
    if (s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC) then
      e(0, 1:ny) = e(nx, 1:ny); e(nx + 1, 1:ny) = e(1, 1:ny)
    else
      e(0, 1:ny) = e(1, 1:ny); e(nx + 1, 1:ny) = e(nx, 1:ny)
    end if
    if (s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC) then
      e(:, 0) = e(:, ny); e(:, ny + 1) = e(:, 1)
    else
      e(:, 0) = e(:, 1); e(:, ny + 1) = e(:, ny)
    end if
  end subroutine pf_fill_eps_ghosts

  !> Pressure ghosts: periodic copy, p_out at an outlet, zero normal gradient elsewhere.
  pure subroutine pf_fill_pressure_ghosts(s, p)
    type(pf_state_t), intent(in) :: s
    real(wp), intent(inout) :: p(0:, 0:)
    integer(ik) :: nx, ny
    nx = s%g%nx; ny = s%g%ny
    if (s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC) then
      p(0, 1:ny) = p(nx, 1:ny); p(nx + 1, 1:ny) = p(1, 1:ny)
    else
      p(0, 1:ny) = p(1, 1:ny); p(nx + 1, 1:ny) = p(nx, 1:ny)
      if (s%bc(PF_SIDE_XLOW) == PF_BC_OUTLET) p(0, 1:ny) = s%outlet_pressure_Pa(PF_SIDE_XLOW)
      if (s%bc(PF_SIDE_XHIGH) == PF_BC_OUTLET) p(nx + 1, 1:ny) = s%outlet_pressure_Pa(PF_SIDE_XHIGH)
    end if
    if (s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC) then
      p(:, 0) = p(:, ny); p(:, ny + 1) = p(:, 1)
    else
      p(:, 0) = p(:, 1); p(:, ny + 1) = p(:, ny)
      if (s%bc(PF_SIDE_YLOW) == PF_BC_OUTLET) p(:, 0) = s%outlet_pressure_Pa(PF_SIDE_YLOW)
      if (s%bc(PF_SIDE_YHIGH) == PF_BC_OUTLET) p(:, ny + 1) = s%outlet_pressure_Pa(PF_SIDE_YHIGH)
    end if
  end subroutine pf_fill_pressure_ghosts

  !> Boundary faces and ghosts of u and v. extrapolate_outlet: set outlet-face normal velocities from
  !> the interior (zero gradient of the superficial velocity eps u_n), done before the momentum solve only,
  !> so that the pressure correction of the outlet face is not undone.
  pure subroutine pf_fill_velocity_ghosts(s, u, v, extrapolate_outlet)
    type(pf_state_t), intent(in) :: s
    real(wp), intent(inout) :: u(0:, 0:), v(0:, 0:)
    logical, intent(in) :: extrapolate_outlet
    integer(ik) :: nx, ny, side
    real(wp) :: alpha, beta
    nx = s%g%nx; ny = s%g%ny
    ! x sides: normal u(0,:), u(nx,:); tangential ghosts v(0,:), v(nx+1,:)
    if (s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC) then
      u(0, :) = u(nx, :)
      v(0, :) = v(nx, :); v(nx + 1, :) = v(1, :)
    else
      side = PF_SIDE_XLOW
      select case (s%bc(side))
      case (PF_BC_INLET)
        u(0, 1:ny) = s%inlet_normal_m_per_s(side)
      case (PF_BC_OUTLET)
        if (extrapolate_outlet) u(0, 1:ny) = u(1, 1:ny) * face_ratio(s%eps(1, 1:ny) + s%eps(2, 1:ny), &
                                                                    s%eps(0, 1:ny) + s%eps(1, 1:ny))
      case default
        u(0, 1:ny) = 0
      end select
      call pf_ghost_relation(s, side, alpha, beta)
      v(0, :) = alpha * v(1, :) + beta
      side = PF_SIDE_XHIGH
      select case (s%bc(side))
      case (PF_BC_INLET)
        u(nx, 1:ny) = s%inlet_normal_m_per_s(side)
      case (PF_BC_OUTLET)
        if (extrapolate_outlet) u(nx, 1:ny) = u(nx - 1, 1:ny) * &
          face_ratio(s%eps(nx - 1, 1:ny) + s%eps(nx, 1:ny), s%eps(nx, 1:ny) + s%eps(nx + 1, 1:ny))
      case default
        u(nx, 1:ny) = 0
      end select
      call pf_ghost_relation(s, side, alpha, beta)
      v(nx + 1, :) = alpha * v(nx, :) + beta
    end if
    ! y sides: normal v(:,0), v(:,ny); tangential ghosts u(:,0), u(:,ny+1)
    if (s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC) then
      v(:, 0) = v(:, ny)
      u(:, 0) = u(:, ny); u(:, ny + 1) = u(:, 1)
    else
      side = PF_SIDE_YLOW
      select case (s%bc(side))
      case (PF_BC_INLET)
        v(1:nx, 0) = s%inlet_normal_m_per_s(side)
      case (PF_BC_OUTLET)
        if (extrapolate_outlet) v(1:nx, 0) = v(1:nx, 1) * face_ratio(s%eps(1:nx, 1) + s%eps(1:nx, 2), &
                                                                    s%eps(1:nx, 0) + s%eps(1:nx, 1))
      case default
        v(1:nx, 0) = 0
      end select
      call pf_ghost_relation(s, side, alpha, beta)
      u(:, 0) = alpha * u(:, 1) + beta
      side = PF_SIDE_YHIGH
      select case (s%bc(side))
      case (PF_BC_INLET)
        v(1:nx, ny) = s%inlet_normal_m_per_s(side)
      case (PF_BC_OUTLET)
        if (extrapolate_outlet) v(1:nx, ny) = v(1:nx, ny - 1) * &
          face_ratio(s%eps(1:nx, ny - 1) + s%eps(1:nx, ny), s%eps(1:nx, ny) + s%eps(1:nx, ny + 1))
      case default
        v(1:nx, ny) = 0
      end select
      call pf_ghost_relation(s, side, alpha, beta)
      u(:, ny + 1) = alpha * u(:, ny) + beta
    end if
    ! Corner ghosts of v along x after the y sides changed nothing they depend on; refresh the x ghosts of
    ! the boundary rows of v so that corner stresses see consistent values.
    if (s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC) then
      v(0, :) = v(nx, :); v(nx + 1, :) = v(1, :)
    end if
  end subroutine pf_fill_velocity_ghosts

  !> Ratio of face porosities (sums of the two cells) for the zero-gradient superficial outlet velocity.
  elemental real(wp) function face_ratio(eps_sum_inner, eps_sum_boundary)
    real(wp), intent(in) :: eps_sum_inner, eps_sum_boundary
    face_ratio = eps_sum_inner / eps_sum_boundary
  end function face_ratio
end module pf_boundary
