#!/usr/bin/env bash
# Runs the three paper cases with the multi-rate integrator to END seconds of simulated time
# (default 1e-3) one after another on one core, and prints simulated milliseconds per wall
# minute and the share of bodies on fine steps from each run's time series.
#   bash bench/multirate/run_paper_cases.sh [BUILD_DIR] [END_S] [OUT_DIR]
set -euo pipefail
build=${1:-build}
end=${2:-1e-3}
out=${3:-bench-runs/multirate}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
for v in 050 075 100; do
  "$build/bin/asphaltene-floc" run "$here/paper_u${v}_multirate.nml" --end-time "$end" --out "$out" > "$out/u$v.log" 2>&1
  folder=$(ls -td "$out"/paper_u${v}_multirate-* | head -n 1)
  python3 - "$folder/timeseries.csv" "$v" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
last = rows[-1]
t, wall = float(last["time_s"]), float(last["wall_time_s"])
print(f"paper_u{sys.argv[2]}: {t*1e3:.3g} ms simulated in {wall:.1f} s wall: "
      f"{t*1e3/(wall/60):.3g} ms per wall minute; fine-step share {float(last['fine_body_share']):.4f}; "
      f"missed contacts {int(float(last['missed_contacts']))}; mean primaries per floc {float(last['mean_primaries_per_floc']):.3f}")
PY
done
