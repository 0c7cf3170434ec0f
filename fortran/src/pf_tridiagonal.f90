!> Tridiagonal solvers for the line Gauss-Seidel of the momentum equations:
!> Thomas algorithm, and its cyclic variant (Sherman-Morrison) for lines along a periodic direction.
!> Each line is   ap(k) x(k) - aw(k) x(k-1) - ae(k) x(k+1) = rhs(k),   k = 1..n.
module pf_tridiagonal
  use pf_kinds, only: wp, ik
  implicit none
  private
  public :: pf_thomas, pf_thomas_cyclic, pf_factor_lines_i, pf_factor_lines_j, pf_line_solve, &
            pf_solve_lines_i, pf_solve_lines_j

contains

  !> Non-periodic line: aw(1) and ae(n) are ignored. Diagonal dominance (ap >= aw + ae, ap > 0) is
  !> guaranteed by the upwind assembly, so no pivoting is needed.
  pure subroutine pf_thomas(n, aw, ap, ae, rhs, x, work)
    integer(ik), intent(in) :: n
    real(wp), intent(in) :: aw(n), ap(n), ae(n), rhs(n)
    real(wp), intent(out) :: x(n)
    real(wp), intent(inout) :: work(n)   !< scratch of length n
    integer(ik) :: k
    real(wp) :: denom
    work(1) = -ae(1) / ap(1)
    x(1) = rhs(1) / ap(1)
    do k = 2, n
      denom = ap(k) + aw(k) * work(k - 1)
      work(k) = -ae(k) / denom
      x(k) = (rhs(k) + aw(k) * x(k - 1)) / denom
    end do
    do k = n - 1, 1, -1
      x(k) = x(k) - work(k) * x(k + 1)
    end do
  end subroutine pf_thomas

  !> Periodic line (x(0) = x(n), x(n+1) = x(1)), n >= 3. Sherman-Morrison on the two corner entries.
  pure subroutine pf_thomas_cyclic(n, aw, ap, ae, rhs, x, work, z, apm)
    integer(ik), intent(in) :: n
    real(wp), intent(in) :: aw(n), ap(n), ae(n), rhs(n)
    real(wp), intent(out) :: x(n)
    real(wp), intent(inout) :: work(n), z(n), apm(n)  !< scratch of length n
    real(wp) :: gam, alpha, beta, fact, uvec(n)
    ! Corners of the matrix: A(1,n) = -aw(1) = alpha, A(n,1) = -ae(n) = beta.
    alpha = -aw(1); beta = -ae(n)
    gam = -ap(1)
    apm = ap
    apm(1) = ap(1) - gam
    apm(n) = ap(n) - alpha * beta / gam
    call pf_thomas(n, aw, apm, ae, rhs, x, work)
    uvec = 0.0_wp
    uvec(1) = gam; uvec(n) = beta
    call pf_thomas(n, aw, apm, ae, uvec, z, work)
    fact = (x(1) + alpha * x(n) / gam) / (1.0_wp + z(1) + alpha * z(n) / gam)
    x = x - fact * z
  end subroutine pf_thomas_cyclic

  !> Factor all lines along the SECOND index j = ja..jb of the 2D system ap x - aw x(j-1) - ae x(j+1) = r,
  !> one line per first index i = ia..ib, cyclic when periodic (jb - ja >= 2). The lines are independent,
  !> so the inner loop runs across them (vectorised; the division chain of one line is latency-bound).
  !> c = -ae / denom and inv = 1 / denom of the Thomas elimination; periodic: z (Sherman-Morrison vector
  !> of the corners), g = alpha / gamma and den = 1 / (1 + z_first + g z_last) per line.
  !> The same elimination as pf_thomas / pf_thomas_cyclic; pf_line_solve then needs no division.
  pure subroutine pf_factor_lines_j(periodic, ia, ib, ja, jb, aw, ap, ae, c, inv, z, g, den)
    logical, intent(in) :: periodic
    integer(ik), intent(in) :: ia, ib, ja, jb
    real(wp), intent(in) :: aw(0:, 0:), ap(0:, 0:), ae(0:, 0:)
    real(wp), intent(inout) :: c(0:, 0:), inv(0:, 0:), z(0:, 0:), g(0:), den(0:)
    integer(ik) :: i, j
    real(wp) :: apk
    do i = ia, ib
      apk = ap(i, ja)
      if (periodic) apk = 2 * ap(i, ja)          ! ap - gamma, gamma = -ap(first)
      inv(i, ja) = 1 / apk
      c(i, ja) = -ae(i, ja) * inv(i, ja)
    end do
    do j = ja + 1, jb
      do i = ia, ib
        apk = ap(i, j) + aw(i, j) * c(i, j - 1)
        if (periodic .and. j == jb) apk = apk + aw(i, ja) * ae(i, jb) / ap(i, ja)   ! - alpha beta / gamma
        inv(i, j) = 1 / apk
        c(i, j) = -ae(i, j) * inv(i, j)
      end do
    end do
    if (.not. periodic) return
    do i = ia, ib
      z(i, ja) = -ap(i, ja) * inv(i, ja)
    end do
    do j = ja + 1, jb - 1
      do i = ia, ib
        z(i, j) = aw(i, j) * z(i, j - 1) * inv(i, j)
      end do
    end do
    do i = ia, ib
      z(i, jb) = (-ae(i, jb) + aw(i, jb) * z(i, jb - 1)) * inv(i, jb)
    end do
    do j = jb - 1, ja, -1
      do i = ia, ib
        z(i, j) = z(i, j) - c(i, j) * z(i, j + 1)
      end do
    end do
    do i = ia, ib
      g(i) = aw(i, ja) / ap(i, ja)
      den(i) = 1 / (1 + z(i, ja) + g(i) * z(i, jb))
    end do
  end subroutine pf_factor_lines_j

  !> The same for lines along the FIRST index i = ia..ib, one line per j = ja..jb (independent chains
  !> across j in the inner loop). g and den are indexed by j.
  pure subroutine pf_factor_lines_i(periodic, ia, ib, ja, jb, aw, ap, ae, c, inv, z, g, den)
    logical, intent(in) :: periodic
    integer(ik), intent(in) :: ia, ib, ja, jb
    real(wp), intent(in) :: aw(0:, 0:), ap(0:, 0:), ae(0:, 0:)
    real(wp), intent(inout) :: c(0:, 0:), inv(0:, 0:), z(0:, 0:), g(0:), den(0:)
    integer(ik) :: i, j
    real(wp) :: apk
    do j = ja, jb
      apk = ap(ia, j)
      if (periodic) apk = 2 * ap(ia, j)
      inv(ia, j) = 1 / apk
      c(ia, j) = -ae(ia, j) * inv(ia, j)
    end do
    do i = ia + 1, ib
      do j = ja, jb
        apk = ap(i, j) + aw(i, j) * c(i - 1, j)
        if (periodic .and. i == ib) apk = apk + aw(ia, j) * ae(ib, j) / ap(ia, j)
        inv(i, j) = 1 / apk
        c(i, j) = -ae(i, j) * inv(i, j)
      end do
    end do
    if (.not. periodic) return
    do j = ja, jb
      z(ia, j) = -ap(ia, j) * inv(ia, j)
      do i = ia + 1, ib - 1
        z(i, j) = aw(i, j) * z(i - 1, j) * inv(i, j)
      end do
      z(ib, j) = (-ae(ib, j) + aw(ib, j) * z(ib - 1, j)) * inv(ib, j)
      do i = ib - 1, ia, -1
        z(i, j) = z(i, j) - c(i, j) * z(i + 1, j)
      end do
      g(j) = aw(ia, j) / ap(ia, j)
      den(j) = 1 / (1 + z(ia, j) + g(j) * z(ib, j))
    end do
  end subroutine pf_factor_lines_i

  !> Solve one factored line (n entries; aw, c, inv, z are that line's entries, any stride).
  pure subroutine pf_line_solve(periodic, n, aw, c, inv, z, g, den, rhs, x)
    logical, intent(in) :: periodic
    integer(ik), intent(in) :: n
    real(wp), intent(in) :: aw(:), c(:), inv(:), z(:), rhs(:)
    real(wp), intent(in) :: g, den
    real(wp), intent(inout) :: x(:)
    integer(ik) :: k
    real(wp) :: fact
    x(1) = rhs(1) * inv(1)
    do k = 2, n
      x(k) = (rhs(k) + aw(k) * x(k - 1)) * inv(k)
    end do
    do k = n - 1, 1, -1
      x(k) = x(k) - c(k) * x(k + 1)
    end do
    if (periodic) then
      fact = (x(1) + g * x(n)) * den
      do k = 1, n
        x(k) = x(k) - fact * z(k)
      end do
    end if
  end subroutine pf_line_solve
  !> Solve the factored lines along the SECOND index j = ja..jb (factors of pf_factor_lines_j) for the
  !> lines i = ia, ia + istep, ..., ib at once: the inner loop runs across the lines, so the
  !> latency-bound substitution chains of independent lines overlap (zebra line Gauss-Seidel).
  !> r: right-hand sides, x: solutions (only the selected lines are read or written).
  pure subroutine pf_solve_lines_j(periodic, ia, ib, istep, ja, jb, aw, c, inv, z, g, den, r, x)
    logical, intent(in) :: periodic
    integer(ik), intent(in) :: ia, ib, istep, ja, jb
    real(wp), intent(in) :: aw(0:, 0:), c(0:, 0:), inv(0:, 0:), z(0:, 0:), g(0:), den(0:), r(0:, 0:)
    real(wp), intent(inout) :: x(0:, 0:)
    integer(ik) :: i, j
    real(wp) :: fact
    do i = ia, ib, istep
      x(i, ja) = r(i, ja) * inv(i, ja)
    end do
    do j = ja + 1, jb
      do i = ia, ib, istep
        x(i, j) = (r(i, j) + aw(i, j) * x(i, j - 1)) * inv(i, j)
      end do
    end do
    do j = jb - 1, ja, -1
      do i = ia, ib, istep
        x(i, j) = x(i, j) - c(i, j) * x(i, j + 1)
      end do
    end do
    if (.not. periodic) return
    do i = ia, ib, istep
      fact = (x(i, ja) + g(i) * x(i, jb)) * den(i)
      do j = ja, jb
        x(i, j) = x(i, j) - fact * z(i, j)
      end do
    end do
  end subroutine pf_solve_lines_j

  !> The same for lines along the FIRST index i = ia..ib (factors of pf_factor_lines_i), lines
  !> j = ja, ja + jstep, ..., jb at once.
  pure subroutine pf_solve_lines_i(periodic, ia, ib, ja, jb, jstep, aw, c, inv, z, g, den, r, x)
    logical, intent(in) :: periodic
    integer(ik), intent(in) :: ia, ib, ja, jb, jstep
    real(wp), intent(in) :: aw(0:, 0:), c(0:, 0:), inv(0:, 0:), z(0:, 0:), g(0:), den(0:), r(0:, 0:)
    real(wp), intent(inout) :: x(0:, 0:)
    integer(ik) :: i, j
    real(wp) :: fact
    do j = ja, jb, jstep
      x(ia, j) = r(ia, j) * inv(ia, j)
    end do
    do i = ia + 1, ib
      do j = ja, jb, jstep
        x(i, j) = (r(i, j) + aw(i, j) * x(i - 1, j)) * inv(i, j)
      end do
    end do
    do i = ib - 1, ia, -1
      do j = ja, jb, jstep
        x(i, j) = x(i, j) - c(i, j) * x(i + 1, j)
      end do
    end do
    if (.not. periodic) return
    do j = ja, jb, jstep
      fact = (x(ia, j) + g(j) * x(ib, j)) * den(j)
      do i = ia, ib
        x(i, j) = x(i, j) - fact * z(i, j)
      end do
    end do
  end subroutine pf_solve_lines_i
end module pf_tridiagonal
