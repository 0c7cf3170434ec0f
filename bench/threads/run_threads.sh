#!/usr/bin/env bash
# One thread against two (issue 12, docs/performance.md "Threads"): wall time of the same work,
# interleaved (1, 2, 1, 2, ...) so that both see the same load, ratios from one run:
#   paper case (cases/paper_u075.nml, two-way coupled, 5000 primaries), uniform (bench/coupled/paper_u075_uniform.nml) and multi-rate
#     (bench/multirate/paper_u075_multirate.nml), build/bin/bench_coupled_paper;
#   the 5e5-primary half channel of bench_scale (prescribed flow), uniform and multi-rate.
#   bash bench/threads/run_threads.sh [BUILD_DIR=build] [ROUNDS=2] [PAPER_UNIFORM_S=5e-7]
#        [PAPER_MULTIRATE_S=1e-5] [SCALE_PRIMARIES=500000] [SCALE_STEPS=100] [SCALE_MACRO=3]
# About 10 minutes of CPU with the defaults. The machine must be otherwise idle: on a loaded
# machine a thread that waits at the end of a pass for its descheduled partner loses the gain
# (and more); the load average is printed with every run. On a loaded machine
# OMP_WAIT_POLICY=passive (waiting threads sleep instead of spinning) limits the loss
# (docs/performance.md, Threads).
# Prints each run's wall time, the load average, and the ratio t(1 thread) / t(2 threads).
set -euo pipefail
build="${1:-build}"
rounds="${2:-2}"
paper_uniform_s="${3:-5e-7}"
paper_multirate_s="${4:-1e-5}"
scale_n="${5:-500000}"
scale_steps="${6:-100}"
scale_macro="${7:-3}"
here="$(cd "$(dirname "$0")/../.." && pwd)"
bash "$(dirname "$0")/../ensure_built.sh" "$build" bench_coupled_paper bench_scale
paper="$build/bin/bench_coupled_paper"
scale="$build/bin/bench_scale"
for exe in "$paper" "$scale"; do
  [[ -x "$exe" ]] || { echo "run_threads.sh: $exe missing (build it first)" >&2; exit 1; }
done
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
load() { cut -d' ' -f1 /proc/loadavg; }
# wall seconds of one run: the paper benchmark prints "wall time per simulated microsecond",
# bench_scale prints wall_s
paper_run() {  # label case span threads
  local l0; l0=$(load)
  local w; w=$("$paper" "$2" "$3" "$4" | sed -n 's/^wall time per simulated microsecond: \([0-9.e+-]*\) s.*/\1/p')
  echo "$1 threads=$4 wall_s_per_us=$w load=$l0" | tee -a "$out"
}
scale_run() {  # label threads options...
  local label=$1 t=$2; shift 2
  local l0; l0=$(load)
  local w; w=$("$scale" "$@" --threads "$t" | sed -n 's/.* wall_s=\([0-9.e+-]*\) .*/\1/p')
  echo "$label threads=$t wall_s=$w load=$l0" | tee -a "$out"
}
echo "# $(date -u +%FT%TZ) $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)," \
  "OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-(unset)}"
for r in $(seq "$rounds"); do
  for t in 1 2; do paper_run paper_uniform "$here/bench/coupled/paper_u075_uniform.nml" "$paper_uniform_s" "$t"; done
  for t in 1 2; do paper_run paper_multirate "$here/bench/multirate/paper_u075_multirate.nml" "$paper_multirate_s" "$t"; done
  for t in 1 2; do scale_run scale_uniform "$t" --primaries "$scale_n" --drag gidaspow --steps "$scale_steps"; done
  for t in 1 2; do
    scale_run scale_multirate "$t" --primaries "$scale_n" --integrator multirate --drag gidaspow \
      --macro-steps "$scale_macro"
  done
done
echo "# end $(date -u +%FT%TZ) load $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "$out" << 'PY'
import sys
runs = {}
for line in open(sys.argv[1]):
    label, *kv = line.split()
    d = dict(x.split("=", 1) for x in kv)
    w = float(d.get("wall_s", d.get("wall_s_per_us")))
    runs.setdefault(label, []).append((int(d["threads"]), w, d["load"]))
print("\nvariant\tround\twall 1 thread\twall 2 threads\tratio 1/2\tload at start")
for label, rs in runs.items():
    ones = [r for r in rs if r[0] == 1]
    twos = [r for r in rs if r[0] == 2]
    for k, (a, b) in enumerate(zip(ones, twos), 1):
        print(f"{label}\t{k}\t{a[1]:.4g}\t{b[1]:.4g}\t{a[1] / b[1]:.2f}\t{a[2]}, {b[2]}")
PY
