# cpp/flow: fluid velocity providers.

# --- afloc_flow_solver: C++ wrapper of the porous-flow library (fortran/) and its verification report.
add_library(afloc_flow_solver porous_flow_solver.cpp verify_flow.cpp)
target_link_libraries(afloc_flow_solver PUBLIC afloc_core PorousFlow::porousflow)
target_compile_options(afloc_flow_solver PRIVATE ${AFLOC_WARNINGS})
# --- end afloc_flow_solver

# --- afloc_flow: prescribed flows (closed-form profiles), the "prescribed" coupling mode.
# (kept by the DEM/driver engineers; please leave this block in place)
add_library(afloc_flow fluid_profiles.cpp)
target_link_libraries(afloc_flow PUBLIC afloc_dem afloc_core)
target_compile_options(afloc_flow PRIVATE ${AFLOC_WARNINGS})
# --- end afloc_flow
