#!/usr/bin/env bash
# The multi-rate integrator against the uniform step on paper_u075, 4 seeds each way, to 1 ms
# (issue 9's statistics; docs/multirate.md). The two ensembles have the same ensemble seed, so
# member k has the same initial placement in both. The uniform members cost about 40 min each
# per core on an idle machine; run on a quiet machine, or resume with --restart.
#   bash bench/multirate/statistics_1ms.sh [BUILD_DIR] [OUT_DIR]
#   python3 bench/multirate/compare_statistics.py OUT_DIR/uniform OUT_DIR/multirate
set -euo pipefail
build=${1:-build}
out=${2:-bench-runs/statistics_1ms}
here=$(cd "$(dirname "$0")" && pwd)
case="$here/../../cases/paper_u075.nml"
mkdir -p "$out"
"$build/bin/asphaltene-floc" ensemble "$case" --seeds 4 --processes 2 --no-plots \
  --set "particles.integrator='multirate'" --output "$out/multirate"
"$build/bin/asphaltene-floc" ensemble "$case" --seeds 4 --processes 2 --no-plots --output "$out/uniform"
python3 "$here/compare_statistics.py" "$out/uniform" "$out/multirate"
