#!/usr/bin/env bash
# Our uniform-step DEM and LAMMPS side by side on one core, interleaved (ours, LAMMPS, ours,
# LAMMPS, ...), on the same 5000-primary workload (docs/performance.md "Against LAMMPS"):
#   gidaspow: bench_dem_channel gidaspow    | lmp channel.in drag gidaspow (per-atom formulas)
#   stokes:   bench_dem_channel stokes      | lmp channel.in drag stokes (per-atom formulas)
#                                           | lmp channel.in drag viscous (fix viscous)
#   flocs:    bench_flocs_channel 5000/20   | lmp channel_flocs.in drag gidaspow (rigid/small)
#                                           | lmp channel_flocs.in drag viscous
# LAMMPS starts from our seeded placement (write_lammps_data). Prints ns per particle-step of
# each run (CPU time: Google Benchmark's cpu_time, LAMMPS' loop time times its "% CPU use"; wall
# time beside it) and the ratios LAMMPS / ours within each round, with the load average.
#   bash bench/lammps/run_side_by_side.sh [BUILD_DIR=build] [ROUNDS=2] [LAMMPS_STEPS=5000]
#        [OUR_MIN_TIME_S=2]
# Needs lmp on PATH (Debian: apt-get install lammps). For benchmarks only: no test uses it.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="${1:-build}"
rounds="${2:-2}"
nrun="${3:-5000}"
min_time="${4:-2}"
bin="$build/bin"
bash "$(dirname "$0")/../ensure_built.sh" "$build" write_lammps_data bench_dem_channel bench_flocs_channel
for exe in bench_dem_channel bench_flocs_channel write_lammps_data; do
  [[ -x "$bin/$exe" ]] || { echo "run_side_by_side.sh: $bin/$exe missing (build it first)" >&2; exit 1; }
done
command -v lmp > /dev/null || { echo "run_side_by_side.sh: lmp not on PATH (apt-get install lammps)" >&2; exit 1; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$bin/write_lammps_data" primaries "$work/primaries.data" > "$work/primaries.txt"
"$bin/write_lammps_data" flocs "$work/flocs.data" > "$work/flocs.txt"
extent=$(awk '/^extent_m/ {print $2}' "$work/flocs.txt")
# ghost cutoff: the floc extent (centre to farthest surface) twice, plus the pair cutoff
# (one diameter) and the skin, so that every atom of a floc is present around its owner
ghost=$(/usr/bin/python3 -c "print(f'{2*$extent + 1.0e-6 + 0.5e-6:.3e}')")
lmp -h > "$work/lmp_help.txt" || true
lmp_version=$(awk '/Simulator/ {sub(/.*Simulator - /, ""); print; exit}' "$work/lmp_help.txt")
echo "# LAMMPS: $lmp_version; floc extent $extent m, ghost cutoff $ghost m; $rounds rounds"

results="$work/results.tsv"
: > "$results"
ours() {  # label executable filter
  local label=$1 exe=$2 filter=$3
  local load; load=$(cut -d' ' -f1 /proc/loadavg)
  "$bin/$exe" --benchmark_filter="$filter" --benchmark_min_time="$min_time" \
    --benchmark_format=json > "$work/ours.json" 2> /dev/null
  /usr/bin/python3 - "$work/ours.json" "$label" "$load" "$round" >> "$results" << 'EOF'
import json, sys
b = json.load(open(sys.argv[1]))["benchmarks"][0]
unit = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}[b["time_unit"]]
n = 5000
print(f"{sys.argv[4]}\t{sys.argv[2]}\tours\t{b['cpu_time'] * unit / n:.3f}\t{b['real_time'] * unit / n:.3f}\t{sys.argv[3]}")
EOF
}
lammps() {  # label input drag
  local label=$1 input=$2 drag=$3
  local load; load=$(cut -d' ' -f1 /proc/loadavg)
  local data="$work/primaries.data"
  [[ $input == channel_flocs.in ]] && data="$work/flocs.data"
  (cd "$work" && lmp -nocite -log none -in "$here/$input" -var here "$here" -var drag "$drag" \
    -var data "$data" -var ghost "$ghost" -var nrun "$nrun" > "$work/lmp_$label.log" 2>&1) ||
    { echo "run_side_by_side.sh: lmp failed, log:" >&2; tail -20 "$work/lmp_$label.log" >&2; exit 1; }
  cp "$work/lmp_$label.log" "$work/lmp_${label}_round$round.log"
  /usr/bin/python3 - "$work/lmp_$label.log" "$label" "$load" "$round" >> "$results" << 'EOF'
import re, sys
log = open(sys.argv[1]).read()
t, steps, atoms = re.findall(r"Loop time of (\S+) on 1 procs for (\d+) steps with (\d+) atoms", log)[-1]
cpu = float(re.findall(r"(\S+)% CPU use", log)[-1]) / 100  # CPU time / wall time of the loop
if int(atoms) != 5000: sys.exit(f"LAMMPS ended with {atoms} atoms, not 5000")
wall = 1e9 * float(t) / (int(steps) * int(atoms))
print(f"{sys.argv[4]}\t{sys.argv[2]}\tlammps\t{wall * cpu:.3f}\t{wall:.3f}\t{sys.argv[3]}")
EOF
}

for round in $(seq 1 "$rounds"); do
  ours gidaspow bench_dem_channel 'BM_ChannelStep/gidaspow/5000$'
  lammps gidaspow channel.in gidaspow
  ours stokes bench_dem_channel 'BM_ChannelStep/stokes/5000$'
  lammps stokes channel.in stokes
  lammps viscous channel.in viscous
  ours flocs bench_flocs_channel 'BM_FlocChannelStep/5000/20$'
  lammps flocs channel_flocs.in gidaspow
  lammps flocs_viscous channel_flocs.in viscous
done

if [[ -n "${KEEP_LOGS:-}" ]]; then mkdir -p "$KEEP_LOGS" && cp "$work"/lmp_*_round*.log "$results" "$KEEP_LOGS/"; fi
/usr/bin/python3 - "$results" << 'EOF'
import sys
rows = [l.split("\t") for l in open(sys.argv[1]).read().split("\n") if l]
ns = {(r[0], r[1], r[2]): float(r[3]) for r in rows}    # CPU time
wall = {(r[0], r[1], r[2]): float(r[4]) for r in rows}
load = {(r[0], r[1], r[2]): r[5] for r in rows}
rounds = sorted({r[0] for r in rows}, key=int)
print("ns per particle-step of CPU time (wall time in brackets); ratio of CPU times")
print("round\tworkload\tours_ns\tlammps_ns\tlammps/ours\tload_ours\tload_lammps")
pairs = [("gidaspow", "gidaspow"), ("stokes", "stokes"), ("stokes", "viscous"), ("flocs", "flocs"),
         ("flocs", "flocs_viscous")]
for rd in rounds:
    for o, l in pairs:
        a, b = ns[(rd, o, "ours")], ns[(rd, l, "lammps")]
        name = o if o == l else f"{o} vs {l}"
        wa, wb = wall[(rd, o, "ours")], wall[(rd, l, "lammps")]
        print(f"{rd}\t{name}\t{a:.2f} ({wa:.2f})\t{b:.2f} ({wb:.2f})\t{b / a:.2f}\t{load[(rd, o, 'ours')]}\t{load[(rd, l, 'lammps')]}")
EOF
