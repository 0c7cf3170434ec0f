#!/usr/bin/env bash
# A converged-fluid reference for the 1 ms statistics of paper_u075 (issue 9: the fluid time step
# chosen from measured error; docs/multirate.md "Which fluid step is nearer converged"): the
# multi-rate integrator with a BDF2 fluid step of dt_f = H = 5e-8 s and the library's default
# iteration criteria, 4 seeds with ensemble seed 1, so member k has the placement of member k of
# bench/multirate/statistics_1ms.sh's ensembles (their paired differences against this one are the
# fluid-step errors of Euler at 1e-7 s and of the cheaper BDF2 step at 2e-7 s).
#   bash bench/multirate/fluid_reference_1ms.sh [BUILD_DIR] [OUT_DIR] [PROCESSES]
# then python3 bench/multirate/compare_statistics.py OUT_DIR/multirate_bdf2_5e-8 OTHER --at 1e-3
set -euo pipefail
build=${1:-build}
out=${2:-bench-runs/statistics_1ms}
procs=${3:-1}
here=$(cd "$(dirname "$0")" && pwd)
case="$here/../../cases/paper_u075.nml"
mkdir -p "$out"
"$build/bin/asphaltene-floc" ensemble "$case" --seeds 4 --processes "$procs" --no-plots \
  --set "particles.integrator='multirate'" --set "particles.macro_step_s=5.0e-8" \
  --set "coupling.fluid_time_step_s=5.0e-8" --set "coupling.fluid_time_scheme='bdf2'" \
  --output "$out/multirate_bdf2_5e-8"
