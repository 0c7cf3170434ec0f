#pragma once
// What built this binary: recorded in every manifest.json so a run can be traced to its code.
#include <string>

namespace afloc::io {

/// Versions and build settings, fixed at configure / compile time (see cpp/io/CMakeLists.txt).
struct BuildInfo {
  std::string project;           ///< "asphaltene-floc"
  std::string version;           ///< PROJECT_VERSION
  std::string git_commit;        ///< short hash, "-dirty" if the tree had changes at configure time, or "unknown"
  std::string compiler_id;       ///< CMAKE_CXX_COMPILER_ID, e.g. "GNU"
  std::string compiler_version;  ///< __VERSION__ of the compiler
  std::string cxx_standard;      ///< __cplusplus, e.g. "202002"
  std::string build_type;        ///< Release, Debug, ...
  std::string eigen_version;     ///< EIGEN_WORLD_VERSION.MAJOR.MINOR
  std::string sundials_version;  ///< SUNDIALS_VERSION from find_package, or "unknown"
  std::string fortran_compiler_version;  ///< CMAKE_Fortran_COMPILER_VERSION (gfortran), or "unknown"
};

/// The build information of this binary.
const BuildInfo& build_info();

}  // namespace afloc::io
