# Benchmarks: built on demand, not by `cmake --build build` (the tests' build is most of CI's
# time and needs none of them). `cmake --build build --target benchmarks` builds them all,
# `--target bench_scale` one; the scripts under bench/ build what they run
# (bench/ensure_built.sh).
add_custom_target(benchmarks)
file(GLOB afloc_bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${afloc_bench_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir} EXCLUDE_FROM_ALL)
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    if(targets)
      add_dependencies(benchmarks ${targets})
    endif()
  endif()
endforeach()
