# The command-line driver. The built-in default case is cases/default.nml, compiled in.
file(READ ${PROJECT_SOURCE_DIR}/cases/default.nml AFLOC_DEFAULT_CASE_TEXT)
configure_file(default_case.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_case.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cases/default.nml)

add_library(afloc_app
  case_definition.cpp
  case_config.cpp
  model_registries.cpp
  scene_setup.cpp
  run_driver.cpp
  run_outputs.cpp
  checkpoint.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_case.cpp)
target_include_directories(afloc_app PUBLIC ${PROJECT_SOURCE_DIR}/cpp)
target_link_libraries(afloc_app PUBLIC afloc_equilibrium afloc_io afloc_dem afloc_drag afloc_flow afloc_flocs afloc_coupling afloc_reference afloc_core)
target_compile_options(afloc_app PRIVATE ${AFLOC_WARNINGS})

add_executable(asphaltene-floc main.cpp)
target_link_libraries(asphaltene-floc PRIVATE afloc_app afloc_analysis afloc_reference afloc_flow_solver)
target_compile_options(asphaltene-floc PRIVATE ${AFLOC_WARNINGS})
install(TARGETS asphaltene-floc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
