# afloc_add_gtest(NAME LABEL <unit|verification|slow> SOURCES ... LIBS ...)
# One GoogleTest executable; each TEST becomes a ctest test carrying LABEL.
include(GoogleTest)
find_package(GTest REQUIRED)

function(afloc_add_gtest name)
  cmake_parse_arguments(A "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT A_LABEL)
    message(FATAL_ERROR "afloc_add_gtest(${name}): LABEL is required (unit, verification or slow)")
  endif()
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE AFLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name}
    PROPERTIES LABELS ${A_LABEL}
    DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
