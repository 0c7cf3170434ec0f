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
  use pf_state, only: pf_state_t, pf_momentum_system_t, pf_assembly_work_t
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

  !> The component's frame on the MAC grid for one assembly: unit offsets along the component (ni, nj)
  !> and across it (ti, tj), its unknown faces, the corners of pass B and the loop constants.
  type :: frame_t
    integer(ik) :: nx, ny, ni, nj, ti, tj, ilo, ihi, jlo, jhi, ia, ib, ja, jb
    real(wp) :: hn, ht, dv, rho, mu, inv_hn, mu_ht_hn, mu_hn_ht, relax, inv_relax, keep_relax, time_coef, &
                rho_dv_inv_dt, c1, c2, drive_dv, gravity
    !> The options as weights 0 or 1 (exact: x * 1 + 0 = x, x * 0 + 1 = 1), so that the loops have no branch.
    real(wp) :: vanleer_on, eps_pressure_on, simplec_on
  end type frame_t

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
  elemental real(wp) function vl(up, c, d)
    real(wp), intent(in) :: up, c, d
    real(wp) :: r1, r2
    r1 = c - up; r2 = d - c
    ! Branch-free, so that the assembly's loops vectorise (this form does with gfortran 12; one with
    ! sign() does not): where r1 r2 > 0, r1 and r2 have one sign, the sign of r1 + r2, so this is
    ! r1 r2 / (r1 + r2) to the last bit; elsewhere 0 (the denominator kept off zero: below tiny,
    ! r1 r2 underflows to 0).
    vl = max(r1 * r2, 0.0_wp) / max(abs(r1 + r2), tiny(1.0_wp)) * merge(1.0_wp, -1.0_wp, r1 > 0)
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
  !> One procedure for both components (assemble_component below): the stencil is written once, the
  !> component's direction entering as unit offsets, and the coefficients are stored under their
  !> geographic names (ae, aw along x; an, as along y) for the line solvers.
  subroutine pf_assemble_momentum(s, comp, fu, fv, tw, res)
    type(pf_state_t), intent(inout) :: s
    integer(ik), intent(in) :: comp          !< PF_COMPONENT_U or PF_COMPONENT_V
    real(wp), intent(in), contiguous :: fu(0:, 0:), fv(0:, 0:)   !< (s%fu, s%fv: no copy is made)
    type(pf_time_weights_t), intent(in) :: tw
    real(wp), intent(out) :: res
    if (comp == PF_COMPONENT_U) then
      call assemble_component(s, tw, res, s%mu_sys, s%assembly, s%u, s%v, fu, fv, s%u_old, s%u_old2, s%source_x, &
                              s%exchange_x, s%mu_sys%ae, s%mu_sys%aw, s%mu_sys%an, s%mu_sys%as, .true.)
    else
      call assemble_component(s, tw, res, s%mv_sys, s%assembly, s%v, s%u, fv, fu, s%v_old, s%v_old2, s%source_y, &
                              s%exchange_y, s%mv_sys%an, s%mv_sys%as, s%mv_sys%ae, s%mv_sys%aw, .false.)
    end if
  end subroutine pf_assemble_momentum

  !> m: the system; w: the assembly's work arrays; c: the component, t: the other one; fc, ft:
  !> continuity-face mass fluxes along c's and t's directions; c_old, c_old2: time levels of c; src:
  !> the source on c's faces; kex: the linear exchange coefficient on c's faces (N s/m4); a_np, a_nm,
  !> a_tp, a_tm: the system's coefficient arrays of the neighbours along (n) and across (t) the
  !> component, plus and minus side (u: ae, aw, an, as; v: an, as, ae, aw).
  !>
  !> Every loop runs over geographic (i, j), i innermost, for both components: the component's frame
  !> enters only through the unit offsets (ni, nj) along it and (ti, tj) across it, so each loop is
  !> stride 1 and branch-free (the upwind choice and van Leer's limiter by weights, the boundaries in
  !> a separate pass) and vectorises. Four passes, each a procedure whose arrays are its own dummies
  !> (the loops vectorise on them, not on components of the state): (A) cell_faces, the faces of the
  !> momentum cells along the component, at the cell centres; (B) corner_faces, the faces across it,
  !> at the cell corners; (C) combine, the coefficients and the source of each unknown face from its
  !> four faces, then the boundary rows; (D) finish, the residual, the relaxation and the correction
  !> coefficients. A face shared by two momentum cells is evaluated once, not once per cell
  !> (docs/performance_flow.md, seventh session).
  subroutine assemble_component(s, tw, res, m, w, c, t, fc, ft, c_old, c_old2, src, kex, a_np, a_nm, &
                                a_tp, a_tm, along_x)
    type(pf_state_t), intent(in) :: s
    type(pf_time_weights_t), intent(in) :: tw
    real(wp), intent(out) :: res
    type(pf_momentum_system_t), intent(inout) :: m
    type(pf_assembly_work_t), intent(inout) :: w
    real(wp), intent(in), contiguous :: c(0:, 0:), t(0:, 0:), fc(0:, 0:), ft(0:, 0:), c_old(0:, 0:), &
                                        c_old2(0:, 0:), src(0:, 0:), kex(0:, 0:)
    real(wp), intent(inout), contiguous :: a_np(0:, 0:), a_nm(0:, 0:), a_tp(0:, 0:), a_tm(0:, 0:)
    logical, intent(in) :: along_x         !< true for u (direction of the component = x)
    type(frame_t) :: f
    integer(ik) :: side_tp, side_tm, hi1, hi2
    logical :: pn, pt, threaded
    f%nx = s%g%nx; f%ny = s%g%ny
    f%dv = s%g%dx_m * s%g%dy_m
    f%rho = s%rho_kg_per_m3; f%mu = s%mu_Pa_s; f%relax = tw%relax_u
    hi1 = ubound(c, 1); hi2 = ubound(c, 2)
    if (along_x) then
      f%ni = 1; f%nj = 0; f%ti = 0; f%tj = 1
      f%hn = s%g%dx_m; f%ht = s%g%dy_m
      pn = s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC; pt = s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC
      side_tp = PF_SIDE_YHIGH; side_tm = PF_SIDE_YLOW; f%gravity = s%gravity_m_per_s2(1)
      call pf_u_range(s, f%ilo, f%ihi); f%jlo = 1; f%jhi = f%ny
      f%ia = f%ilo; f%ib = f%ihi; f%ja = 0; f%jb = f%ny
    else
      f%ni = 0; f%nj = 1; f%ti = 1; f%tj = 0
      f%hn = s%g%dy_m; f%ht = s%g%dx_m
      pn = s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC; pt = s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC
      side_tp = PF_SIDE_XHIGH; side_tm = PF_SIDE_XLOW; f%gravity = s%gravity_m_per_s2(2)
      call pf_v_range(s, f%jlo, f%jhi); f%ilo = 1; f%ihi = f%nx
      f%ia = 0; f%ib = f%nx; f%ja = f%jlo; f%jb = f%jhi
    end if
    f%vanleer_on = merge(1, 0, s%opt%convection == PF_CONV_VANLEER)
    f%eps_pressure_on = merge(1, 0, s%opt%pressure_model == PF_PRESSURE_EPS)
    f%simplec_on = merge(1, 0, s%opt%algorithm == PF_SIMPLEC)
    f%inv_hn = 1 / f%hn; f%mu_ht_hn = f%mu * f%ht / f%hn; f%mu_hn_ht = f%mu * f%hn / f%ht
    f%inv_relax = 1 / f%relax; f%keep_relax = (1 - f%relax) / f%relax
    f%time_coef = tw%c0 * f%rho * f%dv * tw%inv_dt; f%rho_dv_inv_dt = f%rho * f%dv * tw%inv_dt
    f%c1 = tw%c1; f%c2 = tw%c2
    f%drive_dv = 0
    if (s%drive_mode /= PF_DRIVE_NONE .and. s%drive_direction == merge(PF_COMPONENT_U, PF_COMPONENT_V, along_x)) &
      f%drive_dv = s%drive_gradient_N_per_m3 * f%dv
    res = 0
    ! Rows on threads (pf_set_threads): each element writes only its own entries and the residual is
    ! a maximum, so the result does not depend on the thread count. The passes' loops are orphaned
    ! work-sharing constructs of this one region.
    threaded = s%threads > 1 .and. (f%jhi - f%jlo + 1) * (f%ihi - f%ilo + 1) >= 1024
    !$omp parallel if (threaded) num_threads(s%threads) default(shared)
    call pad_velocity(s, c, w%c, hi1, hi2)
    call cell_faces(f, fc, c, w%c, s%eps, s%divc, w%flux_n, w%cond_n, w%deferred_n)
    call corner_faces(f, ft, t, w%c, s%eps, w%flux_t, w%cond_t, w%deferred_t)
    !$omp single
    ! Along a periodic component direction the last unknown's plus face is the first one's minus face.
    if (pn) call copy_first_layer()
    !$omp end single
    call combine(f, c, s%eps, s%eps_old, s%eps_old2, c_old, c_old2, s%p, src, kex, w%flux_n, w%cond_n, &
                 w%deferred_n, w%flux_t, w%cond_t, w%deferred_t, a_np, a_nm, a_tp, a_tm, m%ap, m%b)
    !$omp single
    call boundary_rows()
    !$omp end single
    call finish(f, c, w%c, s%eps, a_np, a_nm, a_tp, a_tm, m%ap, m%b, m%d, m%dvol, res)
    !$omp end parallel
  contains
    !> Periodic along the component: pass A's layer 1 is also layer nn + 1.
    subroutine copy_first_layer()
      integer(ik) :: nx, ny
      nx = f%nx; ny = f%ny
      if (along_x) then
        w%flux_n(nx + 1, 1:ny) = w%flux_n(1, 1:ny); w%cond_n(nx + 1, 1:ny) = w%cond_n(1, 1:ny)
        w%deferred_n(nx + 1, 1:ny) = w%deferred_n(1, 1:ny)
      else
        w%flux_n(1:nx, ny + 1) = w%flux_n(1:nx, 1); w%cond_n(1:nx, ny + 1) = w%cond_n(1:nx, 1)
        w%deferred_n(1:nx, ny + 1) = w%deferred_n(1:nx, 1)
      end if
    end subroutine copy_first_layer

    !> Boundary rows: the ghost rows across the component (walls, symmetry, inlet, outlet) go into ap
    !> and b; the known boundary faces along it go into b. In this order on every face, as one face
    !> may take several.
    subroutine boundary_rows()
      integer(ik) :: k
      if (.not. pt) then
        call ghost_line(side_tp, a_tp, .true.)
        call ghost_line(side_tm, a_tm, .false.)
      end if
      if (.not. pn) then
        if (along_x) then
          do k = f%jlo, f%jhi
            call known(f%ihi, k, f%ihi + 1, k, a_np)
            call known(f%ilo, k, f%ilo - 1, k, a_nm)
          end do
        else
          do k = f%ilo, f%ihi
            call known(k, f%jhi, k, f%jhi + 1, a_np)
            call known(k, f%jlo, k, f%jlo - 1, a_nm)
          end do
        end if
      end if
    end subroutine boundary_rows

    !> The unknowns next to the ghost row of `side` (the last row across the component if upper,
    !> else the first), with a the coefficient toward it.
    subroutine ghost_line(side, a, upper)
      integer(ik), intent(in) :: side
      real(wp), intent(inout) :: a(0:, 0:)
      logical, intent(in) :: upper
      integer(ik) :: k
      real(wp) :: alpha, beta
      call pf_ghost_relation(s, side, alpha, beta)
      if (along_x) then
        do k = f%ilo, f%ihi
          call ghost(k, merge(f%jhi, f%jlo, upper), a, alpha, beta)
        end do
      else
        do k = f%jlo, f%jhi
          call ghost(merge(f%ihi, f%ilo, upper), k, a, alpha, beta)
        end do
      end if
    end subroutine ghost_line

    !> Face (i_, j_) next to a ghost row: ghost = alpha interior + beta folded into ap and b.
    subroutine ghost(i_, j_, a, alpha, beta)
      integer(ik), intent(in) :: i_, j_
      real(wp), intent(inout) :: a(0:, 0:)
      real(wp), intent(in) :: alpha, beta
      m%ap(i_, j_) = m%ap(i_, j_) - alpha * a(i_, j_); m%b(i_, j_) = m%b(i_, j_) + a(i_, j_) * beta
      a(i_, j_) = 0
    end subroutine ghost

    !> Face (i_, j_) next to the known boundary face (ib_, jb_): its value moves into b.
    subroutine known(i_, j_, ib_, jb_, a)
      integer(ik), intent(in) :: i_, j_, ib_, jb_
      real(wp), intent(inout) :: a(0:, 0:)
      m%b(i_, j_) = m%b(i_, j_) + a(i_, j_) * c(ib_, jb_)
      a(i_, j_) = 0
    end subroutine known
  end subroutine assemble_component

  !> cw = c with two padding layers (-1:hi1+1, -1:hi2+1): along a periodic direction its images (the
  !> unknowns wrap as in the line solvers); elsewhere copies of the last known value, so that a van
  !> Leer correction that would reach past the boundary compares equal values and vanishes
  !> (first-order upwind there). Called by every thread of the assembly's region.
  subroutine pad_velocity(s, c, cw, hi1, hi2)
    type(pf_state_t), intent(in) :: s
    real(wp), intent(in), contiguous :: c(0:, 0:)
    real(wp), intent(inout), contiguous :: cw(-1:, -1:)
    integer(ik), intent(in) :: hi1, hi2
    integer(ik) :: j, k, per
    !$omp do schedule(static)
    do j = 0, hi2
      cw(0:hi1, j) = c(0:hi1, j)
    end do
    !$omp end do
    !$omp single
    ! Along x: u has faces 0..nx (nx distinct: 1..nx) along its own direction, v has the columns
    ! 0..nx+1 (ghosts 0, nx+1) across it; the same wrap onto 1..nx serves both (and 1..ny along y).
    if (s%bc(PF_SIDE_XLOW) == PF_BC_PERIODIC) then
      per = s%g%nx
      do k = -1, hi1 + 1
        if (k < 1 .or. k > per) cw(k, 0:hi2) = c(modulo(k - 1, per) + 1, 0:hi2)
      end do
    else
      cw(-1, 0:hi2) = c(0, 0:hi2); cw(hi1 + 1, 0:hi2) = c(hi1, 0:hi2)
    end if
    if (s%bc(PF_SIDE_YLOW) == PF_BC_PERIODIC) then
      per = s%g%ny
      do k = -1, hi2 + 1
        if (k < 1 .or. k > per) cw(-1:hi1 + 1, k) = cw(-1:hi1 + 1, modulo(k - 1, per) + 1)
      end do
    else
      cw(-1:hi1 + 1, -1) = cw(-1:hi1 + 1, 0); cw(-1:hi1 + 1, hi2 + 1) = cw(-1:hi1 + 1, hi2)
    end if
    !$omp end single
  end subroutine pad_velocity

  !> (A) The faces of the momentum cells along the component, at the cell centres (i, j), i = 1..nx,
  !> j = 1..ny (for u the x-faces of u's momentum cells, for v their y-faces): mass flux (the mean of
  !> the two continuity faces), diffusion conductance, and the deferred flux out of the face's
  !> minus-side momentum cell: viscous eps mu (dc/dn - 2/3 div u) and the van Leer correction of the
  !> upwind face value (previous iterate).
  subroutine cell_faces(f, fc, c, cw, eps, divc, flux, cond, deferred)
    type(frame_t), intent(in) :: f
    real(wp), intent(in), contiguous :: fc(0:, 0:), c(0:, 0:), cw(-1:, -1:), eps(0:, 0:), divc(0:, 0:)
    real(wp), intent(inout), contiguous :: flux(-1:, -1:), cond(-1:, -1:), deferred(-1:, -1:)
    integer(ik) :: i, j, ni, nj
    real(wp) :: fl, up
    real(wp), parameter :: two_thirds = 2.0_wp / 3.0_wp
    ni = f%ni; nj = f%nj
    !$omp do schedule(static)
    do j = 1, f%ny
      do i = 1, f%nx
        fl = 0.5_wp * (fc(i - ni, j - nj) + fc(i, j))
        up = upwind_weight(fl)
        flux(i, j) = fl
        cond(i, j) = f%mu_ht_hn * eps(i, j)
        deferred(i, j) = eps(i, j) * f%mu * ((c(i, j) - c(i - ni, j - nj)) * f%inv_hn &
                                             - two_thirds * divc(i, j)) * f%ht &
                         - fl * f%vanleer_on * (up * vl(cw(i - 2 * ni, j - 2 * nj), cw(i - ni, j - nj), cw(i, j)) &
                                                + (1 - up) * vl(cw(i + ni, j + nj), cw(i, j), cw(i - ni, j - nj)))
      end do
    end do
    !$omp end do nowait
  end subroutine cell_faces

  !> (B) The faces of the momentum cells across the component, at the cell corners (i dx, j dy):
  !> mass flux, conductance (corner porosity), and the deferred flux: viscous eps mu d(t)/dn (the
  !> transpose part of the stress) and the van Leer correction.
  subroutine corner_faces(f, ft, t, cw, eps, flux, cond, deferred)
    type(frame_t), intent(in) :: f
    real(wp), intent(in), contiguous :: ft(0:, 0:), t(0:, 0:), cw(-1:, -1:), eps(0:, 0:)
    real(wp), intent(inout), contiguous :: flux(-1:, -1:), cond(-1:, -1:), deferred(-1:, -1:)
    integer(ik) :: i, j, ni, nj, ti, tj
    real(wp) :: fl, co, up
    ni = f%ni; nj = f%nj; ti = f%ti; tj = f%tj
    !$omp do schedule(static)
    do j = f%ja, f%jb
      do i = f%ia, f%ib
        fl = 0.5_wp * (ft(i, j) + ft(i + ni, j + nj))
        up = upwind_weight(fl)
        co = 0.25_wp * (eps(i, j) + eps(i + 1, j) + eps(i, j + 1) + eps(i + 1, j + 1))   ! corner porosity
        flux(i, j) = fl
        cond(i, j) = f%mu_hn_ht * co
        deferred(i, j) = co * f%mu * (t(i + ni, j + nj) - t(i, j)) * f%inv_hn * f%hn &
                         - fl * f%vanleer_on * (up * vl(cw(i - ti, j - tj), cw(i, j), cw(i + ti, j + tj)) &
                                                + (1 - up) * vl(cw(i + 2 * ti, j + 2 * tj), cw(i + ti, j + tj), cw(i, j)))
      end do
    end do
    !$omp end do
  end subroutine corner_faces

  !> (C) Each unknown face from the four faces of its momentum cell: upwind in the matrix,
  !> Patankar's max(df, 0) for the net outflow, the time term, the implicit exchange on the
  !> diagonal; the source with the history, pressure gradient, gravity, drive and deferred fluxes.
  subroutine combine(f, c, eps, eps_old, eps_old2, c_old, c_old2, p, src, kex, flux_n, cond_n, deferred_n, &
                     flux_t, cond_t, deferred_t, a_np, a_nm, a_tp, a_tm, ap, b)
    type(frame_t), intent(in) :: f
    real(wp), intent(in), contiguous :: c(0:, 0:), eps(0:, 0:), eps_old(0:, 0:), eps_old2(0:, 0:), &
                                        c_old(0:, 0:), c_old2(0:, 0:), p(0:, 0:), src(0:, 0:), kex(0:, 0:)
    real(wp), intent(in), contiguous :: flux_n(-1:, -1:), cond_n(-1:, -1:), deferred_n(-1:, -1:), &
                                        flux_t(-1:, -1:), cond_t(-1:, -1:), deferred_t(-1:, -1:)
    real(wp), intent(inout), contiguous :: a_np(0:, 0:), a_nm(0:, 0:), a_tp(0:, 0:), a_tm(0:, 0:), ap(0:, 0:), &
                                           b(0:, 0:)
    integer(ik) :: i, j, ni, nj, ti, tj
    real(wp) :: fnp, fnm, ftp, ftm, anp, anm, atp, atm, df, epsf, fp
    ni = f%ni; nj = f%nj; ti = f%ti; tj = f%tj
    !$omp do schedule(static)
    do j = f%jlo, f%jhi
      do i = f%ilo, f%ihi
        fnp = flux_n(i + ni, j + nj); fnm = flux_n(i, j)
        ftp = flux_t(i, j); ftm = flux_t(i - ti, j - tj)
        anp = cond_n(i + ni, j + nj) + max(-fnp, 0.0_wp); anm = cond_n(i, j) + max(fnm, 0.0_wp)
        atp = cond_t(i, j) + max(-ftp, 0.0_wp); atm = cond_t(i - ti, j - tj) + max(ftm, 0.0_wp)
        df = fnp - fnm + ftp - ftm
        epsf = 0.5_wp * (eps(i, j) + eps(i + ni, j + nj))
        fp = epsf * f%eps_pressure_on + (1 - f%eps_pressure_on)
        a_np(i, j) = anp; a_nm(i, j) = anm; a_tp(i, j) = atp; a_tm(i, j) = atm
        ap(i, j) = anp + anm + atp + atm + max(df, 0.0_wp) + f%time_coef * epsf + kex(i, j) * f%dv
        b(i, j) = max(-df, 0.0_wp) * c(i, j) &
                  + f%rho_dv_inv_dt * (f%c1 * 0.5_wp * (eps_old(i, j) + eps_old(i + ni, j + nj)) * c_old(i, j) &
                                     - f%c2 * 0.5_wp * (eps_old2(i, j) + eps_old2(i + ni, j + nj)) * c_old2(i, j)) &
                  - fp * (p(i + ni, j + nj) - p(i, j)) * f%ht &
                  + f%rho * epsf * f%gravity * f%dv + src(i, j) * f%dv + fp * f%drive_dv &
                  + (deferred_n(i + ni, j + nj) - deferred_n(i, j)) + (deferred_t(i, j) - deferred_t(i - ti, j - tj))
      end do
    end do
    !$omp end do
  end subroutine combine

  !> (D) The residual of the current iterate (before relaxation, m/s: max |residual / a_P|),
  !> Patankar's under-relaxation ap/relax c = sum + b + (1-relax)/relax ap c_old, and the
  !> pressure-correction coefficients d (SIMPLE: fp A / a_P; SIMPLEC: fp A / (a_P - sum a_nb), kept
  !> off zero) and dvol.
  subroutine finish(f, c, cw, eps, a_np, a_nm, a_tp, a_tm, ap, b, d, dvol, res)
    type(frame_t), intent(in) :: f
    real(wp), intent(in), contiguous :: c(0:, 0:), cw(-1:, -1:), eps(0:, 0:), a_np(0:, 0:), a_nm(0:, 0:), &
                                        a_tp(0:, 0:), a_tm(0:, 0:)
    real(wp), intent(inout), contiguous :: ap(0:, 0:), b(0:, 0:), d(0:, 0:), dvol(0:, 0:)
    real(wp), intent(inout) :: res
    integer(ik) :: i, j, ni, nj, ti, tj
    real(wp) :: a, apr, inv_ap, r, fp, sum_nb
    ni = f%ni; nj = f%nj; ti = f%ti; tj = f%tj
    !$omp do schedule(static) reduction(max:res)
    do j = f%jlo, f%jhi
      do i = f%ilo, f%ihi
        a = ap(i, j)
        inv_ap = 1 / a
        r = (a * c(i, j) - a_np(i, j) * cw(i + ni, j + nj) - a_nm(i, j) * cw(i - ni, j - nj) &
             - a_tp(i, j) * cw(i + ti, j + tj) - a_tm(i, j) * cw(i - ti, j - tj) - b(i, j)) * inv_ap
        res = max(res, abs(r))
        fp = 0.5_wp * (eps(i, j) + eps(i + ni, j + nj)) * f%eps_pressure_on + (1 - f%eps_pressure_on)
        b(i, j) = b(i, j) + f%keep_relax * a * c(i, j)
        apr = a * f%inv_relax
        ap(i, j) = apr
        sum_nb = a_np(i, j) + a_nm(i, j) + a_tp(i, j) + a_tm(i, j)
        d(i, j) = fp * f%ht / (max(apr - sum_nb, 1.0e-12_wp * apr) * f%simplec_on + apr * (1 - f%simplec_on))
        dvol(i, j) = fp * f%dv * f%relax * inv_ap
      end do
    end do
    !$omp end do
  end subroutine finish

  !> 1 where the flux through a face is >= 0 (the upwind cell is on its minus side), else 0. Exact
  !> either way where the flux is 0: the van Leer correction is multiplied by it.
  elemental real(wp) function upwind_weight(flux)
    real(wp), intent(in) :: flux
    upwind_weight = 0.5_wp + sign(0.5_wp, flux)
  end function upwind_weight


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
