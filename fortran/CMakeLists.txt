# porous-flow library: SIMPLE solver for the volume-averaged Navier-Stokes equations (paper Eq 1-2).
# Target porousflow (alias PorousFlow::porousflow), Fortran modules pf_*, C API include/porous_flow.h.
# See docs/flow_library.md. Installed with: cmake --install <build> --component porousflow
set(PF_SOURCES
  src/pf_kinds.f90 src/pf_errors.f90 src/pf_options.f90 src/pf_grid.f90 src/pf_tridiagonal.f90
  src/pf_multigrid.f90 src/pf_state.f90 src/pf_boundary.f90 src/pf_momentum.f90
  src/pf_pressure_correction.f90 src/pf_solver.f90 src/pf_checkpoint.f90 src/pf_capi.f90 src/pf_api.f90)

# Shared: a C or C++ consumer links it without knowing the Fortran runtime.
add_library(porousflow SHARED ${PF_SOURCES})
add_library(PorousFlow::porousflow ALIAS porousflow)
set(PF_MODULE_SUBDIR porousflow/${CMAKE_Fortran_COMPILER_ID}-${CMAKE_Fortran_COMPILER_VERSION})
set_target_properties(porousflow PROPERTIES
  Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/mod
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME porousflow
  LINKER_LANGUAGE Fortran)
target_compile_options(porousflow PRIVATE
  $<$<Fortran_COMPILER_ID:GNU>:-std=f2018 -fimplicit-none -Wall -Wextra -Wno-compare-reals
                                -Wno-maybe-uninitialized $<$<CONFIG:Debug>:-fcheck=all -g>>)
# The momentum assembly's rows on threads (pf_set_threads; serial by default). PRIVATE: the
# shared library carries its OpenMP runtime, consumers need not know.
if(OpenMP_Fortran_FOUND)
  target_link_libraries(porousflow PRIVATE OpenMP::OpenMP_Fortran)
endif()
target_include_directories(porousflow PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/mod>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/${PF_MODULE_SUBDIR}>)

# Install: library, C header, .mod files in a compiler-specific folder, CMake package config.
include(CMakePackageConfigHelpers)
set(PF_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/PorousFlow)
install(TARGETS porousflow EXPORT PorousFlowTargets COMPONENT porousflow
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/include/porous_flow.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  COMPONENT porousflow)
install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/mod/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${PF_MODULE_SUBDIR}
  COMPONENT porousflow FILES_MATCHING PATTERN "*.mod")
install(EXPORT PorousFlowTargets NAMESPACE PorousFlow:: DESTINATION ${PF_CMAKE_DIR} COMPONENT porousflow)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/PorousFlowConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/PorousFlowConfig.cmake INSTALL_DESTINATION ${PF_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/PorousFlowConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/PorousFlowConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/PorousFlowConfigVersion.cmake
  DESTINATION ${PF_CMAKE_DIR} COMPONENT porousflow)
