!> Precision of the porous-flow library, defined once (style habit 9).
!> Every real is real(wp) = C double, so that arrays cross the C boundary without copies.
module pf_kinds
  use, intrinsic :: iso_c_binding, only: c_double, c_int
  implicit none
  private

  !> Working precision: C double (8 bytes, IEEE binary64).
  integer, parameter, public :: wp = c_double
  !> Integer kind of every argument that crosses the C boundary.
  integer, parameter, public :: ik = c_int
end module pf_kinds
