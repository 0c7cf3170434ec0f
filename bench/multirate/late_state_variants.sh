#!/usr/bin/env bash
# The multi-rate options on one late state of a long run, interleaved: bench_coupled_paper from
# RUN's checkpoint for SPAN_S with each case (RUN's own case_resolved.nml with one or more
# numerical options changed), ROUNDS times; prints the wall time per simulated us, the shares
# and the fine body-steps of each.
#   bash bench/multirate/late_state_variants.sh BUILD RUN SPAN_S ROUNDS CASE...
# Used for docs/multirate.md ("Heavy clusters on longer fine steps"): the variants of
# fine_step_fluid_hold, sub_step_margin and fine_step_multiple_max at 18.25 ms of paper_u050.
set -euo pipefail
build=${1:?build dir}; run=${2:?run folder}; span=${3:?seconds}; rounds=${4:?rounds}; shift 4
bash "$(dirname "$0")/../ensure_built.sh" "$build" bench_coupled_paper
for ((r = 1; r <= rounds; ++r)); do
  for c in "$@"; do
    echo "== round $r: $c"
    "$build/bin/bench_coupled_paper" "$c" "$span" 1 "$run" |
      grep -E "wall time per|drag  |fragmentation|free flights|fine steps of a body|integration|missed"
  done
done
