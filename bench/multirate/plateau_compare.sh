#!/usr/bin/env bash
# The plateau of dynamic equilibrium under the multi-rate integrator against the uniform step
# (issue 9's plateau figures; docs/multirate.md, "Plateau on the default scene"): the built-in
# default case (cases/default.nml), 4 seeds each way with the same ensemble seed (member k has
# the same initial placement in both), one member at a time. Each uniform member costs
# about 2 CPU minutes. Further arguments go to both ensembles, for another scene, e.g. the
# default scene with flocs of tens of primaries at equilibrium (docs/multirate.md):
#   --set fragmentation.bond_strength_N=1e-8 --set run.end_time_s=3e-3
#   bash bench/multirate/plateau_compare.sh [BUILD_DIR] [OUT_DIR] [SEEDS] [--set group.key=value]...
set -euo pipefail
build=${1:-build}
out=${2:-bench-runs/plateau}
seeds=${3:-4}
shift $(( $# < 3 ? $# : 3 ))
here=$(cd "$(dirname "$0")" && pwd)
bash "$here/../ensure_built.sh" "$build" asphaltene-floc bench_multirate_plateau
case="$here/../../cases/default.nml"
mkdir -p "$out"
[ -e "$out/uniform/ensemble.json" ] ||
  "$build/bin/asphaltene-floc" ensemble "$case" --seeds "$seeds" --processes 1 --no-plots \
    --set "particles.integrator='uniform'" "$@" --output "$out/uniform"
[ -e "$out/multirate/ensemble.json" ] ||
  "$build/bin/asphaltene-floc" ensemble "$case" --seeds "$seeds" --processes 1 --no-plots \
    --set "particles.integrator='multirate'" "$@" --output "$out/multirate"
for way in uniform multirate; do
  "$build/bin/bench_multirate_plateau" "$out/$way"/members/*/ > "$out/${way}_plateau.tsv" 2> "$out/${way}_verdicts.txt"
done
/usr/bin/python3 "$here/plateau_compare.py" "$out/uniform_plateau.tsv" "$out/multirate_plateau.tsv"
