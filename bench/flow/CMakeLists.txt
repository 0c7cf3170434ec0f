# One fluid step of the porous-flow library on the paper's domain (docs/performance_flow.md).
add_executable(bench_flow_step bench_flow_step.cpp)
target_link_libraries(bench_flow_step PRIVATE afloc_flow_solver benchmark::benchmark)
