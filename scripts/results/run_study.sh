#!/usr/bin/env bash
# The study behind docs/results.md: the reduced scene (cases/default.nml) at the paper's three
# bulk velocities, several seeds each, for the base choices and for every row of the sensitivity
# sweep (scripts/results/sensitivity_rows.tsv), each row one `asphaltene-floc ensemble`; then
# `compare` on every member and on every ensemble (seeds pooled per velocity) and `sweep` on
# every ensemble. make_results.py turns the folders into docs/results.md's tables and figures.
#
#   bash scripts/results/run_study.sh [--out DIR] [--seeds N] [--end-time S] [--rows a,b,...]
#        [--velocities v1,v2,...] [--processes P] [--integrator multirate|uniform]
#        [--psd-interval S] [--case FILE] [--binary PATH] [--reduced]
#
# Defaults: 4 seeds, 0.4 ms, PSD snapshots every 1e-5 s, every row whose status is not
# pending, velocities 0.5,0.75,1.0, 2 processes, multi-rate integrator, case cases/default.nml,
# build/bin/asphaltene-floc, output results_study/ (docs/results.md gives the commands of its
# study). --reduced (the slow test): 2 seeds, 6e-5 s, PSD every 5e-6 s, the rows marked
# `reduced`; options given after --reduced override it. Members run at nice 10.
# A row whose ensemble folder already holds a completed ensemble is not run again, and an
# interrupted one (an ensemble.json, not completed) is continued with `ensemble --restart`.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="results_study"
seeds=4
end_time="4.0e-4"
rows=""
velocities="0.5,0.75,1.0"
processes=2
integrator="multirate"
binary="$root/build/bin/asphaltene-floc"
reduced_mode=0
case_file="$root/cases/default.nml"
psd_interval="1.0e-5"

while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    --end-time) end_time="$2"; shift 2 ;;
    --rows) rows="$2"; shift 2 ;;
    --velocities) velocities="$2"; shift 2 ;;
    --processes) processes="$2"; shift 2 ;;
    --integrator) integrator="$2"; shift 2 ;;
    --binary) binary="$2"; shift 2 ;;
    --case) case_file="$(cd "$(dirname "$2")" && pwd)/$(basename "$2")"; shift 2 ;;
    --psd-interval) psd_interval="$2"; shift 2 ;;
    --reduced) reduced_mode=1; seeds=2; end_time="6.0e-5"; psd_interval="5.0e-6"; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d'; exit 0 ;;
    *) echo "run_study.sh: unknown option '$1' (see --help)" >&2; exit 1 ;;
  esac
done

[ -x "$binary" ] || { echo "run_study.sh: no executable $binary (build first, or --binary PATH)" >&2; exit 1; }
case "$integrator" in multirate|uniform) ;; *) echo "run_study.sh: --integrator must be multirate or uniform" >&2; exit 1 ;; esac

# Rows to run: the named ones, else every row that is not pending (--reduced: those marked reduced).
table="$here/sensitivity_rows.tsv"
selected=()
while IFS=$'\t' read -r id status sets what; do
  case "$id" in ''|'#'*) continue ;; esac
  if [ -n "$rows" ]; then
    case ",$rows," in *",$id,"*) ;; *) continue ;; esac
    if [ "$status" = pending ]; then echo "run_study.sh: row $id is pending (its key is not in the code yet): skipped" >&2; continue; fi
  elif [ "$reduced_mode" = 1 ]; then
    [ "$status" = reduced ] || continue
  else
    [ "$status" = pending ] && continue
  fi
  selected+=("$id"$'\t'"$sets")
done < "$table"
[ ${#selected[@]} -gt 0 ] || { echo "run_study.sh: no row selected" >&2; exit 1; }

mkdir -p "$out/ensembles"
out="$(cd "$out" && pwd)"
{
  echo "seeds=$seeds"
  echo "end_time_s=$end_time"
  echo "velocities=$velocities"
  echo "integrator=$integrator"
  echo "processes=$processes"
  echo "case=$case_file"
  echo "binary=$binary"
  echo "reduced=$reduced_mode"
} > "$out/study.txt"
# CPU seconds per row (this script's children: members, compare, sweep), appended by every
# invocation, so that the base and the sensitivity rows run separately add up.
[ -f "$out/cpu_times_rows.tsv" ] || echo -e "row\tcpu_s" > "$out/cpu_times_rows.tsv"

for entry in "${selected[@]}"; do
  id="${entry%%$'\t'*}"
  sets="${entry#*$'\t'}"
  dir="$out/ensembles/$id"
  args=(--seeds "$seeds" --processes "$processes" --no-plots
        --set "fluid.bulk_velocity_m_per_s=$velocities"
        --set "run.end_time_s=$end_time"
        --set "particles.integrator='$integrator'"
        --set "output.psd_interval_s=$psd_interval")
  if [ -n "$sets" ] && [ "$sets" != "-" ]; then
    IFS=';' read -r -a extra <<< "$sets"
    for s in "${extra[@]}"; do args+=(--set "$s"); done
  fi
  start_cpu=$(awk '{print $14+$15+$16+$17}' /proc/$$/stat)
  if [ -f "$dir/members.tsv" ] && awk -F'\t' 'NR > 1 && $5 != "completed" { bad = 1 } END { exit bad }' "$dir/members.tsv"; then
    echo "== $id: already completed in $dir"
  elif [ -f "$dir/ensemble.json" ]; then
    echo "== $id: resuming $dir"
    nice -n 10 "$binary" ensemble --restart "$dir" --processes "$processes" --no-plots ||
      echo "run_study.sh: ensemble $id exited with $? (failed members are left out of the analysis)" >&2
  else
    echo "== $id: ${args[*]}"
    nice -n 10 "$binary" ensemble "$case_file" "${args[@]}" --output "$dir" ||
      echo "run_study.sh: ensemble $id exited with $? (failed members are left out of the analysis)" >&2
  fi
  # Every member alone (its own Chimmili fit, equilibrium, d_f), the seeds pooled per velocity,
  # and the velocities as one sweep.
  [ -d "$dir/members" ] || { echo "run_study.sh: no members in $dir: row $id not analysed" >&2; continue; }
  for m in "$dir"/members/m*/; do
    [ -d "$m" ] || continue
    [ -f "$m/compare/summary.csv" ] || printf '%s\0' "$m"
  done | xargs -0 -r -P "$processes" -I{} sh -c 'nice -n 10 "$1" compare "$2" > "$2/compare.log" 2>&1 || echo "run_study.sh: compare failed on $2 (see its compare.log)" >&2' sh "$binary" {}
  [ -d "$dir/compare" ] || nice -n 10 "$binary" compare "$dir" > "$dir/compare.log" 2>&1 ||
    echo "run_study.sh: compare failed on $dir (see compare.log)" >&2
  [ -d "$dir/sweep" ] || nice -n 10 "$binary" sweep "$dir" --out "$dir/sweep" > "$dir/sweep.log" 2>&1 ||
    echo "run_study.sh: sweep failed on $dir (see sweep.log)" >&2
  end_cpu=$(awk '{print $14+$15+$16+$17}' /proc/$$/stat)
  ticks=$(getconf CLK_TCK)
  echo -e "$id\t$(( (end_cpu - start_cpu) / ticks ))" >> "$out/cpu_times_rows.tsv"
done
echo "run_study.sh: done; next: /usr/bin/python3 $here/make_results.py --study $out"
