# afloc_add_gtest(NAME LABEL <unit|verification|slow> SOURCES ... LIBS ...)
# One GoogleTest executable; each TEST becomes a ctest test carrying LABEL.
include(GoogleTest)
find_package(GTest REQUIRED)

# One precompiled header for every test executable: GoogleTest, Eigen and the standard headers
# the suites use. The suites are about seventy small files; parsing these headers took about a
# fifth of their compile time, and the build is most of CI's time. The header is built once
# (afloc_test_pch) and reused by every test target, which must then share its compile flags:
# the same definitions and OpenMP. AFLOC_TEST_PCH=OFF builds without it (same results).
# The test code itself (not the libraries it tests, which keep the build type's flags) is
# compiled at -O1 in a Release build: at -O3 the optimizer spends most of a suite's compile time
# on the code GoogleTest's macros expand to, and the suites run no faster for it (the whole
# `-LE slow` set takes the same 59 s either way).
set(AFLOC_TEST_OPT $<$<CONFIG:Release>:-O1>)
option(AFLOC_TEST_PCH "Build the test suites with one shared precompiled header" ON)
if(AFLOC_TEST_PCH)
  file(WRITE ${PROJECT_BINARY_DIR}/afloc_test_pch.cpp "// translation unit of the shared test precompiled header\n")
  add_library(afloc_test_pch OBJECT ${PROJECT_BINARY_DIR}/afloc_test_pch.cpp)
  # An object library would be compiled -fPIC and the executables -fPIE, and a header
  # precompiled with one is not used by the other: neither flag on either (the compiler's
  # default then holds for both).
  set_target_properties(afloc_test_pch PROPERTIES POSITION_INDEPENDENT_CODE OFF)
  target_link_libraries(afloc_test_pch PRIVATE GTest::gtest Eigen3::Eigen)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(afloc_test_pch PRIVATE OpenMP::OpenMP_CXX)
  endif()
  target_compile_definitions(afloc_test_pch PRIVATE AFLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(afloc_test_pch PRIVATE ${AFLOC_TEST_OPT})
  target_precompile_headers(afloc_test_pch PRIVATE
    <gtest/gtest.h> <Eigen/Core>
    <algorithm> <cmath> <cstdio> <cstdlib> <filesystem> <fstream> <limits> <map> <memory>
    <random> <set> <sstream> <string> <vector>)
endif()

# Every test runs with OpenMP's threads waiting passively: ctest -j2 runs two tests at once on
# two cores, and threads that spin while they wait (libgomp's default) then steal the cores
# the other test needs. With it the `-LE slow` set takes 28 s instead of 59 s, with the same
# results (the wait policy changes no arithmetic).
set(AFLOC_TEST_ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

function(afloc_add_gtest name)
  cmake_parse_arguments(A "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT A_LABEL)
    message(FATAL_ERROR "afloc_add_gtest(${name}): LABEL is required (unit, verification or slow)")
  endif()
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE AFLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE ${AFLOC_TEST_OPT})
  if(AFLOC_TEST_PCH)
    if(OpenMP_CXX_FOUND)
      target_link_libraries(${name} PRIVATE OpenMP::OpenMP_CXX)
    endif()
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE OFF)
    target_precompile_headers(${name} REUSE_FROM afloc_test_pch)
  endif()
  gtest_discover_tests(${name}
    PROPERTIES LABELS ${A_LABEL} ENVIRONMENT "${AFLOC_TEST_ENVIRONMENT}"
    DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
