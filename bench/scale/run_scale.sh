#!/usr/bin/env bash
# ns per particle-step and memory per primary at 5e3, 5e4, 5e5 and 1e6 primaries (issue 12;
# docs/performance.md "Scaling with the primary count"), one bench_scale process per scene,
# all in one run so that the ratios between counts are comparable:
#   uniform step: Gidaspow, Stokes, and flocs of 20 (Gidaspow, coalescence and fragmentation);
#   multi-rate:   Gidaspow, and flocs of 20.
#   bash bench/scale/run_scale.sh [BUILD_DIR=build] [COUNTS="5000 50000 500000 1000000"]
#        [STEPS=1000] [MACRO_STEPS=10] [RESORT=16]
# RESORT: contact-list rebuilds between re-sorts into spatial order (the case default, 16; 0:
# creation order, as bench_scale's own default and the table of 2026-12-15).
# Prints the bench_scale lines and a table with each count's cost relative to 5e3's.
set -euo pipefail
build="${1:-build}"
counts="${2:-5000 50000 500000 1000000}"
steps="${3:-1000}"
macro="${4:-10}"
resort="${5:-16}"
bash "$(dirname "$0")/../ensure_built.sh" "$build" bench_scale
exe="$build/bin/bench_scale"
[[ -x "$exe" ]] || { echo "run_scale.sh: $exe missing (build it first)" >&2; exit 1; }
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
run() {  # label, bench_scale options
  local label=$1; shift
  local load; load=$(cut -d' ' -f1 /proc/loadavg)
  # one line per scene (with --resort, bench_scale adds lines of its own)
  local line; line=$("$exe" "$@" --resort "$resort" | tr '\n' ' ')
  echo "$line load=$load"
  echo "$label $line load=$load" >> "$out"
}
echo "# $(date -u +%FT%TZ) $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), resort $resort"
for n in $counts; do
  run uniform_gidaspow --primaries "$n" --drag gidaspow --steps "$steps"
  run uniform_stokes --primaries "$n" --drag stokes --steps "$steps"
  run uniform_flocs20 --primaries "$n" --drag gidaspow --floc-size 20 --steps "$steps"
  run multirate_gidaspow --primaries "$n" --integrator multirate --drag gidaspow --macro-steps "$macro"
  run multirate_flocs20 --primaries "$n" --integrator multirate --drag gidaspow --floc-size 20 \
    --macro-steps "$macro"
done
/usr/bin/python3 - "$out" << 'EOF'
import sys
rows = []
for line in open(sys.argv[1]):
    label, *kv = line.split()
    rows.append((label, dict(x.split("=", 1) for x in kv)))
labels = list(dict.fromkeys(r[0] for r in rows))
print("\nvariant\tprimaries\tns/particle-step\trelative to smallest\tpeak RSS MiB\tbytes/primary (peak)\tload")
for lab in labels:
    rs = [r for l, r in rows if l == lab]
    base = float(rs[0]["ns_per_particle_step"])
    for r in rs:
        ns = float(r["ns_per_particle_step"])
        print(f"{lab}\t{float(r['primaries']):.0f}\t{ns:.3g}\t{ns / base:.2f}\t{r['peak_rss_MiB']}"
              f"\t{r['bytes_per_primary_peak']}\t{r['load']}")
EOF
