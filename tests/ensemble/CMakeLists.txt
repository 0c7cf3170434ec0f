# Ensembles (issue 10, docs/ensembles.md): statistics over seeds, the plan of members, and whole
# ensembles of a tiny case through the command line (local processes, MPI ranks when found).
afloc_add_gtest(test_ensemble_unit LABEL unit
  SOURCES test_ensemble_statistics.cpp test_ensemble_plan.cpp
  LIBS afloc_ensemble)
afloc_add_gtest(test_ensemble_runs LABEL verification
  SOURCES test_ensemble_runs.cpp
  LIBS afloc_ensemble)
add_dependencies(test_ensemble_runs asphaltene-floc)
set(afloc_test_mpiexec "")
if(AFLOC_HAVE_MPI)
  set(afloc_test_mpiexec "${AFLOC_MPIEXEC}")
endif()
target_compile_definitions(test_ensemble_runs PRIVATE
  AFLOC_EXE="$<TARGET_FILE:asphaltene-floc>"
  AFLOC_TINY_CASE="${CMAKE_CURRENT_SOURCE_DIR}/tiny_case.nml"
  AFLOC_MPIEXEC="${afloc_test_mpiexec}")

# A bad --set is refused with the case-file diagnostic before anything runs (no folder made).
add_test(NAME cli_ensemble_rejects_bad_value
  COMMAND sh -c "dir='${CMAKE_CURRENT_BINARY_DIR}/bad_ensemble'; rm -rf \"$dir\"; '$<TARGET_FILE:asphaltene-floc>' ensemble '${CMAKE_CURRENT_SOURCE_DIR}/tiny_case.nml' --seeds 2 --set fluid.bulk_velocity_m_per_s=0.5,-1 --output \"$dir\"; status=$?; test $status -eq 1 && test ! -e \"$dir\""
)
set_tests_properties(cli_ensemble_rejects_bad_value PROPERTIES LABELS unit)
add_test(NAME cli_ensemble_bad_value_message
  COMMAND asphaltene-floc ensemble ${CMAKE_CURRENT_SOURCE_DIR}/tiny_case.nml --seeds 2
          --set fluid.bulk_velocity_m_per_s=0.5,-1 --output ${CMAKE_CURRENT_BINARY_DIR}/bad_ensemble2)
set_tests_properties(cli_ensemble_bad_value_message PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "--set fluid.bulk_velocity_m_per_s=-1: &fluid bulk_velocity_m_per_s: value -1 m/s is out of range: must be >= 0 m/s")
# A build without MPI says so when started by a launcher, instead of running every member on
# every rank (the launcher is recognised by its environment).
if(NOT AFLOC_HAVE_MPI)
  add_test(NAME cli_ensemble_without_mpi_refuses_launcher
    COMMAND ${CMAKE_COMMAND} -E env OMPI_COMM_WORLD_SIZE=2
            $<TARGET_FILE:asphaltene-floc> ensemble ${CMAKE_CURRENT_SOURCE_DIR}/tiny_case.nml --seeds 2
            --output ${CMAKE_CURRENT_BINARY_DIR}/no_mpi_ensemble)
  set_tests_properties(cli_ensemble_without_mpi_refuses_launcher PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "built without MPI")
endif()
