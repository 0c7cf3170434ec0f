# Cost per particle-step and memory per primary from 5e3 to 1e6 primaries (issue 12);
# run_scale.sh runs the matrix, one process per scene.
add_executable(bench_scale bench_scale.cpp)
target_link_libraries(bench_scale PRIVATE afloc_flocs afloc_dem afloc_drag afloc_flow)
