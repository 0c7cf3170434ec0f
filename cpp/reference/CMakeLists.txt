# Reference models: Chimmili's kinetics (paper Eq 17-20) and a population balance on a discrete
# or sectional size grid with kernels chosen by name, all integrated by SUNDIALS CVODE (BDF,
# Newton, dense or banded direct linear solver).
add_library(afloc_reference
  cvode_integrator.cpp
  eigen_dense_linear_solver.cpp
  chimmili_model.cpp
  size_table_file.cpp
  aggregation_kernels.cpp
  breakage_models.cpp
  size_grid.cpp
  population_balance.cpp
  smoluchowski.cpp
  work_precision.cpp
  plot_script.cpp)
target_link_libraries(afloc_reference
  PUBLIC afloc_core afloc_io
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsolband_shared SUNDIALS::sunmatrixband_shared)
target_compile_options(afloc_reference PRIVATE ${AFLOC_WARNINGS})
# The work-precision report calls scripts/plots/plot_work_precision.py from the source tree.
target_compile_definitions(afloc_reference PRIVATE AFLOC_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts/plots")

# Small stand-alone printer of the work-precision tables (until `asphaltene-floc verify reference`).
add_executable(afloc_reference_verify reference_verify_main.cpp)
target_link_libraries(afloc_reference_verify PRIVATE afloc_reference)
