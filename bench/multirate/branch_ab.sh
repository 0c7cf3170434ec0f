#!/usr/bin/env bash
# Two cases on the same late state of a run, interleaved, one build: each round branches RUN's
# checkpoint (run CASE --from RUN) with CASE_A, then with CASE_B, for SPAN_S past the checkpoint,
# one thread, and prints the user CPU time of each; then the start-up (reading the checkpoint)
# alone, to subtract. CASE_A is usually RUN's own case_resolved.nml, CASE_B the same with one
# numerical option changed (the output folders go to a scratch directory).
#   bash bench/multirate/branch_ab.sh BUILD RUN CASE_A CASE_B SPAN_S [ROUNDS]
# Used for docs/multirate.md ("Held fluid sample of flocs on fine steps").
set -euo pipefail
build=${1:?build dir}; run=${2:?run folder}; case_a=${3:?case A}; case_b=${4:?case B}
span=${5:?seconds}; rounds=${6:-2}
bash "$(dirname "$0")/../ensure_built.sh" "$build" asphaltene-floc
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
exe="$build/bin/asphaltene-floc"
# the checkpoint's time, from the refusal of a branch that would end before it
t0=$("$exe" run "$case_a" --from "$run" --end-time 1e-300 --out "$scratch" 2>&1 |
     sed -n 's/.* is at t = \([^ ]*\) s, not before.*/\1/p' || true)
if [ -z "$t0" ]; then
  echo "branch_ab.sh: $run has no checkpoint that $case_a can take" >&2; exit 1
fi
end=$(python3 -c "print($t0 + $span)")
for ((r = 1; r <= rounds; ++r)); do
  for side in A B; do
    c=$case_a; [ $side = B ] && c=$case_b
    /usr/bin/time -f "$side round $r: user %U s" "$exe" run "$c" --from "$run" --end-time "$end" \
      --threads 1 --out "$scratch" > /dev/null
  done
done
start_end=$(python3 -c "print($t0 + 1e-10)")
/usr/bin/time -f "start-up: user %U s" "$exe" run "$case_a" --from "$run" --end-time "$start_end" \
  --threads 1 --out "$scratch" > /dev/null
