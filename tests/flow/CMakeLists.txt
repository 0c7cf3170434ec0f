# Tests of the porous-flow library (fortran/) and its C++ wrapper (cpp/flow, afloc_flow_solver).
afloc_add_gtest(test_flow_api LABEL unit SOURCES test_flow_api.cpp LIBS afloc_flow_solver)
afloc_add_gtest(test_flow_verification LABEL verification SOURCES test_flow_verification.cpp LIBS afloc_flow_solver)

# Fortran-side unit tests: the module API used directly, without the C layer.
add_executable(test_pf_fortran test_pf_fortran.f90)
target_link_libraries(test_pf_fortran PRIVATE PorousFlow::porousflow)
add_test(NAME flow.fortran_unit COMMAND test_pf_fortran)
set_tests_properties(flow.fortran_unit PROPERTIES LABELS unit TIMEOUT 60)

# The installed package: cmake --install into a prefix in the build tree, then configure, build and
# run examples/ against it with find_package(PorousFlow).
add_test(NAME flow.install_examples
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install_prefix
    -DEXAMPLES_SRC=${PROJECT_SOURCE_DIR}/examples
    -DEXAMPLES_BUILD=${CMAKE_CURRENT_BINARY_DIR}/examples_build
    -DC_COMPILER=${CMAKE_C_COMPILER} -DFortran_COMPILER=${CMAKE_Fortran_COMPILER}
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_examples.cmake)
set_tests_properties(flow.install_examples PROPERTIES LABELS verification TIMEOUT 120)
