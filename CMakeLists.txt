# asphaltene-floc: DEM-CFD simulation of asphaltene flocculation in a 2D shear flow.
# Layout (see docs/architecture.md):
#   fortran/  porous-flow SIMPLE library (Fortran 2008) + C API (include/porous_flow.h)
#   cpp/      C++ modules, one folder per physical idea, one library per folder
#   tests/    GoogleTest suites and the Fortran test harness (ctest labels unit, verification, slow)
#   bench/    Google Benchmark programs and benchmark scripts
cmake_minimum_required(VERSION 3.20)
project(asphaltene_floc VERSION 0.1.0 LANGUAGES C CXX Fortran)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release by default)" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(AFLOC_BUILD_TESTS "Build the test suites" ON)
option(AFLOC_BUILD_BENCH "Build the benchmarks (needs libbenchmark-dev)" ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(AflocSanitize)  # option AFLOC_SANITIZE (ASan + UBSan), before any target

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)  # targets SUNDIALS::cvode_shared, ::nvecserial_shared, ::sunlinsoldense_shared, ...
# Threads of the DEM passes (docs/performance.md, "Threads"): the compiler's OpenMP (libgomp
# with GCC), no new package. Without it everything builds and runs on one thread.
find_package(OpenMP COMPONENTS CXX Fortran)
if(OpenMP_CXX_FOUND)
  message(STATUS "OpenMP ${OpenMP_CXX_VERSION}: the DEM passes can use threads (&run threads)")
else()
  message(STATUS "OpenMP not found: the DEM runs on one thread")
endif()

# The flow library stands on its own (other codes link it); the C++ code uses it.
add_subdirectory(fortran)
add_subdirectory(cpp)

if(AFLOC_BUILD_TESTS)
  enable_testing()
  include(AflocTesting)
  add_subdirectory(tests)
endif()

if(AFLOC_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is skipped (apt-get install libbenchmark-dev)")
  endif()
endif()
