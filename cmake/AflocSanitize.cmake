# AFLOC_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer for C, C++ and Fortran, with
# float-cast-overflow (which GCC's `undefined` leaves out; it catches a float-to-integer
# conversion out of range, as a diverged position sizing a table). Every report stops the
# program (-fno-sanitize-recover), so a test with undefined behaviour fails.
#   cmake -S . -B build-sanitize -DAFLOC_SANITIZE=ON && cmake --build build-sanitize -j2
#   ctest --test-dir build-sanitize -L unit
# AFLOC_SANITIZE_LINK_OPTIONS is also written into the installed PorousFlowConfig.cmake: a
# program linked against a sanitized library needs the sanitizer runtimes linked first.
option(AFLOC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (C, C++, Fortran)" OFF)
set(AFLOC_SANITIZE_LINK_OPTIONS "")
if(AFLOC_SANITIZE)
  set(afloc_sanitizers "-fsanitize=address,undefined,float-cast-overflow")
  add_compile_options(${afloc_sanitizers} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  # The instrumentation makes GCC 12 see "maybe uninitialized" members in libstdc++'s <regex>
  # that a plain build does not: a false positive of the instrumented code, silenced here only.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wno-maybe-uninitialized>)
  endif()
  add_link_options(${afloc_sanitizers})
  set(AFLOC_SANITIZE_LINK_OPTIONS "${afloc_sanitizers}")
  message(STATUS "AFLOC_SANITIZE: building with ${afloc_sanitizers}")
endif()
