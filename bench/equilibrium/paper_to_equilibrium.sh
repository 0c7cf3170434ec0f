#!/usr/bin/env bash
# A paper case to dynamic equilibrium (issue 11): an ensemble of seeds of one paper case with the
# default (multi-rate) integrator, each member ending at its equilibrium (&run
# stop_at_equilibrium, docs/analysis.md "Dynamic equilibrium") or at END_S at the latest.
# Members run one after the other on one core (P = 1); a stopped ensemble resumes with
#   build/bin/asphaltene-floc ensemble --restart OUT --processes 1
# Usage: bash bench/equilibrium/paper_to_equilibrium.sh BUILD OUT [CASE] [SEEDS] [END_S] [P] [--set K=V]...
# (further --set arguments go to the ensemble, e.g. --set fragmentation.bond_strength_N=8.28e-8).
# With LATE_OPTIONS=1 in the environment the members run with the three late-state options of
# docs/multirate.md from t = 0 (fine_step_fluid_hold = 10, sub_step_margin = 'scaled',
# fine_step_multiple_max = 20; 9-11x cheaper past 15 ms). ENSEMBLE_SEED=S sets the ensemble seed
# (default 1), so that further members of a case get seeds of their own; STOP_AT_EQUILIBRIUM=.false.
# runs every member to END_S (for a study cut at one common time, scripts/results/assemble_study.py).
# FAST_FLUID=1 adds the fluid-step options of docs/performance_flow.md, seventh session
# (mass_tolerance_step 1e-4, time_dominance 0.25, one outer iteration a step: the floc statistics
# unchanged at 1 ms within +0.1 +- 0.6 %).
# EXCHANGE=semi_implicit sets &coupling exchange (docs/coupling.md "Runs that diverged with the
# explicit exchange": at 0.3x Table 2's bond strength past 10 ms runs stopped with either exchange).
set -euo pipefail
build=${1:?build dir}; out=${2:?output dir}
case_file=${3:-cases/paper_u075.nml}; seeds=${4:-4}; end_s=${5:-0.05}; procs=${6:-1}
extra=()
if [ "${LATE_OPTIONS:-0}" = 1 ]; then
  extra=(--set particles.fine_step_fluid_hold=10 --set "particles.sub_step_margin='scaled'"
        --set particles.fine_step_multiple_max=20)
fi
if [ "${FAST_FLUID:-0}" = 1 ]; then
  extra+=(--set coupling.fluid_mass_tolerance_step=1e-4 --set coupling.fluid_time_dominance=0.25
          --set coupling.fluid_max_outer_iterations=1)
fi
if [ -n "${EXCHANGE:-}" ]; then extra+=(--set "coupling.exchange='$EXCHANGE'"); fi
cd "$(dirname "$0")/../.."
exec "$build/bin/asphaltene-floc" ensemble "$case_file" --seeds "$seeds" --processes "$procs" \
  --ensemble-seed "${ENSEMBLE_SEED:-1}" "${extra[@]}" \
  --set run.end_time_s="$end_s" --set run.stop_at_equilibrium="${STOP_AT_EQUILIBRIUM:-.true.}" \
  --set output.snapshot_interval_s=1e-3 --set output.psd_interval_s=2.5e-4 \
  --set checkpoint.interval_s=2.5e-4 "${@:7}" --no-plots --output "$out"
