# afloc_io: case files (namelist parser, schema), run folder and manifest, CSV / VTK writers, progress line.
add_library(afloc_io
  diagnostic.cpp
  number_format.cpp
  namelist.cpp
  case_schema.cpp
  atomic_file.cpp
  csv_writer.cpp
  csv_reader.cpp
  vtk_writer.cpp
  json.cpp
  utf8.cpp
  build_info.cpp
  run_folder.cpp
  progress.cpp
  binary_archive.cpp
)
target_link_libraries(afloc_io PUBLIC afloc_core)
target_compile_options(afloc_io PRIVATE ${AFLOC_WARNINGS})

# Commit of the source tree for manifest.json, read at configure time ("-dirty" if the tree had
# uncommitted changes then; "unknown" outside a git tree). Re-configuring after a commit refreshes
# it: HEAD's log is a configure dependency, so `cmake --build` re-runs configure after a commit.
set(afloc_git_commit "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    OUTPUT_VARIABLE afloc_git_hash OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE afloc_git_result ERROR_QUIET)
  if(afloc_git_result EQUAL 0 AND afloc_git_hash)
    set(afloc_git_commit "${afloc_git_hash}")
    execute_process(COMMAND ${GIT_EXECUTABLE} status --porcelain
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      OUTPUT_VARIABLE afloc_git_status OUTPUT_STRIP_TRAILING_WHITESPACE
      RESULT_VARIABLE afloc_git_status_result ERROR_QUIET)
    if(NOT afloc_git_status_result EQUAL 0 OR afloc_git_status)
      set(afloc_git_commit "${afloc_git_commit}-dirty")
    endif()
    if(EXISTS ${PROJECT_SOURCE_DIR}/.git/logs/HEAD)
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/.git/logs/HEAD)
    endif()
  endif()
endif()

set(afloc_sundials_version "${SUNDIALS_VERSION}")
if(NOT afloc_sundials_version)
  set(afloc_sundials_version "unknown")
endif()
set(afloc_fortran_version "${CMAKE_Fortran_COMPILER_VERSION}")
if(NOT afloc_fortran_version)
  set(afloc_fortran_version "unknown")
endif()

# Only build_info.cpp sees these, so a new commit or version recompiles one file.
set_source_files_properties(build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "AFLOC_PROJECT_VERSION=\"${PROJECT_VERSION}\";AFLOC_GIT_COMMIT=\"${afloc_git_commit}\";AFLOC_CXX_COMPILER_ID=\"${CMAKE_CXX_COMPILER_ID}\";AFLOC_BUILD_TYPE=\"$<IF:$<CONFIG:>,unknown,$<CONFIG>>\";AFLOC_SUNDIALS_VERSION=\"${afloc_sundials_version}\";AFLOC_FORTRAN_COMPILER_VERSION=\"${afloc_fortran_version}\"")
message(STATUS "afloc_io: git commit ${afloc_git_commit}, SUNDIALS ${afloc_sundials_version}, gfortran ${afloc_fortran_version}")
