#!/usr/bin/env bash
# Builds benchmark targets on demand: they are not part of the default build (`cmake --build
# build` builds the library, the program and the tests; bench/CMakeLists.txt). A benchmark
# script calls this before it runs its executables; up to date targets cost a second.
#   bash bench/ensure_built.sh BUILD_DIR TARGET...
set -euo pipefail
build=${1:?build dir}; shift
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  echo "ensure_built.sh: $build is not a CMake build folder (cmake -S . -B $build first)" >&2
  exit 1
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! cmake --build "$build" -j2 --target "$@" > "$log" 2>&1; then
  cat "$log" >&2
  echo "ensure_built.sh: building $* in $build failed (benchmarks need libbenchmark-dev and" \
       "-DAFLOC_BUILD_BENCH=ON, the default)" >&2
  exit 1
fi
