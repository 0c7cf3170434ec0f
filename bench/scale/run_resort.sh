#!/usr/bin/env bash
# Spatial order of the stores (issue 12; docs/performance.md "Spatial order (issue 12)"): ns per
# particle-step of bench_scale with the stores in creation order (--resort 0) and re-sorted into
# Morton order (--resort R: at the start and after every R contact-list rebuilds), the two
# interleaved scene by scene in one run so that their ratio is comparable on a shared machine:
#   uniform step: Gidaspow, and flocs of 20 (coalescence and fragmentation);
#   multi-rate:   Gidaspow, and flocs of 20.
#   bash bench/scale/run_resort.sh [BUILD_DIR=build] [COUNTS="5000 50000"] [REPEATS=2]
#        [STEPS=1000] [MACRO_STEPS=10] [R=16]
# Prints the bench_scale lines and a table: the median over the repeats of each variant's
# ns per particle-step in creation order and sorted, and of the pairs' ratio sorted / creation.
set -euo pipefail
build="${1:-build}"
counts="${2:-5000 50000}"
repeats="${3:-2}"
steps="${4:-1000}"
macro="${5:-10}"
resort="${6:-16}"
bash "$(dirname "$0")/../ensure_built.sh" "$build" bench_scale
exe="$build/bin/bench_scale"
[[ -x "$exe" ]] || { echo "run_resort.sh: $exe missing (build it first)" >&2; exit 1; }
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
run() {  # label, bench_scale options
  local label=$1; shift
  local load; load=$(cut -d' ' -f1 /proc/loadavg)
  local line; line=$("$exe" "$@")
  echo "$label $line load=$load"
  echo "$label $line load=$load" | grep "primaries=" >> "$out"
}
echo "# $(date -u +%FT%TZ) $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
for n in $counts; do
  for ((k = 0; k < repeats; ++k)); do
    for r in 0 "$resort"; do
      run "uniform_gidaspow" --primaries "$n" --drag gidaspow --steps "$steps" --resort "$r"
      run "uniform_flocs20" --primaries "$n" --drag gidaspow --floc-size 20 --steps "$steps" --resort "$r"
      run "multirate_gidaspow" --primaries "$n" --integrator multirate --drag gidaspow \
        --macro-steps "$macro" --resort "$r"
      run "multirate_flocs20" --primaries "$n" --integrator multirate --drag gidaspow --floc-size 20 \
        --macro-steps "$macro" --resort "$r"
    done
  done
done
/usr/bin/python3 - "$out" << 'PYEOF'
import sys, statistics
runs = {}
for line in open(sys.argv[1]):
    if "primaries=" not in line: continue
    label, *kv = line.split()
    d = dict(x.split("=", 1) for x in kv)
    n = round(float(d["primaries"]), -3)
    runs.setdefault((label, n), {}).setdefault(d["resort"] != "0", []).append(float(d["ns_per_particle_step"]))
counts = sorted({n for _, n in runs})
labels = sorted({l for l, _ in runs})
print("| variant | " + " | ".join(f"{n:g}" for n in counts) + " |")
print("|---|" + "---|" * len(counts))
for l in labels:
    cells = []
    for n in counts:
        r = runs.get((l, n))
        if not r or False not in r or True not in r: cells.append("-"); continue
        ratios = [s / c for c, s in zip(r[False], r[True])]
        cells.append(f"{statistics.median(r[False]):.3g} -> {statistics.median(r[True]):.3g} (x{statistics.median(ratios):.2f})")
    print(f"| {l} | " + " | ".join(cells) + " |")
PYEOF
