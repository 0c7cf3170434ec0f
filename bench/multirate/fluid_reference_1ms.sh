#!/usr/bin/env bash
# The fluid time step's error in the 1 ms statistics of paper_u075 (issue 9: the fluid step chosen
# from measured error; docs/multirate.md "The fluid step's error at 1 ms"): the multi-rate
# integrator with H = dt_f and the library's default iteration criteria, 4 seeds with ensemble
# seed 1, so member k has the placement of member k of bench/multirate/statistics_1ms.sh's
# ensembles and the paired differences between any two are the errors of their settings.
#   bash bench/multirate/fluid_reference_1ms.sh [BUILD_DIR] [OUT_DIR] [PROCESSES] [SCHEME DT_S]...
# (default: bdf2 5e-8; each SCHEME DT_S pair makes OUT_DIR/multirate_SCHEME_DT_S; SEEDS=N in the
# environment runs N members instead of 4, the first N of the 4), then
#   python3 bench/multirate/compare_statistics.py OUT_DIR/multirate_bdf2_2.5e-8 OTHER --at 1e-3
set -euo pipefail
build=${1:-build}
out=${2:-bench-runs/statistics_1ms}
procs=${3:-1}
shift $(( $# < 3 ? $# : 3 ))
settings=("$@")
[ ${#settings[@]} -eq 0 ] && settings=(bdf2 5e-8)
here=$(cd "$(dirname "$0")" && pwd)
case="$here/../../cases/paper_u075.nml"
mkdir -p "$out"
for ((k = 0; k < ${#settings[@]}; k += 2)); do
  scheme=${settings[k]}; dt=${settings[k + 1]}
  [ -d "$out/multirate_${scheme}_${dt}" ] && { echo "exists: $out/multirate_${scheme}_${dt}"; continue; }
  "$build/bin/asphaltene-floc" ensemble "$case" --seeds "${SEEDS:-4}" --processes "$procs" --no-plots \
    --set "particles.integrator='multirate'" --set "particles.macro_step_s=$dt" \
    --set "coupling.fluid_time_step_s=$dt" --set "coupling.fluid_time_scheme='$scheme'" \
    --output "$out/multirate_${scheme}_${dt}"
done
