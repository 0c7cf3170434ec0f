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
!> - source: the caller's force per unit volume on the fluid at the face (= -F_p^f of Eq 2), s - k u with
!>   the linear part k >= 0 (pf_set_momentum_exchange) implicit on the diagonal: a_P += k dV;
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
    integer(ik) :: sweeps = 1 !< momentum sweeps of this solve (momentum_sweeps, or momentum_sweeps_step in a step)
    !> Time-dominated step: each sweep takes only the lines along y (one TDMA per column, the inner loops
    !> along x in memory order) for u and v; the coupling along x is about 1 % of a_P there
    !> (docs/flow_library.md).
    logical :: y_lines_only = .false.
    !> SIMPLEC transient step whose time term dominates (pf_solver, time_dominated): relax_u_step,
    !> momentum_sweeps_step, the predictor and the one-iteration acceptance apply.
    logical :: time_dominated = .false.
  end type pf_time_weights_t

  !> Velocity components (the direction argument of the momentum procedures).
  integer(ik), parameter, public :: PF_COMPONENT_U = 1, PF_COMPONENT_V = 2

  public :: pf_mass_fluxes, pf_cell_divergence, pf_assemble_momentum, pf_factor_momentum, &
            pf_solve_momentum, pf_u_range, pf_v_range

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
  !> outer iteration before pf_assemble_momentum: each divergence enters four faces' stresses.
  subroutine pf_cell_divergence(s)
    type(pf_state_t), intent(inout) :: s
    integer(ik) :: i, j
    do j = 0, s%g%ny + 1
      do i = 0, s%g%nx + 1
        s%divc(i, j) = div(s, i, j)
      end do
    end do
  end subroutine pf_cell_divergence

  !> Assemble the momentum system of component comp (PF_COMPONENT_U: u on the x-faces,
  !> PF_COMPONENT_V: v on the y-faces) on its unknown faces, after pf_cell_divergence; returns the
  !> normalised residual of the current iterate (before relaxation) in res (m/s: max |residual / a_P|).
  !> One procedure for both components: the face stencil is written in the component's own frame,
  !> index kn along its direction (normal to its face) and kt across it, with (kn, kt) = (i, j) for u
  !> and (j, i) for v; fields are read through at() (u: a(kn, kt), v: a(kt, kn)), and the coefficients
  !> are stored under their geographic names (ae, aw along x; an, as along y) for the line solvers.
  !> The loops run with i innermost for both components (the memory order of every array).
  subroutine pf_assemble_momentum(s, comp, fu, fv, tw, res)
    type(pf_state_t), intent(inout) :: s
    integer(ik), intent(in) :: comp          !< PF_COMPONENT_U or PF_COMPONENT_V
    real(wp), intent(in) :: fu(0:, 0:), fv(0:, 0:)
    type(pf_time_weights_t), intent(in) :: tw
    real(wp), intent(out) :: res
    if (comp == PF_COMPONENT_U) then
      call assemble_component(s, comp, tw, res, s%mu_sys, s%u, s%v, fu, fv, s%u_old, s%u_old2, s%source_x, &
                              s%exchange_x, .true.)
    else
      call assemble_component(s, comp, tw, res, s%mv_sys, s%v, s%u, fv, fu, s%v_old, s%v_old2, s%source_y, &
                              s%exchange_y, .false.)
    end if
  end subroutine pf_assemble_momentum

  !> m: the system; c: the component, t: the other one; fc, ft: continuity-face mass fluxes along
  !> c's and t's directions; c_old, c_old2: time levels of c; src: the source on c's faces; kex: the
  !> linear exchange coefficient on c's faces (N s/m4).
  subroutine assemble_component(s, comp, tw, res, m, c, t, fc, ft, c_old, c_old2, src, kex, along_x)
    type(pf_state_t), intent(in) :: s
    integer(ik), intent(in) :: comp
    type(pf_time_weights_t), intent(in) :: tw
    real(wp), intent(out) :: res
    type(pf_momentum_system_t), intent(inout) :: m
    real(wp), intent(in) :: c(0:, 0:), t(0:, 0:), fc(0:, 0:), ft(0:, 0:), c_old(0:, 0:), c_old2(0:, 0:), &
                            src(0:, 0:), kex(0:, 0:)
    logical, intent(in) :: along_x         !< true for u (direction of the component = x)
    integer(ik) :: nn, nt, i, j, ilo, ihi, jlo, jhi, kn, kt, knp, knm, ktp, ktm, knpp, knmm, ktpp, ktmm
    integer(ik) :: side_tp, side_tm
    logical :: pn, pt, vanleer, eps_pressure, simplec
    real(wp) :: hn, ht, dv, rho, mu, fnp, fnm, ftp, ftm, dnp, dnm, dtp, dtm, epsf, df, fp, alpha, beta, &
                anp, anm, atp, atm, ap, b, corr, r, tnp, tnm, ttp, ttm, relax, inv_hn, mu_ht_hn, mu_hn_ht, &
                inv_ap, inv_relax, time_coef, drive_dv, gravity, cp
    dv = s%g%dx_m * s%g%dy_m
    rho = s%rho_kg_per_m3; mu = s%mu_Pa_s; relax = tw%relax_u
    if (along_x) then
      nn = s%g%nx; nt = s%g%ny; hn = s%g%dx_m; ht = s%g%dy_m
      pn = s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC; pt = s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC
      side_tp = PF_SIDE_YHIGH; side_tm = PF_SIDE_YLOW; gravity = s%gravity_m_per_s2(1)
      call pf_u_range(s, ilo, ihi); jlo = 1; jhi = nt
    else
      nn = s%g%ny; nt = s%g%nx; hn = s%g%dy_m; ht = s%g%dx_m
      pn = s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC; pt = s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC
      side_tp = PF_SIDE_XHIGH; side_tm = PF_SIDE_XLOW; gravity = s%gravity_m_per_s2(2)
      call pf_v_range(s, jlo, jhi); ilo = 1; ihi = nt
    end if
    vanleer = s%opt%convection == PF_CONV_VANLEER
    eps_pressure = s%opt%pressure_model == PF_PRESSURE_EPS; simplec = s%opt%algorithm == PF_SIMPLEC
    ! Loop invariants: the face loop then divides only where it must (1/a_P once, SIMPLEC d, van Leer).
    inv_hn = 1 / hn; mu_ht_hn = mu * ht / hn; mu_hn_ht = mu * hn / ht; inv_relax = 1 / relax
    time_coef = tw%c0 * rho * dv * tw%inv_dt
    drive_dv = 0
    if (s%drive_mode /= PF_DRIVE_NONE .and. s%drive_direction == comp) drive_dv = s%drive_gradient_N_per_m3 * dv
    res = 0
    associate (eps => s%eps, p => s%p)
      ! Rows on threads (pf_set_threads): each face writes only its own coefficients, and the
      ! residual is a maximum, so the result does not depend on the thread count.
      !$omp parallel do if (s%threads > 1 .and. (jhi - jlo + 1) * (ihi - ilo + 1) >= 1024) &
      !$omp   num_threads(s%threads) schedule(static) default(shared) reduction(max:res) &
      !$omp   private(i, kn, kt, knp, knm, ktp, ktm, knpp, knmm, ktpp, ktmm, epsf, fnp, fnm, ftp, ftm, &
      !$omp           dnp, dnm, dtp, dtm, anp, anm, atp, atm, df, ap, fp, cp, b, tnp, tnm, ttp, ttm, corr, &
      !$omp           alpha, beta, inv_ap, r)
      do j = jlo, jhi
        do i = ilo, ihi
          if (along_x) then
            kn = i; kt = j
          else
            kn = j; kt = i
          end if
          knp = kn + 1; knm = kn - 1; ktp = kt + 1; ktm = kt - 1
          if (pn) then
            knp = wrap(kn + 1, nn); knm = wrap(kn - 1, nn)
          end if
          if (pt) then
            ktp = wrap(kt + 1, nt); ktm = wrap(kt - 1, nt)
          end if
          ! Face porosity, mass fluxes through the momentum cell (averages of continuity-face fluxes)
          ! and diffusion conductances: plus / minus sides along (n) and across (t) the component.
          epsf = 0.5_wp * (at(eps, kn, kt) + at(eps, kn + 1, kt))
          fnp = 0.5_wp * (at(fc, kn, kt) + at(fc, knp, kt)); fnm = 0.5_wp * (at(fc, kn - 1, kt) + at(fc, kn, kt))
          ftp = 0.5_wp * (at(ft, kn, kt) + at(ft, kn + 1, kt))
          ftm = 0.5_wp * (at(ft, kn, kt - 1) + at(ft, kn + 1, kt - 1))
          dnp = mu_ht_hn * at(eps, kn + 1, kt); dnm = mu_ht_hn * at(eps, kn, kt)
          dtp = mu_hn_ht * corner_at(kn, kt); dtm = mu_hn_ht * corner_at(kn, kt - 1)
          anp = dnp + max(-fnp, 0.0_wp); anm = dnm + max(fnm, 0.0_wp)
          atp = dtp + max(-ftp, 0.0_wp); atm = dtm + max(ftm, 0.0_wp)
          df = fnp - fnm + ftp - ftm
          ap = anp + anm + atp + atm + max(df, 0.0_wp) + time_coef * epsf + at(kex, kn, kt) * dv
          fp = 1; if (eps_pressure) fp = epsf
          cp = at(c, kn, kt)
          b = max(-df, 0.0_wp) * cp &
              + rho * dv * tw%inv_dt * (tw%c1 * 0.5_wp * (at(s%eps_old, kn, kt) + at(s%eps_old, kn + 1, kt)) &
                                        * at(c_old, kn, kt) &
                                      - tw%c2 * 0.5_wp * (at(s%eps_old2, kn, kt) + at(s%eps_old2, kn + 1, kt)) &
                                        * at(c_old2, kn, kt)) &
              - fp * (at(p, kn + 1, kt) - at(p, kn, kt)) * ht &
              + rho * epsf * gravity * dv + at(src, kn, kt) * dv
          b = b + fp * drive_dv
          ! Deferred viscous part: d/dn(eps mu (dc/dn - 2/3 div u)) + d/dt(eps mu dt_comp/dn).
          tnp = at(eps, kn + 1, kt) * mu * ((at(c, knp, kt) - cp) * inv_hn &
                                            - 2.0_wp / 3.0_wp * at(s%divc, kn + 1, kt))
          tnm = at(eps, kn, kt) * mu * ((cp - at(c, kn - 1, kt)) * inv_hn - 2.0_wp / 3.0_wp * at(s%divc, kn, kt))
          ttp = corner_at(kn, kt) * mu * (at(t, kn + 1, kt) - at(t, kn, kt)) * inv_hn
          ttm = corner_at(kn, kt - 1) * mu * (at(t, kn + 1, kt - 1) - at(t, kn, kt - 1)) * inv_hn
          b = b + ((tnp - tnm) * ht + (ttp - ttm) * hn)
          ! Deferred correction to van Leer face values (previous iterate); c is indexed 0..nn along
          ! its direction and 0..nt+1 across it.
          if (vanleer) then
            knpp = kn + 2; knmm = kn - 2
            if (pn) then
              knpp = wrap(kn + 2, nn); knmm = wrap(kn - 2, nn)
            end if
            if (fnp >= 0) then
              corr = vl(at(c, knm, kt), cp, at(c, knp, kt))
            else
              corr = 0; if (pn .or. knpp <= nn) corr = vl(at(c, knpp, kt), at(c, knp, kt), cp)
            end if
            b = b - fnp * corr
            if (fnm >= 0) then
              corr = 0; if (pn .or. knmm >= 0) corr = vl(at(c, knmm, kt), at(c, knm, kt), cp)
            else
              corr = vl(at(c, knp, kt), cp, at(c, knm, kt))
            end if
            b = b + fnm * corr
            ktpp = kt + 2; ktmm = kt - 2
            if (pt) then
              ktpp = wrap(kt + 2, nt); ktmm = wrap(kt - 2, nt)
            end if
            if (ftp >= 0) then
              corr = vl(at(c, kn, ktm), cp, at(c, kn, ktp))
            else
              corr = 0; if (pt .or. ktpp <= nt + 1) corr = vl(at(c, kn, ktpp), at(c, kn, ktp), cp)
            end if
            b = b - ftp * corr
            if (ftm >= 0) then
              corr = 0; if (pt .or. ktmm >= 0) corr = vl(at(c, kn, ktmm), at(c, kn, ktm), cp)
            else
              corr = vl(at(c, kn, ktp), cp, at(c, kn, ktm))
            end if
            b = b + ftm * corr
          end if
          ! Ghost rows across the component (walls, symmetry, inlet, outlet) go into ap and b.
          if (.not. pt) then
            if (kt == nt) then
              call pf_ghost_relation(s, side_tp, alpha, beta)
              ap = ap - alpha * atp; b = b + atp * beta; atp = 0
            end if
            if (kt == 1) then
              call pf_ghost_relation(s, side_tm, alpha, beta)
              ap = ap - alpha * atm; b = b + atm * beta; atm = 0
            end if
          end if
          ! Known boundary faces along the component go into b.
          if (.not. pn) then
            if (kn == nn - 1) then
              b = b + anp * at(c, nn, kt); anp = 0
            end if
            if (kn == 1) then
              b = b + anm * at(c, 0, kt); anm = 0
            end if
          end if
          inv_ap = 1 / ap
          r = (ap * cp - anp * at(c, knp, kt) - anm * at(c, knm, kt) - atp * at(c, kn, ktp) &
               - atm * at(c, kn, ktm) - b) * inv_ap
          res = max(res, abs(r))
          ! Under-relaxation (Patankar): ap/relax c = sum + b + (1-relax)/relax ap c_old.
          m%b(i, j) = b + (1 - relax) / relax * ap * cp
          m%ap(i, j) = ap * inv_relax
          if (along_x) then
            m%ae(i, j) = anp; m%aw(i, j) = anm; m%an(i, j) = atp; m%as(i, j) = atm
          else
            m%an(i, j) = anp; m%as(i, j) = anm; m%ae(i, j) = atp; m%aw(i, j) = atm
          end if
          if (simplec) then
            m%d(i, j) = fp * ht / max(m%ap(i, j) - (anp + anm + atp + atm), 1.0e-12_wp * m%ap(i, j))
          else
            m%d(i, j) = fp * ht / m%ap(i, j)
          end if
          m%dvol(i, j) = fp * dv * relax * inv_ap
        end do
      end do
      !$omp end parallel do
    end associate
  contains
    !> Field value at (kn, kt) of the component's frame: a(kn, kt) for u, a(kt, kn) for v.
    pure real(wp) function at(a, kn_, kt_)
      real(wp), intent(in) :: a(0:, 0:)
      integer(ik), intent(in) :: kn_, kt_
      if (along_x) then
        at = a(kn_, kt_)
      else
        at = a(kt_, kn_)
      end if
    end function at

    !> Porosity at the cell corner after face (kn, kt) across the component (corner is symmetric in i, j).
    pure real(wp) function corner_at(kn_, kt_)
      integer(ik), intent(in) :: kn_, kt_
      if (along_x) then
        corner_at = corner(s%eps, kn_, kt_)
      else
        corner_at = corner(s%eps, kt_, kn_)
      end if
    end function corner_at
  end subroutine assemble_component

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

  !> Unknown faces of component comp (PF_COMPONENT_U: u-faces i = ilo..ihi, j = 1..ny;
  !> PF_COMPONENT_V: v-faces i = 1..nx, j = jlo..jhi).
  pure subroutine component_range(s, comp, ia, ib, ja, jb)
    type(pf_state_t), intent(in) :: s
    integer(ik), intent(in) :: comp
    integer(ik), intent(out) :: ia, ib, ja, jb
    if (comp == PF_COMPONENT_U) then
      call pf_u_range(s, ia, ib); ja = 1; jb = s%g%ny
    else
      call pf_v_range(s, ja, jb); ia = 1; ib = s%g%nx
    end if
  end subroutine component_range

  !> Factor the lines of one momentum system (after its assembly): lines along y (one per unknown
  !> column i) and along x (one per row j), cyclic along a periodic direction. Every later sweep and
  !> every right-hand side reuses these factors, so a sweep costs no division. One procedure for u and
  !> v: the systems share the memory order (first index along x), only the unknown range differs.
  subroutine pf_factor_momentum(s, comp, y_lines_only)
    type(pf_state_t), intent(inout) :: s
    integer(ik), intent(in) :: comp   !< PF_COMPONENT_U or PF_COMPONENT_V
    logical, intent(in) :: y_lines_only  !< factor only the lines along y (see pf_solve_momentum)
    integer(ik) :: ia, ib, ja, jb
    logical :: px, py
    px = s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC; py = s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC
    call component_range(s, comp, ia, ib, ja, jb)
    if (ib < ia .or. jb < ja) return
    if (comp == PF_COMPONENT_U) then
      call factor_system(s%mu_sys)
    else
      call factor_system(s%mv_sys)
    end if
  contains
    subroutine factor_system(m)
      type(pf_momentum_system_t), intent(inout) :: m
      call pf_factor_lines_j(py, ia, ib, ja, jb, m%as, m%ap, m%an, m%yc, m%yinv, m%yz, m%yg, m%yden)
      if (.not. y_lines_only) &
        call pf_factor_lines_i(px, ia, ib, ja, jb, m%aw, m%ap, m%ae, m%xc, m%xinv, m%xz, m%xg, m%xden)
    end subroutine factor_system
  end subroutine pf_factor_momentum

  !> Alternating zebra line Gauss-Seidel on one momentum component (factors of pf_factor_momentum):
  !> first the lines across the component's own direction (u: lines along y, TDMA, exact for a fully
  !> developed channel profile; v: lines along x), then the lines along it; cyclic TDMA along a
  !> periodic direction. Each direction takes its lines in two colours (odd, then even): the lines of
  !> one colour depend only on the other colour, so they are substituted together (pf_solve_lines_*),
  !> their chains overlapping instead of each line waiting for the previous one as in lexicographic
  !> order. With y_lines_only (time-dominated steps) a sweep is the lines along y only, for both
  !> components.
  subroutine pf_solve_momentum(s, comp, sweeps, y_lines_only, rhs, x)
    type(pf_state_t), intent(inout) :: s
    integer(ik), intent(in) :: comp         !< PF_COMPONENT_U or PF_COMPONENT_V
    integer(ik), intent(in) :: sweeps
    logical, intent(in) :: y_lines_only     !< each sweep: only the lines along y (factors of the same flag)
    real(wp), intent(in) :: rhs(0:, 0:)     !< right-hand side on the component's faces (its system's b, or a response source)
    real(wp), intent(inout) :: x(0:, 0:)    !< solution in the component's face layout, updated in place
    integer(ik) :: nx, ny, k, ia, ib, ja, jb
    logical :: px, py
    nx = s%g%nx; ny = s%g%ny
    px = s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC; py = s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC
    call component_range(s, comp, ia, ib, ja, jb)
    if (ib < ia .or. jb < ja) return
    do k = 1, sweeps
      if (y_lines_only) then
        if (comp == PF_COMPONENT_U) then
          call sweep_lines_j(s%mu_sys)
        else
          call sweep_lines_j(s%mv_sys)
        end if
      else if (comp == PF_COMPONENT_U) then
        call sweep_lines_j(s%mu_sys)
        call sweep_lines_i(s%mu_sys)
      else
        call sweep_lines_i(s%mv_sys)
        call sweep_lines_j(s%mv_sys)
      end if
    end do
  contains
    !> Lines along y in two colours of i; then the periodic images.
    subroutine sweep_lines_j(m)
      type(pf_momentum_system_t), intent(inout) :: m
      integer(ik) :: i, j, ie, iw, colour
      do colour = 0, 1
        do j = ja, jb
          do i = ia + colour, ib, 2
            ie = i + 1; iw = i - 1
            if (px) then
              ie = wrap(i + 1, nx); iw = wrap(i - 1, nx)
            end if
            m%r2(i, j) = rhs(i, j) + m%ae(i, j) * x(ie, j) + m%aw(i, j) * x(iw, j)
          end do
        end do
        call pf_solve_lines_j(py, ia + colour, ib, 2_ik, ja, jb, m%as, m%yc, m%yinv, m%yz, m%yg, m%yden, m%r2, x)
      end do
      call refresh_images()
    end subroutine sweep_lines_j

    !> Lines along x in two colours of j; then the periodic images.
    subroutine sweep_lines_i(m)
      type(pf_momentum_system_t), intent(inout) :: m
      integer(ik) :: i, j, jn, js, colour
      do colour = 0, 1
        do j = ja + colour, jb, 2
          jn = j + 1; js = j - 1
          if (py) then
            jn = wrap(j + 1, ny); js = wrap(j - 1, ny)
          end if
          do i = ia, ib
            m%r2(i, j) = rhs(i, j) + m%an(i, j) * x(i, jn) + m%as(i, j) * x(i, js)
          end do
        end do
        call pf_solve_lines_i(px, ia, ib, ja + colour, jb, 2_ik, m%aw, m%xc, m%xinv, m%xz, m%xg, m%xden, m%r2, x)
      end do
      call refresh_images()
    end subroutine sweep_lines_i

    !> Periodic images: along the component's own direction face 0 is face n; across it the ghost
    !> rows (u) or columns (v) 0 and n+1 copy n and 1. (The sweeps read neighbours through wrap, so
    !> the images only keep the array consistent for the callers.)
    subroutine refresh_images()
      if (comp == PF_COMPONENT_U) then
        if (px) x(0, :) = x(nx, :)
        if (py) then
          x(:, 0) = x(:, ny); x(:, ny + 1) = x(:, 1)
        end if
      else
        if (py) x(:, 0) = x(:, ny)
        if (px) then
          x(0, :) = x(nx, :); x(nx + 1, :) = x(1, :)
        end if
      end if
    end subroutine refresh_images
  end subroutine pf_solve_momentum
end module pf_momentum
