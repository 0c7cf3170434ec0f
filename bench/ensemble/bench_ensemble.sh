#!/usr/bin/env bash
# Ensemble throughput (issue 10): 8 members of a small case (the built-in default case, 600
# primaries two-way coupled, cut to 1e-5 s by a one-value --set) run one after another
# (--processes 1) and two at a time (--processes 2), in one invocation, so both figures come from
# the same machine state. Prints the wall times and their ratio (target: <= 0.55).
# Usage: bench/ensemble/bench_ensemble.sh [BUILD_DIR] [END_TIME_S] [WORK_DIR]
set -euo pipefail
build=${1:-build}
end_time=${2:-1e-5}
work=${3:-$(mktemp -d /tmp/afloc_bench_ensemble.XXXXXX)}
exe="$build/bin/asphaltene-floc"
mkdir -p "$work"
[ -x "$exe" ] || { echo "no $exe: build first" >&2; exit 1; }
run() {  # processes, output folder; prints "wall_s cpu_s" (cpu: user + system of the members)
  local t
  t=$( { TIMEFORMAT='%R %U %S'; time "$exe" ensemble --seeds 8 --set run.end_time_s="$end_time" --processes "$1" \
        --output "$2" --no-plots > "$2.log" 2>&1; } 2>&1 )
  echo "$t" | awk '{printf "%.3f %.3f\n", $1, $2 + $3}'
}
echo "machine: $(nproc) cores, load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
read -r serial serial_cpu < <(run 1 "$work/serial")
read -r parallel parallel_cpu < <(run 2 "$work/parallel")
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
printf "8 members, one after another: %7.2f s wall, %7.2f s cpu\n" "$serial" "$serial_cpu"
printf "8 members, 2 processes:       %7.2f s wall, %7.2f s cpu\n" "$parallel" "$parallel_cpu"
printf "ratio of wall times: %.3f (target <= 0.55)\n" "$(echo "$parallel / $serial" | bc -l)"
# The two ensembles are the same members: their aggregates must be identical.
for f in "$work"/serial/aggregate/g00/*.csv; do
  cmp -s "$f" "$work/parallel/aggregate/g00/$(basename "$f")" || { echo "aggregates differ: $f" >&2; exit 1; }
done
echo "aggregates identical; folders in $work"
