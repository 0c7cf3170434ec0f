!> Save and restore the complete time-stepping state of a solver (fields, time levels, porosity
!> history, driving gradient, clock, the outer contraction rate of the one-iteration acceptance),
!> so that a restarted run continues bit for bit.
!> The state is a flat array of doubles in a fixed order; integers and logicals are stored as
!> exact small doubles. Grid, options and boundary types are not part of it: they come from the
!> case that re-creates the solver.
module pf_checkpoint
  use pf_kinds, only: wp, ik
  use pf_errors
  use pf_solver, only: pf_solver_t
  implicit none
  private
  public :: pf_state_size, pf_save_state, pf_load_state

  integer(ik), parameter :: n_scalars = 11

contains

  !> Number of doubles of the state of s.
  pure function pf_state_size(s) result(n)
    type(pf_solver_t), intent(in) :: s
    integer(ik) :: n
    n = n_scalars + size(s%u) + size(s%v) + size(s%p) + size(s%eps) + size(s%source_x) &
        + size(s%source_y) + size(s%u_old) + size(s%v_old) + size(s%u_old2) + size(s%v_old2) &
        + size(s%eps_old) + size(s%eps_old2) + size(s%p_old) + size(s%p_old2)
  end function pf_state_size

  !> Packs the state into buf (size pf_state_size(s)).
  subroutine pf_save_state(s, buf)
    type(pf_solver_t), intent(in) :: s
    real(wp), intent(out) :: buf(:)
    integer(ik) :: at
    buf(1) = s%time_s
    buf(2) = s%dt_old_s
    buf(3) = real(s%steps_taken, wp)
    buf(4) = merge(1.0_wp, 0.0_wp, s%have_old2)
    buf(5) = merge(1.0_wp, 0.0_wp, s%eps_history_set)
    buf(6) = s%drive_gradient_N_per_m3
    buf(7) = s%bulk_target_m_per_s
    buf(8) = real(s%outer_iterations, wp)
    buf(9) = s%rate_step
    buf(10) = s%rate_dt_s
    buf(11) = real(s%rate_uses_left, wp)
    at = n_scalars
    call put(s%u); call put(s%v); call put(s%p); call put(s%eps)
    call put(s%source_x); call put(s%source_y)
    call put(s%u_old); call put(s%v_old); call put(s%u_old2); call put(s%v_old2)
    call put(s%eps_old); call put(s%eps_old2); call put(s%p_old); call put(s%p_old2)
  contains
    subroutine put(a)
      real(wp), intent(in) :: a(:,:)
      buf(at + 1:at + size(a)) = reshape(a, [size(a)])
      at = at + size(a)
    end subroutine put
  end subroutine pf_save_state

  !> Restores the state from buf (as written by pf_save_state for a solver of the same grid).
  subroutine pf_load_state(s, buf)
    type(pf_solver_t), intent(inout) :: s
    real(wp), intent(in) :: buf(:)
    integer(ik) :: at
    s%time_s = buf(1)
    s%dt_old_s = buf(2)
    s%steps_taken = nint(buf(3), ik)
    s%have_old2 = buf(4) > 0.5_wp
    s%eps_history_set = buf(5) > 0.5_wp
    s%drive_gradient_N_per_m3 = buf(6)
    s%bulk_target_m_per_s = buf(7)
    s%outer_iterations = nint(buf(8), ik)
    s%rate_step = buf(9)
    s%rate_dt_s = buf(10)
    s%rate_uses_left = nint(buf(11), ik)
    at = n_scalars
    call take(s%u); call take(s%v); call take(s%p); call take(s%eps)
    call take(s%source_x); call take(s%source_y)
    call take(s%u_old); call take(s%v_old); call take(s%u_old2); call take(s%v_old2)
    call take(s%eps_old); call take(s%eps_old2); call take(s%p_old); call take(s%p_old2)
  contains
    subroutine take(a)
      real(wp), intent(inout) :: a(:,:)
      a = reshape(buf(at + 1:at + size(a)), shape(a))
      at = at + size(a)
    end subroutine take
  end subroutine pf_load_state

end module pf_checkpoint
