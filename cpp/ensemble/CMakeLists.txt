# Ensembles of runs (issue 10, docs/ensembles.md): members are child processes of this executable's
# `run` command, handed out dynamically to local processes, or over MPI ranks when CMake finds MPI.
add_library(afloc_ensemble
  ensemble_plan.cpp
  member_process.cpp
  local_runner.cpp
  ensemble_command.cpp)
target_include_directories(afloc_ensemble PUBLIC ${PROJECT_SOURCE_DIR}/cpp)
target_link_libraries(afloc_ensemble PUBLIC afloc_app afloc_analysis afloc_io afloc_core)
target_compile_options(afloc_ensemble PRIVATE ${AFLOC_WARNINGS})

find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_sources(afloc_ensemble PRIVATE mpi_runner.cpp)
  target_link_libraries(afloc_ensemble PUBLIC MPI::MPI_CXX)
  target_compile_definitions(afloc_ensemble PRIVATE AFLOC_HAVE_MPI)
  message(STATUS "afloc_ensemble: MPI ${MPI_CXX_VERSION} found: `ensemble` under mpirun spreads members over ranks")
else()
  message(STATUS "afloc_ensemble: MPI not found: `ensemble` runs members as local processes only (apt-get install libopenmpi-dev openmpi-bin for the cluster mode)")
endif()
set(AFLOC_HAVE_MPI ${MPI_CXX_FOUND} CACHE INTERNAL "MPI found for the ensemble runner")
set(AFLOC_MPIEXEC ${MPIEXEC_EXECUTABLE} CACHE INTERNAL "mpirun for the ensemble tests")
# The executable dispatches its `ensemble` command here.
target_link_libraries(asphaltene-floc PRIVATE afloc_ensemble)
