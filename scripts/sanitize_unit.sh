#!/usr/bin/env bash
# Builds the unit-test executables of the parser, the DEM, the flocs, the coupling and the flow
# library with AddressSanitizer + UndefinedBehaviorSanitizer and runs them; any report fails.
#   bash scripts/sanitize_unit.sh [BUILD_DIR] [--with-corpus-replay]
# --with-corpus-replay also replays the fuzz corpus and the case files through the whole
# command-line parser under the sanitizers. CI leaves it out: it builds the app, analysis and
# reference libraries (a fifth of the step's compile time) for a parser that test_io already
# runs sanitized.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build-sanitize}
# The flow library's out-of-memory tests ask for more than the machine has and expect the
# allocation to fail with a code (allocate stat=): ASan must return null, not abort.
export ASAN_OPTIONS=${ASAN_OPTIONS:-allocator_may_return_null=1}
replay=0
[ "${2:-}" = "--with-corpus-replay" ] && replay=1
targets=(test_io test_dem_unit test_flocs_unit test_coupling_unit test_flow_api test_pf_fortran)
[ $replay -eq 1 ] && targets+=(fuzz_corpus_replay)
# Debug, with assert() on and, in the flow library, gfortran's -fcheck=all bounds checks. C and
# C++ at -O0: under the sanitizers -O1 takes up to 7x the compile time (dem_system.cpp: 32 s
# against 4.5 s) and CI's budget is mostly compilation; the tests then run about 19 s longer,
# still less than the compile time saved. The Fortran library at -O1: its tests run 3x longer at
# -O0 for a small compile time.
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS_DEBUG=-O0 -DCMAKE_CXX_FLAGS_DEBUG=-O0 \
  -DCMAKE_Fortran_FLAGS_DEBUG=-O1 -DAFLOC_SANITIZE=ON -DAFLOC_BUILD_BENCH=OFF > /dev/null
cmake --build "$dir" -j2 --target "${targets[@]}"
for t in test_io test_dem_unit test_flocs_unit test_coupling_unit test_flow_api; do
  (cd "$dir" && "./bin/$t" --gtest_brief=1)
done
"$dir/bin/test_pf_fortran"
if [ $replay -eq 1 ]; then "$dir/bin/fuzz_corpus_replay" tests/fuzz/corpus cases; fi
echo "sanitizer unit tests: all passed"
