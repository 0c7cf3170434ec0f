#!/usr/bin/env bash
# Interleaved speed of the paper case (docs/multirate.md "Speed on the paper's scene"): the
# uniform step over 2 us and three multi-rate variants (no sub-steps, sub-steps with the full
# margin, sub-steps with the scaled margin) over 20 us, twice.
#   bash bench/multirate/paper_speed.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
here=$(cd "$(dirname "$0")" && pwd)
bash "$here/../ensure_built.sh" "$build" bench_coupled_paper
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
base="$here/paper_u075_multirate.nml"
sed -e "s/integrator = 'multirate'/integrator = 'multirate', sub_step_ratio = 0/" "$base" > "$tmp/nosub.nml"
cp "$base" "$tmp/full.nml"
sed -e "s/integrator = 'multirate'/integrator = 'multirate', sub_step_margin = 'scaled'/" "$base" > "$tmp/scaled.nml"
for round in 1 2; do
  echo "round $round: uniform"
  "$build/bin/bench_coupled_paper" "$here/../coupled/paper_u075_uniform.nml" 2e-6 | grep -E "per simulated"
  for v in nosub full scaled; do
    echo "round $round: multirate $v"
    "$build/bin/bench_coupled_paper" "$tmp/$v.nml" 2e-5 | grep -E "per simulated|SIMPLE|flights  |share of bodies"
  done
done
