add_library(afloc_coupling porosity.cpp staggered_transfer.cpp coupled_flow.cpp scene_stepper.cpp)
target_link_libraries(afloc_coupling PUBLIC afloc_dem afloc_flow_solver afloc_io afloc_core)
target_compile_options(afloc_coupling PRIVATE ${AFLOC_WARNINGS})
