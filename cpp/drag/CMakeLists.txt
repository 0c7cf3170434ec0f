add_library(afloc_drag drag_law.cpp hydrodynamic_torque.cpp)
target_link_libraries(afloc_drag PUBLIC afloc_dem afloc_core)
target_compile_options(afloc_drag PRIVATE ${AFLOC_WARNINGS})
