#!/usr/bin/env bash
# Two builds on the same late state of a run, interleaved: each round copies RUN (a stopped or
# running run folder with a checkpoint) and resumes it with build A, then with build B, for SPAN_S
# past the checkpoint, one thread; prints the user CPU time of each. Start-up (reading the
# checkpoint, the initial steady flow solve) is in both: time it with a tiny SPAN_S.
#   bash bench/multirate/restart_ab.sh BUILD_A BUILD_B RUN SPAN_S [ROUNDS]
# Used for docs/performance.md ("The multi-rate integrator on the paper's scene"): a late state
# of paper_u075 (flocs of tens of primaries) costs differently from the first microseconds.
set -euo pipefail
a=${1:?build A}; b=${2:?build B}; run=${3:?run folder}; span=${4:?seconds}; rounds=${5:-2}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cp -r "$run" "$scratch/source"
# the checkpoint's time, from the refusal of a restart that would end before it
t0=$("$a/bin/asphaltene-floc" run --restart "$scratch/source" --end-time 1e-300 2>&1 |
     sed -n 's/.* is at t = \([^ ]*\) s, not before.*/\1/p' || true)
if [ -z "$t0" ]; then
  echo "restart_ab.sh: $run has no checkpoint to resume" >&2; exit 1
fi
end=$(python3 -c "print($t0 + $span)")
for ((r = 1; r <= rounds; ++r)); do
  for side in A B; do
    build=$a; [ $side = B ] && build=$b
    rm -rf "$scratch/run"; cp -r "$scratch/source" "$scratch/run"
    /usr/bin/time -f "$side round $r: user %U s" "$build/bin/asphaltene-floc" run --restart "$scratch/run" \
      --end-time "$end" --threads 1 > /dev/null
  done
done
