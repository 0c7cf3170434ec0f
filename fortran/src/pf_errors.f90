!> Return codes of the porous-flow library and the error record kept on each solver.
!> Codes live in documented ranges (SUNDIALS habit): 0 success, positive warning, negative error.
!> The same numbers are in include/porous_flow.h.
module pf_errors
  use pf_kinds, only: ik
  implicit none
  private

  integer(ik), parameter, public :: PF_OK = 0                  !< success
  integer(ik), parameter, public :: PF_WARN_NOT_CONVERGED = 1  !< SIMPLE stopped at max outer iterations
  integer(ik), parameter, public :: PF_WARN_INCOMPATIBLE = 2   !< closed domain: d(eps)/dt had a net mean, removed
  integer(ik), parameter, public :: PF_ERR_ARGUMENT = -1       !< bad argument (size, range, null pointer)
  integer(ik), parameter, public :: PF_ERR_STATE = -2          !< handle not usable (creation failed, null)
  integer(ik), parameter, public :: PF_ERR_DIVERGED = -3       !< NaN or blow-up; fields restored to the last step
  integer(ik), parameter, public :: PF_ERR_SINGULAR = -4       !< pressure-correction system singular or indefinite
  integer(ik), parameter, public :: PF_ERR_LINEAR = -5         !< pressure-correction solver failed to converge
  integer(ik), parameter, public :: PF_ERR_ALLOC = -6          !< memory allocation failed

  !> Last code and message of one solver (no global state: each handle has its own).
  type, public :: pf_error_t
    integer(ik) :: code = PF_OK                    !< code of the last call
    character(len=:), allocatable :: message       !< message of the last non-zero code
  end type pf_error_t

  public :: pf_set_error, pf_clear_error

contains

  !> Record a code and its message; returns the code so that callers can write `stat = pf_set_error(...)`.
  function pf_set_error(err, code, message) result(stat)
    type(pf_error_t), intent(inout) :: err  !< error record of the solver
    integer(ik), intent(in) :: code         !< one of the PF_* codes
    character(len=*), intent(in) :: message !< what went wrong, in words a user can act on
    integer(ik) :: stat
    err%code = code
    err%message = message
    stat = code
  end function pf_set_error

  !> Reset the record to success with an empty message.
  subroutine pf_clear_error(err)
    type(pf_error_t), intent(inout) :: err  !< error record of the solver
    err%code = PF_OK
    err%message = ''
  end subroutine pf_clear_error
end module pf_errors
