# Fluid velocity providers.
# afloc_flow: prescribed flows (closed-form profiles), the "prescribed" coupling mode.
add_library(afloc_flow fluid_profiles.cpp)
target_link_libraries(afloc_flow PUBLIC afloc_dem afloc_core)
target_compile_options(afloc_flow PRIVATE ${AFLOC_WARNINGS})

# afloc_flow_solver (C++ wrapper of the Fortran porous-flow library) is defined below.
