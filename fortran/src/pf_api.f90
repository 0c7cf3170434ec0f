!> Umbrella module for Fortran codes: `use pf_api` gives the solver type, its procedures, the
!> options and the PF_* constants (docs/flow_library.md, "Fortran module API").
module pf_api
  use pf_kinds, only: wp, ik
  use pf_errors
  use pf_options
  use pf_solver
  use pf_checkpoint
  implicit none
  public
end module pf_api
