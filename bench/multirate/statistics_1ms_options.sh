#!/usr/bin/env bash
# The three late-state options of the multi-rate integrator (fine_step_fluid_hold = 10,
# sub_step_margin = 'scaled', fine_step_multiple_max = 20) on paper_u075 to 1 ms, 4 seeds, and
# the multi-rate integrator as the case is, with the ensemble seed of statistics_1ms.sh, so that
# member k has the initial placement of member k of the uniform-step reference there
# (docs/multirate.md "The late-state options at 1 ms"). About 2-3 minutes per member.
#   bash bench/multirate/statistics_1ms_options.sh [BUILD_DIR] [OUT_DIR]
# then: python3 bench/multirate/compare_statistics.py OUT_DIR/multirate OUT_DIR/options --at 1e-3
set -euo pipefail
build=${1:-build}
out=${2:-bench-runs/statistics_1ms_options}
here=$(cd "$(dirname "$0")" && pwd)
case="$here/../../cases/paper_u075.nml"
mkdir -p "$out"
"$build/bin/asphaltene-floc" ensemble "$case" --seeds 4 --processes 1 --no-plots \
  --set "particles.integrator='multirate'" --set "particles.fine_step_fluid_hold=10" \
  --set "particles.sub_step_margin='scaled'" --set "particles.fine_step_multiple_max=20" \
  --output "$out/options"
"$build/bin/asphaltene-floc" ensemble "$case" --seeds 4 --processes 1 --no-plots \
  --set "particles.integrator='multirate'" --output "$out/multirate"
python3 "$here/compare_statistics.py" "$out/multirate" "$out/options" --at 1e-3
