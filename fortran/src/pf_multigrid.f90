!> Pressure-correction solver: conjugate gradients preconditioned by one geometric multigrid V-cycle.
!>
!> The system is the 5-point finite-volume operator of the SIMPLE pressure correction,
!>   (A x)_P = sum_f c_f (x_P - x_nb(f)),
!> written with face coefficients c_f >= 0 (rho eps_f A_f d_f), so it is symmetric; with no Dirichlet face
!> it is singular with the constants as null space, and CG is run on the mean-free subspace.
!> Why MG-PCG: CG is the optimal Krylov method for this SPD (semi-definite) system, and the V-cycle
!> makes the iteration count independent of the grid size (24x144 up to 256x1536 need about the same
!> 5-12 iterations), while eps in [0.4, 1] only gives a mild coefficient contrast that the rediscretised
!> coarse operators handle. The V-cycle is symmetric (red-black pre-smoothing, black-red post-smoothing,
!> restriction = transpose of prolongation), as PCG requires.
!>
!> Coarsening: cell-centred agglomeration. A direction with n >= 4 cells is coarsened to n/2 (integer
!> division) cells, each made of two fine cells, except the last, which takes three when n is odd; a
!> direction with fewer than 4 cells is kept (semi-coarsening). So every grid size coarsens, odd or even:
!> 144x24 -> 72x12 -> 36x6 -> 18x3 -> 9x3 -> 4x3 -> 2x3, and 129x129 -> 64x64 -> ... -> 2x2; the work per
!> cell is the same for any cell count (docs/performance_flow.md). Coarse cells may then be uneven
!> (widths w, counted in finest cells). A coarse face coefficient is the sum of the fine faces it covers,
!> times d_fine / d_coarse, the ratio of the centre-to-centre distances across the fine and the coarse
!> face (half a cell width to a Dirichlet boundary): the rediscretisation of c = k A / d. For uniform
!> halving this ratio is 1/2 (and 1 along a direction that was not coarsened).
module pf_multigrid
  use pf_kinds, only: wp, ik
  use pf_errors, only: PF_OK, PF_ERR_SINGULAR, PF_ERR_LINEAR, PF_ERR_ALLOC
  implicit none
  private

  !> One grid level. Arrays x and ghosts: index 0 and n+1 hold periodic copies or zero (Dirichlet).
  type :: pf_level_t
    integer(ik) :: nx = 0, ny = 0
    logical :: coarsen_x = .false., coarsen_y = .false.   !< how the next coarser level was made
    real(wp), allocatable :: cx(:,:)    !< (0:nx, 1:ny) x-face coefficients
    real(wp), allocatable :: cy(:,:)    !< (1:nx, 0:ny) y-face coefficients
    real(wp), allocatable :: diag(:,:)  !< (nx, ny) sum of the face coefficients around the cell
    real(wp), allocatable :: inv_diag(:,:)  !< (nx, ny) 1/diag, 0 where diag = 0 (smoother: no division)
    real(wp), allocatable :: x(:,:)     !< (0:nx+1, 0:ny+1) solution with ghosts
    real(wp), allocatable :: b(:,:)     !< (nx, ny) right-hand side
    real(wp), allocatable :: r(:,:)     !< (nx, ny) residual / scratch
    real(wp), allocatable :: wx(:), wy(:)  !< (nx), (ny) cell widths in finest-grid cells
    !> Map to the next coarser level: parent_x(i) is the coarse column of fine column i, and the
    !> children of coarse column ic are first_x(ic) .. first_x(ic + 1) - 1 (likewise in y).
    integer(ik), allocatable :: parent_x(:), parent_y(:), first_x(:), first_y(:)
  end type pf_level_t
  !> The hierarchy and the work vectors of PCG.
  type, public :: pf_mg_t
    integer(ik) :: nlev = 0
    logical :: periodic_x = .false., periodic_y = .false.
    logical :: singular = .false.       !< no Dirichlet face: null space = constants
    type(pf_level_t), allocatable :: lev(:)
    real(wp), allocatable :: pk(:,:), qk(:,:), rk(:,:), zk(:,:)  !< PCG vectors (pk with ghosts)
    real(wp), allocatable :: cg_r(:,:), cg_p(:,:), cg_q(:,:)     !< coarsest-level CG vectors (cg_p with ghosts)
    integer(ik) :: smooth_sweeps = 2    !< red-black sweeps before and after the coarse correction
  end type pf_mg_t

  public :: pf_mg_init, pf_mg_set_coefficients, pf_mg_solve, pf_apply_operator, pf_mg_level_cells

contains

  !> Allocate the hierarchy for an nx x ny grid. stat: PF_OK or PF_ERR_ALLOC (nothing is left half-made
  !> that a later call could use: mg%nlev is 0 after a failure).
  subroutine pf_mg_init(mg, nx, ny, periodic_x, periodic_y, stat)
    type(pf_mg_t), intent(out) :: mg
    integer(ik), intent(in) :: nx, ny
    logical, intent(in) :: periodic_x, periodic_y
    integer(ik), intent(out) :: stat
    integer(ik) :: n, mx, my, l, ierr
    mg%periodic_x = periodic_x; mg%periodic_y = periodic_y
    stat = PF_ERR_ALLOC
    ! Count the levels first.
    n = 1; mx = nx; my = ny
    do
      if (.not. (can_coarsen(mx) .or. can_coarsen(my))) exit
      if (can_coarsen(mx)) mx = mx / 2
      if (can_coarsen(my)) my = my / 2
      n = n + 1
    end do
    allocate(mg%lev(n), stat=ierr)
    if (ierr /= 0) return
    mx = nx; my = ny
    do l = 1, n
      associate (L_ => mg%lev(l))
        L_%nx = mx; L_%ny = my
        allocate(L_%cx(0:mx, 1:my), L_%cy(1:mx, 0:my), L_%diag(mx, my), L_%inv_diag(mx, my), &
                 L_%x(0:mx+1, 0:my+1), L_%b(mx, my), L_%r(mx, my), L_%wx(mx), L_%wy(my), stat=ierr)
        if (ierr /= 0) return
        L_%cx = 0; L_%cy = 0; L_%diag = 0; L_%inv_diag = 0; L_%x = 0; L_%b = 0; L_%r = 0
        if (l == 1) then
          L_%wx = 1; L_%wy = 1
        end if
        if (l == n) then
          allocate(mg%cg_r(mx, my), mg%cg_p(0:mx+1, 0:my+1), mg%cg_q(mx, my), stat=ierr)
          if (ierr /= 0) return
          mg%cg_r = 0; mg%cg_p = 0; mg%cg_q = 0
        end if
        L_%coarsen_x = can_coarsen(mx) .and. l < n
        L_%coarsen_y = can_coarsen(my) .and. l < n
        if (L_%coarsen_x) mx = mx / 2
        if (L_%coarsen_y) my = my / 2
        allocate(L_%parent_x(L_%nx), L_%parent_y(L_%ny), L_%first_x(mx + 1), L_%first_y(my + 1), stat=ierr)
        if (ierr /= 0) return
        call agglomerate(L_%nx, mx, L_%coarsen_x, L_%parent_x, L_%first_x)
        call agglomerate(L_%ny, my, L_%coarsen_y, L_%parent_y, L_%first_y)
      end associate
    end do
    ! Widths of the coarse cells: sums of their children's widths.
    do l = 2, n
      call coarse_widths(mg%lev(l - 1)%wx, mg%lev(l - 1)%first_x, mg%lev(l)%wx)
      call coarse_widths(mg%lev(l - 1)%wy, mg%lev(l - 1)%first_y, mg%lev(l)%wy)
    end do
    allocate(mg%pk(0:nx+1, 0:ny+1), mg%qk(nx, ny), mg%rk(nx, ny), mg%zk(nx, ny), stat=ierr)
    if (ierr /= 0) return
    mg%pk = 0; mg%qk = 0; mg%rk = 0; mg%zk = 0
    mg%nlev = n
    stat = PF_OK
  end subroutine pf_mg_init

  !> Cells of level l (1 = finest), 0 beyond the coarsest level: the hierarchy, for tests and reports.
  pure integer(ik) function pf_mg_level_cells(mg, l)
    type(pf_mg_t), intent(in) :: mg
    integer(ik), intent(in) :: l
    pf_mg_level_cells = 0
    if (l >= 1 .and. l <= mg%nlev) pf_mg_level_cells = mg%lev(l)%nx * mg%lev(l)%ny
  end function pf_mg_level_cells

  !> A direction is coarsened while it has at least 4 cells (to n/2 cells, the last taking 3 when n is odd).
  pure logical function can_coarsen(n)
    integer(ik), intent(in) :: n
    can_coarsen = n >= 4
  end function can_coarsen

  !> Parents and child ranges of one direction: pairs of cells, the last coarse cell taking the odd one
  !> out; a direction that is not coarsened maps cell k to k.
  pure subroutine agglomerate(nf, nc, coarsened, parent, first)
    integer(ik), intent(in) :: nf, nc      !< fine and coarse cell counts
    logical, intent(in) :: coarsened
    integer(ik), intent(out) :: parent(nf), first(nc + 1)
    integer(ik) :: k
    if (.not. coarsened) then
      parent = [(k, k = 1, nf)]
      first = [(k, k = 1, nf + 1)]
      return
    end if
    do k = 1, nf
      parent(k) = min((k + 1) / 2, nc)
    end do
    first(1:nc) = [(2 * k - 1, k = 1, nc)]
    first(nc + 1) = nf + 1
  end subroutine agglomerate

  pure subroutine coarse_widths(wf, first, wc)
    real(wp), intent(in) :: wf(:)
    integer(ik), intent(in) :: first(:)
    real(wp), intent(out) :: wc(:)
    integer(ik) :: k
    do k = 1, size(wc)
      wc(k) = sum(wf(first(k):first(k + 1) - 1))
    end do
  end subroutine coarse_widths

  !> Centre-to-centre distance across face k (0..n) of a direction with cell widths w(1:n): to the
  !> periodic image across the seam, or to the boundary (half a width) for a Dirichlet face.
  pure real(wp) function face_distance(w, k, periodic)
    real(wp), intent(in) :: w(:)
    integer(ik), intent(in) :: k
    logical, intent(in) :: periodic
    integer(ik) :: n
    n = size(w)
    if (k == 0 .or. k == n) then
      if (periodic) then
        face_distance = 0.5_wp * (w(n) + w(1))
      else
        face_distance = 0.5_wp * w(max(k, 1))
      end if
    else
      face_distance = 0.5_wp * (w(k) + w(k + 1))
    end if
  end function face_distance

  !> Take the fine face coefficients (cx(0:nx,1:ny), cy(1:nx,0:ny)) and build every level.
  !> For a periodic direction, face 0 and face n are the same face and must hold the same value.
  !> singular: true when no boundary face carries a Dirichlet coefficient.
  subroutine pf_mg_set_coefficients(mg, cx, cy, singular)
    type(pf_mg_t), intent(inout) :: mg
    real(wp), intent(in) :: cx(0:, 1:), cy(1:, 0:)
    logical, intent(in) :: singular
    integer(ik) :: l, i, j, ic, jc
    real(wp) :: sx, sy
    mg%singular = singular
    mg%lev(1)%cx = cx
    mg%lev(1)%cy = cy
    do l = 1, mg%nlev - 1
      associate (F => mg%lev(l), C => mg%lev(l + 1))
        ! Coarse face ic lies on the fine face after the last child of coarse cell ic (face 0 on face 0).
        do ic = 0, C%nx
          i = F%first_x(ic + 1) - 1
          sx = face_distance(F%wx, i, mg%periodic_x) / face_distance(C%wx, ic, mg%periodic_x)
          do jc = 1, C%ny
            C%cx(ic, jc) = sx * sum(F%cx(i, F%first_y(jc):F%first_y(jc + 1) - 1))
          end do
        end do
        do jc = 0, C%ny
          j = F%first_y(jc + 1) - 1
          sy = face_distance(F%wy, j, mg%periodic_y) / face_distance(C%wy, jc, mg%periodic_y)
          do ic = 1, C%nx
            C%cy(ic, jc) = sy * sum(F%cy(F%first_x(ic):F%first_x(ic + 1) - 1, j))
          end do
        end do
      end associate
    end do
    do l = 1, mg%nlev
      associate (L_ => mg%lev(l))
        do j = 1, L_%ny
          do i = 1, L_%nx
            L_%diag(i, j) = L_%cx(i, j) + L_%cx(i - 1, j) + L_%cy(i, j) + L_%cy(i, j - 1)
            L_%inv_diag(i, j) = 0
            if (L_%diag(i, j) > 0) L_%inv_diag(i, j) = 1 / L_%diag(i, j)
          end do
        end do
      end associate
    end do
  end subroutine pf_mg_set_coefficients

  !> Ghosts: periodic copies, or zero (the Dirichlet value of a correction; zero-coefficient walls ignore it).
  pure subroutine fill_ghosts(x, nx, ny, periodic_x, periodic_y)
    integer(ik), intent(in) :: nx, ny
    real(wp), intent(inout) :: x(0:nx+1, 0:ny+1)
    logical, intent(in) :: periodic_x, periodic_y
    if (periodic_x) then
      x(0, 1:ny) = x(nx, 1:ny); x(nx + 1, 1:ny) = x(1, 1:ny)
    else
      x(0, :) = 0; x(nx + 1, :) = 0
    end if
    if (periodic_y) then
      x(1:nx, 0) = x(1:nx, ny); x(1:nx, ny + 1) = x(1:nx, 1)
    else
      x(:, 0) = 0; x(:, ny + 1) = 0
    end if
  end subroutine fill_ghosts

  !> y = A x on one level (x with ghosts, refreshed here).
  subroutine pf_apply_operator(L_, x, y, periodic_x, periodic_y)
    type(pf_level_t), intent(in) :: L_
    real(wp), intent(inout) :: x(0:, 0:)
    real(wp), intent(out) :: y(:, :)
    logical, intent(in) :: periodic_x, periodic_y
    integer(ik) :: i, j
    call fill_ghosts(x, L_%nx, L_%ny, periodic_x, periodic_y)
    do j = 1, L_%ny
      do i = 1, L_%nx
        y(i, j) = L_%diag(i, j) * x(i, j) - L_%cx(i, j) * x(i + 1, j) - L_%cx(i - 1, j) * x(i - 1, j) &
                  - L_%cy(i, j) * x(i, j + 1) - L_%cy(i, j - 1) * x(i, j - 1)
      end do
    end do
  end subroutine pf_apply_operator

  !> One colour of red-black Gauss-Seidel; colour 0 updates cells with i+j even.
  !> Values of one colour are computed from the other colour only (into r, then copied), so that the
  !> sweep is one fixed linear map even across an odd periodic seam: the V-cycle stays symmetric.
  !> When no periodic direction has an odd count, no cell has a neighbour of its own colour, and the
  !> update is done in place (the same values, one pass less).
  subroutine smooth_colour(L_, colour, periodic_x, periodic_y)
    type(pf_level_t), intent(inout) :: L_
    integer(ik), intent(in) :: colour
    logical, intent(in) :: periodic_x, periodic_y
    integer(ik) :: i, j
    call fill_ghosts(L_%x, L_%nx, L_%ny, periodic_x, periodic_y)
    if (.not. ((periodic_x .and. mod(L_%nx, 2) == 1) .or. (periodic_y .and. mod(L_%ny, 2) == 1))) then
      do j = 1, L_%ny
        do i = 1 + mod(j + 1 + colour, 2), L_%nx, 2
          L_%x(i, j) = (L_%b(i, j) + L_%cx(i, j) * L_%x(i + 1, j) + L_%cx(i - 1, j) * L_%x(i - 1, j) &
                        + L_%cy(i, j) * L_%x(i, j + 1) + L_%cy(i, j - 1) * L_%x(i, j - 1)) * L_%inv_diag(i, j)
        end do
      end do
      return
    end if
    do j = 1, L_%ny
      do i = 1 + mod(j + 1 + colour, 2), L_%nx, 2
        L_%r(i, j) = (L_%b(i, j) + L_%cx(i, j) * L_%x(i + 1, j) + L_%cx(i - 1, j) * L_%x(i - 1, j) &
                      + L_%cy(i, j) * L_%x(i, j + 1) + L_%cy(i, j - 1) * L_%x(i, j - 1)) * L_%inv_diag(i, j)
      end do
    end do
    do j = 1, L_%ny
      do i = 1 + mod(j + 1 + colour, 2), L_%nx, 2
        L_%x(i, j) = L_%r(i, j)
      end do
    end do
  end subroutine smooth_colour

  !> Unpreconditioned CG on the coarsest level, to 1e-12 relative: close to an exact solve, so the
  !> preconditioner is a fixed symmetric map. Work vectors persist in the level (no allocation per call).
  subroutine coarse_solve(mg)
    type(pf_mg_t), intent(inout) :: mg
    real(wp) :: rr, rr0, alpha, pq
    integer(ik) :: it, nx, ny
    associate (L_ => mg%lev(mg%nlev), r => mg%cg_r, p => mg%cg_p, q => mg%cg_q)
      nx = L_%nx; ny = L_%ny
      L_%x = 0
      r = L_%b
      if (mg%singular) r = r - sum(r) / (nx * ny)
      p = 0; p(1:nx, 1:ny) = r
      rr = sum(r * r); rr0 = rr
      do it = 1, 4 * nx * ny
        if (rr <= 1.0e-24_wp * rr0) exit
        call pf_apply_operator(L_, p, q, mg%periodic_x, mg%periodic_y)
        pq = sum(p(1:nx, 1:ny) * q)
        if (pq <= 0) exit
        alpha = rr / pq
        L_%x(1:nx, 1:ny) = L_%x(1:nx, 1:ny) + alpha * p(1:nx, 1:ny)
        r = r - alpha * q
        if (mg%singular) r = r - sum(r) / (nx * ny)
        pq = rr; rr = sum(r * r)
        p(1:nx, 1:ny) = r + (rr / pq) * p(1:nx, 1:ny)
      end do
    end associate
  end subroutine coarse_solve

  !> One V-cycle from level l with zero initial guess: lev(l)%x ~ A^-1 lev(l)%b.
  recursive subroutine vcycle(mg, l)
    type(pf_mg_t), intent(inout) :: mg
    integer(ik), intent(in) :: l
    integer(ik) :: s, i, j, ic, jc
    if (l == mg%nlev) then
      call coarse_solve(mg)
      return
    end if
    associate (F => mg%lev(l), C => mg%lev(l + 1))
      F%x = 0
      do s = 1, mg%smooth_sweeps
        call smooth_colour(F, 0, mg%periodic_x, mg%periodic_y)
        call smooth_colour(F, 1, mg%periodic_x, mg%periodic_y)
      end do
      call pf_apply_operator(F, F%x, F%r, mg%periodic_x, mg%periodic_y)
      F%r = F%b - F%r
      ! Restriction: sum of the children (integrated residual), gathered per coarse cell (no chain of
      ! read-modify-writes on one coarse entry), in the order of a row-by-row accumulation.
      do jc = 1, C%ny
        do ic = 1, C%nx
          C%b(ic, jc) = sum(F%r(F%first_x(ic):F%first_x(ic + 1) - 1, F%first_y(jc):F%first_y(jc + 1) - 1))
        end do
      end do
    end associate
    call vcycle(mg, l + 1)
    associate (F => mg%lev(l), C => mg%lev(l + 1))
      do j = 1, F%ny
        jc = F%parent_y(j)
        do i = 1, F%nx
          F%x(i, j) = F%x(i, j) + C%x(F%parent_x(i), jc)   ! prolongation: piecewise constant (transpose of the sum)
        end do
      end do
      do s = 1, mg%smooth_sweeps
        call smooth_colour(F, 1, mg%periodic_x, mg%periodic_y)
        call smooth_colour(F, 0, mg%periodic_x, mg%periodic_y)
      end do
    end associate
  end subroutine vcycle

  !> Solve A x = b on the finest level by MG-preconditioned CG, from x = 0.
  !> Stops when ||r||_2 <= max(rtol ||b||_2, atol). For a singular A the mean of b is removed first
  !> (the caller reports it) and x is returned with zero mean.
  subroutine pf_mg_solve(mg, b, x, rtol, atol, max_iter, iterations, res_norm, stat)
    type(pf_mg_t), intent(inout) :: mg
    real(wp), intent(in) :: b(:,:)          !< (nx, ny) right-hand side
    real(wp), intent(out) :: x(:,:)         !< (nx, ny) solution
    real(wp), intent(in) :: rtol, atol      !< relative and absolute residual tolerances
    integer(ik), intent(in) :: max_iter
    integer(ik), intent(out) :: iterations
    real(wp), intent(out) :: res_norm       !< final ||b - A x||_2
    integer(ik), intent(out) :: stat        !< PF_OK, PF_ERR_SINGULAR (breakdown), PF_ERR_LINEAR (max_iter)
    real(wp) :: rz, rz_old, pq, alpha, bnorm, stop_norm
    integer(ik) :: nx, ny, it
    nx = mg%lev(1)%nx; ny = mg%lev(1)%ny
    stat = PF_OK
    x = 0
    associate (r => mg%rk, z => mg%zk, p => mg%pk, q => mg%qk)
      r = b
      if (mg%singular) r = r - sum(r) / (nx * ny)
      bnorm = sqrt(sum(r * r))
      stop_norm = max(rtol * bnorm, atol)
      res_norm = bnorm
      iterations = 0
      if (bnorm <= stop_norm) return
      call precondition(mg, r, z)
      p = 0; p(1:nx, 1:ny) = z
      rz = sum(r * z)
      do it = 1, max_iter
        iterations = it
        call pf_apply_operator(mg%lev(1), p, q, mg%periodic_x, mg%periodic_y)
        pq = sum(p(1:nx, 1:ny) * q)
        if (.not. (pq > 0)) then
          stat = PF_ERR_SINGULAR   ! p^T A p <= 0 (or NaN): A is not positive definite on this subspace
          return
        end if
        alpha = rz / pq
        x = x + alpha * p(1:nx, 1:ny)
        r = r - alpha * q
        if (mg%singular) r = r - sum(r) / (nx * ny)
        res_norm = sqrt(sum(r * r))
        if (res_norm <= stop_norm) exit
        if (it == max_iter) then
          stat = PF_ERR_LINEAR
          exit
        end if
        call precondition(mg, r, z)
        rz_old = rz
        rz = sum(r * z)
        p(1:nx, 1:ny) = z + (rz / rz_old) * p(1:nx, 1:ny)
      end do
      if (mg%singular) x = x - sum(x) / (nx * ny)
    end associate
  end subroutine pf_mg_solve

  !> z = M^-1 r by one V-cycle.
  subroutine precondition(mg, r, z)
    type(pf_mg_t), intent(inout) :: mg
    real(wp), intent(in) :: r(:,:)
    real(wp), intent(out) :: z(:,:)
    integer(ik) :: nx, ny
    nx = mg%lev(1)%nx; ny = mg%lev(1)%ny
    mg%lev(1)%b = r
    call vcycle(mg, 1_ik)
    z = mg%lev(1)%x(1:nx, 1:ny)
    if (mg%singular) z = z - sum(z) / (nx * ny)
  end subroutine precondition
end module pf_multigrid
