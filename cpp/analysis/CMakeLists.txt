# Analysis of a run folder (docs/architecture.md, "Run folder contract"): PSD, Eq 21-23,
# dynamic equilibrium, distribution fits, Chimmili fits, the `compare` report and the velocity sweep.
# The equilibrium test alone (and the special functions it needs): what a run uses to stop at
# the plateau (&run stop_at_equilibrium), without the rest of the analysis.
add_library(afloc_equilibrium special_functions.cpp equilibrium.cpp)
target_link_libraries(afloc_equilibrium PUBLIC afloc_core)
target_compile_options(afloc_equilibrium PRIVATE ${AFLOC_WARNINGS})

add_library(afloc_analysis
  run_folder.cpp
  psd.cpp
  distribution_fit.cpp
  fractal_dimension.cpp
  chimmili_fit.cpp
  measured_kernels.cpp
  collision_rates.cpp
  compare_report.cpp
  ensemble_folder.cpp
  ensemble_statistics.cpp
  ensemble_report.cpp)
target_link_libraries(afloc_analysis PUBLIC afloc_equilibrium afloc_core afloc_io afloc_reference)
target_compile_options(afloc_analysis PRIVATE ${AFLOC_WARNINGS})
