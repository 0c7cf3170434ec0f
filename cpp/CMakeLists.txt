# One library per physical idea (folder); the executable lives in app/.
# A folder joins the build when it has a CMakeLists.txt.
set(AFLOC_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(NOT OpenMP_CXX_FOUND)  # the threads' pragmas (dem/parallel.hpp) are then ignored, by design
  list(APPEND AFLOC_WARNINGS -Wno-unknown-pragmas)
endif()
foreach(module core io dem drag flow flocs coupling reference analysis app ensemble)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
