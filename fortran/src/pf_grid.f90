!> Uniform staggered (MAC) grid of nx x ny cells on [0, lx] x [0, ly].
!> Cell (i, j), i = 1..nx, j = 1..ny, has its centre at ((i-1/2) dx, (j-1/2) dy).
!> u(i, j) lives on the x-face at (i dx, (j-1/2) dy), v(i, j) on the y-face at ((i-1/2) dx, j dy).
module pf_grid
  use pf_kinds, only: wp, ik
  use pf_errors, only: PF_OK, PF_ERR_ALLOC
  implicit none
  private

  !> Grid sizes, spacings and the coordinates of the staggered locations.
  type, public :: pf_grid_t
    integer(ik) :: nx = 0, ny = 0         !< cells along x and y
    real(wp) :: lx_m = 0, ly_m = 0        !< domain size (m)
    real(wp) :: dx_m = 0, dy_m = 0        !< cell size (m)
    real(wp), allocatable :: xc_m(:)      !< cell-centre x, index 0..nx+1 (0 and nx+1 ghosts) (m)
    real(wp), allocatable :: yc_m(:)      !< cell-centre y, index 0..ny+1 (m)
    real(wp), allocatable :: xf_m(:)      !< x-face x, index 0..nx (m)
    real(wp), allocatable :: yf_m(:)      !< y-face y, index 0..ny (m)
  end type pf_grid_t

  public :: pf_grid_init

contains

  !> Fill the grid; sizes are checked by the caller. stat: PF_OK, or PF_ERR_ALLOC when the coordinate
  !> arrays cannot be allocated (the grid is then unusable; the caller reports it).
  subroutine pf_grid_init(g, nx, ny, lx_m, ly_m, stat)
    type(pf_grid_t), intent(out) :: g
    integer(ik), intent(in) :: nx, ny     !< cells along x and y
    real(wp), intent(in) :: lx_m, ly_m    !< domain size (m)
    integer(ik), intent(out) :: stat      !< PF_OK or PF_ERR_ALLOC
    integer(ik) :: i, ierr
    g%nx = nx; g%ny = ny; g%lx_m = lx_m; g%ly_m = ly_m
    g%dx_m = lx_m / nx; g%dy_m = ly_m / ny
    allocate(g%xc_m(0:nx+1), g%yc_m(0:ny+1), g%xf_m(0:nx), g%yf_m(0:ny), stat=ierr)
    if (ierr /= 0) then
      stat = PF_ERR_ALLOC; return
    end if
    stat = PF_OK
    g%xc_m = [((i - 0.5_wp) * g%dx_m, i = 0, nx + 1)]
    g%yc_m = [((i - 0.5_wp) * g%dy_m, i = 0, ny + 1)]
    g%xf_m = [(i * g%dx_m, i = 0, nx)]
    g%yf_m = [(i * g%dy_m, i = 0, ny)]
  end subroutine pf_grid_init
end module pf_grid
