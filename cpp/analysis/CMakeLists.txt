# Analysis of a run folder (docs/architecture.md, "Run folder contract"): PSD, Eq 21-23,
# dynamic equilibrium, distribution fits, Chimmili fits, the `compare` report and the velocity sweep.
add_library(afloc_analysis
  run_folder.cpp
  psd.cpp
  special_functions.cpp
  distribution_fit.cpp
  fractal_dimension.cpp
  equilibrium.cpp
  chimmili_fit.cpp
  measured_kernels.cpp
  collision_rates.cpp
  compare_report.cpp
  ensemble_folder.cpp
  ensemble_statistics.cpp
  ensemble_report.cpp)
target_link_libraries(afloc_analysis PUBLIC afloc_core afloc_io afloc_reference)
target_compile_options(afloc_analysis PRIVATE ${AFLOC_WARNINGS})
