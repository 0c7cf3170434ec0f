#!/usr/bin/env bash
# The multi-rate integrator against the uniform step on paper_u075, 4 seeds each way, to 1 ms
# (issue 9's statistics; docs/multirate.md "Statistics on the paper's scene"). Three ensembles
# with the same ensemble seed, so member k has the same initial placement in all of them:
#   uniform         the case as it is (uniform step, Euler fluid step of 1e-7 s);
#   multirate       the multi-rate integrator, H = dt_f = 1e-7 s;
#   multirate_fast  the multi-rate integrator with the cheaper fluid step of
#                   docs/performance_flow.md: BDF2 at dt_f = H = 2e-7 s, continuity met at 1e-4
#                   of the step's own velocity change, time dominance 0.25.
# The uniform members cost about 40 min each per core on an idle machine; run on a quiet
# machine, or resume with `asphaltene-floc ensemble --restart OUT_DIR/uniform`.
#   bash bench/multirate/statistics_1ms.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
build=${1:-build}
out=${2:-bench-runs/statistics_1ms}
here=$(cd "$(dirname "$0")" && pwd)
case="$here/../../cases/paper_u075.nml"
mkdir -p "$out"
"$build/bin/asphaltene-floc" ensemble "$case" --seeds 4 --processes 2 --no-plots \
  --set "particles.integrator='multirate'" --output "$out/multirate"
"$build/bin/asphaltene-floc" ensemble "$case" --seeds 4 --processes 2 --no-plots \
  --set "particles.integrator='multirate'" --set "particles.macro_step_s=2.0e-7" \
  --set "coupling.fluid_time_step_s=2.0e-7" --set "coupling.fluid_time_scheme='bdf2'" \
  --set "coupling.fluid_mass_tolerance_step=1.0e-4" --set "coupling.fluid_time_dominance=0.25" \
  --output "$out/multirate_fast"
"$build/bin/asphaltene-floc" ensemble "$case" --seeds 4 --processes 2 --no-plots \
  --set "particles.integrator='uniform'" --output "$out/uniform"
python3 "$here/compare_statistics.py" "$out/uniform" "$out/multirate"
python3 "$here/compare_statistics.py" "$out/uniform" "$out/multirate_fast"
