# Work-precision of the DEM integrators on the multi-rate tests' encounter scenes
# (docs/multirate.md); the paper-case runs are in run_paper_cases.sh.
add_executable(bench_multirate_work_precision work_precision.cpp)
target_include_directories(bench_multirate_work_precision PRIVATE ${PROJECT_SOURCE_DIR}/tests/flocs)
target_link_libraries(bench_multirate_work_precision PRIVATE afloc_flocs afloc_dem afloc_drag afloc_flow)

# The dynamic-equilibrium plateau of run folders (plateau_compare.sh; docs/multirate.md).
add_executable(bench_multirate_plateau plateau_of_runs.cpp)
target_link_libraries(bench_multirate_plateau PRIVATE afloc_analysis)
