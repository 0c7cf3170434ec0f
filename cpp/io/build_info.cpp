#include "io/build_info.hpp"

#include <Eigen/Core>

// Set per source file by cpp/io/CMakeLists.txt, so a new commit recompiles only this file.
#ifndef AFLOC_PROJECT_VERSION
#define AFLOC_PROJECT_VERSION "unknown"
#endif
#ifndef AFLOC_GIT_COMMIT
#define AFLOC_GIT_COMMIT "unknown"
#endif
#ifndef AFLOC_CXX_COMPILER_ID
#define AFLOC_CXX_COMPILER_ID "unknown"
#endif
#ifndef AFLOC_BUILD_TYPE
#define AFLOC_BUILD_TYPE "unknown"
#endif
#ifndef AFLOC_SUNDIALS_VERSION
#define AFLOC_SUNDIALS_VERSION "unknown"
#endif
#ifndef AFLOC_FORTRAN_COMPILER_VERSION
#define AFLOC_FORTRAN_COMPILER_VERSION "unknown"
#endif

namespace afloc::io {

namespace {
std::string or_unknown(const char* s) { return (s && *s) ? s : "unknown"; }
}  // namespace

const BuildInfo& build_info() {
  static const BuildInfo info{
      "asphaltene-floc",
      or_unknown(AFLOC_PROJECT_VERSION),
      or_unknown(AFLOC_GIT_COMMIT),
      or_unknown(AFLOC_CXX_COMPILER_ID),
      or_unknown(__VERSION__),
      std::to_string(__cplusplus),
      or_unknown(AFLOC_BUILD_TYPE),
      std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
          std::to_string(EIGEN_MINOR_VERSION),
      or_unknown(AFLOC_SUNDIALS_VERSION),
      or_unknown(AFLOC_FORTRAN_COMPILER_VERSION),
  };
  return info;
}

}  // namespace afloc::io
