#!/usr/bin/env bash
# The claims table of docs/results.md on the paper's own scene (cases/paper_u050.nml,
# paper_u075.nml, paper_u100.nml): runs of those cases, from any ensembles, branches or restarts,
# cut at one common end time (assemble_study.py), compared one by one, and judged by
# make_results.py with the same rules as the reduced scene's table. The figures are written as
# docs/figures/paper_scene_*.png and the blocks paper_claims and paper_study of docs/results.md
# are replaced (docs/results.md, "The claims on the paper's scene").
#
#   bash scripts/results/paper_scene_study.sh OUT END_S RUN...
#   ROW=bond_0.3x bash scripts/results/paper_scene_study.sh OUT - RUN...
#
# RUN: run folders of the paper cases (each reaching END_S); OUT: a new folder. With ROW (an id of
# scripts/results/sensitivity_rows.tsv) the runs join the study OUT as that sensitivity row, cut
# at the study's end time, and the sensitivity table (block paper_sensitivity) is written too. The runs of
# docs/results.md come from, per velocity and ensemble seed S (one member each, or SEEDS):
#   ENSEMBLE_SEED=S LATE_OPTIONS=1 bash bench/equilibrium/paper_to_equilibrium.sh build DIR \
#       cases/paper_u075.nml SEEDS 0.010 1
# Environment: BINARY (default build/bin/asphaltene-floc), PYTHON (default /usr/bin/python3),
# FIGURES (default docs/figures), DOC (default docs/results.md; empty: leave it alone), PROCESSES
# (compare runs at a time, default 2).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out=${1:?output folder}; end_s=${2:?common end time in s}; shift 2
[ $# -gt 0 ] || { echo "paper_scene_study.sh: no run folders given" >&2; exit 1; }
binary=${BINARY:-$root/build/bin/asphaltene-floc}
python=${PYTHON:-/usr/bin/python3}
figures=${FIGURES:-$root/docs/figures}
doc=${DOC-$root/docs/results.md}

if [ -n "${ROW:-}" ] && [ "$ROW" != base ]; then
  "$python" "$here/assemble_study.py" --out "$out" --row "$ROW" --binary "$binary" --processes "${PROCESSES:-2}" "$@"
  end_s=$(sed -n 's/^end_time_s=//p' "$out/study.txt")
else
  "$python" "$here/assemble_study.py" --out "$out" --end-time "$end_s" --binary "$binary" --processes "${PROCESSES:-2}" \
    --note "runs of the paper cases cut at $end_s s (scripts/results/assemble_study.py)" "$@"
fi
args=(--study "$out" --figures "$figures" --tables "$out/tables" --prefix paper_scene_
      --scene "paper scene, to $end_s s" --block-prefix paper_)
[ -n "$doc" ] && args+=(--update-doc "$doc")
"$python" "$here/make_results.py" "${args[@]}"
