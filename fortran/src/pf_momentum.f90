!> Momentum equations of the volume-averaged Navier-Stokes equations (paper Eq 2) on the MAC grid:
!>   d(rho eps u)/dt + div(rho eps u u) = -grad P - F_p^f + div(eps tau) + rho eps g,
!> finite volumes around each u-face and v-face. Choices (docs/flow_library.md):
!> - convection: first-order upwind in the matrix (bounded, diagonally dominant) plus a deferred
!>   correction to the van Leer TVD face value (second order where smooth, bounded at extrema);
!>   the momentum-cell mass fluxes are averages of the continuity-face fluxes rho eps u A, so each
!>   momentum cell conserves mass as well as its two continuity cells do;
!> - viscous stress: tau = mu (grad u + grad u^T - 2/3 div u I); the part eps mu grad u is implicit,
!>   the transpose and dilatation parts (non-zero where eps varies, Eq 1) are deferred;
!> - pressure: -grad P as written in Eq 2, or -eps grad P (model A) by option;
!> - source: the caller's force per unit volume on the fluid at the face (= -F_p^f of Eq 2);
!> - time: implicit Euler or BDF2 on rho eps u (c0, c1, c2 below), none for a steady solve.
module pf_momentum
  use pf_kinds, only: wp, ik
  use pf_options, only: PF_BC_PERIODIC, PF_SIMPLEC, PF_CONV_VANLEER, PF_PRESSURE_EPS, PF_DRIVE_NONE, &
                        PF_SIDE_XLOW, PF_SIDE_XHIGH, PF_SIDE_YLOW, PF_SIDE_YHIGH
  use pf_state, only: pf_state_t, pf_momentum_system_t
  use pf_boundary, only: pf_ghost_relation
  use pf_tridiagonal, only: pf_factor_lines_i, pf_factor_lines_j, pf_solve_lines_i, pf_solve_lines_j
  implicit none
  private

  !> Time-derivative weights: d(phi)/dt ~ inv_dt (c0 phi^{n+1} - c1 phi^n + c2 phi^{n-1}).
  type, public :: pf_time_weights_t
    real(wp) :: inv_dt = 0, c0 = 1, c1 = 1, c2 = 0
    real(wp) :: relax_u = 1   !< velocity under-relaxation of this solve (relax_u, or relax_u_step in a step)
  end type pf_time_weights_t

  public :: pf_mass_fluxes, pf_cell_divergence, pf_assemble_u, pf_assemble_v, pf_factor_u, pf_factor_v, pf_solve_u, pf_solve_v, &
            pf_u_range, pf_v_range

contains

  !> Unknown u-faces: i = ilo..ihi (all rows j = 1..ny).
  pure subroutine pf_u_range(s, ilo, ihi)
    type(pf_state_t), intent(in) :: s
    integer(ik), intent(out) :: ilo, ihi
    ilo = 1
    ihi = merge(s%g%nx, s%g%nx - 1, s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC)
  end subroutine pf_u_range

  !> Unknown v-faces: j = jlo..jhi (all columns i = 1..nx).
  pure subroutine pf_v_range(s, jlo, jhi)
    type(pf_state_t), intent(in) :: s
    integer(ik), intent(out) :: jlo, jhi
    jlo = 1
    jhi = merge(s%g%ny, s%g%ny - 1, s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC)
  end subroutine pf_v_range

  !> Continuity-face mass fluxes per unit depth (kg/(m s)): fu = rho eps_f u dy, fv = rho eps_f v dx.
  pure subroutine pf_mass_fluxes(s, fu, fv)
    type(pf_state_t), intent(in) :: s
    real(wp), intent(out) :: fu(0:, 0:), fv(0:, 0:)   !< (0:nx, 0:ny+1), (0:nx+1, 0:ny)
    integer(ik) :: nx, ny, i, j
    nx = s%g%nx; ny = s%g%ny
    do j = 0, ny + 1
      do i = 0, nx
        fu(i, j) = s%rho_kg_per_m3 * 0.5_wp * (s%eps(i, j) + s%eps(i + 1, j)) * s%u(i, j) * s%g%dy_m
      end do
    end do
    do j = 0, ny
      do i = 0, nx + 1
        fv(i, j) = s%rho_kg_per_m3 * 0.5_wp * (s%eps(i, j) + s%eps(i, j + 1)) * s%v(i, j) * s%g%dx_m
      end do
    end do
  end subroutine pf_mass_fluxes

  !> van Leer TVD correction of the upwind face value: phi_f = c + vl(up, c, d), with up the
  !> upwind-upwind, c the upwind, d the downwind value. Harmonic-mean form: no division by zero.
  pure real(wp) function vl(up, c, d)
    real(wp), intent(in) :: up, c, d
    real(wp) :: r1, r2
    r1 = c - up; r2 = d - c
    if (r1 * r2 > 0) then
      vl = r1 * r2 / (r1 + r2)
    else
      vl = 0
    end if
  end function vl

  !> Periodic index: k in [-1, n + 2] (at most two cells beyond either end, n >= 3) mapped into 1..n.
  !> A compare instead of modulo (an integer division), as it runs once per face and neighbour.
  pure integer(ik) function wrap(k, n)
    integer(ik), intent(in) :: k, n
    wrap = k
    if (k < 1) then
      wrap = k + n
    else if (k > n) then
      wrap = k - n
    end if
  end function wrap

  !> Cell divergence of the current (u, v) on every cell and ghost, into s%divc (by div below), once per
  !> outer iteration before pf_assemble_u / pf_assemble_v: each divergence enters four faces' stresses.
  subroutine pf_cell_divergence(s)
    type(pf_state_t), intent(inout) :: s
    integer(ik) :: i, j
    do j = 0, s%g%ny + 1
      do i = 0, s%g%nx + 1
        s%divc(i, j) = div(s, i, j)
      end do
    end do
  end subroutine pf_cell_divergence

  !> Assemble the u-momentum system on the unknown u-faces (after pf_cell_divergence); returns the normalised residual of the
  !> current u (before relaxation) in res (m/s: max |residual / a_P|).
  subroutine pf_assemble_u(s, fu, fv, tw, res)
    type(pf_state_t), intent(inout) :: s
    real(wp), intent(in) :: fu(0:, 0:), fv(0:, 0:)
    type(pf_time_weights_t), intent(in) :: tw
    real(wp), intent(out) :: res
    integer(ik) :: nx, ny, i, j, ilo, ihi, ie, iw, iee, iww, jn, js, jnn, jss, ce
    logical :: px, py, vanleer, eps_pressure, simplec
    real(wp) :: dx, dy, dv, rho, mu, fe, fw, fn, fs, de, dw, dn, ds, epsf, df, fp, alpha, beta, &
                ae, aw, an, as, ap, b, corr, r, tn_e, tn_w, ts_n, ts_s, relax, inv_dx, inv_dy, mdydx, mdxdy, &
                inv_ap, inv_relax, time_coef, drive_dv
    nx = s%g%nx; ny = s%g%ny; dx = s%g%dx_m; dy = s%g%dy_m; dv = dx * dy
    rho = s%rho_kg_per_m3; mu = s%mu_Pa_s; relax = tw%relax_u
    px = s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC; py = s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC
    vanleer = s%opt%convection == PF_CONV_VANLEER
    eps_pressure = s%opt%pressure_model == PF_PRESSURE_EPS; simplec = s%opt%algorithm == PF_SIMPLEC
    ! Loop invariants: the face loop then divides only where it must (1/a_P once, SIMPLEC d, van Leer).
    inv_dx = 1 / dx; inv_dy = 1 / dy; mdydx = mu * dy / dx; mdxdy = mu * dx / dy; inv_relax = 1 / relax
    time_coef = tw%c0 * rho * dv * tw%inv_dt
    drive_dv = 0
    if (s%drive_mode /= PF_DRIVE_NONE .and. s%drive_direction == 1) drive_dv = s%drive_gradient_N_per_m3 * dv
    call pf_u_range(s, ilo, ihi)
    res = 0
    associate (u => s%u, v => s%v, eps => s%eps, p => s%p, m => s%mu_sys)
      do j = 1, ny
        jn = j + 1; js = j - 1
        if (py) then
          jn = wrap(j + 1, ny); js = wrap(j - 1, ny)
        end if
        do i = ilo, ihi
          ie = i + 1; iw = i - 1
          if (px) then
            ie = wrap(i + 1, nx); iw = wrap(i - 1, nx)
          end if
          ce = i + 1                       ! cell east of the face (ghost nx+1 is the periodic copy)
          epsf = 0.5_wp * (eps(i, j) + eps(i + 1, j))
          fe = 0.5_wp * (fu(i, j) + fu(ie, j)); fw = 0.5_wp * (fu(i - 1, j) + fu(i, j))
          fn = 0.5_wp * (fv(i, j) + fv(i + 1, j)); fs = 0.5_wp * (fv(i, j - 1) + fv(i + 1, j - 1))
          de = mdydx * eps(ce, j); dw = mdydx * eps(i, j)
          dn = mdxdy * corner(eps, i, j); ds = mdxdy * corner(eps, i, j - 1)
          ae = de + max(-fe, 0.0_wp); aw = dw + max(fw, 0.0_wp)
          an = dn + max(-fn, 0.0_wp); as = ds + max(fs, 0.0_wp)
          df = fe - fw + fn - fs
          ap = ae + aw + an + as + max(df, 0.0_wp) + time_coef * epsf
          fp = 1; if (eps_pressure) fp = epsf
          b = max(-df, 0.0_wp) * u(i, j) &
              + rho * dv * tw%inv_dt * (tw%c1 * 0.5_wp * (s%eps_old(i, j) + s%eps_old(i + 1, j)) * s%u_old(i, j) &
                                      - tw%c2 * 0.5_wp * (s%eps_old2(i, j) + s%eps_old2(i + 1, j)) * s%u_old2(i, j)) &
              - fp * (p(i + 1, j) - p(i, j)) * dy &
              + rho * epsf * s%gravity_m_per_s2(1) * dv + s%source_x(i, j) * dv
          b = b + fp * drive_dv
          ! Deferred viscous part: d/dx(eps mu (du/dx - 2/3 div u)) + d/dy(eps mu dv/dx).
          tn_e = eps(ce, j) * mu * ((u(ie, j) - u(i, j)) * inv_dx - 2.0_wp / 3.0_wp * s%divc(ce, j))
          tn_w = eps(i, j) * mu * ((u(i, j) - u(i - 1, j)) * inv_dx - 2.0_wp / 3.0_wp * s%divc(i, j))
          ts_n = corner(eps, i, j) * mu * (v(i + 1, j) - v(i, j)) * inv_dx
          ts_s = corner(eps, i, j - 1) * mu * (v(i + 1, j - 1) - v(i, j - 1)) * inv_dx
          b = b + ((tn_e - tn_w) * dy + (ts_n - ts_s) * dx)
          ! Deferred correction to van Leer face values (previous iterate).
          if (vanleer) then
            iee = i + 2; iww = i - 2
            if (px) then
              iee = wrap(i + 2, nx); iww = wrap(i - 2, nx)
            end if
            if (fe >= 0) then
              corr = vl(u(iw, j), u(i, j), u(ie, j))
            else
              corr = 0; if (px .or. iee <= nx) corr = vl(u(iee, j), u(ie, j), u(i, j))
            end if
            b = b - fe * corr
            if (fw >= 0) then
              corr = 0; if (px .or. iww >= 0) corr = vl(u(iww, j), u(iw, j), u(i, j))
            else
              corr = vl(u(ie, j), u(i, j), u(iw, j))
            end if
            b = b + fw * corr
            jnn = j + 2; jss = j - 2
            if (py) then
              jnn = wrap(j + 2, ny); jss = wrap(j - 2, ny)
            end if
            if (fn >= 0) then
              corr = vl(u(i, js), u(i, j), u(i, jn))
            else
              corr = 0; if (py .or. jnn <= ny + 1) corr = vl(u(i, jnn), u(i, jn), u(i, j))
            end if
            b = b - fn * corr
            if (fs >= 0) then
              corr = 0; if (py .or. jss >= 0) corr = vl(u(i, jss), u(i, js), u(i, j))
            else
              corr = vl(u(i, jn), u(i, j), u(i, js))
            end if
            b = b + fs * corr
          end if
          ! Ghost rows (walls, symmetry, inlet, outlet in y) go into ap and b.
          if (.not. py) then
            if (j == ny) then
              call pf_ghost_relation(s, PF_SIDE_YHIGH, alpha, beta)
              ap = ap - alpha * an; b = b + an * beta; an = 0
            end if
            if (j == 1) then
              call pf_ghost_relation(s, PF_SIDE_YLOW, alpha, beta)
              ap = ap - alpha * as; b = b + as * beta; as = 0
            end if
          end if
          ! Known boundary faces in x go into b.
          if (.not. px) then
            if (i == nx - 1) then
              b = b + ae * u(nx, j); ae = 0
            end if
            if (i == 1) then
              b = b + aw * u(0, j); aw = 0
            end if
          end if
          inv_ap = 1 / ap
          r = (ap * u(i, j) - ae * u(ie, j) - aw * u(iw, j) - an * u(i, jn) - as * u(i, js) - b) * inv_ap
          res = max(res, abs(r))
          ! Under-relaxation (Patankar): ap/relax u = sum + b + (1-relax)/relax ap u_old.
          m%b(i, j) = b + (1 - relax) / relax * ap * u(i, j)
          m%ap(i, j) = ap * inv_relax
          m%ae(i, j) = ae; m%aw(i, j) = aw; m%an(i, j) = an; m%as(i, j) = as
          if (simplec) then
            m%d(i, j) = fp * dy / max(m%ap(i, j) - (ae + aw + an + as), 1.0e-12_wp * m%ap(i, j))
          else
            m%d(i, j) = fp * dy / m%ap(i, j)
          end if
          m%dvol(i, j) = fp * dv * relax * inv_ap
        end do
      end do
    end associate
  end subroutine pf_assemble_u

  !> Assemble the v-momentum system (the mirror of pf_assemble_u with x and y exchanged).
  subroutine pf_assemble_v(s, fu, fv, tw, res)
    type(pf_state_t), intent(inout) :: s
    real(wp), intent(in) :: fu(0:, 0:), fv(0:, 0:)
    type(pf_time_weights_t), intent(in) :: tw
    real(wp), intent(out) :: res
    integer(ik) :: nx, ny, i, j, jlo, jhi, jn, js, jnn, jss, ie, iw, iee, iww, cn
    logical :: px, py, vanleer, eps_pressure, simplec
    real(wp) :: dx, dy, dv, rho, mu, fe, fw, fn, fs, de, dw, dn, ds, epsf, df, fp, alpha, beta, &
                ae, aw, an, as, ap, b, corr, r, tn_n, tn_s, ts_e, ts_w, relax, inv_dx, inv_dy, mdydx, mdxdy, &
                inv_ap, inv_relax, time_coef, drive_dv
    nx = s%g%nx; ny = s%g%ny; dx = s%g%dx_m; dy = s%g%dy_m; dv = dx * dy
    rho = s%rho_kg_per_m3; mu = s%mu_Pa_s; relax = tw%relax_u
    px = s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC; py = s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC
    vanleer = s%opt%convection == PF_CONV_VANLEER
    eps_pressure = s%opt%pressure_model == PF_PRESSURE_EPS; simplec = s%opt%algorithm == PF_SIMPLEC
    inv_dx = 1 / dx; inv_dy = 1 / dy; mdydx = mu * dy / dx; mdxdy = mu * dx / dy; inv_relax = 1 / relax
    time_coef = tw%c0 * rho * dv * tw%inv_dt
    drive_dv = 0
    if (s%drive_mode /= PF_DRIVE_NONE .and. s%drive_direction == 2) drive_dv = s%drive_gradient_N_per_m3 * dv
    call pf_v_range(s, jlo, jhi)
    res = 0
    associate (u => s%u, v => s%v, eps => s%eps, p => s%p, m => s%mv_sys)
      do j = jlo, jhi
        jn = j + 1; js = j - 1
        if (py) then
          jn = wrap(j + 1, ny); js = wrap(j - 1, ny)
        end if
        cn = j + 1
        do i = 1, nx
          ie = i + 1; iw = i - 1
          if (px) then
            ie = wrap(i + 1, nx); iw = wrap(i - 1, nx)
          end if
          epsf = 0.5_wp * (eps(i, j) + eps(i, j + 1))
          fn = 0.5_wp * (fv(i, j) + fv(i, jn)); fs = 0.5_wp * (fv(i, j - 1) + fv(i, j))
          fe = 0.5_wp * (fu(i, j) + fu(i, j + 1)); fw = 0.5_wp * (fu(i - 1, j) + fu(i - 1, j + 1))
          dn = mdxdy * eps(i, cn); ds = mdxdy * eps(i, j)
          de = mdydx * corner(eps, i, j); dw = mdydx * corner(eps, i - 1, j)
          ae = de + max(-fe, 0.0_wp); aw = dw + max(fw, 0.0_wp)
          an = dn + max(-fn, 0.0_wp); as = ds + max(fs, 0.0_wp)
          df = fe - fw + fn - fs
          ap = ae + aw + an + as + max(df, 0.0_wp) + time_coef * epsf
          fp = 1; if (eps_pressure) fp = epsf
          b = max(-df, 0.0_wp) * v(i, j) &
              + rho * dv * tw%inv_dt * (tw%c1 * 0.5_wp * (s%eps_old(i, j) + s%eps_old(i, j + 1)) * s%v_old(i, j) &
                                      - tw%c2 * 0.5_wp * (s%eps_old2(i, j) + s%eps_old2(i, j + 1)) * s%v_old2(i, j)) &
              - fp * (p(i, j + 1) - p(i, j)) * dx &
              + rho * epsf * s%gravity_m_per_s2(2) * dv + s%source_y(i, j) * dv
          b = b + fp * drive_dv
          ! Deferred viscous part: d/dy(eps mu (dv/dy - 2/3 div u)) + d/dx(eps mu du/dy).
          tn_n = eps(i, cn) * mu * ((v(i, jn) - v(i, j)) * inv_dy - 2.0_wp / 3.0_wp * s%divc(i, cn))
          tn_s = eps(i, j) * mu * ((v(i, j) - v(i, j - 1)) * inv_dy - 2.0_wp / 3.0_wp * s%divc(i, j))
          ts_e = corner(eps, i, j) * mu * (u(i, j + 1) - u(i, j)) * inv_dy
          ts_w = corner(eps, i - 1, j) * mu * (u(i - 1, j + 1) - u(i - 1, j)) * inv_dy
          b = b + ((tn_n - tn_s) * dx + (ts_e - ts_w) * dy)
          if (vanleer) then
            jnn = j + 2; jss = j - 2
            if (py) then
              jnn = wrap(j + 2, ny); jss = wrap(j - 2, ny)
            end if
            if (fn >= 0) then
              corr = vl(v(i, js), v(i, j), v(i, jn))
            else
              corr = 0; if (py .or. jnn <= ny) corr = vl(v(i, jnn), v(i, jn), v(i, j))
            end if
            b = b - fn * corr
            if (fs >= 0) then
              corr = 0; if (py .or. jss >= 0) corr = vl(v(i, jss), v(i, js), v(i, j))
            else
              corr = vl(v(i, jn), v(i, j), v(i, js))
            end if
            b = b + fs * corr
            iee = i + 2; iww = i - 2
            if (px) then
              iee = wrap(i + 2, nx); iww = wrap(i - 2, nx)
            end if
            if (fe >= 0) then
              corr = vl(v(iw, j), v(i, j), v(ie, j))
            else
              corr = 0; if (px .or. iee <= nx + 1) corr = vl(v(iee, j), v(ie, j), v(i, j))
            end if
            b = b - fe * corr
            if (fw >= 0) then
              corr = 0; if (px .or. iww >= 0) corr = vl(v(iww, j), v(iw, j), v(i, j))
            else
              corr = vl(v(ie, j), v(i, j), v(iw, j))
            end if
            b = b + fw * corr
          end if
          if (.not. px) then
            if (i == nx) then
              call pf_ghost_relation(s, PF_SIDE_XHIGH, alpha, beta)
              ap = ap - alpha * ae; b = b + ae * beta; ae = 0
            end if
            if (i == 1) then
              call pf_ghost_relation(s, PF_SIDE_XLOW, alpha, beta)
              ap = ap - alpha * aw; b = b + aw * beta; aw = 0
            end if
          end if
          if (.not. py) then
            if (j == ny - 1) then
              b = b + an * v(i, ny); an = 0
            end if
            if (j == 1) then
              b = b + as * v(i, 0); as = 0
            end if
          end if
          inv_ap = 1 / ap
          r = (ap * v(i, j) - ae * v(ie, j) - aw * v(iw, j) - an * v(i, jn) - as * v(i, js) - b) * inv_ap
          res = max(res, abs(r))
          m%b(i, j) = b + (1 - relax) / relax * ap * v(i, j)
          m%ap(i, j) = ap * inv_relax
          m%ae(i, j) = ae; m%aw(i, j) = aw; m%an(i, j) = an; m%as(i, j) = as
          if (simplec) then
            m%d(i, j) = fp * dx / max(m%ap(i, j) - (ae + aw + an + as), 1.0e-12_wp * m%ap(i, j))
          else
            m%d(i, j) = fp * dx / m%ap(i, j)
          end if
          m%dvol(i, j) = fp * dv * relax * inv_ap
        end do
      end do
    end associate
  end subroutine pf_assemble_v

  !> Porosity at the cell corner (i dx, j dy): mean of the four cells around it (ghosts included).
  pure real(wp) function corner(eps, i, j)
    real(wp), intent(in) :: eps(0:, 0:)
    integer(ik), intent(in) :: i, j
    corner = 0.25_wp * (eps(i, j) + eps(i + 1, j) + eps(i, j + 1) + eps(i + 1, j + 1))
  end function corner

  !> Velocity divergence of cell (i, j) (1/s); i may be the ghost nx+1 of a periodic x (its copy is used).
  pure real(wp) function div(s, i, j)
    type(pf_state_t), intent(in) :: s
    integer(ik), intent(in) :: i, j
    integer(ik) :: ii, jj
    ii = i; jj = j
    if (s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC) ii = wrap(i, s%g%nx)
    if (s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC) jj = wrap(j, s%g%ny)
    if (ii < 1 .or. ii > s%g%nx .or. jj < 1 .or. jj > s%g%ny) then
      div = 0    ! ghost cell of a non-periodic side: no stress term is taken from it
    else
      div = (s%u(ii, jj) - s%u(ii - 1, jj)) / s%g%dx_m + (s%v(ii, jj) - s%v(ii, jj - 1)) / s%g%dy_m
    end if
  end function div

  !> Factor the lines of the u system (after pf_assemble_u): lines along y (one per unknown column i)
  !> and along x (one per row j), cyclic along a periodic direction. Every later sweep and every
  !> right-hand side reuses these factors, so a sweep costs no division.
  subroutine pf_factor_u(s)
    type(pf_state_t), intent(inout) :: s
    integer(ik) :: ny, ilo, ihi
    logical :: px, py
    ny = s%g%ny
    px = s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC; py = s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC
    call pf_u_range(s, ilo, ihi)
    if (ihi < ilo) return
    associate (m => s%mu_sys)
      call pf_factor_lines_j(py, ilo, ihi, 1_ik, ny, m%as, m%ap, m%an, m%yc, m%yinv, m%yz, m%yg, m%yden)
      call pf_factor_lines_i(px, ilo, ihi, 1_ik, ny, m%aw, m%ap, m%ae, m%xc, m%xinv, m%xz, m%xg, m%xden)
    end associate
  end subroutine pf_factor_u

  !> Factor the lines of the v system (after pf_assemble_v): along x (rows j), then along y (columns i).
  subroutine pf_factor_v(s)
    type(pf_state_t), intent(inout) :: s
    integer(ik) :: nx, jlo, jhi
    logical :: px, py
    nx = s%g%nx
    px = s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC; py = s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC
    call pf_v_range(s, jlo, jhi)
    if (jhi < jlo) return
    associate (m => s%mv_sys)
      call pf_factor_lines_i(px, 1_ik, nx, jlo, jhi, m%aw, m%ap, m%ae, m%xc, m%xinv, m%xz, m%xg, m%xden)
      call pf_factor_lines_j(py, 1_ik, nx, jlo, jhi, m%as, m%ap, m%an, m%yc, m%yinv, m%yz, m%yg, m%yden)
    end associate
  end subroutine pf_factor_v

  !> Alternating zebra line Gauss-Seidel on u: lines along y (TDMA, exact for a fully developed channel
  !> profile), then lines along x; cyclic TDMA along a periodic direction. Each direction takes its
  !> lines in two colours (odd, then even): the lines of one colour depend only on the other colour, so
  !> they are substituted together (pf_solve_lines_*), their chains overlapping instead of each line
  !> waiting for the previous one as in lexicographic order. Uses the factors of pf_factor_u (call it
  !> after every assembly).
  subroutine pf_solve_u(s, sweeps, rhs, u)
    type(pf_state_t), intent(inout) :: s
    integer(ik), intent(in) :: sweeps
    real(wp), intent(in) :: rhs(0:, 0:)     !< right-hand side on the u-faces (s%mu_sys%b, or a response source)
    real(wp), intent(inout) :: u(0:, 0:)    !< u-shaped solution, updated in place
    integer(ik) :: nx, ny, i, j, k, ilo, ihi, ie, iw, jn, js, colour
    logical :: px, py
    nx = s%g%nx; ny = s%g%ny
    px = s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC; py = s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC
    call pf_u_range(s, ilo, ihi)
    if (ihi < ilo) return
    associate (m => s%mu_sys)
      do k = 1, sweeps
        do colour = 0, 1
          do j = 1, ny
            do i = ilo + colour, ihi, 2
              ie = i + 1; iw = i - 1
              if (px) then
                ie = wrap(i + 1, nx); iw = wrap(i - 1, nx)
              end if
              m%r2(i, j) = rhs(i, j) + m%ae(i, j) * u(ie, j) + m%aw(i, j) * u(iw, j)
            end do
          end do
          call pf_solve_lines_j(py, ilo + colour, ihi, 2_ik, 1_ik, ny, m%as, m%yc, m%yinv, m%yz, m%yg, m%yden, &
                                m%r2, u)
        end do
        if (px) u(0, 1:ny) = u(nx, 1:ny)
        do colour = 0, 1
          do j = 1 + colour, ny, 2
            jn = j + 1; js = j - 1
            if (py) then
              jn = wrap(j + 1, ny); js = wrap(j - 1, ny)
            end if
            do i = ilo, ihi
              m%r2(i, j) = rhs(i, j) + m%an(i, j) * u(i, jn) + m%as(i, j) * u(i, js)
            end do
          end do
          call pf_solve_lines_i(px, ilo, ihi, 1_ik + colour, ny, 2_ik, m%aw, m%xc, m%xinv, m%xz, m%xg, m%xden, &
                                m%r2, u)
        end do
        if (px) u(0, :) = u(nx, :)
        if (py) then
          u(:, 0) = u(:, ny); u(:, ny + 1) = u(:, 1)
        end if
      end do
    end associate
  end subroutine pf_solve_u

  !> Alternating zebra line Gauss-Seidel on v: lines along x, then along y (factors of pf_factor_v).
  subroutine pf_solve_v(s, sweeps, rhs, v)
    type(pf_state_t), intent(inout) :: s
    integer(ik), intent(in) :: sweeps
    real(wp), intent(in) :: rhs(0:, 0:)     !< right-hand side on the v-faces
    real(wp), intent(inout) :: v(0:, 0:)    !< v-shaped solution, updated in place
    integer(ik) :: nx, ny, i, j, k, jlo, jhi, ie, iw, jn, js, colour
    logical :: px, py
    nx = s%g%nx; ny = s%g%ny
    px = s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC; py = s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC
    call pf_v_range(s, jlo, jhi)
    if (jhi < jlo) return
    associate (m => s%mv_sys)
      do k = 1, sweeps
        do colour = 0, 1
          do j = jlo + colour, jhi, 2
            jn = j + 1; js = j - 1
            if (py) then
              jn = wrap(j + 1, ny); js = wrap(j - 1, ny)
            end if
            do i = 1, nx
              m%r2(i, j) = rhs(i, j) + m%an(i, j) * v(i, jn) + m%as(i, j) * v(i, js)
            end do
          end do
          call pf_solve_lines_i(px, 1_ik, nx, jlo + colour, jhi, 2_ik, m%aw, m%xc, m%xinv, m%xz, m%xg, m%xden, &
                                m%r2, v)
        end do
        if (px) then
          v(0, :) = v(nx, :); v(nx + 1, :) = v(1, :)
        end if
        if (py) v(:, 0) = v(:, ny)
        do colour = 0, 1
          do j = jlo, jhi
            do i = 1 + colour, nx, 2
              ie = i + 1; iw = i - 1
              if (px) then
                ie = wrap(i + 1, nx); iw = wrap(i - 1, nx)
              end if
              m%r2(i, j) = rhs(i, j) + m%ae(i, j) * v(ie, j) + m%aw(i, j) * v(iw, j)
            end do
          end do
          call pf_solve_lines_j(py, 1_ik + colour, nx, 2_ik, jlo, jhi, m%as, m%yc, m%yinv, m%yz, m%yg, m%yden, &
                                m%r2, v)
        end do
        if (py) v(:, 0) = v(:, ny)
        if (px) then
          v(0, :) = v(nx, :); v(nx + 1, :) = v(1, :)
        end if
      end do
    end associate
  end subroutine pf_solve_v
end module pf_momentum
