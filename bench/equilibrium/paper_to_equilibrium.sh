#!/usr/bin/env bash
# A paper case to dynamic equilibrium (issue 11): an ensemble of seeds of one paper case with the
# default (multi-rate) integrator, each member ending at its equilibrium (&run
# stop_at_equilibrium, docs/analysis.md "Dynamic equilibrium") or at END_S at the latest.
# Members run one after the other on one core (P = 1); a stopped ensemble resumes with
#   build/bin/asphaltene-floc ensemble --restart OUT --processes 1
# Usage: bash bench/equilibrium/paper_to_equilibrium.sh BUILD OUT [CASE] [SEEDS] [END_S] [P]
set -euo pipefail
build=${1:?build dir}; out=${2:?output dir}
case_file=${3:-cases/paper_u075.nml}; seeds=${4:-4}; end_s=${5:-0.05}; procs=${6:-1}
cd "$(dirname "$0")/../.."
exec "$build/bin/asphaltene-floc" ensemble "$case_file" --seeds "$seeds" --processes "$procs" \
  --set run.end_time_s="$end_s" --set run.stop_at_equilibrium=.true. \
  --set output.snapshot_interval_s=1e-3 --set output.psd_interval_s=2.5e-4 \
  --set checkpoint.interval_s=2.5e-4 --no-plots --output "$out"
