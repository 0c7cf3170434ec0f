#!/usr/bin/env bash
# The fluid step's options at a late state of a run (docs/performance.md, "A late state with the
# faster fluid step"): branches of SPAN seconds from RUN's checkpoint, interleaved ROUNDS times,
#   fast:    the case of RUN with the three FAST_FLUID options (fluid_mass_tolerance_step = 1e-4,
#            fluid_time_dominance = 0.25, fluid_max_outer_iterations = 1);
#   default: the same with the library's defaults (0, 1, 50);
#   default with another flow library, when OTHER_LIB names a folder holding a libporousflow.so.0
#            (for example a copy of build/fortran from an earlier commit; swapped by LD_LIBRARY_PATH).
# Prints the run wall time of each branch (timeseries.csv, last row: set-up excluded).
#   bash bench/fluid_step/late_state_branches.sh BUILD RUN [SPAN=1e-4] [ROUNDS=3] [OTHER_LIB]
# One thread each (--threads 1), so run it on an otherwise idle core.
set -euo pipefail
build=${1:?build dir}; run=${2:?run folder with a checkpoint}
span=${3:-1e-4}; rounds=${4:-3}; other_lib=${5:-}
exe="$build/bin/asphaltene-floc"
[[ -x "$exe" ]] || { echo "late_state_branches.sh: $exe missing (build it first)" >&2; exit 1; }
[[ -f "$run/checkpoint.bin" && -f "$run/case_resolved.nml" ]] || {
  echo "late_state_branches.sh: $run has no checkpoint.bin or case_resolved.nml" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
t0=$(/usr/bin/python3 -c "import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); print(r[-1]['time_s'])" \
  "$run/timeseries.csv")
end=$(/usr/bin/python3 -c "print(repr(float('$t0') + float('$span')))")
# the two cases: every key of the resolved case, the three fluid options set (or added to &coupling)
/usr/bin/python3 - "$run/case_resolved.nml" "$work" << 'PY'
import re, sys
text = open(sys.argv[1]).read()
def with_options(t, values):
    for key, value in values.items():
        t, n = re.subn(r'(\b%s\s*=\s*)\S+' % key, r'\g<1>%s' % value, t)
        if n == 0:
            t = re.sub(r'(&coupling\b[^\n]*\n)', r'\g<1>  %s = %s\n' % (key, value), t, count=1)
    return t
open(sys.argv[2] + '/fast.nml', 'w').write(with_options(text, {
    'fluid_mass_tolerance_step': '1e-4', 'fluid_time_dominance': '0.25', 'fluid_max_outer_iterations': '1'}))
open(sys.argv[2] + '/default.nml', 'w').write(with_options(text, {
    'fluid_mass_tolerance_step': '0.0', 'fluid_time_dominance': '1.0', 'fluid_max_outer_iterations': '50'}))
PY
echo "# $(date -u +%FT%TZ) branches of $span s from t = $t0 s of $run, load $(cut -d' ' -f1-3 /proc/loadavg)"
branch() {  # label case library-folder-or-empty
  local out="$work/out_$1_$r"
  if [[ -n "$3" ]]; then
    LD_LIBRARY_PATH="$3" "$exe" run "$2" --from "$run" --end-time "$end" --threads 1 --out "$out" \
      > "$out.log" 2>&1 || { cat "$out.log" >&2; exit 1; }
  else
    "$exe" run "$2" --from "$run" --end-time "$end" --threads 1 --out "$out" > "$out.log" 2>&1 \
      || { cat "$out.log" >&2; exit 1; }
  fi
  local wall
  wall=$(/usr/bin/python3 -c "import csv,sys,glob; r=list(csv.DictReader(open(glob.glob(sys.argv[1]+'/*/timeseries.csv')[0]))); print(r[-1]['wall_time_s'])" "$out")
  echo "$1 round $r: run wall $wall s"
}
for r in $(seq "$rounds"); do
  branch fast "$work/fast.nml" ""
  branch default "$work/default.nml" ""
  if [[ -n "$other_lib" ]]; then branch default_other_lib "$work/default.nml" "$other_lib"; fi
done
